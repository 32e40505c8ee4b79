// The continuous search methods behind one interface, split as pagmo2 splits them: a
// ContinuousProblem is what is searched (the box of a ParameterMap, its start point and the
// refinement's scoring), a ContinuousAlgorithm is how (NLopt's methods, uniform random
// search, pagmo2's peers, the restricted GA). An Evaluator counts each run's budget in one
// place: an algorithm scores candidates only through it, so no method can overshoot.
// refine() (refine.hpp), the memetic step and the suite's cells all run their method by
// name through make_continuous_algorithm(); the families are in optim/algorithms/.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "adam/refine.hpp"

namespace adam {

/// A refinement as a continuous problem: maximise the score of x over the map's box, from
/// the start robot's values. Scoring is evaluate_candidate()'s with `options`. Holds
/// references: start, map and options must outlive it.
class ContinuousProblem {
 public:
  ContinuousProblem(const RobotSpec& start, const ParameterMap& map, const RefineOptions& options);

  std::size_t dimension() const { return m_lower.size(); }
  const std::vector<double>& lower() const { return m_lower; }
  const std::vector<double>& upper() const { return m_upper; }
  /// The start robot's values (map.encode(start)).
  const std::vector<double>& x0() const { return m_x0; }
  /// For methods that search whole robots rather than vectors (the restricted GA).
  const RobotSpec& start() const { return *m_start; }
  const ParameterMap& map() const { return *m_map; }
  const RefineOptions& options() const { return *m_options; }

 private:
  const RobotSpec* m_start;
  const ParameterMap* m_map;
  const RefineOptions* m_options;
  std::vector<double> m_lower, m_upper, m_x0;
};

/// Receives every evaluation of a run in order: its record (index and best filled in), the
/// robot it scored and that robot's simulation (empty when none ran: the FCL gate refused it).
using OnEvaluation =
    std::function<void(const RefineEval& eval, const RobotSpec& robot, const std::optional<SimResult>& sim)>;

/// The budget of one run: every evaluation of every method is scored or recorded here.
class Evaluator {
 public:
  Evaluator(const ContinuousProblem& problem, int budget_evals, const std::atomic<bool>* stop,
            OnEvaluation on_eval);

  bool spent() const { return m_evaluations >= m_budget_evals; }
  bool stopped() const { return m_stop && m_stop->load(); }
  /// Nothing more may be evaluated: the budget is spent or `stop` is set.
  bool done() const { return spent() || stopped(); }
  int evaluations() const { return m_evaluations; }
  int budget_evals() const { return m_budget_evals; }

  /// Scores x as evaluate_candidate() does and counts it; the robot handed on is the one
  /// of the clamped x (map.decode(start, eval.x)). Throws std::logic_error once the budget
  /// is spent (a method must ask done() first).
  const RefineEval& evaluate(const std::vector<double>& x);
  /// The same, handing on `as` as the robot scored instead of the one of the clamped x.
  const RefineEval& evaluate(const std::vector<double>& x, const RobotSpec& as);
  /// Counts an evaluation the method scored itself (the restricted GA scores robots that
  /// no vector of the map describes). Throws std::logic_error once the budget is spent.
  void record(RefineEval eval, const RobotSpec& robot, const std::optional<SimResult>& sim);

 private:
  const RefineEval& evaluate_as(const std::vector<double>& x, const RobotSpec* as);

  const ContinuousProblem* m_problem;
  int m_budget_evals;
  const std::atomic<bool>* m_stop;
  OnEvaluation m_on_eval;
  int m_evaluations = 0;
  double m_best = 0;
  RefineEval m_last;
};

/// A continuous search method.
class ContinuousAlgorithm {
 public:
  virtual ~ContinuousAlgorithm() = default;
  /// The name the factory knows it by (LN_BOBYQA, random, pagmo_cmaes, ga, ...).
  virtual std::string name() const = 0;

  /// Searches `problem` with at most `budget_evals` evaluations, the start point's included
  /// (every method but the restricted GA scores the start first), seeded by `seed`, until
  /// the budget is spent, `stop` is set or the method ends; hands each evaluation to
  /// `on_eval`. The same (problem, budget, seed) gives the same evaluations. Returns the
  /// status: NLopt's (MAXEVAL_REACHED, FORCED_STOP, ...), or BUDGET, CONVERGED, STALLED,
  /// FORCED_STOP. Throws std::invalid_argument for a budget < 1.
  std::string run(const ContinuousProblem& problem, int budget_evals, std::uint64_t seed,
                  const std::atomic<bool>* stop, const OnEvaluation& on_eval) const;

 protected:
  /// The method itself: scores candidates through `evaluator` until it is done().
  virtual std::string search(const ContinuousProblem& problem, Evaluator& evaluator, std::uint64_t seed) const = 0;
};

/// Every method by name: NLopt's (refine_algorithms()), "ga", "random", then pagmo2's peers
/// pagmo_cmaes, pagmo_xnes, pagmo_sade, pagmo_de, pagmo_pso (the suite's order of methods).
const std::vector<std::string>& continuous_algorithm_names();

/// The method called `name`. Throws std::invalid_argument listing the known names.
std::unique_ptr<ContinuousAlgorithm> make_continuous_algorithm(const std::string& name);

}  // namespace adam
