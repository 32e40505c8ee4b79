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
  /// Throws std::invalid_argument for a frozen structure.
  MapElites(GaSettings ga, double crossover_rate, bool curiosity = false, int emitters = 0);
  Population initial_population(const SearchContext& ctx, std::uint64_t seed) const override;
  Population evolve(Population pop, const SearchContext& ctx) const override;

 private:
  TreeGA m_ga;
  double m_crossover_rate;
  bool m_curiosity;
  int m_emitters;
};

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
