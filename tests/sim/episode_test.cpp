// adam::Episode (adam/episode.hpp): a trial driven from outside, one control period per step.
// The anchor is simulate_trial(): an episode whose policy plays the open-loop sine's own
// targets at every step ends in its bits, in ODE and in MuJoCo.
#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <functional>
#include <memory>
#include <limits>
#include <string>
#include <vector>

#include "adam/controller.hpp"
#include "adam/episode.hpp"
#include "adam/sim_model.hpp"
#include "adam/simulation.hpp"
#include "test_robots.hpp"
#include "test_worm.hpp"

namespace adam {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// Short trials; one step per control period unless a test says otherwise.
SimulationOptions short_options(Engine engine = Engine::Ode) {
  SimulationOptions o = default_simulation_options();
  o.engine = engine;
  o.time_s = 1.0;
  o.settle_s = 0.5;
  o.trials = 1;
  o.control_hz = 1.0 / o.dt_s;
  return o;
}

/// The open-loop sine's targets at the observation's time (its last entry): what the rollout
/// gives a sine robot's powered joints at the start of that step.
std::vector<double> sine_action(const Episode& ep, const Observation& obs) {
  std::vector<double> a;
  for (const SimJoint& j : ep.model().joints)
    if (j.kind == JointKind::Powered) a.push_back(j.target_rad(obs.back()));
  return a;
}

using Policy = std::function<std::vector<double>(const Episode&, const Observation&)>;

/// Steps `ep` (reset already) with `policy` until the trial ends; the rewards' sum and the last step.
struct Played {
  double reward_sum = 0;
  int steps = 0;
  StepResult last;
};
Played play(Episode& ep, Observation obs, const Policy& policy) {
  Played p;
  do {
    p.last = ep.step(policy(ep, obs));
    obs = p.last.observation;
    p.reward_sum += p.last.reward;
    ++p.steps;
  } while (!p.last.terminated && !p.last.truncated);
  return p;
}

/// simulate_trial()'s trial `k` of `options` with trial seed `seed`.
SimResult reference(const RobotSpec& robot, SimulationOptions options, std::uint64_t seed, int k) {
  options.trial_seed = seed;
  return simulate_trial(robot, options, trial_setup(options, k));
}

void expect_same_result(const SimResult& a, const SimResult& b) {
  EXPECT_EQ(a.valid, b.valid);
  EXPECT_EQ(a.reason, b.reason);
  EXPECT_EQ(a.state_hash, b.state_hash);
  EXPECT_EQ(a.fitness, b.fitness);
  EXPECT_EQ(a.head_start, b.head_start);
  EXPECT_EQ(a.head_end, b.head_end);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.time_s, b.time_s);
  EXPECT_EQ(a.energy_j, b.energy_j);
  EXPECT_EQ(a.motor_work_j, b.motor_work_j);
  EXPECT_EQ(a.max_excess_energy_j, b.max_excess_energy_j);
  EXPECT_EQ(a.has_target, b.has_target);
  EXPECT_EQ(a.target, b.target);
}

struct IdentityCase {
  Engine engine;
  double target_m;
  TerrainKind terrain;
  double motor_noise_deg;  // the sine's noise too: one draw per control step in both
};

TEST(Episode, PlayingTheSineIsSimulateTrialBitForBit) {
  const RobotSpec worm = test::data_robot("worm.adam");
  for (const IdentityCase& c :
       {IdentityCase{Engine::Ode, 0.0, TerrainKind::Flat, 0.0}, IdentityCase{Engine::Ode, 5.0, TerrainKind::Rough, 0.0},
        IdentityCase{Engine::Ode, 0.0, TerrainKind::Flat, 3.0}, IdentityCase{Engine::Mujoco, 0.0, TerrainKind::Flat, 0.0},
        IdentityCase{Engine::Mujoco, 5.0, TerrainKind::Flat, 3.0}}) {
    SimulationOptions o = short_options(c.engine);
    o.target_distance_m = c.target_m;
    o.motor_noise_deg = c.motor_noise_deg;
    o.terrain = c.terrain;
    if (c.terrain != TerrainKind::Flat) o.terrain_height_m = 0.2;
    for (int k : {0, 2}) {
      SCOPED_TRACE(std::string(to_string(c.engine)) + " target " + std::to_string(c.target_m) + " motor noise " +
                   std::to_string(c.motor_noise_deg) + " trial " + std::to_string(k));
      Episode ep(worm, o);
      const Played p = play(ep, ep.reset(7, k), sine_action);
      const SimResult want = reference(worm, o, 7, k);
      ASSERT_TRUE(want.valid) << want.reason;
      EXPECT_GT(std::fabs(want.fitness), 0.05);  // it moved: the bits are of a run, not of a robot at rest
      expect_same_result(ep.result(), want);
      EXPECT_EQ(p.steps, 100);
      EXPECT_TRUE(p.last.truncated);
      EXPECT_EQ(p.last.info.fitness, want.fitness);
    }
  }
}

