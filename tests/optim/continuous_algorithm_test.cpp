// The continuous algorithms behind refine() and the suite (continuous_algorithm.hpp): the
// factory's names and errors, the budget every method keeps, determinism for a seed, and the
// restricted GA's parameter groups.
#include "adam/continuous_algorithm.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>

#include "adam/genetic_operators.hpp"
#include "adam/script.hpp"

namespace adam {
namespace {

const char* kQuadruped = ADAM_DATA_DIR "/quadruped.adam";
const char* kCpgSnake = ADAM_DATA_DIR "/cpg_snake.adam";

RefineOptions short_options() {
  RefineOptions o;
  // The methods' machinery, not the physics: one short trial per evaluation.
  o.simulation.time_s = 1;
  o.simulation.trials = 1;
  return o;
}

/// Every evaluation of one run, and its status.
struct Outcome {
  std::vector<RefineEval> evals;
  std::string status;
};

Outcome run_method(const std::string& method, const RobotSpec& robot, const ParameterMap& map, int budget,
        std::uint64_t seed, const std::atomic<bool>* stop = nullptr) {
  const RefineOptions o = short_options();
  const ContinuousProblem problem(robot, map, o);
  Outcome r;
  r.status = make_continuous_algorithm(method)->run(
      problem, budget, seed, stop,
      [&r](const RefineEval& e, const RobotSpec&, const std::optional<SimResult>&) { r.evals.push_back(e); });
  return r;
}

TEST(ContinuousAlgorithm, FactoryKnowsEveryMethodInTheSuitesOrder) {
  std::vector<std::string> expected = refine_algorithms();
  for (const char* m : {"ga", "random", "pagmo_cmaes", "pagmo_xnes", "pagmo_sade", "pagmo_de", "pagmo_pso"})
    expected.push_back(m);
  EXPECT_EQ(continuous_algorithm_names(), expected);
  for (const std::string& name : continuous_algorithm_names()) EXPECT_EQ(make_continuous_algorithm(name)->name(), name);
}

TEST(ContinuousAlgorithm, UnknownNameListsTheKnownOnes) {
  try {
    make_continuous_algorithm("hillclimb");
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("unknown algorithm 'hillclimb'"), std::string::npos) << what;
    for (const std::string& name : continuous_algorithm_names()) EXPECT_NE(what.find(name), std::string::npos) << what;
  }
}

TEST(ContinuousAlgorithm, RefusesABudgetBelowOne) {
  const RobotSpec q = load_robot(kQuadruped);
  const ParameterMap map(q, {TunedParam::Phase});
  EXPECT_THROW(run_method("random", q, map, 0, 1), std::invalid_argument);
}

// pagmo's generations and the GA's population (20) pass a budget of 12 within one
// generation: the evaluations past it are never simulated nor counted.
TEST(ContinuousAlgorithm, EveryMethodKeepsItsBudget) {
  const RobotSpec q = load_robot(kQuadruped);
  const ParameterMap map(q, {TunedParam::Phase, TunedParam::Amplitude});
  for (const std::string& name : continuous_algorithm_names()) {
    const Outcome r = run_method(name, q, map, 12, 3);
    ASSERT_FALSE(r.evals.empty()) << name;
    EXPECT_LE(r.evals.size(), 12u) << name;
    for (std::size_t i = 0; i < r.evals.size(); ++i) EXPECT_EQ(r.evals[i].index, static_cast<int>(i) + 1) << name;
    // Every method but the GA scores the start first.
    if (name != "ga") {
      EXPECT_EQ(r.evals.front().x, map.encode(q)) << name;
    }
    // Populations larger than what is left of the budget spend all of it.
    if (name == "random" || name == "ga" || name.rfind("pagmo_", 0) == 0) {
      EXPECT_EQ(r.evals.size(), 12u) << name;
      EXPECT_EQ(r.status, "BUDGET") << name;
    }
  }
}

TEST(ContinuousAlgorithm, SameSeedSameEvaluations) {
  const RobotSpec q = load_robot(kQuadruped);
  const ParameterMap map(q, {TunedParam::Phase});
  for (const std::string& name : continuous_algorithm_names()) {
    const Outcome a = run_method(name, q, map, 8, 5), b = run_method(name, q, map, 8, 5);
    ASSERT_EQ(a.evals.size(), b.evals.size()) << name;
    for (std::size_t i = 0; i < a.evals.size(); ++i) {
      EXPECT_EQ(a.evals[i].x, b.evals[i].x) << name << " evaluation " << i;
      EXPECT_EQ(a.evals[i].fitness, b.evals[i].fitness) << name << " evaluation " << i;
    }
    EXPECT_EQ(a.status, b.status) << name;
  }
  // The seed matters to a stochastic method.
  EXPECT_NE(run_method("random", q, map, 4, 5).evals.back().x, run_method("random", q, map, 4, 6).evals.back().x);
}

TEST(ContinuousAlgorithm, StoppedBeforeTheStartEvaluatesNothing) {
  const RobotSpec q = load_robot(kQuadruped);
  const ParameterMap map(q, {TunedParam::Phase});
  const std::atomic<bool> stop{true};
  for (const std::string& name : continuous_algorithm_names()) {
    const Outcome r = run_method(name, q, map, 8, 1, &stop);
    EXPECT_TRUE(r.evals.empty()) << name;
    // NLopt's own status may say why it would have stopped anyway (CRS2's population is
    // larger than the budget: MAXEVAL_REACHED); the others report the stop.
    const auto& nlopt = refine_algorithms();
    if (std::find(nlopt.begin(), nlopt.end(), name) == nlopt.end()) {
      EXPECT_EQ(r.status, "FORCED_STOP") << name;
    }
  }
}

TEST(Evaluator, RefusesToEvaluatePastTheBudget) {
  const RobotSpec q = load_robot(kQuadruped);
  const ParameterMap map(q, {TunedParam::Phase});
  const RefineOptions o = short_options();
  const ContinuousProblem problem(q, map, o);
  Evaluator evaluator(problem, 1, nullptr, {});
  EXPECT_EQ(evaluator.evaluate(problem.x0()).index, 1);
  EXPECT_TRUE(evaluator.spent());
  EXPECT_THROW(evaluator.evaluate(problem.x0()), std::logic_error);
}

// The suite's *_cpg tasks tune "couplings,feedback": the GA's mask once read the group
// names itself and refused "couplings"; the groups now come expanded from kGeneGroups.
// With a target every method scores progress towards it (SimResult::fitness), the GA too:
// its robots carry their simulation, and each recorded score must be that simulation's.
TEST(RestrictedGa, ScoresProgressTowardsTheTargetAsTheOtherMethodsDo) {
  const RobotSpec q = load_robot(kQuadruped);
  const ParameterMap map(q, {TunedParam::Phase});
  RefineOptions o = short_options();
  o.simulation.target_distance_m = 10;
  const ContinuousProblem problem(q, map, o);
  int checked = 0;
  make_continuous_algorithm("ga")->run(problem, 6, 2, nullptr,
                                       [&](const RefineEval& e, const RobotSpec&, const std::optional<SimResult>& sim) {
                                         ASSERT_TRUE(sim.has_value());
                                         if (!sim->valid) return;
                                         EXPECT_DOUBLE_EQ(e.fitness, sim->fitness);
                                         ++checked;
                                       });
  EXPECT_GT(checked, 0);
}

TEST(RestrictedGa, EvolvesTheGroupsOfTheRefinementParameters) {
  GeneMask cpg = GeneMask::parameters_only(parse_tuned_params("couplings,feedback"));
  EXPECT_FALSE(cpg.structure);
  EXPECT_TRUE(cpg.coupling && cpg.phase_bias && cpg.feedback);
  EXPECT_FALSE(cpg.phase || cpg.amplitude || cpg.bias || cpg.weights);
  const GeneMask neural = GeneMask::parameters_only(parse_tuned_params("weights"));
  EXPECT_TRUE(neural.bias && neural.weights);
  EXPECT_FALSE(neural.tau || neural.coupling);
  EXPECT_EQ(GeneMask::parameters_only(parse_tuned_params("phase,amplitude")), GeneMask::parameters_only("phase,amplitude"));

  const RobotSpec snake = load_robot(kCpgSnake);
  const ParameterMap map(snake, parse_tuned_params("couplings,feedback"));
  const Outcome r = run_method("ga", snake, map, 6, 2);
  EXPECT_EQ(r.evals.size(), 6u);
  EXPECT_EQ(r.status, "BUDGET");
}

}  // namespace
}  // namespace adam
