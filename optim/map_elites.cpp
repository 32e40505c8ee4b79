// MAP-Elites over the morphology archive (search_algorithm.hpp, archive.hpp).
#include <algorithm>
#include <stdexcept>
#include <string>

#include "adam/archive.hpp"
#include "detail/breeder.hpp"
#include "detail/search_algorithms.hpp"

namespace adam::detail {

MapElites::MapElites(GaSettings ga, double crossover_rate, const std::string& selection, int emitters)
    : m_ga(ga),
      m_crossover_rate(crossover_rate),
      m_curiosity(selection == "curiosity"),
      m_rank(selection == "rank"),
      m_emitters(emitters) {
  if (const std::string e = SearchSettings{"map-elites", crossover_rate, selection, emitters}.check(); !e.empty())
    throw std::invalid_argument("map-elites: " + e);
  if (!ga.operators.mask.structure)
    throw std::invalid_argument("map-elites: expected an evolving structure (its archive is over morphology), got --evolve");
}

Population MapElites::initial_population(const SearchContext& ctx, std::uint64_t seed) const {
  if (!ctx.archive) throw std::invalid_argument("map-elites: expected an archive, got none");
  return m_ga.initial_population(ctx, seed);
}

namespace {

/// The index of the elite of `cell` in the archive (sorted by cell), or -1.
/// Each weight replaced by the sum of it and those before it (draw_index's `cumulative`).
std::vector<double> running_sums(std::vector<double> w) {
  for (std::size_t i = 1; i < w.size(); ++i) w[i] += w[i - 1];
  return w;
}

std::int64_t elite_index(const std::vector<Elite>& archive, std::int64_t cell) {
  auto it = std::lower_bound(archive.begin(), archive.end(), cell, [](const Elite& a, std::int64_t c) { return a.cell < c; });
  return it != archive.end() && it->cell == cell ? it - archive.begin() : -1;
}

}  // namespace

// Rank (fitness-biased selection): parents in proportion to the square of the elite's rank
// by training fitness (the least fit 1, the fittest N^2; about a tournament of 3), so that a
// good gait is carried into neighbouring bodies, as the GA's few children per generation do
// (papers/quality-diversity: uniform draws spread the budget over ~75 mostly weak elites).
// Ties rank by cell, so the draw is deterministic.
std::vector<double> rank_cumulative(const std::vector<Elite>& archive) {
  std::vector<std::size_t> order(archive.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t c) {
    const double fa = archive[a].individual.fitness, fc = archive[c].individual.fitness;
    return fa != fc ? fa < fc : archive[a].cell < archive[c].cell;
  });
  std::vector<double> weight(order.size());
  for (std::size_t r = 0; r < order.size(); ++r) weight[order[r]] = static_cast<double>((r + 1) * (r + 1));
  return running_sums(std::move(weight));
}

Population MapElites::evolve(Population pop, const SearchContext& ctx) const {
  if (!ctx.archive) throw std::invalid_argument("map-elites: expected an archive, got none");
  const std::int64_t gen = pop.generation + 1;
  const GaSettings& s = m_ga.settings();
  Breeder b(s, ctx, pop);
  pop.individuals.clear();
  const std::int64_t n = b.generation_size();
  std::vector<const RobotSpec*> elites;
  for (const Elite& e : pop.archive) elites.push_back(&e.individual.robot);
  // Curiosity (Cully and Demiris 2018): parents in proportion to curiosity - least + 1,
  // fixed for the generation; after the batch each child's parent gains 1 if the child
  // entered the archive and loses 0.5 if not. A parent replaced in its cell by an earlier
  // child of the same batch passes the credit to the cell's new elite.
  std::vector<double> cumulative;  // empty: uniform selection
  if (m_curiosity) {
    double least = 0.0;
    for (const Elite& e : pop.archive) least = std::min(least, e.curiosity);
    for (const Elite& e : pop.archive) cumulative.push_back(e.curiosity - least + 1.0);
    cumulative = running_sums(std::move(cumulative));
  }
  if (m_rank) cumulative = rank_cumulative(pop.archive);
  const std::vector<double>* weights = m_curiosity || m_rank ? &cumulative : nullptr;
  std::vector<std::int64_t> parent_cell;  // of each child (-1: a random robot)
  if (m_emitters == 0) {
    for (std::int64_t i = 0; i < n; ++i) {
      std::size_t parent = 0;
      bool fell_back = false;
      pop.individuals.push_back(fresh(varied_child(b, elites, m_crossover_rate, &fell_back, weights, &parent), gen));
      parent_cell.push_back(fell_back || elites.empty() ? -1 : pop.archive[parent].cell);
    }
  } else {
    // Improvement emitters: child i belongs to emitter i mod K, which breeds from the elite
    // of its cell (the cell's elite may have improved since the emitter moved there); an
    // emitter without a cell restarts from an elite drawn by the selection.
    pop.emitters.resize(static_cast<std::size_t>(m_emitters), -1);
    for (std::int64_t& cell : pop.emitters)
      if (!elites.empty() && elite_index(pop.archive, cell) < 0) cell = pop.archive[draw_index(b.rng(), elites.size(), weights)].cell;
    for (std::int64_t i = 0; i < n; ++i) {
      const std::int64_t cell = pop.emitters[static_cast<std::size_t>(i % m_emitters)];
      const std::int64_t at = elite_index(pop.archive, cell);
      bool fell_back = at < 0;
      RobotSpec child = at < 0 ? b.random_individual()
                               : varied_child_of(b, pop.archive[static_cast<std::size_t>(at)].individual.robot, elites,
                                                 m_crossover_rate, &fell_back);
      pop.individuals.push_back(fresh(std::move(child), gen));
      parent_cell.push_back(fell_back ? -1 : cell);
    }
  }
  pop.generation = gen;
  b.evaluate_pending();
  if (m_curiosity)
    for (std::size_t i = 0; i < parent_cell.size(); ++i) {
      if (parent_cell[i] < 0 || !pop.individuals[i].evaluated) continue;
      const std::int64_t at = elite_index(pop.archive, parent_cell[i]);
      if (at >= 0) pop.archive[static_cast<std::size_t>(at)].curiosity += b.entered_archive(i) ? 1.0 : -0.5;
    }
  if (m_emitters > 0) {
    // Each emitter moves to its fittest child that entered the archive, or restarts.
    for (std::size_t e = 0; e < pop.emitters.size(); ++e) {
      std::int64_t next = -1;
      double best = 0.0;
      for (std::size_t i = e; i < pop.individuals.size(); i += pop.emitters.size()) {
        const Individual& c = pop.individuals[i];
        if (!b.entered_archive(i) || (next >= 0 && !(c.fitness > best))) continue;
        next = b.cell(i);
        best = c.fitness;
      }
      pop.emitters[e] = next;
    }
  }
  b.finish();
  return pop;
}

}  // namespace adam::detail