/// The neural controller's arithmetic (controller.cpp) for neurons that weigh only their
/// oscillator: blind to the sensors, so that a policy can replay it bit for bit.
Policy blind_neurons(const RobotSpec& robot) {
  struct State {
    std::vector<double> y;
    double t = 0;
    bool started = false;
  };
  auto state = std::make_shared<State>();
  return [&robot, state](const Episode& ep, const Observation& obs) {
    constexpr double kDegToRad = kPi / 180.0;
    const double t = obs.back();
    const double dt = state->started ? t - state->t : 0.0;
    state->started = true;
    state->t = t;
    std::vector<double> a;
    for (const SimJoint& j : ep.model().joints) {
      if (j.kind != JointKind::Powered) continue;
      const HingeParams& p = robot[static_cast<std::size_t>(j.module)].params;
      const double u = p.neuron_weights[kInOscillator] * std::sin(2 * kPi * p.frequency_hz * t + p.phase_deg * kDegToRad);
      if (state->y.size() <= a.size()) state->y.push_back(0.0);
      double& y = state->y[a.size()];
      y += (dt > 0 ? 1.0 - std::exp(-dt / p.neuron_tau_s) : 0.0) * (u - y);
      a.push_back(std::clamp(p.amplitude_deg * kDegToRad * std::tanh(y), -j.lo_rad, j.hi_rad));
    }
    return a;
  };
}

TEST(Episode, SensesOncePerControlStepWithTheNoiseOfAnyController) {
  // The same trial as the robot's own neural controller runs it: every reading and its noise,
  // then the motors' noise, drawn once per control step in the same order (a second reading
  // would shift the stream and the motors' noise with it).
  const RobotSpec neural = test::worm("neural", "  H.neuron(0.05, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1.5, 0, 0, 0)\n");
  for (Engine engine : {Engine::Ode, Engine::Mujoco}) {
    SCOPED_TRACE(to_string(engine));
    SimulationOptions o = short_options(engine);
    o.control_hz = 50;
    o.sensor_noise = 0.2;
    o.motor_noise_deg = 2;
    o.target_distance_m = 3;
    Episode ep(neural, o);
    play(ep, ep.reset(5, 1), blind_neurons(neural));
    const SimResult want = reference(neural, o, 5, 1);
    ASSERT_TRUE(want.valid) << want.reason;
    expect_same_result(ep.result(), want);
  }
}

TEST(Episode, RewardsSumToTheFitness) {
  const RobotSpec quadruped = test::data_robot("quadruped.adam");
  // A policy of its own, at the default 50 Hz (two physics steps per action).
  const Policy wave = [](const Episode& ep, const Observation& obs) {
    std::vector<double> a(static_cast<std::size_t>(ep.action_size()));
    for (std::size_t k = 0; k < a.size(); ++k) a[k] = 0.7 * std::sin(2 * kPi * obs.back() + 1.3 * static_cast<double>(k));
    return a;
  };
  for (double target : {0.0, 4.0}) {
    SCOPED_TRACE("target " + std::to_string(target));
    SimulationOptions o = short_options();
    o.control_hz = 50;
    o.target_distance_m = target;
    Episode ep(quadruped, o);
    const Played p = play(ep, ep.reset(1, 0), wave);
    const SimResult r = ep.result();
    ASSERT_TRUE(r.valid) << r.reason;
    EXPECT_EQ(p.steps, 50);
    EXPECT_GT(std::fabs(r.fitness), 0.01);
    EXPECT_NEAR(p.reward_sum, r.fitness, 1e-12);
    EXPECT_EQ(p.last.info.fitness, r.fitness);
    EXPECT_EQ(r.has_target, target > 0);
    EXPECT_EQ(r.time_s, 1.0);
  }
}

