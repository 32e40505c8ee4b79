#include "adam/validation.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <thread>

#include "adam/placement.hpp"
#include "adam/robot_spec.hpp"
#include "adam/source_location.hpp"
#include "detail/random_robot.hpp"

#include "test_robots.hpp"

namespace adam {
namespace {

using V = Eigen::Vector3d;
constexpr double kPi = 3.14159265358979323846;

using test::mod;

/// Two limbs standing on top of Ha, side by side: Hb on cube 0 (P1), Hc on cube 1 (P5).
/// Their cubes touch along the plane x = 0. Turning Hc's hinge negative folds Hc's second
/// cube back over Hb.
RobotSpec two_towers(double hc_angle_deg) {
  return RobotSpec::from_modules(
      {mod("Ha"), mod("Hb", 0, 1), mod("Hc", 0, 5, 0, Orientation::N, hc_angle_deg)});
}

/// A hand-made placement of two modules of edge s: module 0 along x at the origin, module
/// 1 a copy moved by `offset` and turned by `turn`.
Placement two_modules(double s, const V& offset, const Eigen::Matrix3d& turn = Eigen::Matrix3d::Identity()) {
  Placement p;
  p.cube_size_m = s;
  p.module_frames.resize(2);
  p.hinge_angles_rad = {0, 0};
  p.module_frames[1].rotation = turn;
  p.module_frames[1].position = offset;
  for (int i = 0; i < 2; ++i)
    for (int k = 0; k < 2; ++k) p.cubes.push_back(p.module_frames[i] * cube_in_module(k, 0, s));
  return p;
}

TEST(Validation, SingleModuleIsValidEvenFoldedOntoItself) {
  // The two cubes of one module overlap at 150° (that is the hinge); they are never tested.
  const ValidationReport r = validate(RobotSpec::from_modules({mod("Ha", -1, 9, 0, Orientation::N, 150)}));
  EXPECT_TRUE(r.valid);
  EXPECT_EQ(r.tested_pairs, 0u);
}

TEST(Validation, TouchingFacesAreValidAlthoughFclReportsThem) {
  const ValidationReport r = validate(two_towers(0));
  EXPECT_TRUE(r.valid);
  EXPECT_TRUE(r.intersections.empty());
  // Ha-Hb, Ha-Hc face contacts and Hb-Hc side by side: FCL counts touching as colliding.
  EXPECT_GE(r.contact_pairs, 4u);
  EXPECT_GE(r.tested_pairs, r.contact_pairs);
}

TEST(Validation, LimbFoldedBackOntoSiblingIntersects) {
  // At -90° Hc's second cube lies centred at (0, 0, 1.5): half inside Hb's first cube.
  const RobotSpec robot = two_towers(-90);
  const ValidationReport r = validate(robot);
  ASSERT_FALSE(r.valid);
  ASSERT_EQ(r.intersections.size(), 1u);
  EXPECT_EQ(robot[r.intersections[0].first].name, "Hb");
  EXPECT_EQ(robot[r.intersections[0].second].name, "Hc");
  double deepest = 0;
  for (const auto& c : r.cube_intersections) deepest = std::max(deepest, c.depth_m);
  EXPECT_NEAR(deepest, 0.5, 1e-12);
  // Folding the other way is free.
  EXPECT_TRUE(validate(two_towers(90)).valid);
}

TEST(Validation, ChainFoldedBackOntoItselfIntersects) {
  // `Ha Hb` with Hb at 150°: Hb's second cube swings back over Hb's first one (allowed)
  // and one of its corners, (0.884, 0.067) before resting, enters Ha's second cube.
  const RobotSpec robot = RobotSpec::from_modules({mod("Ha"), mod("Hb", 0, 9, 0, Orientation::N, 150)});
  const ValidationReport r = validate(robot);
  ASSERT_FALSE(r.valid);
  EXPECT_EQ(r.intersections, (std::vector<std::pair<int, int>>{{0, 1}}));
  ASSERT_EQ(r.cube_intersections.size(), 1u);
  EXPECT_EQ(r.cube_intersections[0].cube_a, 1);
  EXPECT_EQ(r.cube_intersections[0].cube_b, 1);
  EXPECT_EQ(validate_all_pairs(place(robot)).intersections, r.intersections);
  // At 90° the second cube stands upright on Hb's first: touching only.
  EXPECT_TRUE(validate(RobotSpec::from_modules({mod("Ha"), mod("Hb", 0, 9, 0, Orientation::N, 90)})).valid);
}

TEST(Validation, ToleranceIsOneMillionthOfTheCubeEdge) {
  // Module 1 stands beside module 0 in +y: gap 0 touches; overlaps below 1e-6·s are
  // still valid, overlaps above are not. Checked at two cube sizes and with module 1
  // turned about the contact normal, so the contact is not face-aligned.
  for (double s : {1.0, 0.05}) {
    for (double turn_deg : {0.0, 30.0}) {
      SCOPED_TRACE("s = " + std::to_string(s) + ", turn = " + std::to_string(turn_deg));
      const Eigen::Matrix3d turn = Eigen::AngleAxisd(turn_deg * kPi / 180, V(0, 1, 0)).toRotationMatrix();
      auto at_overlap = [&](double overlap_rel) { return validate(two_modules(s, V(0, s * (1 - overlap_rel), 0), turn)); };
      EXPECT_TRUE(at_overlap(-1e-3).valid);  // a gap
      EXPECT_TRUE(at_overlap(0.0).valid);    // exactly touching
      EXPECT_TRUE(at_overlap(0.5e-6).valid);
      EXPECT_TRUE(at_overlap(0.9e-6).valid);
      const ValidationReport over = at_overlap(1.5e-6);
      ASSERT_FALSE(over.valid);
      EXPECT_EQ(over.intersections, (std::vector<std::pair<int, int>>{{0, 1}}));
      for (const auto& c : over.cube_intersections) EXPECT_NEAR(c.depth_m, 1.5e-6 * s, 1e-12 * s);
      EXPECT_FALSE(at_overlap(2e-6).valid);
      EXPECT_FALSE(at_overlap(0.3).valid);
    }
  }
}

TEST(Validation, EdgeAgainstFaceUsesTheTrueDepth) {
  // Module 1 turned 45° about z and pushed along x until one vertical edge of its cube
  // presses into the front face of module 0's second cube.
  const double s = 1.0, h = s / 2;
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(kPi / 4, V(0, 0, 1)).toRotationMatrix();
  // Module 1's first cube is centred at offset + turn·(-h, 0, 0); its edge nearest to
  // module 0 reaches h·√2 towards -x from that centre. Place that edge at x = s - d.
  auto at_depth = [&](double d) {
    const V cube_centre(s + h * std::sqrt(2.0) - d, 0, 0);
    return validate(two_modules(s, cube_centre - turn * V(-h, 0, 0), turn));
  };
  EXPECT_TRUE(at_depth(0.0).valid);
  EXPECT_TRUE(at_depth(0.5e-6).valid);
  const ValidationReport r = at_depth(1e-3);
  ASSERT_FALSE(r.valid);
  ASSERT_EQ(r.cube_intersections.size(), 1u);
  EXPECT_NEAR(r.cube_intersections[0].depth_m, 1e-3, 1e-12);
  EXPECT_EQ(r.cube_intersections[0].cube_a, 1);
  EXPECT_EQ(r.cube_intersections[0].cube_b, 0);
}

TEST(Validation, StopAtFirstReportsOnePair) {
  // Two folded towers: Hc onto Hb above Ha, and the same mirrored below, He onto Hd.
  const RobotSpec robot = RobotSpec::from_modules({mod("Ha"), mod("Hb", 0, 1), mod("Hd", 0, 3),
                                                   mod("Hc", 0, 5, 0, Orientation::N, -90),
                                                   mod("He", 0, 7, 0, Orientation::N, -90)});
  const ValidationReport all = validate(robot);
  ASSERT_EQ(all.intersections.size(), 2u);
  EXPECT_EQ(robot[all.intersections[0].first].name, "Hb");
  EXPECT_EQ(robot[all.intersections[0].second].name, "Hc");
  EXPECT_EQ(robot[all.intersections[1].first].name, "Hd");
  EXPECT_EQ(robot[all.intersections[1].second].name, "He");
  ValidationOptions first;
  first.stop_at_first = true;
  const ValidationReport one = validate(robot, {}, first);
  EXPECT_FALSE(one.valid);
  EXPECT_EQ(one.intersections.size(), 1u);
}

TEST(Validation, BroadphaseEqualsAllPairsOnRandomRobots) {
  int invalid = 0, valid = 0;
  for (std::uint64_t seed = 1; seed <= 120; ++seed) {
    // A third grown valid (many touching faces), a third gently bent, a third wildly bent.
    const int n = 2 + static_cast<int>(seed % 23);
    const auto shape = seed % 2 ? detail::RandomShape::Branched : detail::RandomShape::Worm;
    const RobotSpec robot = seed % 3 == 1 ? detail::random_valid_robot(n, seed, shape)
                                          : detail::random_robot(n, seed, shape, seed % 3 == 0 ? 150.0 : 10.0);
    const Placement p = place(robot);
    const ValidationReport broad = validate(p);
    const ValidationReport all = validate_all_pairs(p);
    SCOPED_TRACE("seed " + std::to_string(seed));
    EXPECT_EQ(broad.valid, all.valid);
    EXPECT_EQ(broad.intersections, all.intersections);
    ASSERT_EQ(broad.cube_intersections.size(), all.cube_intersections.size());
    for (std::size_t k = 0; k < broad.cube_intersections.size(); ++k) {
      const auto& a = broad.cube_intersections[k];
      const auto& b = all.cube_intersections[k];
      EXPECT_EQ(std::tie(a.module_a, a.cube_a, a.module_b, a.cube_b), std::tie(b.module_a, b.cube_a, b.module_b, b.cube_b));
      EXPECT_EQ(a.depth_m, b.depth_m);
    }
    EXPECT_EQ(broad.contact_pairs, all.contact_pairs);
    EXPECT_LE(broad.tested_pairs, all.tested_pairs);
    EXPECT_EQ(all.tested_pairs, static_cast<std::size_t>(2 * n * (2 * n - 1) / 2 - n));
    (broad.valid ? valid : invalid)++;
  }
  std::printf("random robots: %d valid, %d invalid\n", valid, invalid);
  // The comparison covers both outcomes.
  EXPECT_GT(valid, 10);
  EXPECT_GT(invalid, 10);
}

TEST(Validation, ValidatorReusesStateAcrossPlacements) {
  Validator v;
  const Placement ok = place(two_towers(0)), bad = place(two_towers(-90));
  EXPECT_TRUE(v.validate(ok).valid);
  EXPECT_FALSE(v.validate(bad).valid);
  EXPECT_TRUE(v.validate(ok).valid);
  EXPECT_TRUE(v.validate(place(RobotSpec::from_modules({mod("Ha"), mod("Hb", 0)}))).valid);  // other size
  EXPECT_FALSE(v.validate(bad).valid);
  // Another cube size rebuilds the shape.
  EXPECT_FALSE(v.validate(place(two_towers(-90), PlacementOptions{0.1, true})).valid);
  EXPECT_TRUE(v.validate(place(two_towers(0), PlacementOptions{0.1, true})).valid);
}

TEST(Validation, ThreadsValidateDifferentRobotsAtOnce) {
  std::vector<RobotSpec> robots;
  for (std::uint64_t seed = 200; seed < 216; ++seed)
    robots.push_back(detail::random_robot(20, seed, detail::RandomShape::Branched, 120.0));
  std::vector<ValidationReport> expected;
  for (const RobotSpec& r : robots) expected.push_back(validate_all_pairs(place(r)));
  std::vector<std::vector<ValidationReport>> got(4);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      for (int rep = 0; rep < 5; ++rep)
        for (std::size_t i = t; i < robots.size(); i += 4) got[t].push_back(validate(place(robots[i])));
    });
  for (auto& th : threads) th.join();
  for (int t = 0; t < 4; ++t) {
    std::size_t k = 0;
    for (int rep = 0; rep < 5; ++rep)
      for (std::size_t i = t; i < robots.size(); i += 4, ++k) EXPECT_EQ(got[t][k].intersections, expected[i].intersections);
  }
}

