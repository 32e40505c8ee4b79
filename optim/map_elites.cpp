// MAP-Elites over the morphology archive (search_algorithm.hpp, archive.hpp).
#include <algorithm>
#include <stdexcept>

#include "adam/archive.hpp"
#include "detail/breeder.hpp"
#include "detail/search_algorithms.hpp"

namespace adam::detail {

MapElites::MapElites(GaSettings ga, double crossover_rate) : m_ga(ga), m_crossover_rate(crossover_rate) {
  if (!ga.operators.mask.structure)
    throw std::invalid_argument("map-elites: expected an evolving structure (its archive is over morphology), got --evolve");
}

Population MapElites::initial_population(const SearchContext& ctx, std::uint64_t seed) const {
  if (!ctx.archive) throw std::invalid_argument("map-elites: expected an archive, got none");
  return m_ga.initial_population(ctx, seed);
}

Population MapElites::evolve(Population pop, const SearchContext& ctx) const {
  if (!ctx.archive) throw std::invalid_argument("map-elites: expected an archive, got none");
  const std::int64_t gen = pop.generation + 1;
  const GaSettings& s = m_ga.settings();
  Breeder b(s, ctx, pop);
  pop.individuals.clear();
  const std::int64_t n = std::min<std::int64_t>(s.population_size, b.remaining());
  std::vector<const RobotSpec*> elites;
  for (const Elite& e : pop.archive) elites.push_back(&e.individual.robot);
  for (std::int64_t i = 0; i < n; ++i) pop.individuals.push_back(fresh(varied_child(b, elites, m_crossover_rate), gen));
  pop.generation = gen;
  b.evaluate_pending();
  b.finish();
  return pop;
}

}  // namespace adam::detail
