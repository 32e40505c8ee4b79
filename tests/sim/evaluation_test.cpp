// Determinism (Box2D's test_determinism pattern): a hash of the final body states of fixed
// robots is the same at 1 and 2 workers, run after run, and whatever runs beside it.
#include "adam/evaluation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <thread>
#include <vector>

#include "adam/script.hpp"
#include "../../src/sim/detail/ode_runtime.hpp"
#include "test_robots.hpp"

namespace adam {
namespace {

std::vector<RobotSpec> fixed_robots() {
  std::vector<RobotSpec> robots;
  for (const char* f : {"worm.adam", "quadruped.adam", "snake.adam", "quadruped_phases.adam", "elastic.adam"})
    robots.push_back(load_robot(std::string(ADAM_DATA_DIR) + "/" + f));
  RobotSpec w = robots[0];
  for (std::size_t i = 0; i < w.size(); ++i) w.params(i).phase_deg = -30.0 * static_cast<double>(i);
  robots.push_back(w);
  return robots;
}

SimulationOptions short_run() {
  SimulationOptions o = default_simulation_options();
  o.time_s = 3.0;
  return o;
}

TEST(Determinism, QuickStepDrawsFromAdamsPerThreadGenerator) {
  EXPECT_TRUE(detail::rng_is_per_thread());
  const RobotSpec worm = test::data_robot("worm.adam");
  const auto before = detail::rng_calls_on_thread();
  SimulationOptions quick = default_simulation_options();
  quick.stepper = Stepper::Quick;  // the exact solver draws nothing
  Simulation sim(worm, place(worm), quick);
  sim.run(0.1);
  EXPECT_GT(detail::rng_calls_on_thread(), before);
}

TEST(Determinism, SameHashAtOneAndTwoWorkers) {
  const std::vector<RobotSpec> robots = fixed_robots();
  const auto one = evaluate_many(robots, short_run(), 1);
  const auto two = evaluate_many(robots, short_run(), 2);
  const auto again = evaluate_many(robots, short_run(), 2);
  ASSERT_EQ(one.size(), robots.size());
  for (std::size_t i = 0; i < robots.size(); ++i) {
    ASSERT_TRUE(one[i].valid) << i << ": " << one[i].reason;
    EXPECT_EQ(one[i].state_hash, two[i].state_hash) << "robot " << i;
    EXPECT_EQ(one[i].state_hash, again[i].state_hash) << "robot " << i;
    EXPECT_EQ(one[i].fitness, two[i].fitness) << "robot " << i;  // bit-identical
    EXPECT_EQ(one[i].energy_j, two[i].energy_j) << "robot " << i;
    // Every trial settles, then runs the measured time.
    const SimulationOptions o = short_run();
    EXPECT_EQ(one[i].steps, o.trials * std::llround(o.time_s / o.dt_s));
  }
  // Results are in input order: each equals a lone simulation of its robot.
  for (std::size_t i = 0; i < robots.size(); ++i)
    EXPECT_EQ(simulate(robots[i], short_run()).state_hash, one[i].state_hash) << "robot " << i;
}

TEST(Determinism, InterleavedSimulationsInOneThreadDoNotDisturbEachOther) {
  const RobotSpec quad = test::data_robot("quadruped.adam");
  // One plain trial: no settling, no yaw or drop, the QuickStep seed of trial 0.
  SimulationOptions o = short_run();
  o.trials = 1;
  o.settle_s = 0;
  o.trial_yaw_deg = o.trial_drop_m = 0;
  const std::uint64_t alone = simulate(quad, o).trials.at(0).state_hash;
  o.rng_seed = trial_setup(o, 0).rng_seed;
  Simulation a(quad, place(quad), o), b(quad, place(quad), o);
  for (int k = 0; k < std::llround(o.time_s / o.dt_s); ++k) {
    a.step();
    b.step();
  }
  EXPECT_EQ(a.state_hash(), alone);
  EXPECT_EQ(b.state_hash(), alone);
}

TEST(Determinism, GeneratorSeedChangesQuickStepButNotValidity) {
  const RobotSpec quad = test::data_robot("quadruped.adam");
  SimulationOptions o = short_run();
  o.stepper = Stepper::Quick;
  const SimResult s0 = simulate(quad, o);
  o.rng_seed = 12345;
  const SimResult s1 = simulate(quad, o);
  ASSERT_TRUE(s0.valid && s1.valid);
  EXPECT_NE(s0.state_hash, s1.state_hash);  // the seed reaches QuickStep's reordering
}

TEST(Determinism, EmptyBatchAndMoreWorkersThanRobots) {
  EXPECT_TRUE(evaluate_many({}, short_run(), 2).empty());
  const std::vector<RobotSpec> one = {test::data_robot("worm.adam")};
  const auto r = evaluate_many(one, short_run(), 8);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].state_hash, simulate(one[0], short_run()).state_hash);
}

}  // namespace
}  // namespace adam
