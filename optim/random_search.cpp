// Random sampling (search_algorithm.hpp): the baseline of every comparison.
#include <algorithm>
#include <utility>

#include "adam/selection.hpp"
#include "detail/breeder.hpp"
#include "detail/search_algorithms.hpp"

namespace adam::detail {

Population RandomSearch::initial_population(const SearchContext& ctx, std::uint64_t seed) const {
  // The GA's initial population: the same seed draws the same robots.
  return m_ga.initial_population(ctx, seed);
}

Population RandomSearch::evolve(Population pop, const SearchContext& ctx) const {
  const std::int64_t gen = pop.generation + 1;
  Breeder b(m_ga.settings(), ctx, pop);
  std::vector<Individual> kept = std::exchange(pop.individuals, {});
  const std::int64_t n = b.generation_size();
  for (std::int64_t i = 0; i < n; ++i) pop.individuals.push_back(fresh(b.random_individual(), gen));
  pop.generation = gen;
  b.evaluate_pending();
  // The best population_size of the kept and the new robots (the kept ones first: a tie
  // keeps the older robot).
  kept.insert(kept.end(), std::make_move_iterator(pop.individuals.begin()), std::make_move_iterator(pop.individuals.end()));
  std::vector<double> f;
  std::vector<char> v;
  for (const Individual& ind : kept) {
    const bool ok = ind.evaluated && ind.valid;
    f.push_back(ok ? ind.fitness : 0.0);
    v.push_back(ok ? 1 : 0);
  }
  const std::vector<int> order = rank_order(f, v);
  pop.individuals.clear();
  for (std::size_t r = 0; r < order.size() && static_cast<int>(r) < b.settings().population_size; ++r)
    pop.individuals.push_back(std::move(kept[static_cast<std::size_t>(order[r])]));
  b.finish();
  return pop;
}

}  // namespace adam::detail
