// The bytes between MPI ranks (optim/mpi/wire_format.hpp): every value arrives bit for bit,
// robots come back equal and simulate identically, and damaged messages are refused.
#include "adam/wire_format.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>

#include "adam/evaluation.hpp"
#include "adam/genetic_operators.hpp"
#include "adam/rng.hpp"
#include "adam/script.hpp"

namespace adam {
namespace {

std::uint64_t bits(double v) {
  std::uint64_t b = 0;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

TEST(WireFormat, ScalarsRoundTripBitForBit) {
  const double values[] = {0.0, -0.0, 1.0 / 3.0, -1e-310, std::numeric_limits<double>::max(),
                           std::numeric_limits<double>::infinity(), std::numeric_limits<double>::quiet_NaN(), 0.1};
  wire::Writer w;
  for (double v : values) w.f64(v);
  w.u32(0xdeadbeefu);
  w.i64(-42);
  w.str("H_body0");
  w.str("");
  const wire::Bytes b = w.take();
  wire::Reader r(b);
  for (double v : values) EXPECT_EQ(bits(r.f64()), bits(v));
  EXPECT_EQ(r.u32(), 0xdeadbeefu);
  EXPECT_EQ(r.i64(), -42);
  EXPECT_EQ(r.str(), "H_body0");
  EXPECT_EQ(r.str(), "");
  EXPECT_TRUE(r.at_end());
}

TEST(WireFormat, LittleEndianOnTheWire) {
  wire::Writer w;
  w.u32(0x01020304u);
  EXPECT_EQ(w.data(), (wire::Bytes{4, 3, 2, 1}));
}

TEST(WireFormat, SimulationOptionsRoundTrip) {
  SimulationOptions o = default_simulation_options();
  o.time_s = 3.25;
  o.dt_s = 0.005;
  o.stepper = Stepper::Quick;  // not the default
  o.quick_iterations = 17;
  o.rng_seed = 0xffffffffffffffffull;
  o.friction = 0.7;
  o.max_contacts = 9;
  o.record_rate_hz = 30;
  o.sensor_noise = 0.03;
  o.motor_noise_deg = 2.5;
  o.target_distance_m = 7;
  o.target_bearing_deg = 45;
  o.terrain = TerrainKind::Steps;
  o.terrain_height_m = 0.3;
  wire::Writer w;
  wire::put(w, o);
  const wire::Bytes b = w.take();
  wire::Reader r(b);
  const SimulationOptions back = wire::get_simulation_options(r);
  r.expect_end();
  wire::Writer w1, w2;
  wire::put(w1, o);
  wire::put(w2, back);
  EXPECT_EQ(w1.data(), w2.data());
  EXPECT_EQ(back.stepper, Stepper::Quick);
  EXPECT_EQ(back.rng_seed, o.rng_seed);
  EXPECT_EQ(back.sensor_noise, 0.03);
  EXPECT_EQ(back.motor_noise_deg, 2.5);
  EXPECT_EQ(back.target_distance_m, 7.0);
  EXPECT_EQ(back.target_bearing_deg, 45.0);
  EXPECT_EQ(back.terrain, TerrainKind::Steps);
  EXPECT_EQ(back.terrain_height_m, 0.3);
}

TEST(WireFormat, ResultsRoundTripBitForBit) {
  SimResult a;
  a.valid = true;
  a.fitness = 1.0 / 7.0;
  a.head_start = {0.0, -0.0, 0.5};
  a.head_end = {1e-300, 2.5, -3.75};
  a.time_s = 10;
  a.steps = 1000;
  a.energy_j = 123.456;
  a.wall_time_s = 0.01;
  a.state_hash = 0x0123456789abcdefull;
  a.bodies = 3;
  a.joints = 2;
  a.engine_warnings = 1;
  a.has_target = true;
  a.target = {1.5, -2.25};
  SimResult b;
  b.valid = false;
  b.reason = "speed 1.2e3 m/s > 100";
  b.fitness = std::numeric_limits<double>::quiet_NaN();
  const auto back = wire::decode_results(wire::encode_results({a, b}));
  ASSERT_EQ(back.size(), 2u);
  EXPECT_TRUE(wire::identical(back[0], a));
  EXPECT_TRUE(wire::identical(back[1], b));
  EXPECT_EQ(back[1].reason, b.reason);
  EXPECT_EQ(bits(back[0].head_start[1]), bits(-0.0));
  EXPECT_TRUE(back[0].has_target);
  EXPECT_EQ(back[0].target[1], -2.25);
}

/// Random robots as the GA makes them, plus every example robot.
std::vector<RobotSpec> sample_robots() {
  std::vector<RobotSpec> robots;
  for (const auto& e : std::filesystem::directory_iterator(ADAM_DATA_DIR))
    if (e.path().extension() == ".adam") robots.push_back(load_robot(e.path().string()));
  Rng rng(2024);
  OperatorOptions op;
  std::uint64_t counter = 0;
  for (int i = 0; i < 200; ++i) {
    RobotSpec r = random_robot(rng, op, counter);
    for (int m = 0; m < 3; ++m) mutate(r, rng, op, counter);
    robots.push_back(std::move(r));
  }
  return robots;
}

TEST(WireFormat, RobotsComeBackEqual) {
  const std::vector<RobotSpec> robots = sample_robots();
  SimulationOptions o = default_simulation_options();
  o.time_s = 0.7;
  SimulationOptions o_back;
  std::vector<RobotSpec> back;
  wire::decode_evaluation(wire::encode_evaluation(o, robots), o_back, back);
  ASSERT_EQ(back.size(), robots.size());
  for (std::size_t i = 0; i < robots.size(); ++i) EXPECT_TRUE(back[i] == robots[i]) << write_robot(robots[i]);
  EXPECT_EQ(o_back.time_s, 0.7);
}

TEST(WireFormat, TransmittedRobotsSimulateIdentically) {
  std::vector<RobotSpec> robots = sample_robots();
  robots.resize(40);
  SimulationOptions o = default_simulation_options();
  o.time_s = 1.0;
  SimulationOptions o_back;
  std::vector<RobotSpec> back;
  wire::decode_evaluation(wire::encode_evaluation(o, robots), o_back, back);
  const auto here = evaluate_many(robots, o, 1);
  const auto there = wire::decode_results(wire::encode_results(evaluate_many(back, o_back, 2)));
  ASSERT_EQ(here.size(), there.size());
  for (std::size_t i = 0; i < here.size(); ++i) {
    EXPECT_EQ(here[i].state_hash, there[i].state_hash) << i;
    EXPECT_EQ(bits(here[i].fitness), bits(there[i].fitness)) << i;
    EXPECT_EQ(here[i].valid, there[i].valid) << i;
  }
}

TEST(WireFormat, DamagedMessagesAreRefused) {
  SimResult a;
  a.valid = true;
  a.reason = "x";
  const wire::Bytes good = wire::encode_results({a, a});
  for (std::size_t cut : {std::size_t{0}, std::size_t{3}, good.size() / 2, good.size() - 1}) {
    const wire::Bytes bad(good.begin(), good.begin() + static_cast<std::ptrdiff_t>(cut));
    EXPECT_THROW(wire::decode_results(bad), wire::FormatError) << cut;
  }
  wire::Bytes longer = good;
  longer.push_back(0);
  EXPECT_THROW(wire::decode_results(longer), wire::FormatError);
  wire::Bytes huge_count = good;
  huge_count[7] = 0x7f;  // the count's top byte: more results than bytes
  EXPECT_THROW(wire::decode_results(huge_count), wire::FormatError);
  wire::Bytes bad_valid = good;
  bad_valid[8] = 7;  // the first result's valid flag
  EXPECT_THROW(wire::decode_results(bad_valid), wire::FormatError);
}

TEST(WireFormat, NotARobotIsAParseError) {
  wire::Writer w;
  wire::put(w, default_simulation_options());
  w.u64(1);
  w.str("STRUCTURE H_a PARAMETERS H_a.initAngle(");
  SimulationOptions o;
  std::vector<RobotSpec> robots;
  EXPECT_THROW(wire::decode_evaluation(w.take(), o, robots), ParseError);
}

}  // namespace
}  // namespace adam

// Restarts of adam optimize travel the same way (optim/mpi/refine_restarts.hpp).
#include "adam/refine_restarts.hpp"

namespace adam {
namespace {

TEST(RefineRestarts, JobAndResultRoundTrip) {
  RestartJob j;
  j.robot = load_robot(std::string(ADAM_DATA_DIR) + "/quadruped.adam");
  j.params = "phase,amplitude";
  j.modules = {"H_leg__leg1", "H_leg__leg2"};
  j.options.algorithm = "LN_BOBYQA";
  j.options.max_evals = 7;
  j.options.seed = 11;
  j.options.simulation.time_s = 1.5;
  j.restart = 3;
  const RestartJob back = decode_restart(encode_restart(j));
  EXPECT_TRUE(back.robot == j.robot);
  EXPECT_EQ(back.params, j.params);
  EXPECT_EQ(back.modules, j.modules);
  EXPECT_EQ(back.options.algorithm, "LN_BOBYQA");
  EXPECT_EQ(back.options.max_evals, 7);
  EXPECT_EQ(back.options.seed, 11u);
  EXPECT_EQ(back.options.simulation.time_s, 1.5);
  EXPECT_EQ(back.restart, 3);

  const RefineResult here = run_restart(j);
  const RefineResult there = decode_refine_result(encode_refine_result(run_restart(back)));
  EXPECT_EQ(bits(here.best_fitness), bits(there.best_fitness));
  EXPECT_EQ(here.best_x, there.best_x);
  EXPECT_TRUE(here.best_robot == there.best_robot);
  ASSERT_EQ(here.trace.size(), there.trace.size());
  for (std::size_t i = 0; i < here.trace.size(); ++i) EXPECT_EQ(bits(here.trace[i].fitness), bits(there.trace[i].fitness));
  EXPECT_EQ(here.best_result.has_value(), there.best_result.has_value());
}

TEST(RefineRestarts, StartsDifferAndTheFirstIsTheRobot) {
  const RobotSpec robot = load_robot(std::string(ADAM_DATA_DIR) + "/quadruped.adam");
  const ParameterMap map(robot, parse_tuned_params("phase"));
  EXPECT_TRUE(restart_start(robot, map, 5, 0) == robot);
  EXPECT_FALSE(restart_start(robot, map, 5, 1) == robot);
  EXPECT_FALSE(restart_start(robot, map, 5, 1) == restart_start(robot, map, 5, 2));
  EXPECT_TRUE(restart_start(robot, map, 5, 2) == restart_start(robot, map, 5, 2));
  std::vector<RefineResult> rs(3);
  rs[0].best_fitness = 1;
  rs[1].best_fitness = 2;
  rs[2].best_fitness = 2;
  EXPECT_EQ(best_restart(rs), 1u);
  EXPECT_THROW(best_restart({}), std::invalid_argument);
}

TEST(RefineRestarts, CombinedRestartsKeepTheBestAndEveryTrace) {
  std::vector<RefineResult> rs(4);
  auto finished = [](RefineResult& r, double start, double best, std::vector<int> indices) {
    r.start_fitness = start;
    r.best_fitness = best;
    r.evaluations = static_cast<int>(indices.size());
    for (int i : indices) {
      RefineEval e;
      e.index = i;
      e.fitness = best;
      r.trace.push_back(e);
    }
  };
  finished(rs[0], 1.0, 2.0, {1, 2});
  finished(rs[2], 5.0, 3.0, {1, 2, 3});  // restart 1 stopped before an evaluation
  finished(rs[3], 6.0, 3.0, {1});        // ties with restart 2: the lower k wins
  const std::optional<CombinedRestarts> c = combine_restarts(rs);
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->finished, 3u);
  EXPECT_EQ(c->best, 2);
  EXPECT_EQ(c->result.best_fitness, 3.0);
  EXPECT_EQ(c->result.start_fitness, 1.0);  // restart 0's: it starts from the robot
  EXPECT_EQ(c->result.evaluations, 6);
  EXPECT_EQ(c->restart_of, (std::vector<int>{0, 0, 2, 2, 2, 3}));
  ASSERT_EQ(c->result.trace.size(), 6u);
  EXPECT_EQ(c->result.trace[4].index, 3);
  EXPECT_FALSE(combine_restarts(std::vector<RefineResult>(2)).has_value());  // none finished
}

}  // namespace
}  // namespace adam
