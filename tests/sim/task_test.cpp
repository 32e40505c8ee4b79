// Targets and noise (docs/simulation.md "Targets", docs/controllers.md "Noise"): a trial's
// target and its progress score, the bearing and distance sensor in both engines, and the
// seeded sensor and motor noise.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <string>
#include <vector>

#include "adam/controller.hpp"
#include "adam/mujoco_engine.hpp"
#include "adam/placement.hpp"
#include "adam/script.hpp"
#include "adam/simulation.hpp"
#include "test_worm.hpp"

namespace adam {
namespace {

constexpr double kPi = 3.14159265358979323846;

using test::worm;

// A neural worm that uses its sensors (angle, touch, IMU, oscillator, neighbours).
RobotSpec sensing_worm() {
  return worm("neural", "  H.neuron(0.2, 0, 1, -0.5, 0.3, 0.4, 0.4, 0.2, 0, 0.5, 0.5, 0.5, 1.5, 0.4, 0.4, 0.2)\n");
}

SimulationOptions short_run(double time_s = 3) {
  SimulationOptions o = default_simulation_options();
  o.time_s = time_s;
  return o;
}

double wrap(double a) {
  a = std::remainder(a, 2 * kPi);
  return a <= -kPi ? a + 2 * kPi : a;
}

TEST(Targets, BearingIsDrawnInItsRangeWithoutChangingTheOtherPerturbations) {
  SimulationOptions plain = default_simulation_options(), directed = plain;
  directed.target_distance_m = 10;
  directed.target_bearing_deg = 45;
  std::vector<double> bearings;
  for (int k = 0; k < 50; ++k) {
    const TrialSetup a = trial_setup(plain, k), b = trial_setup(directed, k);
    EXPECT_EQ(a.rng_seed, b.rng_seed);
    EXPECT_EQ(a.yaw_deg, b.yaw_deg);
    EXPECT_EQ(a.drop_m, b.drop_m);
    EXPECT_EQ(a.target_bearing_deg, 0.0);
    EXPECT_GE(b.target_bearing_deg, -45.0);
    EXPECT_LE(b.target_bearing_deg, 45.0);
    bearings.push_back(b.target_bearing_deg);
  }
  std::sort(bearings.begin(), bearings.end());
  EXPECT_LT(bearings.front(), -30.0);  // the range is used, not one value
  EXPECT_GT(bearings.back(), 30.0);
  directed.target_bearing_deg = 0;
  EXPECT_EQ(trial_setup(directed, 3).target_bearing_deg, 0.0);
}

TEST(Targets, ProgressIsTheGapClosed) {
  SimResult r;
  r.head_start = {0, 0, 0.5};
  r.head_end = {3, 4, 0.5};
  EXPECT_EQ(target_progress(r), 0.0);  // no target
  r.has_target = true;
  r.target = {6, 8};  // 10 m away at the start, 5 m at the end
  EXPECT_NEAR(target_progress(r), 5.0, 1e-12);
  r.target = {-6, -8};  // went away: 10 m, then 15 m
  EXPECT_NEAR(target_progress(r), -5.0, 1e-12);
}

TEST(Targets, OptionsAreChecked) {
  SimulationOptions o = default_simulation_options();
  o.target_distance_m = -1;
  EXPECT_NE(check_options(o).find("target_distance_m"), std::string::npos);
  o = default_simulation_options();
  o.target_bearing_deg = 181;
  EXPECT_NE(check_options(o).find("target_bearing_deg"), std::string::npos);
  o = default_simulation_options();
  o.sensor_noise = -0.1;
  EXPECT_NE(check_options(o).find("sensor_noise"), std::string::npos);
  o = default_simulation_options();
  o.motor_noise_deg = NAN;
  EXPECT_NE(check_options(o).find("motor_noise_deg"), std::string::npos);
}

TEST(Targets, ATargetChangesTheScoreNotThePhysicsOfAnOpenLoopRobot) {
  SimulationOptions o = short_run(), directed = o;
  directed.target_distance_m = 10;
  const RobotSpec r = worm("sine");
  const SimResult a = simulate(r, o), b = simulate(r, directed);
  ASSERT_TRUE(a.valid && b.valid) << a.reason << b.reason;
  ASSERT_EQ(a.trials.size(), b.trials.size());
  for (std::size_t k = 0; k < a.trials.size(); ++k) {
    const SimResult &u = a.trials[k], &v = b.trials[k];
    EXPECT_EQ(u.state_hash, v.state_hash);
    EXPECT_FALSE(u.has_target);
    ASSERT_TRUE(v.has_target);
    EXPECT_NEAR(std::hypot(v.target[0], v.target[1]), 10.0, 1e-9);  // from the origin, the head's start vertical
    EXPECT_EQ(v.fitness, target_progress(v));
    EXPECT_LE(std::fabs(v.fitness), u.fitness + 1e-9);  // progress is at most the distance walked
  }
  EXPECT_TRUE(b.has_target);
  EXPECT_EQ(b.target, b.trials[0].target);
}

TEST(Targets, AWormWalkingAtItsTargetProgressesByItsDistance) {
  // The worm walks along the script's +x; a target ahead (bearing 0) far away is approached
  // by about the distance walked.
  SimulationOptions o = short_run(5), directed = o;
  directed.target_distance_m = 1000;
  directed.target_bearing_deg = 0;
  const RobotSpec r = worm("sine");
  const SimResult a = simulate(r, o), b = simulate(r, directed);
  ASSERT_TRUE(a.valid && b.valid);
  for (std::size_t k = 0; k < a.trials.size(); ++k) {
    const double forward = a.trials[k].head_end[0] - a.trials[k].head_start[0];
    EXPECT_NEAR(b.trials[k].fitness, forward, 0.01 * std::fabs(forward) + 0.01);
  }
}

/// Sensors 3 steps after settling, with a target at `target_xy` relative to the head.
Sensors sensed_with_target(Engine engine, const Eigen::Vector2d& target_xy, bool give_target, Eigen::Vector3d* head) {
  const RobotSpec r = worm("neural");
  SimulationOptions o = default_simulation_options();
  o.engine = engine;
  Simulation sim(r, place(r), o);
  const Eigen::Vector3d h0 = sim.head_position();
  if (give_target) sim.set_target(h0.head<2>() + target_xy);
  EXPECT_TRUE(sim.settle(1.0));
  for (int k = 0; k < 3; ++k) EXPECT_TRUE(sim.step());
  *head = sim.head_position();
  return *sim.sensors();
}

void expect_bearing_and_distance(Engine engine) {
  Eigen::Vector3d head;
  const Sensors none = sensed_with_target(engine, {10, 0}, false, &head);
  EXPECT_EQ(none.bearing_rad, 0.0);
  EXPECT_EQ(none.distance_m, 0.0);
  const Sensors ahead = sensed_with_target(engine, {10, 0}, true, &head);
  Eigen::Vector3d head2;
  const Sensors left = sensed_with_target(engine, {0, 10}, true, &head2);
  // The head barely moves while resting: the distance is the target's from where it is.
  EXPECT_NEAR(ahead.distance_m, 10.0, 0.05);
  EXPECT_NEAR(left.distance_m, 10.0, 0.05);
  // A target a quarter turn to the left (counter-clockwise from above) is a quarter turn
  // more in bearing, whichever way the head faces; the resting worm faces along x.
  EXPECT_NEAR(wrap(left.bearing_rad - ahead.bearing_rad), kPi / 2, 0.02);
  EXPECT_LT(std::min(std::fabs(ahead.bearing_rad), kPi - std::fabs(ahead.bearing_rad)), 0.05);
}

TEST(TargetsOde, BearingAndDistanceSensor) { expect_bearing_and_distance(Engine::Ode); }
TEST(TargetsMujoco, BearingAndDistanceSensor) { expect_bearing_and_distance(Engine::Mujoco); }

TEST(TargetsOde, BothEnginesSenseTheSameTarget) {
  Eigen::Vector3d a, b;
  const Sensors ode = sensed_with_target(Engine::Ode, {3, -4}, true, &a);
  const Sensors mj = sensed_with_target(Engine::Mujoco, {3, -4}, true, &b);
  EXPECT_NEAR(ode.distance_m, mj.distance_m, 0.02);
  EXPECT_NEAR(wrap(ode.bearing_rad - mj.bearing_rad), 0.0, 0.02);
}

TEST(Noise, WantedOnlyWhenAsked) {
  SimulationOptions o = default_simulation_options();
  EXPECT_FALSE(Noise::wanted(o));
  o.sensor_noise = 0.01;
  EXPECT_TRUE(Noise::wanted(o));
  o = default_simulation_options();
  o.motor_noise_deg = 1;
  EXPECT_TRUE(Noise::wanted(o));
}

TEST(Noise, MotorNoiseHasTheAskedDeviationAndIsSeeded) {
  SimulationOptions o = default_simulation_options();
  o.motor_noise_deg = 2;
  Noise a(o, 4), b(o, 4);
  o.rng_seed = 7;
  Noise c(o, 4);
  double sum = 0, sum2 = 0;
  bool differs = false;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    a.draw_motors();
    b.draw_motors();
    c.draw_motors();
    for (std::size_t j = 0; j < 4; ++j) {
      EXPECT_EQ(a.motor_rad(j), b.motor_rad(j));
      differs = differs || a.motor_rad(j) != c.motor_rad(j);
      sum += a.motor_rad(j);
      sum2 += a.motor_rad(j) * a.motor_rad(j);
    }
  }
  const double sd_rad = 2 * kPi / 180, m = sum / (4.0 * n), sd = std::sqrt(sum2 / (4.0 * n) - m * m);
  EXPECT_LT(std::fabs(m), 0.02 * sd_rad);
  EXPECT_NEAR(sd, sd_rad, 0.02 * sd_rad);
  EXPECT_TRUE(differs);
}

TEST(Noise, SensorNoiseScalesEachSensorAndLeavesTouchExact) {
  SimulationOptions o = default_simulation_options();
  o.sensor_noise = 0.1;
  Noise noise(o, 1);
  double sum2_angle = 0, sum2_rate = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    Sensors s;
    s.angle_rad = {0.0};
    s.rate_rps = {0.0};
    s.touch = {1, 0};
    noise.perturb(s, 1.0);
    sum2_angle += s.angle_rad[0] * s.angle_rad[0];
    sum2_rate += s.rate_rps[0] * s.rate_rps[0];
    EXPECT_EQ(s.touch[0], 1);
    EXPECT_EQ(s.touch[1], 0);
    EXPECT_EQ(s.distance_m, 0.0);  // no target: its sensor stays at 0
    EXPECT_EQ(s.bearing_rad, 0.0);
  }
  EXPECT_NEAR(std::sqrt(sum2_angle / n), 0.1 * kPi / 2, 0.003);
  EXPECT_NEAR(std::sqrt(sum2_rate / n), 0.1 * 2 * kPi, 0.012);
}

