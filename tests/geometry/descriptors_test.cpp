// Descriptors of shapes simple enough to compute by hand.
#include "adam/descriptors.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "adam/placement.hpp"
#include "adam/robot_spec.hpp"

#include "test_robots.hpp"

namespace adam {
namespace {

using V = Eigen::Vector3d;

using test::mod;

Descriptors describe(const RobotSpec& r, double s = 1.0, DescriptorOptions o = {}) {
  return compute_descriptors(r, place(r, PlacementOptions{s, true}), o);
}

TEST(Descriptors, SingleModule) {
  for (double s : {1.0, 0.2}) {
    SCOPED_TRACE("s = " + std::to_string(s));
    const Descriptors d = describe(RobotSpec::from_modules({mod("Ha")}), s);
    EXPECT_NEAR(d.hull_volume_m3, 2 * s * s * s, 1e-12);
    EXPECT_NEAR(d.hull_area_m2, 10 * s * s, 1e-12);  // 2·(2 + 2 + 1) s²
    EXPECT_NEAR(d.footprint_area_m2, 2 * s * s, 1e-12);
    EXPECT_EQ(d.footprint.size(), 4u);
    EXPECT_LT((d.center_of_mass - V(0, 0, s / 2)).norm(), 1e-12);
    EXPECT_TRUE(d.com_inside_footprint);
    EXPECT_NEAR(d.stability_margin_m, s / 2, 1e-12);  // to the long sides y = ±s/2
    EXPECT_LT((d.extents() - V(2 * s, s, s)).norm(), 1e-12);
    EXPECT_NEAR(d.bbox_min.z(), 0.0, 1e-15);
    EXPECT_EQ(d.modules, 1);
    EXPECT_EQ(d.limbs, 0);
    EXPECT_EQ(d.tree_depth, 0);
    EXPECT_DOUBLE_EQ(d.total_mass_kg, 2.0);
  }
}

TEST(Descriptors, FootprintIsCounterClockwise) {
  const Descriptors d = describe(RobotSpec::from_modules({mod("Ha")}));
  double twice_area = 0;
  for (std::size_t i = 0; i < d.footprint.size(); ++i) {
    const auto& a = d.footprint[i];
    const auto& b = d.footprint[(i + 1) % d.footprint.size()];
    twice_area += a.x() * b.y() - b.x() * a.y();
  }
  EXPECT_NEAR(twice_area, 4.0, 1e-12);
}

TEST(Descriptors, StraightChain) {
  const Descriptors d = describe(RobotSpec::from_modules({mod("Ha"), mod("Hb", 0), mod("Hc", 1)}));
  EXPECT_NEAR(d.hull_volume_m3, 6.0, 1e-12);
  EXPECT_NEAR(d.hull_area_m2, 2 * (6 + 6 + 1), 1e-12);
  EXPECT_NEAR(d.footprint_area_m2, 6.0, 1e-12);
  EXPECT_LT((d.center_of_mass - V(2, 0, 0.5)).norm(), 1e-12);
  EXPECT_LT((d.extents() - V(6, 1, 1)).norm(), 1e-12);
  EXPECT_EQ(d.limbs, 0);
  EXPECT_EQ(d.tree_depth, 2);
}

TEST(Descriptors, LShape) {
  // `Ha P5(Hb)`: Hb stands on Ha's second cube. Side view (x, z): the hull is the pentagon
  // (-1,0) (1,0) (1,3) (0,3) (-1,1), area 5, perimeter 7 + √5, extruded by 1 along y.
  const Descriptors d = describe(RobotSpec::from_modules({mod("Ha"), mod("Hb", 0, 5)}));
  EXPECT_NEAR(d.hull_volume_m3, 5.0, 1e-12);
  EXPECT_NEAR(d.hull_area_m2, 2 * 5.0 + (7 + std::sqrt(5.0)), 1e-12);
  EXPECT_NEAR(d.footprint_area_m2, 2.0, 1e-12);
  // Cube centres (x, z): (-0.5, 0.5) (0.5, 0.5) (0.5, 1.5) (0.5, 2.5).
  EXPECT_LT((d.center_of_mass - V(0.25, 0, 1.25)).norm(), 1e-12);
  EXPECT_TRUE(d.com_inside_footprint);
  EXPECT_NEAR(d.stability_margin_m, 0.5, 1e-12);
  EXPECT_LT((d.extents() - V(2, 1, 3)).norm(), 1e-12);
  EXPECT_EQ(d.limbs, 1);
  EXPECT_EQ(d.tree_depth, 1);
}

TEST(Descriptors, OverhangTipsOutsideTheFootprint) {
  // Hb stands on Ha's second cube with its hinge at 90°, so its second cube points +x;
  // Hc continues it horizontally. Cube centres x: -0.5, 0.5 (Ha), 0.5, 1 (Hb), 2, 3 (Hc):
  // the centre of mass is at x = 6.5 / 6, beyond the footprint's edge x = 1.
  const RobotSpec r =
      RobotSpec::from_modules({mod("Ha"), mod("Hb", 0, 5, 0, Orientation::N, 90), mod("Hc", 1)});
  const Descriptors d = describe(r);
  EXPECT_NEAR(d.center_of_mass.x(), 6.5 / 6, 1e-12);
  EXPECT_NEAR(d.footprint_area_m2, 2.0, 1e-12);
  EXPECT_FALSE(d.com_inside_footprint);
  EXPECT_NEAR(d.stability_margin_m, -(6.5 / 6 - 1), 1e-12);
}

TEST(Descriptors, RestingOnAnEdgeHasADegenerateFootprint) {
  // Rolled 45° about x, the module rests on one long edge: the footprint is a segment.
  const Descriptors d = describe(RobotSpec::from_modules({mod("Ha")}, {45, 0, 0}));
  EXPECT_EQ(d.footprint.size(), 2u);
  EXPECT_EQ(d.footprint_area_m2, 0.0);
  EXPECT_FALSE(d.com_inside_footprint);
  EXPECT_NEAR(d.stability_margin_m, 0.0, 1e-12);  // the centre of mass is right above the edge
  EXPECT_NEAR(d.hull_volume_m3, 2.0, 1e-12);      // volume does not depend on the pose
  EXPECT_NEAR(d.extents().z(), std::sqrt(2.0), 1e-12);
}

TEST(Descriptors, LimbsCountNonDefaultAttachments) {
  // P9 is the chain face: `Ha P9(Hb)` is the chain `Ha Hb`, not a limb.
  EXPECT_EQ(describe(RobotSpec::from_modules({mod("Ha"), mod("Hb", 0, 9)})).limbs, 0);
  const RobotSpec r = RobotSpec::from_modules(
      {mod("Ha"), mod("Hb", 0, 6), mod("Hc", 0, 8), mod("Hd", 0, 9), mod("He", 3, 2), mod("Hf", 4, 9)});
  const Descriptors d = describe(r);
  EXPECT_EQ(d.limbs, 3);       // Hb, Hc, He
  EXPECT_EQ(d.tree_depth, 3);  // Ha - Hd - He - Hf
}

TEST(Descriptors, MassOption) {
  DescriptorOptions o;
  o.cube_mass_kg = 0.25;
  const Descriptors d = describe(RobotSpec::from_modules({mod("Ha"), mod("Hb", 0)}), 1.0, o);
  EXPECT_DOUBLE_EQ(d.total_mass_kg, 1.0);
  o.cube_mass_kg = 0;
  EXPECT_THROW(describe(RobotSpec::from_modules({mod("Ha")}), 1.0, o), std::invalid_argument);
  const RobotSpec two = RobotSpec::from_modules({mod("Ha"), mod("Hb", 0)});
  EXPECT_THROW(compute_descriptors(two, place(RobotSpec::from_modules({mod("Ha")}))), std::invalid_argument);
}

}  // namespace
}  // namespace adam
