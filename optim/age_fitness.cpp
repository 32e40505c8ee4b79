// Age-fitness Pareto optimisation (Schmidt and Lipson 2011; search_algorithm.hpp).
//
// A robot's age is the number of generations since its lineage began with a random robot.
// Each generation: population_size - 1 children of uniformly drawn parents (crossed with a
// second parent with probability crossover_rate, then mutated until they differ; a child
// inherits the older lineage of its parents) and one new random robot of age 0; then the
// population_size survivors of parents and children are chosen by Pareto fronts on (higher
// fitness, lower age), front by front, the last front cut by fitness. A young body is never
// dominated by old ones merely for being slow yet: it competes with its age group, which is
// how age-fitness Pareto keeps new morphologies alive long enough for their control to improve.
#include <algorithm>
#include <limits>
#include <numeric>
#include <utility>

#include "detail/breeder.hpp"
#include "detail/search_algorithms.hpp"

namespace adam::detail {
namespace {

struct Scored {
  double fitness;    // -inf when invalid
  std::int64_t age;
};

bool dominates(const Scored& a, const Scored& b) {
  return a.fitness >= b.fitness && a.age <= b.age && (a.fitness > b.fitness || a.age < b.age);
}

/// Indices of the `keep` survivors: whole Pareto fronts in order, the last front by fitness
/// (then index). O(n^2) per front: populations are small.
std::vector<std::size_t> survivors(const std::vector<Scored>& s, std::size_t keep) {
  std::vector<std::size_t> left(s.size()), out;
  std::iota(left.begin(), left.end(), std::size_t{0});
  while (out.size() < keep && !left.empty()) {
    std::vector<std::size_t> front, rest;
    for (std::size_t i : left) {
      const bool dominated = std::any_of(left.begin(), left.end(), [&](std::size_t j) { return dominates(s[j], s[i]); });
      (dominated ? rest : front).push_back(i);
    }
    if (out.size() + front.size() > keep)
      std::stable_sort(front.begin(), front.end(), [&](std::size_t a, std::size_t b) { return s[a].fitness > s[b].fitness; });
    for (std::size_t i : front)
      if (out.size() < keep) out.push_back(i);
    left = std::move(rest);
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

Population AgeFitnessPareto::initial_population(const SearchContext& ctx, std::uint64_t seed) const {
  return m_ga.initial_population(ctx, seed);  // every lineage starts at generation 0
}

Population AgeFitnessPareto::evolve(Population pop, const SearchContext& ctx) const {
  const std::int64_t gen = pop.generation + 1;
  const GaSettings& s = m_ga.settings();
  Breeder b(s, ctx, pop);
  std::vector<Individual> parents = std::exchange(pop.individuals, {});
  const std::int64_t n = b.generation_size();
  std::vector<const RobotSpec*> pool;
  for (const Individual& p : parents) pool.push_back(&p.robot);
  // A child's lineage is the older of its parents' (a mutant's is its parent's); a child
  // that falls back to a random robot starts a lineage of its own.
  const int np = static_cast<int>(pool.size());
  for (std::int64_t i = 0; i + 1 < n; ++i) {
    const std::size_t m = static_cast<std::size_t>(b.rng().below(np));
    RobotSpec c = *pool[m];
    std::int64_t lineage = parents[m].lineage;
    if (b.rng().bernoulli(m_crossover_rate)) {
      const std::size_t f = static_cast<std::size_t>(b.rng().below(np));
      c = crossover(c, *pool[f], b.rng(), b.operators(), pop.name_counter);
      lineage = std::min(lineage, parents[f].lineage);
    }
    bool fell_back = false;
    Individual ind = fresh(varied_child(b, {&c}, 0.0, &fell_back), gen);
    ind.lineage = fell_back ? gen : lineage;
    pop.individuals.push_back(std::move(ind));
  }
  if (n > 0) {
    Individual young = fresh(b.random_individual(), gen);
    young.lineage = gen;
    pop.individuals.push_back(std::move(young));
  }
  pop.generation = gen;
  b.evaluate_pending();
  std::vector<Individual> all = std::move(parents);
  all.insert(all.end(), std::make_move_iterator(pop.individuals.begin()), std::make_move_iterator(pop.individuals.end()));
  std::vector<Scored> sc;
  for (const Individual& ind : all)
    sc.push_back({ind.evaluated && ind.valid ? ind.fitness : -std::numeric_limits<double>::infinity(), gen - ind.lineage});
  pop.individuals.clear();
  for (std::size_t i : survivors(sc, static_cast<std::size_t>(s.population_size))) pop.individuals.push_back(std::move(all[i]));
  b.finish();
  return pop;
}

}  // namespace adam::detail