template <Engine E>
void expect_noise_in_runs() {
  SimulationOptions o = short_run();
  o.engine = E;
  o.trials = 2;
  const RobotSpec sine = worm("sine"), neural = sensing_worm();
  SimulationOptions motor = o, sensor = o;
  motor.motor_noise_deg = 5;
  sensor.sensor_noise = 0.05;
  // Motor noise perturbs every controller, the open-loop sine too; a run is its seed's.
  const SimResult s0 = simulate(sine, o), s1 = simulate(sine, motor), s2 = simulate(sine, motor);
  ASSERT_TRUE(s0.valid && s1.valid) << s0.reason << s1.reason;
  EXPECT_NE(s0.state_hash, s1.state_hash);
  EXPECT_EQ(s1.state_hash, s2.state_hash);
  // Sensor noise reaches a controller that senses; the sine senses nothing and is unchanged.
  EXPECT_EQ(simulate(sine, sensor).state_hash, s0.state_hash);
  const SimResult n0 = simulate(neural, o), n1 = simulate(neural, sensor), n2 = simulate(neural, sensor);
  ASSERT_TRUE(n0.valid && n1.valid) << n0.reason << n1.reason;
  EXPECT_NE(n0.state_hash, n1.state_hash);
  EXPECT_EQ(n1.state_hash, n2.state_hash);
  // Each trial draws its own noise.
  EXPECT_NE(n1.trials[0].state_hash, n1.trials[1].state_hash);
}

