// Closed-loop controllers (docs/controllers.md): the CPG and neural laws on their own (fed
// made-up sensors), then in ODE (sensors from the world, determinism, the sine unchanged).
#include "adam/controller.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "adam/mujoco_engine.hpp"
#include "adam/placement.hpp"
#include "adam/script.hpp"
#include "adam/simulation.hpp"
#include "test_worm.hpp"

namespace adam {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

using test::worm;

SimModel compiled(const RobotSpec& r) { return compile(r, place(r), default_simulation_options()); }

TEST(Controller, SineBuildsNone) {
  const RobotSpec r = worm("sine");
  EXPECT_EQ(Controller::make(r, compiled(r)), nullptr);
}

TEST(Controller, TreeOfPoweredHingesSkipsRigidAndElasticOnes) {
  // Ha powered, Hb rigid, Hc elastic, Hd powered: Hd's nearest powered ancestor is Ha.
  const RobotSpec r = parse_robot(
      "CONTROLLER(cpg)\nSTRUCTURE Ha Hb Hc Hd\nPARAMETERS\n  Ha.powered(true, 60, 60, 100, 30, 1, 0)\n"
      "  Hc.soft(true, 10, 1)\n  Hd.powered(true, 60, 60, 100, 30, 1, 0)\n");
  const SimModel m = compiled(r);
  const auto c = Controller::make(r, m);
  ASSERT_NE(c, nullptr);
  ASSERT_EQ(c->powered().size(), 2u);
  EXPECT_EQ(m.joints[static_cast<std::size_t>(c->powered()[0])].module, 0);
  EXPECT_EQ(m.joints[static_cast<std::size_t>(c->powered()[1])].module, 3);
  EXPECT_EQ(c->powered_parent()[0], -1);
  EXPECT_EQ(c->powered_parent()[1], 0);
}

TEST(Controller, UncoupledCpgIsTheSine) {
  const RobotSpec r = worm("cpg");
  const SimModel m = compiled(r);
  auto c = Controller::make(r, m);
  Sensors s = Sensors::for_model(m);
  for (int k = 0; k <= 500; ++k) {  // control at 50 Hz, targets asked at 100 Hz
    const double t = 0.01 * k;
    if (k % 2 == 0) {
      s.t_s = t;
      c->step(s);
    }
    for (int j : c->powered()) EXPECT_NEAR(c->target_rad(j, t), m.joints[static_cast<std::size_t>(j)].target_rad(t), 1e-9);
  }
}

/// Phase of joint j's target: the CPG's target is A sin(theta); recovers theta mod 2 pi from
/// two targets a quarter period apart is not possible in general, so the test reads the
/// phase difference from the zero crossings instead.
TEST(Controller, CouplingLocksTheChildThePhaseBiasBehind) {
  // Hb starts 90 degrees ahead of Ha's 0 (powered phase 90) but asks to keep 60 behind.
  const RobotSpec r = worm("cpg", "  Hb.cpg(4, 60, 0)\n  Hc.cpg(4, 60, 0)\n");
  const SimModel m = compiled(r);
  auto c = Controller::make(r, m);
  Sensors s = Sensors::for_model(m);
  const double dt = 0.02;
  double last_a = 0, last_b = 0, cross_a = NAN, cross_b = NAN;
  for (int k = 0; k <= 1000; ++k) {
    s.t_s = dt * k;
    c->step(s);
    const double a = c->target_rad(c->powered()[0], s.t_s), b = c->target_rad(c->powered()[1], s.t_s);
    if (s.t_s > 15) {  // upward zero crossings, interpolated
      if (last_a < 0 && a >= 0) cross_a = s.t_s - dt * a / (a - last_a);
      if (last_b < 0 && b >= 0 && !std::isnan(cross_a)) cross_b = s.t_s - dt * b / (b - last_b);
    }
    last_a = a, last_b = b;
  }
  ASSERT_FALSE(std::isnan(cross_b));
  // Hb crosses 60 degrees (1/6 period at 1 Hz) after Ha.
  double lag = std::fmod(cross_b - cross_a, 1.0);
  if (lag < 0) lag += 1.0;
  EXPECT_NEAR(lag, 60.0 / 360.0, 0.01);
}

TEST(Controller, TouchFeedbackSlowsThePhaseWhereCosineIsPositive) {
  const RobotSpec r = worm("cpg", "  Ha.cpg(0, 0, 3)\n");
  const SimModel m = compiled(r);
  auto c = Controller::make(r, m);
  Sensors s = Sensors::for_model(m);
  s.touch.assign(s.touch.size(), 1);  // Ha's cubes in touch: T = 1
  s.t_s = 0;
  c->step(s);  // theta(0) = 0, rate 2 pi - 3 cos(0)
  const double t = 0.01;
  const double expected = 40 * kDeg * std::sin((2 * kPi - 3) * t);
  EXPECT_NEAR(c->target_rad(c->powered()[0], t), expected, 1e-12);
}

TEST(Controller, NeuronFollowsItsInputThroughTheLeak) {
  // Only Ha's oscillator weight: u = 2 sin(2 pi t); tau 0.1 s.
  const RobotSpec r = worm("neural", "  Ha.neuron(0.1, 0.5, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 2, 0, 0, 0)\n");
  const SimModel m = compiled(r);
  auto c = Controller::make(r, m);
  Sensors s = Sensors::for_model(m);
  s.t_s = 0;
  c->step(s);  // the first step starts the clock: y stays 0
  const int ha = c->powered()[0];
  EXPECT_DOUBLE_EQ(c->target_rad(ha, 0), 0.0);
  s.t_s = 0.02;
  c->step(s);
  const double u = 0.5 + 2 * std::sin(2 * kPi * 0.02);
  const double y = (1 - std::exp(-0.02 / 0.1)) * u;
  EXPECT_NEAR(c->target_rad(ha, 0.02), 40 * kDeg * std::tanh(y), 1e-12);
  // Hb has no weights and no bias: it stays at 0.
  EXPECT_DOUBLE_EQ(c->target_rad(c->powered()[1], 0.02), 0.0);
}

TEST(Controller, NeuronReadsItsParentAndItsChildren) {
  // Hb's neuron: weight 1 on its parent (Ha), Ha's: weight 1 on its children (Hb).
  // Ha's bias 1 drives it; Hb then follows Ha one step later, and Ha hears Hb after that.
  const RobotSpec r = worm("neural",
                           "  Ha.neuron(0.01, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0)\n"
                           "  Hb.neuron(0.01, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0)\n");
  const SimModel m = compiled(r);
  auto c = Controller::make(r, m);
  Sensors s = Sensors::for_model(m);
  for (int k = 0; k < 3; ++k) {
    s.t_s = 0.02 * k;
    c->step(s);
  }
  // tau 0.01 s against steps of 0.02 s: y reaches 1 - e^-2 of u in a step.
  const double a = 1 - std::exp(-2.0);
  const double ya1 = a * 1.0, yb2 = a * std::tanh(ya1);
  const double ya2 = ya1 + a * (1.0 - ya1);
  EXPECT_NEAR(c->target_rad(c->powered()[0], 0.04), 40 * kDeg * std::tanh(ya2), 1e-12);
  EXPECT_NEAR(c->target_rad(c->powered()[1], 0.04), 40 * kDeg * std::tanh(yb2), 1e-12);
}

/// A worm lying on the ground, 3 steps after settling: every cube touches it; level, not turning.
void expect_resting_worm_senses(Simulation& sim) {
  ASSERT_TRUE(sim.settle(1.0));
  for (int k = 0; k < 3; ++k) ASSERT_TRUE(sim.step());
  const Sensors* s = sim.sensors();
  ASSERT_NE(s, nullptr);
  for (std::uint8_t t : s->touch) EXPECT_EQ(t, 1);
  EXPECT_NEAR(s->roll_rad, 0.0, 0.05);
  EXPECT_NEAR(s->pitch_rad, 0.0, 0.05);
  EXPECT_NEAR(s->yaw_rate_rps, 0.0, 0.05);
  EXPECT_EQ(s->angle_rad.size(), 3u);
}

TEST(ControllerOde, TheSineRobotIsUnchangedByTheControllerMachinery) {
  // The sine path never builds a controller: the result of a script without CONTROLLER and
  // one with CONTROLLER(sine) are bit for bit the same, and no sensors are kept.
  SimulationOptions o = default_simulation_options();
  o.time_s = 3;
  o.trials = 1;
  const RobotSpec plain = parse_robot(
      "STRUCTURE Ha Hb Hc\nPARAMETERS\n  H.powered(true, 60, 60, 100, 40, 1, 0)\n"
      "  Hb.powered(true, 60, 60, 100, 40, 1, 90)\n  Hc.powered(true, 60, 60, 100, 40, 1, 180)\n");
  const SimResult a = simulate(plain, o), b = simulate(worm("sine"), o);
  EXPECT_EQ(a.fitness, b.fitness);
  Simulation sim(plain, place(plain), o);
  EXPECT_EQ(sim.sensors(), nullptr);
}

TEST(ControllerOde, UncoupledCpgWalksLikeTheSine) {
  SimulationOptions o = default_simulation_options();
  o.time_s = 5;
  o.trials = 1;
  const SimResult sine = simulate(worm("sine"), o), cpg = simulate(worm("cpg"), o);
  ASSERT_TRUE(sine.valid && cpg.valid) << sine.reason << cpg.reason;
  // The same targets up to round-off (above); chaos may grow that over 5 s, not by much.
  EXPECT_NEAR(cpg.fitness, sine.fitness, 0.05 * sine.fitness + 0.01);
}

TEST(ControllerOde, SensorsSeeTheWorld) {
  SimulationOptions o = default_simulation_options();
  const RobotSpec r = worm("neural");
  Simulation sim(r, place(r), o);
  expect_resting_worm_senses(sim);
  // Lifted 2 m and dropped: nothing touches, and the head falls at g.
  Placement high = place(r);
  for (Pose& p : high.module_frames) p.position.z() += 2.0;
  for (Pose& p : high.cubes) p.position.z() += 2.0;
  Simulation air(r, high, o);
  for (int k = 0; k < 5; ++k) ASSERT_TRUE(air.step());
  const Sensors* f = air.sensors();
  for (std::uint8_t t : f->touch) EXPECT_EQ(t, 0);
  // The IMU reads the kinematic acceleration, gravity included in it here: -g along world z,
  // which for a level head is its own -z.
  EXPECT_NEAR(f->accel_mps2.z(), -9.81, 0.1);
}

TEST(ControllerOde, ClosedLoopRunsAreDeterministic) {
  SimulationOptions o = default_simulation_options();
  o.time_s = 3;
  const RobotSpec r = worm("neural",
                           "  H.neuron(0.2, 0, 1, -0.5, 0.3, 0, 0.2, 0, 0, 0, 0, 0, 1.5, 0.4, 0.4, 0.2)\n");
  const SimResult a = simulate(r, o), b = simulate(r, o);
  ASSERT_TRUE(a.valid) << a.reason;
  EXPECT_EQ(a.fitness, b.fitness);
}

TEST(ControllerMujoco, SensorsAndTheUncoupledCpgAgreeWithTheSine) {
  SimulationOptions o = default_simulation_options();
  o.engine = Engine::Mujoco;
  const RobotSpec r = worm("neural");
  Simulation sim(r, place(r), o);
  expect_resting_worm_senses(sim);
  o.time_s = 5;
  o.trials = 1;
  const SimResult sine = simulate(worm("sine"), o), cpg = simulate(worm("cpg"), o);
  ASSERT_TRUE(sine.valid && cpg.valid) << sine.reason << cpg.reason;
  EXPECT_NEAR(cpg.fitness, sine.fitness, 0.05 * sine.fitness + 0.01);
}

}  // namespace
}  // namespace adam
