#include "adam/geometry_json.hpp"

#include <gtest/gtest.h>

#include "adam/robot_spec.hpp"

namespace adam {
namespace {

Module mod(const std::string& name, int parent = -1, Face at = kDefaultAtFace, double init_deg = 0.0) {
  Module m;
  m.name = name;
  m.parent = parent;
  m.at = at;
  m.params.init_angle_deg = init_deg;
  return m;
}

TEST(GeometryJson, ValidChainLayout) {
  const RobotSpec robot = RobotSpec::from_modules({mod("Ha"), mod("Hb", 0)});
  const nlohmann::json j = geometry_json(robot, check_geometry(robot));
  EXPECT_EQ(j["valid"], true);
  EXPECT_EQ(j["modules"], 2);
  ASSERT_EQ(j["cubes"].size(), 4u);
  const nlohmann::json& c = j["cubes"][3];
  EXPECT_EQ(c["module"], "Hb");
  EXPECT_EQ(c["cube"], 1);
  EXPECT_EQ(c["center"], nlohmann::json({2.5, 0.0, 0.5}));
  EXPECT_EQ(c["rotation"], nlohmann::json({{1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, {0.0, 0.0, 1.0}}));
  EXPECT_EQ(j["intersections"], nlohmann::json::array());
  const nlohmann::json& d = j["descriptors"];
  EXPECT_DOUBLE_EQ(d["hull_volume_m3"].get<double>(), 4.0);
  EXPECT_DOUBLE_EQ(d["footprint_area_m2"].get<double>(), 4.0);
  EXPECT_EQ(d["extents"], nlohmann::json({4.0, 1.0, 1.0}));
  EXPECT_EQ(d["com_inside_footprint"], true);
  EXPECT_EQ(d["limbs"], 0);
  EXPECT_EQ(d["tree_depth"], 1);
  EXPECT_EQ(d["footprint"].size(), 4u);
}

TEST(GeometryJson, VectorsNameTheirUnitAndKeepTheOldNames) {
  // docs/cli.md: a key with a unit names it; the old names stay as aliases ("center", the older key).
  const RobotSpec robot = RobotSpec::from_modules({mod("Ha"), mod("Hb", 0)});
  const nlohmann::json j = geometry_json(robot, check_geometry(robot));
  for (const nlohmann::json& c : j["cubes"]) {
    ASSERT_TRUE(c.contains("center_m"));
    EXPECT_EQ(c["center_m"], c["center"]);
  }
  EXPECT_EQ(j["cubes"][3]["center_m"], nlohmann::json({2.5, 0.0, 0.5}));
  const nlohmann::json& d = j["descriptors"];
  for (const char* key : {"center_of_mass", "bbox_min", "bbox_max", "extents"}) {
    const std::string with_unit = std::string(key) + "_m";
    ASSERT_TRUE(d.contains(with_unit)) << with_unit;
    EXPECT_EQ(d[with_unit], d[key]) << key;
  }
  EXPECT_EQ(d["extents_m"], nlohmann::json({4.0, 1.0, 1.0}));
  EXPECT_EQ(d["bbox_min_m"], nlohmann::json({-1.0, -0.5, 0.0}));
}

TEST(GeometryJson, QuarterTurnRotationIsWrittenExactly) {
  // Ha at 90°: cube 1 stands up; its rotation maps x to z and z to -x.
  const RobotSpec robot = RobotSpec::from_modules({mod("Ha", -1, 9, 90)});
  const nlohmann::json j = geometry_json(robot, check_geometry(robot));
  EXPECT_EQ(j["cubes"][1]["rotation"], nlohmann::json({{0.0, 0.0, -1.0}, {0.0, 1.0, 0.0}, {1.0, 0.0, 0.0}}));
  EXPECT_EQ(j["cubes"][1]["center"], nlohmann::json({0.0, 0.0, 1.0}));
}

TEST(GeometryJson, IntersectionsAreNamePairs) {
  const RobotSpec robot = RobotSpec::from_modules({mod("Ha"), mod("Hb", 0, 1), mod("Hc", 0, 5, -90)});
  const nlohmann::json j = geometry_json(robot, check_geometry(robot));
  EXPECT_EQ(j["valid"], false);
  EXPECT_EQ(j["intersections"].dump(), R"([["Hb","Hc"]])");
}

TEST(GeometryJson, SweepNamesHingesAndPairs) {
  std::vector<Module> ms{mod("Ha"), mod("Hb", 0, 1), mod("Hc", 0, 5)};
  ms[2].params.powered = true;
  const RobotSpec robot = RobotSpec::from_modules(ms);
  SweepOptions o;
  o.samples = 3;  // -90, 0, 90
  const nlohmann::json j = sweep_json(robot, sweep_hinges(robot, {}, o));
  EXPECT_EQ(j["collision_free"], false);
  ASSERT_EQ(j["hinges"].size(), 1u);
  EXPECT_EQ(j["hinges"][0]["module"], "Hc");
  EXPECT_EQ(j["hinges"][0]["angles_deg"], nlohmann::json({-90.0, 0.0, 90.0}));
  ASSERT_EQ(j["hinges"][0]["collisions"].size(), 1u);
  EXPECT_EQ(j["hinges"][0]["collisions"][0]["angle_deg"], -90.0);
  EXPECT_EQ(j["hinges"][0]["collisions"][0]["modules"].dump(), R"(["Hb","Hc"])");
}

}  // namespace
}  // namespace adam
