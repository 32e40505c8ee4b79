// MAP-Elites over the morphology archive (search_algorithm.hpp, archive.hpp).
#include <algorithm>
#include <stdexcept>

#include "adam/archive.hpp"
#include "detail/breeder.hpp"
#include "detail/search_algorithms.hpp"

namespace adam::detail {

MapElites::MapElites(GaSettings ga, double crossover_rate, bool curiosity)
    : m_ga(ga), m_crossover_rate(crossover_rate), m_curiosity(curiosity) {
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
  if (!m_curiosity) {
    for (std::int64_t i = 0; i < n; ++i) pop.individuals.push_back(fresh(varied_child(b, elites, m_crossover_rate), gen));
    pop.generation = gen;
    b.evaluate_pending();
    b.finish();
    return pop;
  }
  // Curiosity (Cully and Demiris 2018): parents in proportion to curiosity - least + 1,
  // fixed for the generation; after the batch each child's parent gains 1 if the child
  // entered the archive and loses 0.5 if not. A parent replaced in its cell by an earlier
  // child of the same batch passes the credit to the cell's new elite.
  std::vector<double> cumulative;
  double least = 0.0;
  for (const Elite& e : pop.archive) least = std::min(least, e.curiosity);
  for (const Elite& e : pop.archive) cumulative.push_back((cumulative.empty() ? 0.0 : cumulative.back()) + e.curiosity - least + 1.0);
  std::vector<std::int64_t> parent_cell;
  for (std::int64_t i = 0; i < n; ++i) {
    std::size_t parent = 0;
    bool fell_back = false;
    pop.individuals.push_back(fresh(varied_child(b, elites, m_crossover_rate, &fell_back, &cumulative, &parent), gen));
    parent_cell.push_back(fell_back || elites.empty() ? -1 : pop.archive[parent].cell);
  }
  pop.generation = gen;
  b.evaluate_pending();
  for (std::size_t i = 0; i < parent_cell.size(); ++i) {
    if (parent_cell[i] < 0 || !pop.individuals[i].evaluated) continue;
    auto it = std::lower_bound(pop.archive.begin(), pop.archive.end(), parent_cell[i],
                               [](const Elite& a, std::int64_t c) { return a.cell < c; });
    if (it == pop.archive.end() || it->cell != parent_cell[i]) continue;
    it->curiosity += b.entered_archive(i) ? 1.0 : -0.5;
  }
  b.finish();
  return pop;
}

}  // namespace adam::detail
