// Geometry of robots written as Adam scripts: the seed's equivalent spellings, and every
// robot in data/.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "adam/descriptors.hpp"
#include "adam/placement.hpp"
#include "adam/script.hpp"
#include "adam/validation.hpp"
#include "test_robots.hpp"

namespace adam {
namespace {

using test::data_files;

void expect_same_geometry(const Placement& a, const Placement& b) {
  ASSERT_EQ(a.cubes.size(), b.cubes.size());
  for (std::size_t i = 0; i < a.cubes.size(); ++i) {
    EXPECT_LT((a.cubes[i].position - b.cubes[i].position).norm(), 1e-12) << "cube " << i;
    EXPECT_LT((a.cubes[i].rotation - b.cubes[i].rotation).norm(), 1e-12) << "cube " << i;
  }
}

TEST(ScriptGeometry, FiveSpellingsOfHaHbAreOneGeometry) {
  const char* spellings[] = {
      "STRUCTURE Ha Hb PARAMETERS",
      "STRUCTURE Ha P9(Hb) PARAMETERS",
      "STRUCTURE Ha P0 Hb PARAMETERS",
      "STRUCTURE Ha N Hb PARAMETERS",
      "STRUCTURE Ha P9(P0 N Hb) PARAMETERS",
  };
  const Placement first = place(parse_robot(spellings[0]), PlacementOptions{1.0, false});
  ASSERT_EQ(first.module_count(), 2u);
  EXPECT_LT((first.module_frames[1].position - Eigen::Vector3d(2, 0, 0)).norm(), 1e-15);
  EXPECT_LT((first.module_frames[1].rotation - Eigen::Matrix3d::Identity()).norm(), 1e-15);
  for (const char* text : spellings) {
    SCOPED_TRACE(text);
    expect_same_geometry(place(parse_robot(text), PlacementOptions{1.0, false}), first);
  }
}

TEST(ScriptGeometry, LimbFoldedOntoSiblingIsRejectedWithItsLocation) {
  const RobotSpec robot = parse_robot(R"(STRUCTURE
  Ha
    P1(Hb)
    P5(Hc)
PARAMETERS
  Hc.initAngle(-90)
)", "towers.adam");
  const ValidationReport r = validate(robot);
  ASSERT_FALSE(r.valid);
  try {
    throw_if_invalid(robot, r);
    FAIL() << "expected a ValidationError";
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.location().str(), "towers.adam:4:8");  // where Hc is written
    EXPECT_NE(std::string(e.what()).find("'Hb' and 'Hc'"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(validate(parse_robot("STRUCTURE Ha P1(Hb) P5(Hc) PARAMETERS Hc.initAngle(90)")).valid);
}

TEST(ScriptGeometry, InitAngleMovesLimbsOfTheSecondCubeOnly) {
  const RobotSpec flat = parse_robot("STRUCTURE Ha P1(Hb) P5(Hc) PARAMETERS");
  const RobotSpec bent = parse_robot("STRUCTURE Ha P1(Hb) P5(Hc) PARAMETERS Ha.initAngle(45)");
  const Placement a = place(flat, PlacementOptions{1.0, false}), b = place(bent, PlacementOptions{1.0, false});
  const int hb = flat.find("Hb"), hc = flat.find("Hc");
  EXPECT_LT((a.cube(hb, 1).position - b.cube(hb, 1).position).norm(), 1e-15);
  EXPECT_GT((a.cube(hc, 1).position - b.cube(hc, 1).position).norm(), 0.5);
}

TEST(ScriptGeometry, EveryDataRobotIsValid) {
  const auto files = data_files();
  if (files.empty()) GTEST_SKIP() << "no data/*.adam files";
  for (const std::string& path : files) {
    SCOPED_TRACE(path);
    const RobotSpec robot = load_robot(path);
    const Placement p = place(robot);
    const ValidationReport r = validate(p);
    EXPECT_TRUE(r.valid) << validation_message(robot, r);
    EXPECT_EQ(validate_all_pairs(p).intersections, r.intersections);
    const Descriptors d = compute_descriptors(robot, p);
    EXPECT_GT(d.hull_volume_m3, 2.0 * static_cast<double>(robot.size()) - 1e-9)
        << "the hull holds every cube, at least 2 s³ per module";
  }
}

}  // namespace
}  // namespace adam
