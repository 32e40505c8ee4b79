// The problem, the budget's one counter and the factory of continuous_algorithm.hpp.
#include "adam/continuous_algorithm.hpp"

#include <stdexcept>

#include "algorithms/families.hpp"

namespace adam {

ContinuousProblem::ContinuousProblem(const RobotSpec& start, const ParameterMap& map, const RefineOptions& options)
    : m_start(&start), m_map(&map), m_options(&options), m_lower(map.lower()), m_upper(map.upper()),
      m_x0(map.encode(start)) {}

Evaluator::Evaluator(const ContinuousProblem& problem, int budget_evals, const std::atomic<bool>* stop,
                     OnEvaluation on_eval)
    : m_problem(&problem), m_budget_evals(budget_evals), m_stop(stop), m_on_eval(std::move(on_eval)) {}

const RefineEval& Evaluator::evaluate(const std::vector<double>& x) { return evaluate_as(x, nullptr); }

const RefineEval& Evaluator::evaluate(const std::vector<double>& x, const RobotSpec& as) { return evaluate_as(x, &as); }

const RefineEval& Evaluator::evaluate_as(const std::vector<double>& x, const RobotSpec* as) {
  if (spent()) throw std::logic_error("evaluate: the budget of " + std::to_string(m_budget_evals) + " is spent");
  const ContinuousProblem& p = *m_problem;
  std::optional<SimResult> sim;
  RefineEval e = evaluate_candidate(p.start(), p.map(), x, p.options(), &sim);
  // By default the robot of the clamped x, as refine() has always kept its best: writing x
  // back gives it.
  const RobotSpec robot = as ? *as : p.map().decode(p.start(), e.x);
  record(std::move(e), robot, sim);
  return m_last;
}

void Evaluator::record(RefineEval eval, const RobotSpec& robot, const std::optional<SimResult>& sim) {
  if (spent()) throw std::logic_error("record: the budget of " + std::to_string(m_budget_evals) + " is spent");
  eval.index = ++m_evaluations;
  if (m_evaluations == 1 || eval.fitness > m_best) m_best = eval.fitness;
  eval.best = m_best;
  if (m_on_eval) m_on_eval(eval, robot, sim);
  m_last = std::move(eval);
}

std::string ContinuousAlgorithm::run(const ContinuousProblem& problem, int budget_evals, std::uint64_t seed,
                                     const std::atomic<bool>* stop, const OnEvaluation& on_eval) const {
  if (budget_evals < 1)
    throw std::invalid_argument(name() + ": expected a budget of at least 1 evaluation, got " +
                                std::to_string(budget_evals));
  Evaluator evaluator(problem, budget_evals, stop, on_eval);
  return search(problem, evaluator, seed);
}

namespace {

/// One family: its names and how to build one of them.
struct Family {
  std::vector<std::string> names;
  std::unique_ptr<ContinuousAlgorithm> (*make)(const std::string& name);
};

/// In the suite's order of methods (its tables list them so).
const std::vector<Family>& families() {
  static const std::vector<Family> kFamilies = {
      {refine_algorithms(), algorithms::make_nlopt},
      {{"ga"}, algorithms::make_restricted_ga},
      {{"random"}, algorithms::make_random},
      {algorithms::pagmo_names(), algorithms::make_pagmo},
  };
  return kFamilies;
}

}  // namespace

const std::vector<std::string>& continuous_algorithm_names() {
  static const std::vector<std::string> kNames = [] {
    std::vector<std::string> all;
    for (const Family& f : families()) all.insert(all.end(), f.names.begin(), f.names.end());
    return all;
  }();
  return kNames;
}

std::unique_ptr<ContinuousAlgorithm> make_continuous_algorithm(const std::string& name) {
  for (const Family& f : families())
    for (const std::string& n : f.names)
      if (n == name) return f.make(name);
  std::string all;
  for (const std::string& n : continuous_algorithm_names()) all += (all.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown algorithm '" + name + "': expected one of " + all);
}

namespace algorithms {

std::vector<double> uniform_point(const ContinuousProblem& problem, SplitMix64& rng) {
  std::vector<double> x(problem.dimension());
  for (std::size_t k = 0; k < x.size(); ++k) x[k] = rng.uniform(problem.lower()[k], problem.upper()[k]);
  return x;
}

}  // namespace algorithms
}  // namespace adam
