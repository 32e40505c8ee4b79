// MAP-Elites over the morphology archive (search_algorithm.hpp, archive.hpp).
#include <algorithm>
#include <stdexcept>

#include "adam/archive.hpp"
#include "detail/breeder.hpp"
#include "detail/search_algorithms.hpp"

namespace adam::detail {
namespace {

/// Tries of the mutation until it changes the robot, per child attempt.
constexpr int kMutationTries = 1000;

/// A valid child of uniformly drawn elites; a random robot when the archive is empty or
/// every attempt failed.
RobotSpec child(Breeder& b, double crossover_rate) {
  Population& pop = b.population();
  if (pop.archive.empty()) return b.random_individual();
  const int size = static_cast<int>(pop.archive.size());
  for (int a = 0; a < b.settings().max_attempts; ++a) {
    RobotSpec r = pop.archive[static_cast<std::size_t>(b.rng().below(size))].individual.robot;
    if (b.rng().bernoulli(crossover_rate)) {
      const RobotSpec& other = pop.archive[static_cast<std::size_t>(b.rng().below(size))].individual.robot;
      r = crossover(r, other, b.rng(), b.operators(), pop.name_counter);
    }
    bool changed = false;
    for (int t = 0; t < kMutationTries && !changed; ++t) {
      RobotSpec m = r;
      if (mutate(m, b.rng(), b.operators(), pop.name_counter)) {
        r = std::move(m);
        changed = true;
      }
    }
    if (changed && b.passes(r)) return r;
  }
  return b.random_individual();
}

}  // namespace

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
  for (std::int64_t i = 0; i < n; ++i) pop.individuals.push_back(fresh(child(b, m_crossover_rate), gen));
  pop.generation = gen;
  b.evaluate_pending();
  b.finish();
  return pop;
}

}  // namespace adam::detail
