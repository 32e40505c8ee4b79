// Physics with reasons (docs/simulation.md, "Fidelity"): the actuator's limits hold, the
// ground never feeds energy into a dropped rigid robot, trials differ where the motion is
// chaotic while a trial repeats bit for bit, settling starts the measure from rest, and
// adam fidelity tells a converged robot from an exploiting setting.
#include "adam/fidelity.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <string>

#include "adam/script.hpp"
#include "adam/simulation.hpp"

namespace adam {
namespace {

RobotSpec data(const char* name) { return load_robot(std::string(ADAM_DATA_DIR) + "/" + name); }

TEST(Actuator, PoweredHingeNeverExceedsItsSpeedLimit) {
  // A fast, wide oscillation that would ask for 2 pi * 2 Hz * 1 rad = 12.6 rad/s, in the air
  // (on the ground a contact can overpower the motor's torque and drive the hinge, as it
  // would backdrive a real servo: the limit is on what the motor commands).
  RobotSpec r = parse_robot("STRUCTURE H1 H2 PARAMETERS H.powered(true, 90, 90, 200, 60, 2, 0)", "<test>");
  SimulationOptions o = default_simulation_options();
  o.max_motor_speed_rad_s = 1.0;
  o.gravity_mps2 = 0;
  Placement pl = place(r);
  for (Pose& p : pl.module_frames) p.position.z() += 3;
  for (Pose& p : pl.cubes) p.position.z() += 3;
  Simulation sim(r, pl, o);
  double fastest = 0;
  std::vector<double> prev(r.size(), 0.0);
  for (int s = 0; s < 600; ++s) {
    ASSERT_TRUE(sim.step()) << sim.invalid_reason();
    for (std::size_t i = 0; i < r.size(); ++i) {
      const double a = sim.hinge_angle_rad(i);
      fastest = std::max(fastest, std::fabs(a - prev[i]) / o.dt_s);
      prev[i] = a;
    }
  }
  // The motor constraint holds the commanded speed; loads below Fmax cannot push it past.
  EXPECT_LE(fastest, 1.0 * 1.05);
  EXPECT_GT(fastest, 0.9);  // and the limit, not a stall, is what bounds it
}

TEST(Actuator, TorqueIsCappedByTheServo) {
  // H1 must lift 4 cubes whose weight acts 0.5 to 3.5 m from its axis (or the 3 on its other
  // side): a script Fmax of 5000 N m does it; a 10 N m servo cannot, whatever the script says.
  // H0 on the other side makes both sides heavy (3 cubes, over 40 N m either way).
  RobotSpec r = parse_robot("STRUCTURE H0 H1 H2 H3 PARAMETERS H1.powered(true, 90, 90, 5000, 60, 0.2, 90)", "<test>");
  auto highest = [&](double servo_nm) {
    SimulationOptions o = default_simulation_options();
    o.max_motor_torque_nm = servo_nm;
    Simulation sim(r, place(r), o);
    double top = 0;
    for (int s = 0; s < 400; ++s) {
      EXPECT_TRUE(sim.step()) << sim.invalid_reason();
      top = std::max(top, std::fabs(sim.hinge_angle_rad(1)));
    }
    return top;
  };
  EXPECT_GT(highest(1e4), 0.5);   // lifted by most of the 60 degrees asked
  EXPECT_LT(highest(10.0), 0.1);  // stalls near the ground
}

TEST(Audit, DroppedRigidRobotGetsNoEnergyFromTheGround) {
  // No powered hinge: whatever the ground does, it may only take energy (friction, impacts).
  for (const char* text : {"STRUCTURE H1 H2 P5(H3) PARAMETERS", "STRUCTURE H1 P6(H2 H3) H4 PARAMETERS"}) {
    const RobotSpec r = parse_robot(text, "<test>");
    Placement pl = place(r);
    for (Pose& p : pl.module_frames) p.position.z() += 1.5;
    for (Pose& p : pl.cubes) p.position.z() += 1.5;
    SimulationOptions o = default_simulation_options();
    o.audit = true;
    Simulation sim(r, pl, o);
    const SimResult res = sim.run(4.0);
    ASSERT_TRUE(res.valid) << res.reason;
    EXPECT_LE(res.ground_work_j, 1e-3) << text;
    EXPECT_LT(res.ground_work_j, 0.0) << text << ": the impact dissipates";
    EXPECT_NEAR(res.motor_work_j, 0.0, 1e-12);
  }
}

TEST(EnergyGuard, RejectsEnergyFromNowhereAndLetsPhysicsBe) {
  // data/energy_leak.adam: a champion evolved before the guard, which found an energy leak of
  // the exact solver at dt 0.01 with every ground contact (the default before issue 28). With
  // the guard off, one trial gains thousands of joules that no motor gave; with it, that
  // trial ends invalid, and so the evaluation.
  const RobotSpec leak = data("energy_leak.adam");
  SimulationOptions full = default_simulation_options();
  full.reduce_ground_contacts = false;
  SimulationOptions off = full;
  off.max_energy_gain = std::numeric_limits<double>::infinity();
  off.audit = true;  // the running excess is measured with the guard off too
  const SimResult free_run = simulate(leak, off);
  ASSERT_TRUE(free_run.valid) << free_run.reason;
  EXPECT_GT(free_run.max_excess_energy_j, 1000.0);
  const SimResult guarded = simulate(leak, full);
  EXPECT_FALSE(guarded.valid);
  EXPECT_NE(guarded.reason.find("energy from nowhere"), std::string::npos) << guarded.reason;
  // With each body's ground contacts reduced to its support (the default), the same trials
  // make no energy: the leak came from the redundant contacts (coincident corners of cubes
  // of one body), not from the robot.
  off.reduce_ground_contacts = true;
  const SimResult reduced = simulate(leak, off);
  ASSERT_TRUE(reduced.valid) << reduced.reason;
  EXPECT_LT(reduced.max_excess_energy_j, 0.005 * 9.81 * reduced.bodies);

  // Physics as it is: what the worm and the snake gain, their motors gave them (up to
  // round-off and a joint's settling), far from the guard's slack of 0.05 M g s.
  for (const char* name : {"worm.adam", "snake.adam"}) {
    SimulationOptions o = default_simulation_options();
    o.time_s = 5;
    const SimResult r = simulate(data(name), o);
    ASSERT_TRUE(r.valid) << name << ": " << r.reason;
    EXPECT_LT(r.max_excess_energy_j, 0.005 * 9.81 * r.bodies) << name;
  }
}

TEST(Trials, ChaoticTrialsDifferWhileATrialRepeatsBitForBit) {
  const RobotSpec r = data("snake.adam");
  SimulationOptions o = default_simulation_options();
  o.time_s = 4;
  o.trials = 4;
  const SimResult a = simulate(r, o), b = simulate(r, o);
  ASSERT_TRUE(a.valid) << a.reason;
  ASSERT_EQ(a.trials.size(), 4u);
  std::set<double> distinct;
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(a.trials[k].state_hash, b.trials[k].state_hash) << "trial " << k;
    EXPECT_EQ(a.trials[k].fitness, b.trials[k].fitness) << "trial " << k;
    distinct.insert(a.trials[k].fitness);
  }
  EXPECT_EQ(distinct.size(), 4u) << "the perturbations reach the motion";
  EXPECT_EQ(a.fitness, apply_statistic(o.statistic, {a.trials[0].fitness, a.trials[1].fitness,
                                                      a.trials[2].fitness, a.trials[3].fitness}));
  // A different trial seed gives other trials; held-out trials use neither.
  SimulationOptions other = o;
  other.trial_seed = o.trial_seed + 1;
  EXPECT_NE(simulate(r, other).trials[0].state_hash, a.trials[0].state_hash);
  const SimulationOptions h = held_out(o, 8);
  EXPECT_NE(h.trial_seed, o.trial_seed);
  EXPECT_NE(trial_setup(h, 0).rng_seed, trial_setup(o, 0).rng_seed);
  // One trial is simulate_trial with its setup.
  EXPECT_EQ(simulate_trial(r, o, trial_setup(o, 2)).state_hash, a.trials[2].state_hash);
}

// --trial-friction F: each trial's friction is mu times a factor drawn log-uniformly in
// [1/F, F], from a draw of its own (the yaw, drop and reordering seed are those without it).
TEST(Trials, FrictionPerturbationDrawsItsOwnFactor) {
  SimulationOptions o = default_simulation_options();
  SimulationOptions f = o;
  f.trial_friction = 2;
  double lo = 10, hi = 0;
  for (int k = 0; k < 64; ++k) {
    const TrialSetup a = trial_setup(o, k), b = trial_setup(f, k);
    EXPECT_EQ(a.friction_scale, 1.0);
    EXPECT_EQ(a.yaw_deg, b.yaw_deg);
    EXPECT_EQ(a.drop_m, b.drop_m);
    EXPECT_EQ(a.rng_seed, b.rng_seed);
    EXPECT_GE(b.friction_scale, 0.5);
    EXPECT_LE(b.friction_scale, 2.0);
    lo = std::min(lo, b.friction_scale);
    hi = std::max(hi, b.friction_scale);
  }
  EXPECT_LT(lo, 0.6);
  EXPECT_GT(hi, 1.7);
  // It reaches the physics: a trial at another friction is another run.
  const RobotSpec worm = data("worm.adam");
  o.time_s = f.time_s = 2;
  EXPECT_NE(simulate_trial(worm, o, trial_setup(o, 0)).state_hash, simulate_trial(worm, f, trial_setup(f, 0)).state_hash);
  f.trial_friction = 0.5;
  EXPECT_FALSE(check_options(f).empty());
}

TEST(Trials, StatisticsAndInvalidTrials) {
  EXPECT_DOUBLE_EQ(apply_statistic(TrialStatistic::Median, {3, 1, 2, 10}), 2.5);
  EXPECT_DOUBLE_EQ(apply_statistic(TrialStatistic::Min, {3, 1, 2}), 1);
  EXPECT_DOUBLE_EQ(apply_statistic(TrialStatistic::Mean, {3, 1, 2}), 2);
  EXPECT_EQ(parse_trial_statistic("median"), TrialStatistic::Median);
  EXPECT_THROW(parse_trial_statistic("max"), std::invalid_argument);
  SimulationOptions o = default_simulation_options();
  o.time_s = 1e17;  // no machine steps that: refused, not silently run for 0 steps
  const SimResult r = simulate(data("worm.adam"), o);
  EXPECT_FALSE(r.valid);
  EXPECT_NE(r.reason.find("steps"), std::string::npos) << r.reason;
}

TEST(Settling, MeasureStartsFromTheSettledPose) {
  // A tall rigid tower topples while settling: its fall is not counted as walking.
  // (Measured: 1.02 m of "walking" without settling, 2e-6 m after 3 s of it.)
  const RobotSpec tower = parse_robot("ORIENTATION(0, -60, 0) STRUCTURE H1 H2 H3 PARAMETERS", "<test>");
  SimulationOptions o = default_simulation_options();
  o.time_s = 3;
  o.settle_s = 3;
  const SimResult settled = simulate(tower, o);
  ASSERT_TRUE(settled.valid) << settled.reason;
  EXPECT_LT(settled.fitness, 0.01);
  o.settle_s = 0;
  const SimResult unsettled = simulate(tower, o);
  EXPECT_GT(unsettled.fitness, 0.5);
}

TEST(Fidelity, TheWormKeepsItsFitness) {
  const RobotSpec worm = data("worm.adam");
  SimulationOptions o = default_simulation_options();
  const FidelityReport rep = check_fidelity(worm, o, 4, 2);
  // The exact solver is the default: its variants are the finer steps (QuickStep adds the
  // exact solver and 4x its iterations), then the other engine's row.
  ASSERT_EQ(rep.variants.size(), o.stepper == Stepper::Exact ? 4u : 6u);
  EXPECT_EQ(rep.variants.back().name, "mujoco");
  EXPECT_FALSE(rep.variants.back().in_verdict);
  EXPECT_GT(rep.score, 2.0);
  for (const FidelityVariant& v : rep.variants) {
    EXPECT_TRUE(v.result.valid) << v.name;
    EXPECT_GE(v.retention, 0.8) << v.name;
  }
  EXPECT_LE(rep.worst_ground_share, 0.05);
  EXPECT_LE(rep.worst_unexplained_share, 0.05);
  // The energy balance closes: what the motors and the ground do not explain is a loss
  // (joint stops, self-contacts), small against the motors' work.
  EXPECT_LT(std::fabs(rep.unexplained_work_j), 0.05 * rep.motor_work_j);
  EXPECT_TRUE(rep.trustworthy) << (rep.reasons.empty() ? "" : rep.reasons.front());
}

TEST(Fidelity, RetentionOfEitherSign) {
  EXPECT_DOUBLE_EQ(retention(2.0, 4.0), 0.5);   // a positive score: median over score
  EXPECT_DOUBLE_EQ(retention(5.0, 4.0), 1.25);
  EXPECT_NEAR(retention(-0.9, -0.75), 0.8, 1e-12);  // 0.15 m below a -0.75 m score: 0.8 kept
  EXPECT_GT(retention(-0.004, -0.712), 1.0);    // held out above a negative score: more than kept
  EXPECT_DOUBLE_EQ(retention(0.0, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(retention(0.3, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(retention(-0.3, 0.0), 0.0);
}

TEST(Fidelity, AHugeStepIsFlagged) {
  const RobotSpec worm = data("worm.adam");
  SimulationOptions o = default_simulation_options();
  o.dt_s = 0.05;
  o.time_s = 5;
  const FidelityReport rep = check_fidelity(worm, o, 4, 2);
  EXPECT_FALSE(rep.trustworthy);
  ASSERT_FALSE(rep.reasons.empty());
  bool named_dt = false;
  for (const std::string& r : rep.reasons) named_dt |= r.find("dt") != std::string::npos;
  EXPECT_TRUE(named_dt);
}

}  // namespace
}  // namespace adam
