// The one rollout (src/sim/detail/rollout.hpp) against both engines: every test body here
// runs once per engine (issue 28: one test body, two engines).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <tuple>
#include <vector>

#include "adam/mujoco_engine.hpp"
#include "adam/script.hpp"
#include "adam/simulation.hpp"
#include "test_robots.hpp"

namespace adam {
namespace {

using test::chain;

constexpr double kInf = std::numeric_limits<double>::infinity();

/// One way to break one guard: a robot, the options that let only that guard fire, where the
/// trial starts (a lift of the resting placement, m; negative: into the ground) and the words
/// the reason must hold.
struct GuardCase {
  const char* name;
  RobotSpec robot;
  SimulationOptions options;
  double lift_m;
  std::vector<std::string> reason;
  // Where MuJoCo needs another setting to break the same guard (0 / empty: the same).
  double mujoco_gravity_mps2 = 0;
  double mujoco_lift_m = 0;
  std::vector<std::string> mujoco_reason = {};
};

SimulationOptions guards_off() {
  SimulationOptions o = default_simulation_options();
  o.settle_s = 0;
  o.time_s = 2;
  o.trials = 1;
  o.max_speed_mps = o.max_angular_speed_rad_s = o.max_accel_mps2 = kInf;
  o.max_energy_gain = kInf;
  return o;
}

std::vector<GuardCase> guard_cases() {
  std::vector<GuardCase> cases;
  {  // A blow-up: gravity (upwards, so that the body does not sink first) that overflows the
    // velocities to infinity. MuJoCo refuses any value
    // beyond 1e10 (mjMAXVAL: its model does not load with 1e308) and flags a state past it
    // itself, so that a blow-up ends a MuJoCo trial with MuJoCo's warning before it is infinite.
    SimulationOptions o = guards_off();
    o.gravity_mps2 = -1e308;
    cases.push_back({"blow_up", chain(2, false), o, 5.0, {"non-finite (NaN or infinite) state of body", " at t = "},
                     -9e9, 0, {"MuJoCo: bad number in q", " at t = "}});
  }
  {  // Speed: a free fall from 5 m passes 2 m/s after 0.2 s.
    SimulationOptions o = guards_off();
    o.max_speed_mps = 2;
    cases.push_back({"speed", chain(1, false), o, 5.0, {"body 0 speed ", "m/s above the bound 2 at t = "}});
  }
  {  // Angular speed: a whipping hinge turns its body faster than 1 rad/s.
    SimulationOptions o = guards_off();
    o.max_angular_speed_rad_s = 1;
    o.max_motor_speed_rad_s = o.max_motor_torque_nm = kInf;
    cases.push_back({"angular_speed", chain(3, true), o, 0.0, {" angular speed ", "rad/s above the bound 1 at t = "}});
  }
  {  // Acceleration: a cube dropped from 1 m stops on the ground far harder than 200 m/s^2
    // (free fall is 9.81).
    SimulationOptions o = guards_off();
    o.max_accel_mps2 = 200;
    cases.push_back({"acceleration", chain(1, false), o, 1.0, {"body 0 acceleration ", "m/s^2 above the bound 200"}});
  }
  {  // Sinking: a step of 0.5 s lets a cube falling from 20 m pass through the ground (MuJoCo's
    // soft contacts catch that one: from 500 m, at 99 m/s, 12 m per substep).
    SimulationOptions o = guards_off();
    o.dt_s = 0.5;
    o.time_s = 20;
    cases.push_back({"sink", chain(1, false), o, 20.0, {"body 0 sank through the ground (centre at z = "}, 0, 500});
  }
  {  // Energy: a robot started 0.3 cube edges inside the ground is pushed out by the contacts,
    // with energy no motor gave it (0.3 M g s, six times the guard's slack of 0.05 M g s).
    SimulationOptions o = guards_off();
    o.max_energy_gain = 0.1;
    cases.push_back({"energy", chain(2, false), o, -0.3, {"energy from nowhere: the robot has ", "(energy guard)"}});
  }
  return cases;
}

class GuardTest : public ::testing::TestWithParam<std::tuple<Engine, int>> {};

// Each guard of the rollout, in each engine: the trial ends invalid with the guard's reason,
// never throws, scores the invalid fitness and takes no step after it; the same options with
// that guard's bound lifted run to the end (so it was this guard, not another, that fired).
TEST_P(GuardTest, EachGuardEndsTheTrialInvalidWithItsReason) {
  const auto [engine, index] = GetParam();
  const GuardCase c = guard_cases()[static_cast<std::size_t>(index)];
  const bool mujoco = engine == Engine::Mujoco;
  SimulationOptions o = c.options;
  o.engine = engine;
  if (mujoco && c.mujoco_gravity_mps2 != 0) o.gravity_mps2 = c.mujoco_gravity_mps2;
  TrialSetup setup;
  setup.drop_m = mujoco && c.mujoco_lift_m != 0 ? c.mujoco_lift_m : c.lift_m;
  SimResult r;
  ASSERT_NO_THROW(r = simulate_trial(c.robot, o, setup));
  EXPECT_FALSE(r.valid) << c.name;
  for (const std::string& words : mujoco && !c.mujoco_reason.empty() ? c.mujoco_reason : c.reason) EXPECT_NE(r.reason.find(words), std::string::npos) << c.name << ": " << r.reason;
  EXPECT_EQ(r.fitness, invalid_fitness(o));
  EXPECT_LT(r.time_s, o.time_s);
  EXPECT_NEAR(r.time_s, static_cast<double>(r.steps) * o.dt_s, 1e-9);
  const SimResult all = simulate(c.robot, o);  // an evaluation with an invalid trial is invalid
  if (c.lift_m == 0) {
    EXPECT_FALSE(all.valid) << c.name;
  }
  // Without the bound (the blow-up has none: it is the state itself), and for the others in the
  // same start: valid to the end.
  if (std::string(c.name) == "blow_up" || std::string(c.name) == "sink") return;
  SimulationOptions lifted = guards_off();
  lifted.engine = engine;
  lifted.dt_s = o.dt_s;
  lifted.max_motor_speed_rad_s = o.max_motor_speed_rad_s;
  lifted.max_motor_torque_nm = o.max_motor_torque_nm;
  lifted.time_s = std::string(c.name) == "energy" ? 0.5 : r.time_s + 0.2;
  const SimResult free_run = simulate_trial(c.robot, lifted, setup);
  EXPECT_TRUE(free_run.valid) << c.name << ": " << free_run.reason;
}

INSTANTIATE_TEST_SUITE_P(BothEngines, GuardTest,
                         ::testing::Combine(::testing::Values(Engine::Ode, Engine::Mujoco), ::testing::Range(0, 6)),
                         [](const ::testing::TestParamInfo<GuardTest::ParamType>& info) {
                           return std::string(to_string(std::get<0>(info.param))) + "_" +
                                  guard_cases()[static_cast<std::size_t>(std::get<1>(info.param))].name;
                         });

class RolloutTest : public ::testing::TestWithParam<Engine> {
 protected:
  /// The default options in the engine under test.
  static SimulationOptions options() {
    SimulationOptions o = default_simulation_options();
    o.engine = GetParam();
    return o;
  }
};

// A trial run as part of an evaluation (after its other trials, on the model MuJoCo compiled
// once for the robot) equals the trial run alone on a model compiled for it, bit for bit,
// in each engine; with friction varying per trial and on a terrain each trial redraws.
TEST_P(RolloutTest, ATrialCompiledOnceEqualsATrialCompiledPerTrial) {
  const RobotSpec worm = test::data_robot("worm.adam");
  SimulationOptions flat = options();
  flat.settle_s = 0.1;
  flat.time_s = 0.4;
  flat.trials = 3;
  flat.trial_friction = 2;
  flat.audit = true;
  SimulationOptions rough = flat;
  rough.terrain = TerrainKind::Rough;
  rough.terrain_height_m = 0.2;
  rough.trials = 2;
  rough.time_s = 0.2;
  for (const SimulationOptions& o : {flat, rough}) {
    clear_mujoco_model_cache();
    const SimResult once = simulate(worm, o);
    ASSERT_TRUE(once.valid) << once.reason;
    for (int k = 0; k < o.trials; ++k) {
      clear_mujoco_model_cache();
      const SimResult anew = simulate_trial(worm, o, trial_setup(o, k));
      const SimResult& t = once.trials[static_cast<std::size_t>(k)];
      EXPECT_EQ(anew.state_hash, t.state_hash) << "trial " << k;
      EXPECT_EQ(anew.fitness, t.fitness) << "trial " << k;
      EXPECT_EQ(anew.energy_j, t.energy_j) << "trial " << k;
      EXPECT_EQ(anew.ground_work_j, t.ground_work_j) << "trial " << k;
      EXPECT_EQ(anew.unexplained_work_j, t.unexplained_work_j) << "trial " << k;
    }
  }
}

// The energy audit closes in both engines: what the worm's bodies gained, its motors and the
// ground gave (the ground's work measured from each engine's contact forces and the contact
// points' velocities), within 5 % of the motors' positive work; and the ground takes energy.
TEST_P(RolloutTest, TheEnergyAuditOfTheWormClosesWithTheGroundsWork) {
  const RobotSpec worm = test::data_robot("worm.adam");
  SimulationOptions o = options();
  o.time_s = 3;
  o.trials = 2;
  o.audit = true;
  const SimResult r = simulate(worm, o);
  ASSERT_TRUE(r.valid) << r.reason;
  for (const SimResult& t : r.trials) {
    EXPECT_GT(t.motor_work_j, 100.0);
    EXPECT_LT(t.ground_work_j, -0.1 * t.motor_work_j);  // friction and impacts take a share
    EXPECT_LT(std::fabs(t.unexplained_work_j), 0.05 * t.motor_work_j) << t.unexplained_work_j;
  }
}

INSTANTIATE_TEST_SUITE_P(BothEngines, RolloutTest, ::testing::Values(Engine::Ode, Engine::Mujoco),
                         [](const ::testing::TestParamInfo<Engine>& info) { return std::string(to_string(info.param)); });

}  // namespace
}  // namespace adam