TEST(Validation, ErrorNamesTheModulesAndTheLaterOnesLocation) {
  std::vector<Module> ms{mod("Ha"), mod("Hb", 0, 1), mod("Hc", 0, 5, 0, Orientation::N, -90)};
  ms[1].loc = {"towers.adam", 3, 5};
  ms[2].loc = {"towers.adam", 4, 7};
  const RobotSpec robot = RobotSpec::from_modules(ms);
  const ValidationReport r = validate(robot);
  try {
    throw_if_invalid(robot, r);
    FAIL() << "expected a ValidationError";
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.location().line, 4);
    EXPECT_EQ(e.location().column, 7);
    EXPECT_EQ(std::string(e.what()), "towers.adam:4:7: modules 'Hb' and 'Hc' intersect (depth 0.5 m)");
  }
  EXPECT_NO_THROW(throw_if_invalid(robot, validate(two_towers(0))));
  EXPECT_EQ(validation_message(robot, validate(two_towers(0))), "");
}

TEST(Validation, RejectsBadArguments) {
  ValidationOptions o;
  o.tolerance_rel = -1;
  EXPECT_THROW(validate(two_towers(0), {}, o), std::invalid_argument);
  Placement broken = place(two_towers(0));
  broken.cubes.pop_back();
  EXPECT_THROW(validate(broken), std::invalid_argument);
  ValidationReport foreign;
  foreign.valid = false;
  foreign.intersections = {{0, 7}};
  EXPECT_THROW(throw_if_invalid(two_towers(0), foreign), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------

TEST(Sweep, FindsTheMotionThatFoldsALimbOntoItsSibling) {
  std::vector<Module> ms{mod("Ha"), mod("Hb", 0, 1), mod("Hc", 0, 5)};
  ms[2].params.powered = true;
  ms[2].params.lo_stop_deg = 90;
  ms[2].params.hi_stop_deg = 90;
  const RobotSpec robot = RobotSpec::from_modules(ms);
  SweepOptions opt;
  opt.samples = 13;  // every 15°
  const SweepReport r = sweep_hinges(robot, {}, opt);
  EXPECT_FALSE(r.collision_free);
  ASSERT_EQ(r.hinges.size(), 1u);  // Ha and Hb are rigid
  const HingeSweep& h = r.hinges[0];
  EXPECT_EQ(robot[h.module].name, "Hc");
  EXPECT_EQ(h.lo_deg, -90);
  EXPECT_EQ(h.hi_deg, 90);
  ASSERT_EQ(h.angles_deg.size(), 13u);
  // Any negative angle tips Hc's second cube into Hb; zero and positive angles are free.
  ASSERT_EQ(h.collisions.size(), 6u);
  for (std::size_t k = 0; k < 6; ++k) {
    EXPECT_NEAR(h.collisions[k].angle_deg, -90 + 15.0 * k, 1e-12);
    EXPECT_EQ(robot[h.collisions[k].module_a].name, "Hb");
    EXPECT_EQ(robot[h.collisions[k].module_b].name, "Hc");
    EXPECT_GT(h.collisions[k].depth_m, 1e-6);
  }
}

TEST(Sweep, AmplitudeOnlyAndClampAndElastic) {
  std::vector<Module> ms{mod("Ha"), mod("Hb", 0, 1), mod("Hc", 0, 5, 0, Orientation::N, 60)};
  ms[2].params.powered = true;
  ms[2].params.lo_stop_deg = 150;
  ms[2].params.hi_stop_deg = 150;
  ms[2].params.amplitude_deg = 30;
  ms[1].params.soft = true;  // elastic: swept over its (default) stops, 90° each way
  const RobotSpec robot = RobotSpec::from_modules(ms);
  SweepReport full = sweep_hinges(robot);
  ASSERT_EQ(full.hinges.size(), 2u);
  EXPECT_EQ(robot[full.hinges[0].module].name, "Hb");
  EXPECT_EQ(full.hinges[0].lo_deg, -90);
  EXPECT_EQ(full.hinges[0].hi_deg, 90);
  EXPECT_EQ(full.hinges[1].lo_deg, -90);   // 60 - 150
  EXPECT_EQ(full.hinges[1].hi_deg, 180);   // 60 + 150 clamped
  SweepOptions amp;
  amp.powered_amplitude_only = true;
  const SweepReport small = sweep_hinges(robot, {}, amp);
  EXPECT_EQ(small.hinges[1].lo_deg, 30);
  EXPECT_EQ(small.hinges[1].hi_deg, 90);
  for (const auto& c : small.hinges[1].collisions) EXPECT_GE(c.angle_deg, 30);
  EXPECT_FALSE(full.collision_free);  // Hc at -90 lands on Hb
  SweepOptions bad;
  bad.samples = 1;
  EXPECT_THROW(sweep_hinges(robot, {}, bad), std::invalid_argument);
  bad.samples = 5;
  bad.angle_limit_deg = 0;
  EXPECT_THROW(sweep_hinges(robot, {}, bad), std::invalid_argument);
}

}  // namespace
}  // namespace adam
