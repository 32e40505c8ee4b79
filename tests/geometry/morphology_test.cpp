// Morphology features of robots simple enough to work out by hand, and of the seed's
// quadruped (data/quadruped.adam).
#include "adam/morphology.hpp"

#include <gtest/gtest.h>

#include <initializer_list>
#include <stdexcept>
#include <utility>

#include "adam/script.hpp"
#include "test_robots.hpp"

namespace adam {
namespace {

using test::mod;

std::vector<double> features_of(const RobotSpec& r, double s = 1.0) {
  return morphology_features(r, place(r, PlacementOptions{s, true}));
}
double feature(const std::vector<double>& f, const char* name) { return f[morphology_feature_index(name)]; }

/// Expects each named feature of f to have its value (to round-off: the counts are whole).
void expect_features(const std::vector<double>& f, std::initializer_list<std::pair<const char*, double>> want) {
  for (const auto& [name, value] : want) EXPECT_NEAR(feature(f, name), value, 1e-12) << name;
}

TEST(Morphology, ChainOfTwoAlongX) {
  for (double s : {1.0, 0.25}) {
    SCOPED_TRACE("s = " + std::to_string(s));
    // Ha Hb: four cubes in a row along x, 4s x s x s.
    const auto f = features_of(RobotSpec::from_modules({mod("Ha"), mod("Hb", 0)}), s);
    // symmetry 1: every cube lies in the head's x-z plane.
    expect_features(f, {{"modules", 2}, {"limbs", 0}, {"depth", 1}, {"powered", 0}, {"proportion", 0.25},
                        {"coverage", 1.0}, {"height", 0.25}, {"symmetry", 1.0}});
  }
}

TEST(Morphology, LimbsOnTheHead) {
  // data/limbs_on_head.adam: Ha P3(Hb) P7(Hc) Hd. Hb and Hc hang two cubes below Ha's cubes,
  // Hd continues the chain: the box is 4 x 1 x 3, 8 cubes in it.
  RobotSpec r = RobotSpec::from_modules({mod("Ha"), mod("Hb", 0, 3), mod("Hc", 0, 7), mod("Hd", 0)});
  r.params(1).powered = true;
  r.params(2).soft = true;
  const auto f = features_of(r);
  expect_features(f, {{"modules", 4}, {"limbs", 2}, {"depth", 1}, {"powered", 0.25}, {"jointed", 0.5},
                      {"proportion", 0.25}, {"coverage", 8.0 / 12.0}, {"height", 0.75}, {"symmetry", 1.0}});
}

TEST(Morphology, ALimbToOneSideBreaksTheMirror) {
  // Ha P6(Hb): Hb leaves cube 1 of Ha to the right (-y), two cubes long. No cube of Hb has a
  // mirror image in the x-z plane; in the y-z plane (x -> -x) Ha's two cubes mirror each
  // other and Hb's do not: 2 of 4.
  const auto f = features_of(RobotSpec::from_modules({mod("Ha"), mod("Hb", 0, 6)}));
  // proportion: 2 x 3 in the ground plane.
  expect_features(f, {{"limbs", 1}, {"symmetry", 0.5}, {"proportion", 2.0 / 3.0}, {"coverage", 4.0 / 6.0}});
}

TEST(Morphology, TheSeedsQuadruped) {
  // Six body modules in a chain, four two-module legs at P6 (limbs), powered hips, elastic
  // feet; the deepest foot hangs from H_body4 (depth 4): depth 6.
  const RobotSpec q = test::data_robot("quadruped.adam");
  const auto f = features_of(q);
  expect_features(f, {{"modules", 14}, {"limbs", 4}, {"depth", 6}, {"powered", 4.0 / 14.0}, {"jointed", 8.0 / 14.0}});
}

TEST(Morphology, UnknownFeatureNamesTheKnownOnes) {
  try {
    morphology_feature_index("legs");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("expected one of modules, limbs"), std::string::npos) << e.what();
  }
  EXPECT_THROW(morphology_features(RobotSpec::from_modules({mod("Ha")}), Placement{}), std::invalid_argument);
}

}  // namespace
}  // namespace adam
