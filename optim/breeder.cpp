#include "detail/breeder.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "adam/archive.hpp"
#include "adam/fitness.hpp"

namespace adam::detail {
namespace {

constexpr int kMaxRandomAttempts = 10000;

/// Mutates r until the mutation changes it (at most 1000 tries); false if it never did.
bool mutate_until_changed(Breeder& b, RobotSpec& r) {
  constexpr int kMutationTries = 1000;
  for (int t = 0; t < kMutationTries; ++t) {
    RobotSpec m = r;
    if (mutate(m, b.rng(), b.operators(), b.population().name_counter)) {
      r = std::move(m);
      return true;
    }
  }
  return false;
}

}  // namespace

Breeder::Breeder(const GaSettings& settings, const SearchContext& ctx, Population& pop)
    : m_s(settings), m_ctx(ctx), m_pop(pop) {
  m_rng.set_state(pop.rng_state);
}

bool Breeder::passes(const RobotSpec& r) {
  if (static_cast<int>(r.size()) > m_s.operators.max_modules) {
    ++m_counts.too_large;
    return false;
  }
  if (!m_ctx.problem.buildable(r)) {
    ++m_counts.intersection;
    return false;
  }
  return true;
}

RobotSpec Breeder::random_individual() {
  const OperatorOptions& ops = m_s.operators;
  for (int a = 0; a < kMaxRandomAttempts; ++a) {
    RobotSpec r = ops.mask.structure ? random_robot(m_rng, ops, m_pop.name_counter)
                                     : randomize_parameters(*m_s.seed_robot, m_rng, ops);
    if (passes(r)) return r;
  }
  throw std::runtime_error("evolve: no valid random robot in " + std::to_string(kMaxRandomAttempts) + " attempts");
}

RobotSpec Breeder::changed_mutant(const RobotSpec& base) {
  for (int a = 0; a < kMaxRandomAttempts; ++a) {
    RobotSpec r = base;
    if (!mutate(r, m_rng, m_s.operators, m_pop.name_counter)) continue;
    if (passes(r)) return r;
  }
  throw std::runtime_error("evolve: no valid mutant in " + std::to_string(kMaxRandomAttempts) +
                           " attempts (mutation rate too low?)");
}

std::int64_t Breeder::remaining() const {
  if (m_ctx.max_evaluations <= 0) return std::numeric_limits<std::int64_t>::max();
  return std::max<std::int64_t>(0, m_ctx.max_evaluations - m_pop.evaluations);
}

std::vector<std::size_t> Breeder::evaluate_pending() {
  std::vector<std::size_t> idx, left;
  std::vector<RobotSpec> batch;
  const std::int64_t allowed = remaining();
  for (std::size_t i = 0; i < m_pop.individuals.size(); ++i) {
    if (m_pop.individuals[i].evaluated) continue;
    if (static_cast<std::int64_t>(batch.size()) < allowed) {
      idx.push_back(i);
      batch.push_back(m_pop.individuals[i].robot);
    } else {
      left.push_back(i);
    }
  }
  m_pop.evaluated_last = static_cast<std::int64_t>(batch.size());
  m_entered.assign(m_pop.individuals.size(), false);
  m_cells.assign(m_pop.individuals.size(), -1);
  if (batch.empty()) return left;
  const std::vector<SimResult> results = m_ctx.problem.evaluate(batch);
  if (results.size() != batch.size())
    throw std::runtime_error("evolve: the evaluator returned " + std::to_string(results.size()) + " results for " +
                             std::to_string(batch.size()) + " robots");
  for (std::size_t k = 0; k < idx.size(); ++k) {
    Individual& ind = m_pop.individuals[idx[k]];
    const SimResult& r = results[k];
    ind.evaluated = true;
    ind.valid = r.valid;
    ind.fitness = 0.0;
    if (r.valid) {
      const double f = score(m_ctx.problem.fitness(), r);
      if (std::isfinite(f)) ind.fitness = f;
      else ind.valid = false;
    }
    if (!ind.valid) ++m_counts.simulation;
    ind.distance_m = r.valid ? r.fitness : 0.0;  // the trials' distance statistic
    ind.energy_j = r.energy_j;
    ind.head_end = r.head_end;
    ind.state_hash = r.state_hash;
    const std::int64_t number = m_pop.evaluations + static_cast<std::int64_t>(k) + 1;
    // The robot is placed once for both the archive and the record of its cell.
    if (m_ctx.archive) {
      std::vector<double> features = m_ctx.archive->features(ind.robot);
      m_cells[idx[k]] = m_ctx.archive->cell_of(features);
      m_entered[idx[k]] = m_ctx.archive->insert(m_pop.archive, ind, number, std::move(features));
    }
    if (m_ctx.records) {
      EvaluationRecord rec;
      rec.evaluation = number;
      rec.generation = m_pop.generation;
      rec.valid = ind.valid;
      rec.fitness = ind.fitness;
      rec.distance_m = ind.distance_m;
      rec.modules = static_cast<int>(ind.robot.size());
      if (m_ctx.archive) rec.cell = m_cells[idx[k]];
      m_ctx.records->push_back(rec);
    }
  }
  m_pop.evaluations += static_cast<std::int64_t>(batch.size());
  return left;
}

void Breeder::finish() {
  m_pop.rng_state = m_rng.state();
  m_pop.invalid_last = m_counts;
  m_pop.invalid_total += m_counts;
  if (m_pop.individuals.empty()) return;
  const std::vector<int> order = rank_order(m_pop);
  const Individual& top = m_pop.individuals[static_cast<std::size_t>(order.front())];
  if (top.evaluated && top.valid && (m_pop.best_generation < 0 || top.fitness > m_pop.best.fitness)) {
    m_pop.best = top;
    m_pop.best_generation = m_pop.generation;
  }
}

std::size_t draw_index(Rng& rng, std::size_t size, const std::vector<double>* cumulative) {
  if (!cumulative) return static_cast<std::size_t>(rng.below(static_cast<int>(size)));
  if (cumulative->size() != size)
    throw std::invalid_argument("draw_index: expected one weight per robot of the pool, got " +
                                std::to_string(cumulative->size()) + " for " + std::to_string(size));
  const double u = rng.uniform01() * cumulative->back();
  const auto it = std::upper_bound(cumulative->begin(), cumulative->end(), u);
  return std::min(static_cast<std::size_t>(it - cumulative->begin()), size - 1);
}

namespace {

/// The attempts both child makers share: the first parent from first() (drawn again at each
/// attempt), crossed with second() with probability crossover_rate when `can_cross`, mutated
/// until it differs; the first that passes the gate, else a random robot (*fell_back set).
template <class First, class Second>
RobotSpec child_attempts(Breeder& b, First first, Second second, bool can_cross, double crossover_rate,
                         bool* fell_back) {
  if (fell_back) *fell_back = false;
  for (int a = 0; a < b.settings().max_attempts; ++a) {
    RobotSpec r = first();
    if (can_cross && b.rng().bernoulli(crossover_rate))
      r = crossover(r, second(), b.rng(), b.operators(), b.population().name_counter);
    if (mutate_until_changed(b, r) && b.passes(r)) return r;
  }
  if (fell_back) *fell_back = true;
  return b.random_individual();
}

}  // namespace

RobotSpec varied_child(Breeder& b, const std::vector<const RobotSpec*>& pool, double crossover_rate, bool* fell_back,
                       const std::vector<double>* cumulative, std::size_t* first_parent) {
  if (pool.empty()) {
    if (fell_back) *fell_back = true;
    return b.random_individual();
  }
  std::size_t first = 0;
  const auto pick = [&](std::size_t* at) -> const RobotSpec& {
    const std::size_t k = draw_index(b.rng(), pool.size(), cumulative);
    if (at) *at = k;
    return *pool[k];
  };
  bool fell = false;
  RobotSpec r = child_attempts(
      b, [&]() -> RobotSpec { return pick(&first); }, [&]() -> const RobotSpec& { return pick(nullptr); }, true,
      crossover_rate, &fell);
  if (fell_back) *fell_back = fell;
  if (!fell && first_parent) *first_parent = first;
  return r;
}

RobotSpec varied_child_of(Breeder& b, const RobotSpec& parent, const std::vector<const RobotSpec*>& pool,
                          double crossover_rate, bool* fell_back) {
  return child_attempts(
      b, [&]() -> RobotSpec { return parent; },
      [&]() -> const RobotSpec& { return *pool[draw_index(b.rng(), pool.size(), nullptr)]; }, !pool.empty(),
      crossover_rate, fell_back);
}

Individual fresh(RobotSpec robot, std::int64_t born) {
  Individual ind;
  ind.robot = std::move(robot);
  ind.born = born;
  return ind;
}

}  // namespace adam::detail
