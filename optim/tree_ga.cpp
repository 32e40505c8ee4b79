#include "adam/tree_ga.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "adam/evaluation.hpp"
#include "adam/script.hpp"
#include "adam/selection.hpp"
#include "adam/validation.hpp"

namespace adam {
namespace {

constexpr int kMaxRandomAttempts = 10000;

enum class Cause { None, Intersection, TooLarge };

/// The work of one generation (or of the initialisation) on one population.
class Breeder {
 public:
  Breeder(const GaSettings& s, const RobotProblem& problem, Population& pop)
      : m_s(s), m_ops(s.operators), m_problem(problem), m_pop(pop) {
    m_rng.set_state(pop.rng_state);
  }

  Rng& rng() { return m_rng; }
  InvalidCounts& counts() { return m_counts; }

  /// Checks a new robot, counting an invalid one.
  bool passes(const RobotSpec& r) {
    Cause c = Cause::None;
    if (static_cast<int>(r.size()) > m_ops.max_modules) c = Cause::TooLarge;
    else if (!m_problem.buildable(r)) c = Cause::Intersection;
    if (c == Cause::Intersection) ++m_counts.intersection;
    if (c == Cause::TooLarge) ++m_counts.too_large;
    return c == Cause::None;
  }

  /// A new valid random individual: a random robot, or with a frozen structure the seed
  /// robot with random evolved parameters.
  RobotSpec random_individual() {
    for (int a = 0; a < kMaxRandomAttempts; ++a) {
      RobotSpec r = m_ops.mask.structure ? random_robot(m_rng, m_ops, m_pop.name_counter)
                                         : randomize_parameters(*m_s.seed_robot, m_rng, m_ops);
      if (passes(r)) return r;
    }
    throw std::runtime_error("evolve: no valid random robot in " + std::to_string(kMaxRandomAttempts) + " attempts");
  }

  /// A mutant of `base` that differs from it and is valid (the --from initialisation).
  RobotSpec changed_mutant(const RobotSpec& base) {
    for (int a = 0; a < kMaxRandomAttempts; ++a) {
      RobotSpec r = base;
      if (!mutate(r, m_rng, m_ops, m_pop.name_counter)) continue;
      if (passes(r)) return r;
    }
    throw std::runtime_error("evolve: no valid mutant of the seed robot in " + std::to_string(kMaxRandomAttempts) +
                             " attempts (mutation rate too low?)");
  }

  /// One child from parents drawn by p_s among the population in `order`.
  RobotSpec child(const std::vector<int>& order) {
    const int n = static_cast<int>(order.size());
    const int attempts = m_s.invalid == InvalidPolicy::Retry ? m_s.max_attempts : 1;
    for (int a = 0; a < attempts; ++a) {
      const auto& mother = m_pop.individuals[static_cast<std::size_t>(order[static_cast<std::size_t>(draw_parent_rank(n, m_rng) - 1)])];
      const auto& father = m_pop.individuals[static_cast<std::size_t>(order[static_cast<std::size_t>(draw_parent_rank(n, m_rng) - 1)])];
      RobotSpec c = crossover(mother.robot, father.robot, m_rng, m_ops, m_pop.name_counter);
      if (passes(c)) return c;
    }
    return random_individual();
  }

  /// Mutates one individual in place (or replaces it per the policy); true when it changed.
  bool mutate_individual(RobotSpec& robot) {
    const int attempts = m_s.invalid == InvalidPolicy::Retry ? m_s.max_attempts : 1;
    for (int a = 0; a < attempts; ++a) {
      RobotSpec r = robot;
      if (!mutate(r, m_rng, m_ops, m_pop.name_counter)) return false;
      if (passes(r)) {
        robot = std::move(r);
        return true;
      }
    }
    if (m_s.invalid == InvalidPolicy::Retry) return false;  // keep the robot unmutated
    robot = random_individual();
    return true;
  }