TEST(Episode, ResetIsDeterministic) {
  const RobotSpec worm = test::data_robot("worm.adam");
  SimulationOptions o = short_options();
  o.control_hz = 50;
  o.sensor_noise = 0.1;  // the noise's stream is the trial's too
  o.motor_noise_deg = 3;
  o.target_distance_m = 3;
  // Acts on what it senses, so that equal actions need equal observations all along.
  const Policy feedback = [](const Episode& ep, const Observation& obs) {
    std::vector<double> a(static_cast<std::size_t>(ep.action_size()));
    for (std::size_t k = 0; k < a.size(); ++k) a[k] = std::sin(3 * obs[2 * k] + obs.back());
    return a;
  };
  Episode a(worm, o), b(worm, o);
  const Observation first = a.reset(11, 3);
  EXPECT_EQ(first, b.reset(11, 3));
  EXPECT_EQ(first.back(), 0.0);  // the measured time starts at the reset
  const Played pa = play(a, first, feedback);
  const Played pb = play(b, first, feedback);
  EXPECT_EQ(a.result().state_hash, b.result().state_hash);
  EXPECT_EQ(pa.last.observation, pb.last.observation);
  EXPECT_EQ(pa.reward_sum, pb.reward_sum);
  // The same Episode reset again replays its trial; another trial starts elsewhere.
  EXPECT_EQ(a.reset(11, 3), first);
  play(a, first, feedback);
  EXPECT_EQ(a.result().state_hash, b.result().state_hash);
  a.reset(11, 4);
  play(a, first, feedback);
  EXPECT_NE(a.result().state_hash, b.result().state_hash);
}

TEST(Episode, ActionsAreClampedToTheStopsAndCheckedForSize) {
  RobotSpec worm = test::data_robot("worm.adam");
  worm.params(1).lo_stop_deg = 20;  // an asymmetric stop
  const SimulationOptions o = short_options();
  Episode ep(worm, o);
  ASSERT_EQ(ep.action_size(), 6);
  EXPECT_DOUBLE_EQ(ep.action_low()[1], -20 * kPi / 180);
  EXPECT_DOUBLE_EQ(ep.action_high()[1], 60 * kPi / 180);
  EXPECT_DOUBLE_EQ(ep.action_low()[0], -60 * kPi / 180);
  for (double big : {1e3, -1e3}) {
    SCOPED_TRACE(big);
    Episode clamped(worm, o), at_stop(worm, o);
    // A whole second: the servo, saturated at its no-load speed, reaches every stop, and the
    // approach to the target differs from pushing on at full speed.
    const std::vector<double> stop = big > 0 ? ep.action_high() : ep.action_low();
    play(clamped, clamped.reset(2, 0), [big](const Episode&, const Observation&) { return std::vector<double>(6, big); });
    play(at_stop, at_stop.reset(2, 0), [&stop](const Episode&, const Observation&) { return stop; });
    EXPECT_EQ(clamped.result().state_hash, at_stop.result().state_hash);
  }
  ep.reset(2, 0);
  try {
    ep.step(std::vector<double>(5, 0.0));
    FAIL() << "a short action was taken";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("expected 6 targets"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("got 5"), std::string::npos) << e.what();
  }
  std::vector<double> nan(6, 0.0);
  nan[4] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(ep.step(nan), std::invalid_argument);
  // A refused action takes no step.
  EXPECT_EQ(ep.step(std::vector<double>(6, 0.0)).info.time_s, o.dt_s);
}

TEST(Episode, AGuardTripTerminatesWithoutReward) {
  const RobotSpec worm = test::data_robot("worm.adam");
  SimulationOptions o = short_options();
  o.max_speed_mps = 1.0;  // settling's drop stays below it; the sine's swing does not
  Episode ep(worm, o);
  const Played p = play(ep, ep.reset(1, 0), sine_action);
  EXPECT_TRUE(p.last.terminated);
  EXPECT_FALSE(p.last.truncated);
  EXPECT_EQ(p.last.reward, 0.0);
  EXPECT_FALSE(p.last.info.valid);
  EXPECT_NE(p.last.info.reason.find("above the bound 1"), std::string::npos) << p.last.info.reason;
  EXPECT_LT(p.last.info.time_s, o.time_s);
  EXPECT_EQ(p.last.info.fitness, invalid_fitness(o));
  EXPECT_THROW(ep.step(sine_action(ep, p.last.observation)), std::logic_error);
  expect_same_result(ep.result(), reference(worm, o, 1, 0));
}

TEST(Episode, ATrialBrokenBySettlingEndsAtItsFirstStep) {
  const RobotSpec worm = test::data_robot("worm.adam");
  SimulationOptions o = short_options();
  o.max_speed_mps = 0.01;  // the drop breaks it
  Episode ep(worm, o);
  const Observation obs = ep.reset(1, 0);
  const StepResult s = ep.step(sine_action(ep, obs));
  EXPECT_TRUE(s.terminated);
  EXPECT_EQ(s.reward, 0.0);
  EXPECT_NE(s.info.reason.find("above the bound 0.01"), std::string::npos) << s.info.reason;
  expect_same_result(ep.result(), reference(worm, o, 1, 0));
}

