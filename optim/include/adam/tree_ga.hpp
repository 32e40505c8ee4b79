// The tree GA of the seed (chapter 4) in pagmo's vocabulary: a RobotProblem says what a
// robot is worth, a Population is plain data, and the TreeGA algorithm turns one
// population into the next (`Population evolve(Population, const RobotProblem&) const`).
//
// One generation (seed 4.6, steady state):
//   1. rank the population (selection.hpp); the fittest is the elite;
//   2. k = `replace` children: each from a mother and a father drawn by the parent
//      roulette p_s, by subtree crossover; each replaces an individual drawn by the deletion
//      roulette p_r (k distinct individuals, never the elite; parents are drawn from the
//      population before any replacement);
//   3. mutation of every individual but the elite (children included); with
//      mutate_parents false, of the new children only (the parents survive as they are);
//   4. every new or changed robot passes the gate (more than max_modules modules, or a
//      self-intersection found by the geometry gate, is invalid); an invalid one is
//      replaced by a new random individual (InvalidPolicy::Random, the seed's policy) or
//      made again (InvalidPolicy::Retry: another child from new parents, another mutation
//      of the same robot; after max_attempts the random individual, resp. the unmutated
//      robot); every invalid robot is counted by cause;
//   5. only the individuals whose robot changed are simulated, in one batch.
// All randomness comes from one Rng whose state lives in the population; the evaluator is
// called from the calling thread with the whole batch, so a deterministic evaluator makes
// the whole run deterministic, whatever its number of workers.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "adam/fitness.hpp"
#include "adam/genetic_operators.hpp"
#include "adam/population.hpp"
#include "adam/robot_spec.hpp"
#include "adam/search_algorithm.hpp"
#include "adam/simulation.hpp"

namespace adam {

/// What happens to an invalid new robot.
enum class InvalidPolicy : std::uint8_t {
  Random,  ///< replaced by a new random individual (seed 4.3)
  Retry,   ///< made again: another child, or another mutation of the same robot
};

/// "random" / "retry".
const char* to_string(InvalidPolicy p);
/// Reads "random" or "retry". Throws std::invalid_argument otherwise.
InvalidPolicy parse_invalid_policy(const std::string& s);

/// Geometry gate: true when the robot can be built (no self-intersection).
using GeometryGate = std::function<bool(const RobotSpec&)>;
/// Simulates a batch; results[i] belongs to robots[i]. Must be deterministic.
using BatchEvaluator = std::function<std::vector<SimResult>(const std::vector<RobotSpec>&)>;

/// The problem: what a robot is worth. Copyable; shares nothing mutable.
class RobotProblem {
 public:
  RobotProblem(GeometryGate gate, BatchEvaluator evaluator, const FitnessFunction& fitness);

  /// The real problem: FCL validation (cube size from `options`) and evaluate_many on
  /// `workers` threads (<= 0: all cores).
  static RobotProblem simulated(const SimulationOptions& options, int workers, const FitnessFunction& fitness);

  bool buildable(const RobotSpec& robot) const { return m_gate(robot); }
  std::vector<SimResult> evaluate(const std::vector<RobotSpec>& robots) const { return m_evaluator(robots); }
  const FitnessFunction& fitness() const { return *m_fitness; }

 private:
  GeometryGate m_gate;
  BatchEvaluator m_evaluator;
  const FitnessFunction* m_fitness;
};

/// Settings of the algorithm.
struct GaSettings {
  int population_size = 100;   ///< N (--pop), >= 2
  int replace = 0;             ///< k children per generation (--replace); 0: max(1, N/10)
  /// Retry since the search study's pilot (papers/quality-diversity); Random is the seed's.
  InvalidPolicy invalid = InvalidPolicy::Retry;
  int max_attempts = 100;      ///< Retry: attempts before falling back
  /// What mutation reaches: every individual but the elite (the seed's 4.6, step 3), or
  /// only the generation's new children, so that a parent survives unchanged until the
  /// deletion roulette removes it (--mutate children, the default since the search study's
  /// pilot: papers/quality-diversity; --mutate all is the seed's).
  bool mutate_parents = false;
  OperatorOptions operators;   ///< mutation rate, max modules, gene ranges, what evolves
  /// --from: the seed robot. The initial population is it and mutants of it (each mutated
  /// until it changes and is valid). Required when operators.mask.structure is false.
  std::optional<RobotSpec> seed_robot;

  /// k after the default is applied.
  int children_per_generation() const;
  /// Empty when usable, otherwise "field: expected X, got Y".
  std::string check() const;
};

/// The algorithm.
class TreeGA : public SearchAlgorithm {
 public:
  /// Throws std::invalid_argument when settings.check() fails.
  explicit TreeGA(GaSettings settings);

  /// Generation 0: N valid robots (seed 4.4, or --from), all evaluated. Throws
  /// std::runtime_error when no valid robot is found in 10000 attempts, and
  /// std::invalid_argument when the seed robot itself is invalid.
  Population initial_population(const RobotProblem& problem, std::uint64_t seed) const;

  /// One generation (see the file comment); returns the next population.
  Population evolve(Population pop, const RobotProblem& problem) const;

  /// The same under a budget, placing evaluated robots in ctx.archive. The initial
  /// population throws std::invalid_argument when the budget is below the population size.
  Population initial_population(const SearchContext& ctx, std::uint64_t seed) const override;
  Population evolve(Population pop, const SearchContext& ctx) const override;

  const GaSettings& settings() const { return m_settings; }

 private:
  GaSettings m_settings;
};

}  // namespace adam