  /// Simulates every individual that is not evaluated, in one batch.
  void evaluate_pending() {
    std::vector<std::size_t> idx;
    std::vector<RobotSpec> batch;
    for (std::size_t i = 0; i < m_pop.individuals.size(); ++i)
      if (!m_pop.individuals[i].evaluated) {
        idx.push_back(i);
        batch.push_back(m_pop.individuals[i].robot);
      }
    m_pop.evaluated_last = static_cast<std::int64_t>(batch.size());
    if (batch.empty()) return;
    const std::vector<SimResult> results = m_problem.evaluate(batch);
    if (results.size() != batch.size())
      throw std::runtime_error("evolve: the evaluator returned " + std::to_string(results.size()) +
                               " results for " + std::to_string(batch.size()) + " robots");
    for (std::size_t k = 0; k < idx.size(); ++k) {
      Individual& ind = m_pop.individuals[idx[k]];
      const SimResult& r = results[k];
      ind.evaluated = true;
      ind.valid = r.valid;
      ind.fitness = 0.0;
      if (r.valid) {
        const double f = score(m_problem.fitness(), r);
        if (std::isfinite(f)) ind.fitness = f;
        else ind.valid = false;
      }
      if (!ind.valid) ++m_counts.simulation;
      ind.distance_m = r.valid ? r.fitness : 0.0;  // the trials' distance statistic
      ind.energy_j = r.energy_j;
      ind.head_end = r.head_end;
      ind.state_hash = r.state_hash;
    }
    m_pop.evaluations += static_cast<std::int64_t>(batch.size());
  }

  /// Bookkeeping at the end of a generation: the engine's state, counts, the best so far.
  void finish() {
    m_pop.rng_state = m_rng.state();
    m_pop.invalid_last = m_counts;
    m_pop.invalid_total += m_counts;
    const std::vector<int> order = rank_order(m_pop);
    const Individual& top = m_pop.individuals[static_cast<std::size_t>(order.front())];
    if (top.evaluated && top.valid && (m_pop.best_generation < 0 || top.fitness > m_pop.best.fitness)) {
      m_pop.best = top;
      m_pop.best_generation = m_pop.generation;
    }
  }

