// The compiled model and the second engine: MuJoCo builds the robot ODE builds (bodies, masses,
// inertias, joint axes and the sign of q), runs deterministically, and moves a travelling-wave
// worm about as far as ODE does.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <thread>

#include "adam/fidelity.hpp"
#include "adam/mujoco_engine.hpp"
#include "adam/placement.hpp"
#include "adam/script.hpp"
#include "adam/sim_model.hpp"
#include "adam/simulation.hpp"
#include "adam/splitmix.hpp"
#include "detail/random_robot.hpp"
#include "test_robots.hpp"

namespace adam {
namespace {

std::vector<std::pair<std::string, RobotSpec>> data_robots() {
  std::vector<std::pair<std::string, RobotSpec>> out;
  for (const std::string& path : test::data_files())
    out.emplace_back(std::filesystem::path(path).filename().string(), load_robot(path));
  return out;
}

/// A random valid tree whose hinges are powered, elastic or rigid at random.
RobotSpec random_jointed_robot(int n, std::uint64_t seed) {
  using detail::RandomShape;
  const RobotSpec shape = detail::random_valid_robot(n, seed, seed % 2 ? RandomShape::Branched : RandomShape::Worm);
  std::vector<Module> ms = shape.modules();
  SplitMix64 rng(seed * 7 + 1);
  for (Module& m : ms) {
    const int kind = rng.below(3);
    m.params.powered = kind == 0;
    m.params.soft = kind == 1;
    m.params.spring = 20;
    m.params.damping = 1;
    m.params.lo_stop_deg = 40;
    m.params.hi_stop_deg = 70;
    m.params.amplitude_deg = 30;
  }
  return RobotSpec::from_modules(ms, shape.head_orientation_deg());
}

void expect_same_robot(const std::string& what, const RobotSpec& robot) {
  SCOPED_TRACE(what);
  const Placement pl = place(robot);
  const SimulationOptions opt = default_simulation_options();
  const SimModel model = compile(robot, pl, opt);
  const MujocoModelInfo mj = mujoco_model_info(robot, pl, opt);
  const auto& bodies = mj.bodies;
  ASSERT_EQ(bodies.size(), model.bodies.size());
  double total = 0;
  for (const SimBody& b : model.bodies) {
    const auto it = std::find_if(bodies.begin(), bodies.end(), [&](const auto& x) { return x.name == b.name; });
    ASSERT_NE(it, bodies.end()) << "body " << b.name << " missing in MuJoCo";
    EXPECT_NEAR(it->mass_kg, b.mass_kg, 1e-12 * b.mass_kg) << b.name;
    EXPECT_LT((it->com - b.frame.position).norm(), 1e-9) << b.name;
    // ODE's inertia is in the body axes; MuJoCo's (principal, in its inertial frame) turned to
    // world. MuJoCo's iterative eigen-decomposition and its inertial quaternion agree to ~1e-7.
    const Eigen::Matrix3d ode_world = b.frame.rotation * b.inertia * b.frame.rotation.transpose();
    EXPECT_LT((it->inertia - ode_world).norm(), 1e-6 * ode_world.norm()) << b.name;
    total += it->mass_kg;
  }
  EXPECT_NEAR(total, model.total_mass_kg, 1e-9);
  EXPECT_NEAR(model.total_mass_kg, static_cast<double>(2 * robot.size()) * opt.cube_mass_kg, 1e-9);

  const auto& joints = mj.joints;
  ASSERT_EQ(joints.size(), model.joints.size());
  for (const SimJoint& j : model.joints) {
    const auto it = std::find_if(joints.begin(), joints.end(), [&](const auto& x) { return x.name == j.name; });
    ASSERT_NE(it, joints.end()) << "joint " << j.name << " missing in MuJoCo";
    EXPECT_LT((it->anchor - j.anchor).norm(), 1e-9) << j.name;
    // Same line, and a sign that makes qpos = q: -axis when MuJoCo's child is cube 1's body.
    EXPECT_NEAR(std::fabs(it->axis.dot(j.axis)), 1.0, 1e-12) << j.name;
    if (j.kind == JointKind::Powered) {
      EXPECT_NEAR(it->lo_rad, j.lo_rad, 1e-12);
      EXPECT_NEAR(it->hi_rad, j.hi_rad, 1e-12);
    }
  }
}

TEST(SimModel, MujocoBuildsTheBodiesAndJointsOdeBuildsForEveryDataRobot) {
  for (const auto& [name, robot] : data_robots()) expect_same_robot(name, robot);
}

TEST(SimModel, MujocoBuildsTheBodiesAndJointsOdeBuildsForRandomRobots) {
  for (std::uint64_t seed = 1; seed <= 12; ++seed)
    expect_same_robot("random seed " + std::to_string(seed), random_jointed_robot(4 + static_cast<int>(seed % 9), seed));
}

TEST(SimModel, BodyCountAndMassMatchTheOdeWorld) {
  for (const auto& [name, robot] : data_robots()) {
    SCOPED_TRACE(name);
    const Placement pl = place(robot);
    const SimModel model = compile(robot, pl, default_simulation_options());
    Simulation ode(robot, pl);
    EXPECT_EQ(ode.body_count(), static_cast<int>(model.bodies.size()));
    EXPECT_EQ(ode.joint_count(), static_cast<int>(model.joints.size()));
    for (std::size_t i = 0; i < robot.size(); ++i)
      for (int k = 0; k < 2; ++k) EXPECT_EQ(ode.body_of_cube(i, k), model.cube_body[2 * i + k]);
  }
}

// qpos = q in MuJoCo: after driving one hinge towards +0.3 rad, cube 1 sits relative to cube 0
// exactly where the placement at initAngle + q puts it (positive q lifts the front of cube 1).
// A hinge blocked by another body reaches less; the pose at the angle reached still agrees.
TEST(MujocoEngine, HingeAngleHasTheSignOfThePlacement) {
  int checked = 0;
  for (const auto& [name, robot] : data_robots()) {
    SCOPED_TRACE(name);
    for (std::size_t i = 0; i < robot.size(); ++i) {
      if (!robot[i].params.powered) continue;
      SimulationOptions opt = default_simulation_options();
      opt.gravity_mps2 = 0;
      opt.settle_s = 0;
      // Not a test of energy: a hinge turning in a robot whose cubes touch presses bodies into
      // each other, and MuJoCo's contact correction then adds energy (docs/simulation.md).
      opt.max_energy_gain = std::numeric_limits<double>::infinity();
      RobotSpec turned = robot;
      for (std::size_t k = 0; k < robot.size(); ++k) turned.params(k).amplitude_deg = 0;
      HingeParams& p = turned.params(i);
      p.amplitude_deg = 0.3 * 180 / 3.14159265358979323846;
      p.phase_deg = 90;  // target = A sin(w t + 90 deg) = A
      p.frequency_hz = 0;
      p.hi_stop_deg = std::max(p.hi_stop_deg, 30.0);
      opt.engine = Engine::Mujoco;
      Simulation mj(turned, place(turned), opt);
      mj.run(2.0);
      ASSERT_TRUE(mj.valid()) << mj.invalid_reason();
      const double q = mj.hinge_angle_rad(i);
      if (std::fabs(q) < 0.05) continue;  // blocked: too little turn to tell a sign
      EXPECT_GT(q, 0.0) << robot[i].name;
      std::vector<double> angles;
      for (const Module& m : robot.modules()) angles.push_back(m.params.init_angle_deg * 3.14159265358979323846 / 180);
      angles[i] += q;
      const Placement expected = place(robot, PlacementOptions{}, angles);
      const Pose rel_mj = mj.cube_pose(i, 0).inverse() * mj.cube_pose(i, 1);
      const Pose rel_pl = expected.cube(i, 0).inverse() * expected.cube(i, 1);
      EXPECT_LT((rel_mj.position - rel_pl.position).norm(), 1e-3) << robot[i].name;
      EXPECT_LT((rel_mj.rotation - rel_pl.rotation).norm(), 1e-3) << robot[i].name;
      ++checked;
    }
  }
  EXPECT_GE(checked, 20);
}

TEST(MujocoEngine, DeterministicAcrossRunsAndThreads) {
  const RobotSpec worm = test::data_robot("worm.adam");
  SimulationOptions opt = default_simulation_options();
  opt.engine = Engine::Mujoco;
  opt.time_s = 3;
  const SimResult a = simulate(worm, opt);
  ASSERT_TRUE(a.valid) << a.reason;
  SimResult b, c;
  std::thread t1([&] { b = simulate(worm, opt); });
  std::thread t2([&] { c = simulate(worm, opt); });
  t1.join();
  t2.join();
  EXPECT_EQ(a.state_hash, b.state_hash);
  EXPECT_EQ(a.state_hash, c.state_hash);
  EXPECT_EQ(a.fitness, b.fitness);
  // Not ODE's run.
  opt.engine = Engine::Ode;
  EXPECT_NE(simulate(worm, opt).state_hash, a.state_hash);
}

// The goal: a hand-written travelling-wave worm goes about as far in both engines
// (held-out median within 25 %).
TEST(MujocoEngine, TravellingWaveWormAgreesWithOdeWithin25Percent) {
  const RobotSpec worm = test::data_robot("worm.adam");
  FidelityCriteria c;
  const FidelityReport rep = check_fidelity(worm, default_simulation_options(), 8, 2, c);
  const FidelityVariant& def = rep.variants.front();
  const FidelityVariant& other = rep.variants.back();
  ASSERT_EQ(other.name, "mujoco");
  EXPECT_FALSE(other.in_verdict);
  ASSERT_TRUE(other.result.valid) << other.result.reason;
  EXPECT_GT(def.median, 5.0);
  EXPECT_NEAR(other.median / def.median, 1.0, 0.25);
  EXPECT_TRUE(rep.trustworthy);
}

TEST(MujocoEngine, EnergyGuardAndWarningsMakeATrialInvalidNotACrash) {
  // A servo far stronger than anything the protocol allows, at a coarse step: whatever MuJoCo
  // does, the result is a scored or an invalid trial, never an exception.
  RobotSpec worm = test::data_robot("worm.adam");
  SimulationOptions opt = default_simulation_options();
  opt.engine = Engine::Mujoco;
  opt.dt_s = 0.05;
  opt.max_motor_torque_nm = std::numeric_limits<double>::infinity();
  opt.max_motor_speed_rad_s = std::numeric_limits<double>::infinity();
  const SimResult r = simulate(worm, opt);
  if (!r.valid) {
    EXPECT_FALSE(r.reason.empty());
  }
  EXPECT_TRUE(std::isfinite(r.fitness));
}

// Under --engine mujoco the fidelity check's last row is ODE's; the ground's work is measured
// (it was 0 before the one rollout) but its two criteria are applied to ODE only, and the
// report says so (src/sim/fidelity.cpp: why).
TEST(MujocoEngine, FidelityUnderMujocoChecksAgainstOdeAndSaysWhatItDidNotApply) {
  const RobotSpec worm = test::data_robot("worm.adam");
  SimulationOptions o = default_simulation_options();
  o.engine = Engine::Mujoco;
  o.time_s = 4;
  const FidelityReport rep = check_fidelity(worm, o, 2, 2);
  ASSERT_EQ(rep.variants.back().name, "ode");
  EXPECT_FALSE(rep.variants.back().in_verdict);
  EXPECT_EQ(rep.variants.front().options.engine, Engine::Mujoco);
  EXPECT_FALSE(rep.ground_audited);
  EXPECT_NE(fidelity_json(rep).find("\"ground_audited\": false"), std::string::npos);
  EXPECT_LT(rep.ground_work_j, 0.0);  // measured: the ground takes energy from the worm
  EXPECT_NE(rep.unexplained_work_j, 0.0);
  o.engine = Engine::Ode;
  EXPECT_TRUE(check_fidelity(worm, o, 2, 2).ground_audited);
}

// A trial compiled once equals a trial compiled anew: tests/sim/rollout_test.cpp, in both engines.

// A trial starts from the once-compiled model turned and lifted as a whole: in the air (no
// contact yet) it moves as the model compiled at the turned and lifted placement does, to
// round-off.
TEST(MujocoEngine, ATrialTurnedAndLiftedStartsWhereItsPlacementSays) {
  const RobotSpec quad = test::data_robot("quadruped.adam");
  SimulationOptions o = default_simulation_options();
  o.engine = Engine::Mujoco;
  const double yaw = 2.0, lift = 1.0;
  const Placement pl = place(quad);
  Placement moved = pl;
  const Pose t{Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix(), Eigen::Vector3d(0, 0, lift)};
  for (Pose& p : moved.module_frames) p = t * p;
  for (Pose& p : moved.cubes) p = t * p;
  Simulation compiled_moved(quad, moved, o);
  Simulation turned(quad, pl, o, o, TrialStart{yaw, lift});
  for (int i = 0; i < 20; ++i) {
    ASSERT_TRUE(compiled_moved.step());
    ASSERT_TRUE(turned.step());
  }
  compiled_moved.run(0.3);  // still in the air: a fall of 0.44 m from 1 m
  turned.run(0.3);
  EXPECT_LT((compiled_moved.head_position() - turned.head_position()).norm(), 1e-9);
  for (std::size_t i = 0; i < quad.size(); ++i)
    EXPECT_LT((compiled_moved.cube_pose(i, 1).position - turned.cube_pose(i, 1).position).norm(), 1e-9);
}

// The sanity guard checks every body in both engines (issue 28: MuJoCo's checked the root's
// speed only). A heavy rigid chain of 5 modules lying on the ground (the root body, 11
// cubes) whips one cube about a powered hinge without speed or torque limits: the cube's
// centre, half a metre from the axis, passes 2 m/s while the root, eleven times heavier and
// held by friction, stays far below it. Both engines must end the trial on the whipping body.
TEST(MujocoEngine, BothEnginesGuardTheSpeedOfEveryBody) {
  const RobotSpec whip = test::chain(6, true);
  SimulationOptions o = default_simulation_options();
  o.settle_s = 0;
  o.time_s = 2;
  o.trials = 1;
  o.max_speed_mps = 2;
  o.max_motor_speed_rad_s = std::numeric_limits<double>::infinity();
  o.max_motor_torque_nm = std::numeric_limits<double>::infinity();
  o.max_energy_gain = std::numeric_limits<double>::infinity();
  const SimModel model = compile(whip, place(whip), o);
  ASSERT_EQ(model.bodies.size(), 2u);
  const std::string tip = "body " + std::to_string(1 - model.head_body) + " speed ";
  for (Engine e : {Engine::Ode, Engine::Mujoco}) {
    o.engine = e;
    const SimResult r = simulate(whip, o);
    EXPECT_FALSE(r.valid) << to_string(e);
    EXPECT_NE(r.reason.find(tip), std::string::npos) << to_string(e) << ": " << r.reason;
  }
}

}  // namespace
}  // namespace adam
