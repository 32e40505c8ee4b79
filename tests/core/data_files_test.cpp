// Every robot in data/ parses, survives parse -> write -> parse, and is in canonical form.
#include <gtest/gtest.h>

#include <filesystem>

#include "test_util.hpp"
#include "test_robots.hpp"

namespace adam {
namespace {

using test::data_files;

TEST(DataFiles, ThereAreExamples) { EXPECT_GE(data_files().size(), 10u); }

TEST(DataFiles, RoundTripAndCanonicalForm) {
  for (const std::string& path : data_files()) {
    SCOPED_TRACE(path);
    const std::string text = read_script_file(path, 1 << 20);
    const ScriptSpec script = parse_script(text, path);
    const RobotSpec robot = expand(script);
    EXPECT_EQ(write_script(script), text) << "not in canonical form: run adam fmt -i " << path;
    EXPECT_EQ(parse_script(write_script(script), path), script);
    EXPECT_EQ(parse_robot(write_robot(robot)), robot);
    EXPECT_EQ(write_robot(parse_robot(write_robot(robot))), write_robot(robot));
  }
}

TEST(DataFiles, QuadrupedHasFourLegsFromOneBodyPart) {
  const RobotSpec q = test::data_robot("quadruped.adam");
  EXPECT_EQ(q.size(), 14u);
  for (int n = 1; n <= 4; ++n) {
    const int leg = q.find("H_leg__leg" + std::to_string(n));
    ASSERT_GE(leg, 0);
    EXPECT_TRUE(q[leg].params.powered);
    EXPECT_EQ(q[leg].params.phase_deg, 0);
    EXPECT_EQ(q[leg].params.init_angle_deg, -60);
    EXPECT_TRUE(q[q.find("H_foot__leg" + std::to_string(n))].params.soft);
  }
  const RobotSpec p = test::data_robot("quadruped_phases.adam");
  EXPECT_EQ(p[p.find("H_leg__leg3")].params.phase_deg, 90);
}

}  // namespace
}  // namespace adam