 private:
  const GaSettings& m_s;
  const OperatorOptions& m_ops;
  const RobotProblem& m_problem;
  Population& m_pop;
  Rng m_rng;
  InvalidCounts m_counts;
};

Individual fresh(RobotSpec robot, std::int64_t born) {
  Individual ind;
  ind.robot = std::move(robot);
  ind.born = born;
  return ind;
}

}  // namespace

const char* to_string(InvalidPolicy p) { return p == InvalidPolicy::Random ? "random" : "retry"; }

InvalidPolicy parse_invalid_policy(const std::string& s) {
  if (s == "random") return InvalidPolicy::Random;
  if (s == "retry") return InvalidPolicy::Retry;
  throw std::invalid_argument("--invalid: expected random or retry, got '" + s + "'");
}

RobotProblem::RobotProblem(GeometryGate gate, BatchEvaluator evaluator, const FitnessFunction& fitness)
    : m_gate(std::move(gate)), m_evaluator(std::move(evaluator)), m_fitness(&fitness) {
  if (!m_gate || !m_evaluator) throw std::invalid_argument("RobotProblem: expected a gate and an evaluator, got an empty function");
}

RobotProblem RobotProblem::simulated(const SimulationOptions& options, int workers, const FitnessFunction& fitness) {
  PlacementOptions placement;
  placement.cube_size_m = options.cube_size_m;
  ValidationOptions validation;
  validation.stop_at_first = true;
  return RobotProblem([placement, validation](const RobotSpec& r) { return validate(r, placement, validation).valid; },
                      [options, workers](const std::vector<RobotSpec>& robots) {
                        return evaluate_many(robots, options, workers);
                      },
                      fitness);
}

int GaSettings::children_per_generation() const {
  if (replace > 0) return replace;
  return std::max(1, population_size / 10);
}

std::string GaSettings::check() const {
  auto bad = [](const std::string& field, const std::string& expected, const std::string& got) {
    return field + ": expected " + expected + ", got " + got;
  };
  if (population_size < 2) return bad("population_size", ">= 2", std::to_string(population_size));
  if (replace < 0 || replace > population_size - 1)
    return bad("replace", "0 (default) .. population_size - 1 = " + std::to_string(population_size - 1),
               std::to_string(replace));
  if (max_attempts < 1) return bad("max_attempts", ">= 1", std::to_string(max_attempts));
  if (!(operators.mutation_rate >= 0.0 && operators.mutation_rate <= 1.0))
    return bad("mutation_rate", "a value in [0, 1]", std::to_string(operators.mutation_rate));
  if (operators.max_modules < 1) return bad("max_modules", ">= 1", std::to_string(operators.max_modules));
  for (const GeneRangeInfo& g : gene_range_table()) {
    const Interval& r = operators.ranges.*(g.field);
    const std::string got = "[" + format_number(r.lo) + ", " + format_number(r.hi) + "]";
    if (!(std::isfinite(r.lo) && std::isfinite(r.hi) && r.lo <= r.hi))
      return bad(std::string("range ") + g.name, "finite bounds with lo <= hi", got);
    if (r.lo < g.script_lo || r.hi > g.script_hi)
      return bad(std::string("range ") + g.name,
                 "bounds inside the script's range [" + format_number(g.script_lo) + ", " + format_number(g.script_hi) + "]",
                 got);
  }
  if (!operators.mask.structure && !seed_robot)
    return bad("seed_robot", "a robot (--from) when only parameters evolve (--evolve)", "none");
  if (seed_robot && seed_robot->empty()) return bad("seed_robot", "a robot with modules", "an empty robot");
  if (seed_robot && static_cast<int>(seed_robot->size()) > operators.max_modules)
    return bad("max_modules", ">= the seed robot's " + std::to_string(seed_robot->size()) + " modules",
               std::to_string(operators.max_modules));
  return {};
}

TreeGA::TreeGA(GaSettings settings) : m_settings(std::move(settings)) {
  if (const std::string e = m_settings.check(); !e.empty()) throw std::invalid_argument("TreeGA: " + e);
}

Population TreeGA::initial_population(const RobotProblem& problem, std::uint64_t seed) const {
  Population pop;
  pop.seed = seed;
  pop.rng_state = Rng(seed).state();
  {
    Breeder b(m_settings, problem, pop);
    const int n = m_settings.population_size;
    if (m_settings.seed_robot) {
      const RobotSpec& s = *m_settings.seed_robot;
      if (!problem.buildable(s)) throw std::invalid_argument("evolve: the seed robot (--from) intersects itself");
      pop.individuals.push_back(fresh(s, 0));
      for (int i = 1; i < n; ++i) pop.individuals.push_back(fresh(b.changed_mutant(s), 0));
    } else {
      for (int i = 0; i < n; ++i) pop.individuals.push_back(fresh(b.random_individual(), 0));
    }
    b.evaluate_pending();
    b.finish();
  }
  return pop;
}

Population TreeGA::evolve(Population pop, const RobotProblem& problem) const {
  if (static_cast<int>(pop.individuals.size()) != m_settings.population_size)
    throw std::invalid_argument("TreeGA::evolve: expected a population of " + std::to_string(m_settings.population_size) +
                                ", got " + std::to_string(pop.individuals.size()));
  const std::int64_t gen = pop.generation + 1;
  {
    Breeder b(m_settings, problem, pop);
    const std::vector<int> order = rank_order(pop);
    const int n = static_cast<int>(order.size());
    const int elite = order.front();

    // Victims: k distinct individuals by the deletion roulette, never the elite.
    const int k = m_settings.children_per_generation();
    std::vector<char> chosen(static_cast<std::size_t>(n), 0);
    std::vector<int> victims;
    while (static_cast<int>(victims.size()) < k) {
      const int v = order[static_cast<std::size_t>(draw_deletion_rank(n, b.rng()) - 1)];
      if (v == elite || chosen[static_cast<std::size_t>(v)]) continue;
      chosen[static_cast<std::size_t>(v)] = 1;
      victims.push_back(v);
    }
    // Children from the population as it was ranked.
    std::vector<RobotSpec> children;
    children.reserve(victims.size());
    for (std::size_t c = 0; c < victims.size(); ++c) children.push_back(b.child(order));
    for (std::size_t c = 0; c < victims.size(); ++c)
      pop.individuals[static_cast<std::size_t>(victims[c])] = fresh(std::move(children[c]), gen);

    // Mutation of everything but the elite.
    for (int i = 0; i < n; ++i) {
      if (i == elite) continue;
      Individual& ind = pop.individuals[static_cast<std::size_t>(i)];
      if (b.mutate_individual(ind.robot)) {
        ind.evaluated = false;
        ind.born = gen;
      }
    }
    pop.generation = gen;
    b.evaluate_pending();
    b.finish();
  }
  return pop;
}

}  // namespace adam
