// The search algorithms besides the tree GA (search_algorithm.hpp says what each does).
// Internal to adam_optim: users reach them through make_search_algorithm().
#pragma once

#include "adam/tree_ga.hpp"

namespace adam::detail {

class RandomSearch : public SearchAlgorithm {
 public:
  explicit RandomSearch(GaSettings ga) : m_ga(std::move(ga)) {}
  Population initial_population(const SearchContext& ctx, std::uint64_t seed) const override;
  Population evolve(Population pop, const SearchContext& ctx) const override;

 private:
  TreeGA m_ga;  // the initial population and the settings
};

class MapElites : public SearchAlgorithm {
 public:
  /// `selection`: "uniform", "curiosity" or "rank" (SearchSettings::selection). Throws
  /// std::invalid_argument for a frozen structure or another selection.
  MapElites(GaSettings ga, double crossover_rate, const std::string& selection = "uniform", int emitters = 0);
  Population initial_population(const SearchContext& ctx, std::uint64_t seed) const override;
  Population evolve(Population pop, const SearchContext& ctx) const override;

 private:
  TreeGA m_ga;
  double m_crossover_rate;
  bool m_curiosity;
  bool m_rank;
  int m_emitters;
};

/// map-elites' rank selection: the running sums of the weights of `archive`'s elites, each
/// the square of its rank by training fitness (1 for the least fit; ties by cell).
std::vector<double> rank_cumulative(const std::vector<Elite>& archive);

class AgeFitnessPareto : public SearchAlgorithm {
 public:
  AgeFitnessPareto(GaSettings ga, double crossover_rate) : m_ga(std::move(ga)), m_crossover_rate(crossover_rate) {}
  Population initial_population(const SearchContext& ctx, std::uint64_t seed) const override;
  Population evolve(Population pop, const SearchContext& ctx) const override;

 private:
  TreeGA m_ga;
  double m_crossover_rate;
};

}  // namespace adam::detail