TEST(NoiseOde, SeededPerturbationsOfTheRun) { expect_noise_in_runs<Engine::Ode>(); }
TEST(NoiseMujoco, SeededPerturbationsOfTheRun) { expect_noise_in_runs<Engine::Mujoco>(); }

}  // namespace
}  // namespace adam

// An invalid directed run is never better than walking away (Karl Sims' law: a score of 0
// for a failure would reward failing once progress can be negative).
namespace adam {
namespace {

TEST(Targets, AnInvalidDirectedRunScoresBelowEveryValidOne) {
  SimulationOptions o = default_simulation_options();
  o.time_s = 2;
  o.trials = 2;
  o.target_distance_m = 10;
  o.max_speed_mps = 0.01;  // the sanity guard trips at once
  EXPECT_EQ(invalid_fitness(o), -0.01 * 2);
  const SimResult r = simulate(test::worm("sine"), o);
  ASSERT_FALSE(r.valid);
  EXPECT_EQ(r.fitness, invalid_fitness(o));
  for (const SimResult& t : r.trials) EXPECT_EQ(t.fitness, invalid_fitness(o));
  // Without a target an invalid run still scores 0, the least distance.
  o.target_distance_m = 0;
  EXPECT_EQ(invalid_fitness(o), 0.0);
  EXPECT_EQ(simulate(test::worm("sine"), o).fitness, 0.0);
  // A valid trial's progress is at least minus the distance walked, which the speed bound caps.
  o = default_simulation_options();
  o.target_distance_m = 10;
  EXPECT_EQ(invalid_fitness(o), -100.0 * 10);
}

}  // namespace
}  // namespace adam
