// The work every search algorithm does on a population within one generation: the geometry
// gate with its invalid-robot counts, random individuals, the batch evaluation under the
// run's budget (each evaluated robot also placed in the archive), and the bookkeeping at
// the end (the RNG's state, counts, the best so far). Internal to adam_optim.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "adam/search_algorithm.hpp"
#include "adam/tree_ga.hpp"

namespace adam::detail {

class Breeder {
 public:
  /// Takes the population's RNG state; finish() writes it back.
  Breeder(const GaSettings& settings, const SearchContext& ctx, Population& pop);

  Rng& rng() { return m_rng; }
  Population& population() { return m_pop; }
  const GaSettings& settings() const { return m_s; }
  const OperatorOptions& operators() const { return m_s.operators; }

  /// Checks a new robot, counting an invalid one by cause.
  bool passes(const RobotSpec& r);
  /// A new valid random individual: a random robot, or with a frozen structure the seed
  /// robot with random evolved parameters. Throws std::runtime_error after 10000 attempts.
  RobotSpec random_individual();
  /// A mutant of `base` that differs from it and is valid. Throws std::runtime_error after
  /// 10000 attempts.
  RobotSpec changed_mutant(const RobotSpec& base);

  /// Evaluations the budget still allows (INT64_MAX without a budget).
  std::int64_t remaining() const;
  /// The children of a generation that makes population_size of them (random search,
  /// map-elites, age-fitness): fewer when the budget allows fewer evaluations.
  std::int64_t generation_size() const { return std::min<std::int64_t>(m_s.population_size, remaining()); }
  /// Simulates the individuals that are not evaluated, in one batch: at most remaining() of
  /// them, in index order. Each valid result is placed in the archive. Returns the indices
  /// left unevaluated by the budget.
  std::vector<std::size_t> evaluate_pending();
  /// Whether individual i of the population entered the archive (a new cell or a better
  /// elite) in the last evaluate_pending().
  bool entered_archive(std::size_t i) const { return i < m_entered.size() && m_entered[i]; }
  /// The archive cell of individual i as placed in the last evaluate_pending() (-1: not
  /// evaluated then, or no archive).
  std::int64_t cell(std::size_t i) const { return i < m_cells.size() ? m_cells[i] : -1; }
  /// End of a generation: the engine's state, the counts, the best so far.
  void finish();

 private:
  const GaSettings& m_s;
  const SearchContext& m_ctx;
  Population& m_pop;
  Rng m_rng;
  InvalidCounts m_counts;
  std::vector<bool> m_entered;
  std::vector<std::int64_t> m_cells;
};

/// An index in [0, size): uniform, or with `cumulative` (running sums of one positive weight
/// per index) in proportion to the weights. Throws std::invalid_argument for a weight count
/// other than size.
std::size_t draw_index(Rng& rng, std::size_t size, const std::vector<double>* cumulative);

/// A valid child of parents drawn from `pool` (crossed with a second one with probability
/// crossover_rate), mutated until it differs; a random robot when the pool is empty or
/// settings().max_attempts attempts all failed the gate (then *fell_back is set when given).
/// Parents are drawn by draw_index (uniformly, or in proportion to `cumulative`'s weights). *first_parent, when given,
/// receives the pool index of the (first) parent of the child returned (unchanged on a
/// fall-back).
RobotSpec varied_child(Breeder& b, const std::vector<const RobotSpec*>& pool, double crossover_rate,
                       bool* fell_back = nullptr, const std::vector<double>* cumulative = nullptr,
                       std::size_t* first_parent = nullptr);

/// The same with the first parent given (crossed with one drawn uniformly from `pool` with
/// probability crossover_rate); a random robot when every attempt failed (*fell_back set).
RobotSpec varied_child_of(Breeder& b, const RobotSpec& parent, const std::vector<const RobotSpec*>& pool,
                          double crossover_rate, bool* fell_back = nullptr);

/// A new individual of generation `born`, not evaluated.
Individual fresh(RobotSpec robot, std::int64_t born);

}  // namespace adam::detail
