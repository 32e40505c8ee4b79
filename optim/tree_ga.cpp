#include "adam/tree_ga.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "adam/enum_names.hpp"
#include "adam/evaluation.hpp"
#include "adam/script.hpp"
#include "adam/selection.hpp"
#include "adam/validation.hpp"
#include "detail/breeder.hpp"

namespace adam {
namespace {

using detail::Breeder;
using detail::fresh;

/// One child from parents drawn by p_s among the population in `order`.
RobotSpec child(Breeder& b, const std::vector<int>& order) {
  const GaSettings& s = b.settings();
  Population& pop = b.population();
  const int n = static_cast<int>(order.size());
  const int attempts = s.invalid == InvalidPolicy::Retry ? s.max_attempts : 1;
  for (int a = 0; a < attempts; ++a) {
    const auto& mother = pop.individuals[static_cast<std::size_t>(order[static_cast<std::size_t>(draw_parent_rank(n, b.rng()) - 1)])];
    const auto& father = pop.individuals[static_cast<std::size_t>(order[static_cast<std::size_t>(draw_parent_rank(n, b.rng()) - 1)])];
    RobotSpec c = crossover(mother.robot, father.robot, b.rng(), b.operators(), pop.name_counter);
    if (b.passes(c)) return c;
  }
  return b.random_individual();
}

/// Mutates one individual in place (or replaces it per the policy); true when it changed.
bool mutate_individual(Breeder& b, RobotSpec& robot) {
  const GaSettings& s = b.settings();
  const int attempts = s.invalid == InvalidPolicy::Retry ? s.max_attempts : 1;
  for (int a = 0; a < attempts; ++a) {
    RobotSpec r = robot;
    if (!mutate(r, b.rng(), b.operators(), b.population().name_counter)) return false;
    if (b.passes(r)) {
      robot = std::move(r);
      return true;
    }
  }
  if (s.invalid == InvalidPolicy::Retry) return false;  // keep the robot unmutated
  robot = b.random_individual();
  return true;
}

}  // namespace

constexpr EnumName<InvalidPolicy> kInvalidPolicies[] = {{InvalidPolicy::Random, "random"}, {InvalidPolicy::Retry, "retry"}};

const char* to_string(InvalidPolicy p) { return enum_name(p, kInvalidPolicies); }

InvalidPolicy parse_invalid_policy(const std::string& s) {
  return parse_enum_name(s, kInvalidPolicies, "invalid policy");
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
  return initial_population(SearchContext{problem}, seed);
}

Population TreeGA::evolve(Population pop, const RobotProblem& problem) const {
  return evolve(std::move(pop), SearchContext{problem});
}

Population TreeGA::initial_population(const SearchContext& ctx, std::uint64_t seed) const {
  Population pop;
  pop.seed = seed;
  pop.rng_state = Rng(seed).state();
  const int n = m_settings.population_size;
  if (ctx.max_evaluations > 0 && ctx.max_evaluations < n)
    throw std::invalid_argument("evolve: a budget of " + std::to_string(ctx.max_evaluations) +
                                " evaluations is below the population of " + std::to_string(n));
  {
    Breeder b(m_settings, ctx, pop);
    if (m_settings.seed_robot) {
      const RobotSpec& s = *m_settings.seed_robot;
      if (!ctx.problem.buildable(s)) throw std::invalid_argument("evolve: the seed robot (--from) intersects itself");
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

Population TreeGA::evolve(Population pop, const SearchContext& ctx) const {
  if (static_cast<int>(pop.individuals.size()) != m_settings.population_size)
    throw std::invalid_argument("TreeGA::evolve: expected a population of " + std::to_string(m_settings.population_size) +
                                ", got " + std::to_string(pop.individuals.size()));
  const std::int64_t gen = pop.generation + 1;
  {
    Breeder b(m_settings, ctx, pop);
    const std::vector<int> order = rank_order(pop);
    const int n = static_cast<int>(order.size());
    const int elite = order.front();
    // A generation the budget may cut short keeps what it cannot evaluate as it was.
    std::vector<Individual> before;
    if (b.remaining() < n) before = pop.individuals;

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
    for (std::size_t c = 0; c < victims.size(); ++c) {
      children.push_back(child(b, order));
      if (!m_settings.mutate_parents) mutate_individual(b, children.back());
    }
    for (std::size_t c = 0; c < victims.size(); ++c)
      pop.individuals[static_cast<std::size_t>(victims[c])] = fresh(std::move(children[c]), gen);

    // Mutation of everything but the elite (the seed's), or of the children alone (above).
    for (int i = 0; i < n && m_settings.mutate_parents; ++i) {
      if (i == elite) continue;
      Individual& ind = pop.individuals[static_cast<std::size_t>(i)];
      if (mutate_individual(b, ind.robot)) {
        ind.evaluated = false;
        ind.born = gen;
      }
    }
    pop.generation = gen;
    for (std::size_t i : b.evaluate_pending()) pop.individuals[i] = before[i];
    b.finish();
  }
  return pop;
}

}  // namespace adam