TEST(Episode, TruncatesAtTheMeasuredTime) {
  const RobotSpec worm = test::data_robot("worm.adam");
  SimulationOptions o = short_options();
  o.time_s = 0.5;
  o.control_hz = 30;  // 3 steps per period: 50 steps are 16 periods and 2 steps
  Episode ep(worm, o);
  Observation obs = ep.reset(1, 0);
  for (int i = 1; i <= 16; ++i) {
    const StepResult s = ep.step(sine_action(ep, obs));
    ASSERT_FALSE(s.truncated || s.terminated) << "step " << i;
    EXPECT_NEAR(s.info.time_s, 0.03 * i, 1e-12);
    obs = s.observation;
  }
  const StepResult last = ep.step(sine_action(ep, obs));
  EXPECT_TRUE(last.truncated);
  EXPECT_FALSE(last.terminated);
  EXPECT_TRUE(last.info.valid);
  EXPECT_DOUBLE_EQ(last.info.time_s, 0.5);
  EXPECT_DOUBLE_EQ(last.observation.back(), 0.5);
  EXPECT_EQ(ep.result().steps, 50);
  try {
    ep.step(sine_action(ep, last.observation));
    FAIL() << "a step after the end was taken";
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("truncated at t = 0.5 s"), std::string::npos) << e.what();
  }
}

TEST(Episode, ObservationsAreNamedBoundedAndInOrder) {
  const RobotSpec worm = test::data_robot("worm.adam");
  SimulationOptions o = short_options();
  o.control_hz = 50;
  o.target_distance_m = 3;
  Episode ep(worm, o);
  const std::vector<std::string>& names = ep.observation_names();
  ASSERT_EQ(ep.observation_size(), 2 * 6 + 12 + 9);
  ASSERT_EQ(names.size(), 33u);
  ASSERT_EQ(ep.observation_low().size(), 33u);
  ASSERT_EQ(ep.observation_high().size(), 33u);
  EXPECT_EQ(names[0], "H1.angle");
  EXPECT_EQ(names[0], ep.model().joints[0].name + ".angle");
  EXPECT_EQ(names[1], ep.model().joints[0].name + ".rate");
  EXPECT_EQ(names[11], ep.model().joints[5].name + ".rate");
  EXPECT_EQ(names[12], ep.model().cube_names[0] + ".touch");
  const std::vector<std::string> tail = {"roll",    "pitch",   "yaw_rate", "accel_x", "accel_y",
                                         "accel_z", "bearing", "distance", "t"};
  EXPECT_EQ(std::vector<std::string>(names.end() - 9, names.end()), tail);
  EXPECT_EQ(ep.observation_low()[12], 0.0);
  EXPECT_EQ(ep.observation_high()[12], 1.0);
  EXPECT_EQ(ep.observation_high()[0], std::numeric_limits<double>::infinity());
  EXPECT_EQ(ep.observation_high()[24], kPi);  // roll, exact without sensor noise
  SimulationOptions noisy = o;
  noisy.sensor_noise = 0.1;
  EXPECT_EQ(Episode(worm, noisy).observation_high()[24], std::numeric_limits<double>::infinity());
  Observation obs = ep.reset(1, 1);
  EXPECT_NEAR(obs[31], 3.0, 0.05);  // the target's distance, 3 cubes from the head's start
  int touching = 0;
  for (bool done = false; !done;) {
    ASSERT_EQ(obs.size(), 33u);
    for (std::size_t i = 0; i < obs.size(); ++i) {
      EXPECT_GE(obs[i], ep.observation_low()[i]) << names[i];
      EXPECT_LE(obs[i], ep.observation_high()[i]) << names[i];
    }
    for (std::size_t c = 12; c < 24; ++c) touching += obs[c] == 1.0;
    const StepResult s = ep.step(sine_action(ep, obs));
    obs = s.observation;
    done = s.truncated || s.terminated;
  }
  EXPECT_GT(touching, 0);  // the worm lies on the ground
}

TEST(Episode, RefusesWhatItCannotRun) {
  const RobotSpec worm = test::data_robot("worm.adam");
  SimulationOptions o = short_options();
  o.dt_s = -1;
  try {
    Episode ep(worm, o);
    FAIL() << "a negative step was taken";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("dt_s"), std::string::npos) << e.what();
  }
  RobotSpec bad = worm;
  bad.params(2).lo_stop_deg = 200;
  try {
    Episode ep(bad, short_options());
    FAIL() << "a stop beyond 180 degrees was taken";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("loStop"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("200"), std::string::npos) << e.what();
  }
  Episode ep(worm, short_options());
  EXPECT_THROW(ep.step(std::vector<double>(6, 0.0)), std::logic_error);
  EXPECT_THROW(ep.result(), std::logic_error);
  EXPECT_THROW(ep.reset(1, -1), std::invalid_argument);
}

}  // namespace
}  // namespace adam
