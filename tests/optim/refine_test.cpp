#include "adam/refine.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "adam/script.hpp"

namespace adam {
namespace {

const char* kQuadruped = ADAM_DATA_DIR "/quadruped.adam";

TEST(ParameterMap, PhaseOnlyKeepsOneReference) {
  const RobotSpec q = load_robot(kQuadruped);
  const ParameterMap map(q, {TunedParam::Phase});
  EXPECT_EQ(map.dimension(), 3u);  // four powered legs, one reference phase
  EXPECT_EQ(q[map.reference_module()].name, "H_leg__leg1");
  for (const auto& s : map.slots()) {
    EXPECT_NE(s.module, map.reference_module());
    EXPECT_EQ(s.lower, -180);
    EXPECT_EQ(s.upper, 180);
  }
  EXPECT_FALSE(map.moves_geometry());
}

TEST(ParameterMap, VectorRobotRoundTrip) {
  const RobotSpec q = load_robot(kQuadruped);
  const ParameterMap map(q, {TunedParam::Phase, TunedParam::Amplitude});
  EXPECT_EQ(map.dimension(), 3u + 4u);
  const std::vector<double> x = {10, 20, 30, 40, 50, 60, 70};
  const RobotSpec r = map.decode(q, x);
  EXPECT_EQ(map.encode(r), x);
  EXPECT_EQ(map.decode(r, map.encode(r)), r);
  // Only the tuned fields changed; the structure did not.
  EXPECT_EQ(r.size(), q.size());
  for (std::size_t i = 0; i < q.size(); ++i) {
    EXPECT_EQ(r[i].name, q[i].name);
    EXPECT_EQ(r[i].params.init_angle_deg, q[i].params.init_angle_deg);
    EXPECT_EQ(r[i].params.frequency_hz, q[i].params.frequency_hz);
  }
  EXPECT_EQ(r[map.reference_module()].params.phase_deg, q[map.reference_module()].params.phase_deg);
}

TEST(ParameterMap, BoundsAndPeriodicity) {
  const RobotSpec q = load_robot(kQuadruped);
  const ParameterMap map(q, {TunedParam::Phase, TunedParam::Amplitude});
  // Every phase coordinate gets 190 (wraps to -170), every amplitude 500 (clamps to 180)
  // or -3 (clamps to 0), alternately.
  std::vector<double> x;
  int amp = 0;
  for (const auto& s : map.slots()) x.push_back(s.param == TunedParam::Phase ? 190.0 : (amp++ % 2 ? -3.0 : 500.0));
  const RobotSpec r = map.decode(q, x);
  const auto back = map.encode(r);
  amp = 0;
  for (std::size_t k = 0; k < back.size(); ++k) {
    if (map.slots()[k].param == TunedParam::Phase)
      EXPECT_DOUBLE_EQ(back[k], -170);
    else
      EXPECT_DOUBLE_EQ(back[k], amp++ % 2 ? 0.0 : 180.0);
    EXPECT_EQ(check_params(r[map.slots()[k].module].params), "");
  }
  EXPECT_DOUBLE_EQ(map.encode(map.decode(q, std::vector<double>(map.dimension(), -540)))[1], -180);
  EXPECT_THROW(map.decode(q, {1, 2}), std::invalid_argument);
  EXPECT_THROW(map.decode(q, std::vector<double>(map.dimension(), NAN)), std::invalid_argument);
}

TEST(ParameterMap, RejectsWhatCannotBeTuned) {
  const RobotSpec q = load_robot(kQuadruped);
  EXPECT_THROW(ParameterMap(q, {TunedParam::Phase}, {"H_body0"}), std::invalid_argument);   // not powered
  EXPECT_THROW(ParameterMap(q, {TunedParam::Phase}, {"H_nope"}), std::invalid_argument);    // unknown
  EXPECT_THROW(ParameterMap(q, {TunedParam::Phase}, {"H_leg__leg1"}), std::invalid_argument);  // only the reference
  EXPECT_THROW(ParameterMap(parse_robot("STRUCTURE Ha PARAMETERS"), {TunedParam::Phase}), std::invalid_argument);
  EXPECT_THROW(parse_tuned_params("phase,wings"), std::invalid_argument);
  EXPECT_EQ(parse_tuned_params("phase,amplitude,phase").size(), 2u);
}

TEST(SimulateTrials, BitIdenticalToSimulateForAnyThreadCount) {
  // adam optimize --threads: the trials of one evaluation on several threads change nothing.
  const RobotSpec q = load_robot(kQuadruped);
  SimulationOptions o = default_simulation_options();
  o.time_s = 0.5;
  o.settle_s = 0;
  o.trials = 3;
  o.trial_seed = 7;
  const SimResult ref = simulate(q, o);
  ASSERT_TRUE(ref.valid) << ref.reason;
  for (int threads : {1, 2, 3, 8}) {
    const SimResult r = simulate_trials(q, o, threads);
    EXPECT_EQ(r.fitness, ref.fitness) << threads;
    EXPECT_EQ(r.state_hash, ref.state_hash) << threads;
    EXPECT_EQ(r.energy_j, ref.energy_j) << threads;
    ASSERT_EQ(r.trials.size(), ref.trials.size());
    for (std::size_t k = 0; k < r.trials.size(); ++k) EXPECT_EQ(r.trials[k].fitness, ref.trials[k].fitness);
  }
  // Invalid options: simulate()'s own answer, not a trial's.
  o.dt_s = 0;
  EXPECT_EQ(simulate_trials(q, o, 4).reason, simulate(q, o).reason);
}

TEST(Refine, TrialThreadsDoNotChangeTheResult) {
  const RobotSpec q = load_robot(kQuadruped);
  const ParameterMap map(q, {TunedParam::Phase});
  RefineOptions o;
  o.algorithm = "GN_CRS2_LM";
  o.max_evals = 4;
  o.seed = 3;
  o.simulation.time_s = 0.5;
  o.simulation.settle_s = 0;
  o.simulation.trials = 2;
  const RefineResult one = refine(q, map, o);
  o.trial_threads = 2;
  const RefineResult two = refine(q, map, o);
  EXPECT_EQ(one.best_fitness, two.best_fitness);
  EXPECT_EQ(one.best_x, two.best_x);
  ASSERT_EQ(one.trace.size(), two.trace.size());
  for (std::size_t i = 0; i < one.trace.size(); ++i) EXPECT_EQ(one.trace[i].x, two.trace[i].x);
}

TEST(Refine, UnknownAlgorithmAndBudget) {
  const RobotSpec q = load_robot(kQuadruped);
  const ParameterMap map(q, {TunedParam::Phase});
  RefineOptions o;
  o.algorithm = "LN_MAGIC";
  EXPECT_THROW(refine(q, map, o), std::invalid_argument);
  o.algorithm = "LN_BOBYQA";
  o.max_evals = 0;
  EXPECT_THROW(refine(q, map, o), std::invalid_argument);
}

RefineOptions short_run(const std::string& algorithm, int evals) {
  RefineOptions o;
  o.algorithm = algorithm;
  o.max_evals = evals;
  o.seed = 3;
  // The optimiser's machinery, not the physics: one short trial per evaluation.
  o.simulation.time_s = 2;
  o.simulation.trials = 1;
  return o;
}

// The seed's claim (chapter 3.7): equal phases do push-ups; tuning only the phases makes the
// quadruped move. A real, short optimisation.
TEST(Refine, PhaseTuningImprovesTheQuadruped) {
  const RobotSpec q = load_robot(kQuadruped);
  const ParameterMap map(q, {TunedParam::Phase});
  RefineOptions o = short_run("GN_DIRECT_L", 30);
  o.simulation.time_s = 10;  // two periods of the legs' 0.2 Hz oscillation
  const RefineResult r = refine(q, map, o);
  EXPECT_EQ(r.evaluations, 30);
  EXPECT_EQ(r.trace.front().x, map.encode(q));  // the start point is evaluated first
  // Push-ups stay in place (the exact solver keeps their mirror symmetry; measured 0.002 m);
  // tuned phases walk (3.5 m in the same 30 evaluations from the command line).
  EXPECT_LT(r.start_fitness, 0.1);
  EXPECT_GT(r.best_fitness, r.start_fitness + 1.0) << "start " << r.start_fitness << " best " << r.best_fitness;
  // The best robot re-simulates to the best fitness exactly.
  EXPECT_EQ(simulate(r.best_robot, o.simulation).fitness, r.best_fitness);
  // Best-so-far never decreases.
  for (std::size_t i = 1; i < r.trace.size(); ++i) EXPECT_GE(r.trace[i].best, r.trace[i - 1].best);
}

TEST(Refine, GlobalMethodsAreReproducibleWithASeed) {
  const RobotSpec q = load_robot(kQuadruped);
  const ParameterMap map(q, {TunedParam::Phase});
  for (const char* algo : {"GN_CRS2_LM", "GN_ISRES"}) {
    const RefineResult a = refine(q, map, short_run(algo, 15));
    const RefineResult b = refine(q, map, short_run(algo, 15));
    ASSERT_EQ(a.trace.size(), b.trace.size()) << algo;
    for (std::size_t i = 0; i < a.trace.size(); ++i) {
      EXPECT_EQ(a.trace[i].x, b.trace[i].x) << algo << " eval " << i;
      EXPECT_EQ(a.trace[i].fitness, b.trace[i].fitness) << algo << " eval " << i;
    }
    EXPECT_EQ(a.trace.front().x, map.encode(q)) << algo;
    EXPECT_LE(a.evaluations, 15) << algo;
    EXPECT_GE(a.best_fitness, a.start_fitness) << algo;
  }
}

TEST(Refine, EveryAlgorithmRunsWithinItsBudget) {
  const RobotSpec q = load_robot(kQuadruped);
  const ParameterMap map(q, {TunedParam::Phase});
  for (const auto& algo : refine_algorithms()) {
    const RefineResult r = refine(q, map, short_run(algo, 8));
    EXPECT_GE(r.evaluations, 1) << algo;
    EXPECT_LE(r.evaluations, 8) << algo;
    EXPECT_GE(r.best_fitness, r.start_fitness) << algo;
    for (const auto& e : r.trace)
      for (std::size_t k = 0; k < e.x.size(); ++k) {
        EXPECT_GE(e.x[k], map.slots()[k].lower) << algo;
        EXPECT_LE(e.x[k], map.slots()[k].upper) << algo;
      }
  }
}

// The start is scored first by every method, also when it lies near a bound: BOBYQA moves a
// start within its first step (10 % of the range) of a bound before evaluating anything, so
// its first evaluation was not the start, the "before" figure was another robot's and the
// result could be worse than the input. Local methods that do begin at the start get its
// score without a second simulation: their runs are unchanged.
TEST(Refine, EveryAlgorithmScoresTheStartFirstEvenNearABound) {
  const RobotSpec q = load_robot(kQuadruped);
  const ParameterMap map(q, {TunedParam::Phase});
  std::vector<double> x0 = map.encode(q);
  x0[0] = 170;  // 10 degrees below the upper bound 180, inside BOBYQA's first step of 36
  const RobotSpec start = map.decode(q, x0);
  for (const auto& algo : refine_algorithms()) {
    const RefineResult r = refine(start, map, short_run(algo, 8));
    ASSERT_FALSE(r.trace.empty()) << algo;
    EXPECT_EQ(r.trace.front().x, map.encode(start)) << algo;
    EXPECT_EQ(r.start_fitness, r.trace.front().fitness) << algo;
    EXPECT_EQ(r.start_fitness, simulate(start, short_run(algo, 8).simulation).fitness) << algo;
    EXPECT_GE(r.best_fitness, r.start_fitness) << algo;
    EXPECT_LE(r.evaluations, 8) << algo;
    // The start is simulated once: no later evaluation is the start again as NLopt's first call.
    if (algo.rfind("LN_", 0) == 0 && r.trace.size() > 1) {
      EXPECT_NE(r.trace[1].x, r.trace[0].x) << algo;
    }
  }
}

TEST(Refine, InvalidCandidatesScoreThePenalty) {
  // Tuning initial angles: a hinge folded into its neighbour fails the FCL gate.
  const RobotSpec worm = load_robot(ADAM_DATA_DIR "/worm.adam");
  const ParameterMap map(worm, {TunedParam::InitAngle}, {"H2", "H3"});
  RefineOptions o = short_run("GN_DIRECT_L", 30);
  o.simulation.time_s = 1;
  const RefineResult r = refine(worm, map, o);
  bool saw_invalid = false;
  for (const auto& e : r.trace)
    if (!e.valid) {
      saw_invalid = true;
      EXPECT_EQ(e.fitness, o.penalty);
      EXPECT_EQ(e.reason, "self-intersection");
    }
  EXPECT_TRUE(saw_invalid) << "DIRECT samples the corners of [-150, 150]^2, where the worm folds onto itself";
  EXPECT_TRUE(std::isfinite(r.best_fitness));
}

TEST(Refine, StopFlagKeepsTheBest) {
  const RobotSpec q = load_robot(kQuadruped);
  const ParameterMap map(q, {TunedParam::Phase});
  std::atomic<bool> stop{false};
  RefineOptions o = short_run("LN_SBPLX", 100);
  o.stop = &stop;
  o.on_eval = [&](const RefineEval& e) {
    if (e.index == 5) stop.store(true);
  };
  const RefineResult r = refine(q, map, o);
  EXPECT_EQ(r.evaluations, 5);
  EXPECT_EQ(r.status, "FORCED_STOP");
  EXPECT_EQ(r.best_robot, map.decode(q, r.best_x));
}

TEST(ParameterMap, ClosedLoopGenes) {
  // The quadruped's four legs hang from rigid or elastic modules of the body, never from
  // one another: no leg has a powered ancestor, so there is no CPG edge to tune.
  const RobotSpec q = load_robot(kQuadruped);
  EXPECT_THROW(ParameterMap(q, parse_tuned_params("couplings")), std::invalid_argument);
  // A worm of three powered hinges: edges above Hb and Hc; every hinge has a neuron.
  RobotSpec w = parse_robot("CONTROLLER(cpg) STRUCTURE Ha Hb Hc PARAMETERS H.powered(true, 60, 60, 100, 30, 1, 0)");
  const ParameterMap edges(w, parse_tuned_params("couplings,feedback"));
  EXPECT_EQ(edges.dimension(), 2u * 2u + 3u);
  const ParameterMap neurons(w, parse_tuned_params("weights"));
  ASSERT_EQ(neurons.dimension(), 3u * (1u + kNeuronInputs));
  std::vector<double> x(neurons.dimension());
  for (std::size_t k = 0; k < x.size(); ++k) x[k] = 0.25 * static_cast<double>(k % 7) - 0.5;
  const RobotSpec back = neurons.decode(w, x);
  EXPECT_EQ(neurons.encode(back), x);
  EXPECT_EQ(back[0].params.neuron_bias, x[0]);
  EXPECT_EQ(back[0].params.neuron_weights[13], x[14]);
  // Phase biases wrap like phases.
  std::vector<double> y = edges.encode(w);
  y[2] = 190;  // Ha.feedback, Hb.coupling, Hb.phase_bias, ...
  EXPECT_EQ(edges.decode(w, y)[1].params.cpg_phase_bias_deg, -170);
  EXPECT_THROW(parse_tuned_params("synapses"), std::invalid_argument);
}

}  // namespace
}  // namespace adam

namespace adam {
namespace {

TEST(Refine, AnInvalidDirectedCandidateScoresBelowEveryValidProgress) {
  RefineOptions o;
  o.simulation.time_s = 1;
  o.simulation.trials = 1;
  o.simulation.max_speed_mps = 0.01;  // invalid at once
  const RobotSpec q = load_robot(kQuadruped);
  EXPECT_EQ(evaluate_robot(q, false, o).fitness, o.penalty);  // no target: the penalty, -1
  o.simulation.target_distance_m = 10;
  const RefineEval e = evaluate_robot(q, false, o);
  EXPECT_FALSE(e.valid);
  EXPECT_LT(e.fitness, invalid_fitness(o.simulation));
}

}  // namespace
}  // namespace adam
