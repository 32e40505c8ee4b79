#include "adam/tree_ga.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "adam/script.hpp"
#include "optim/fake_problem.hpp"
#include "optim/small_ga.hpp"

namespace adam {
namespace {

using test::fake_result;

struct Counting {
  int calls = 0;
  std::size_t robots = 0;
};

RobotProblem fake_problem(Counting* count = nullptr, std::size_t max_gate_modules = 1000) {
  return RobotProblem([max_gate_modules](const RobotSpec& r) { return r.size() <= max_gate_modules; },
                      [count](const std::vector<RobotSpec>& robots) {
                        if (count) ++count->calls, count->robots += robots.size();
                        std::vector<SimResult> out;
                        for (const RobotSpec& r : robots) out.push_back(fake_result(r));
                        return out;
                      },
                      find_fitness("distance"));
}

GaSettings small_settings() { return test::small_ga(12, 3, 15); }

TEST(TreeGA, InitialPopulationIsFullValidAndEvaluated) {
  Counting count;
  const TreeGA ga(small_settings());
  const Population pop = ga.initial_population(fake_problem(&count, 4), 11);
  ASSERT_EQ(pop.individuals.size(), 12u);
  EXPECT_EQ(count.calls, 1);
  EXPECT_EQ(pop.evaluations, 12);
  EXPECT_GT(pop.invalid_total.intersection, 0);  // robots of more than 4 modules were rejected and recreated
  for (const Individual& ind : pop.individuals) {
    EXPECT_TRUE(ind.evaluated);
    EXPECT_LE(ind.robot.size(), 4u);
    EXPECT_LE(ind.robot.tree_depth(), 3);
  }
  EXPECT_EQ(pop.best_generation, 0);
}

TEST(TreeGA, GenerationKeepsTheEliteAndReevaluatesOnlyWhatChanged) {
  Counting count;
  const TreeGA ga(small_settings());
  const RobotProblem problem = fake_problem(&count);
  Population pop = ga.initial_population(problem, 12);
  for (int g = 1; g <= 10; ++g) {
    const Individual elite = pop.individuals[static_cast<std::size_t>(rank_order(pop).front())];
    const std::size_t robots_before = count.robots;
    pop = ga.evolve(std::move(pop), problem);
    EXPECT_EQ(pop.generation, g);
    int changed = 0;
    for (const Individual& ind : pop.individuals) {
      EXPECT_TRUE(ind.evaluated);
      EXPECT_LE(static_cast<int>(ind.robot.size()), 15);
      changed += ind.born == g;
    }
    EXPECT_EQ(static_cast<std::size_t>(changed), count.robots - robots_before);
    EXPECT_EQ(pop.evaluated_last, changed);
    EXPECT_GE(changed, 3);  // at least the k children
    bool elite_kept = false;
    for (const Individual& ind : pop.individuals) elite_kept |= ind == elite;
    EXPECT_TRUE(elite_kept) << "generation " << g;
    EXPECT_GE(pop.best.fitness, elite.fitness);
  }
}

TEST(TreeGA, SameSeedSameRunOtherSeedOtherRun) {
  const TreeGA ga(small_settings());
  const RobotProblem problem = fake_problem();
  auto run = [&](std::uint64_t seed) {
    Population p = ga.initial_population(problem, seed);
    for (int g = 0; g < 6; ++g) p = ga.evolve(std::move(p), problem);
    return p;
  };
  EXPECT_EQ(run(5), run(5));
  EXPECT_FALSE(run(5) == run(6));
}

TEST(TreeGA, InvalidRobotsAreCountedAndNeverEnterThePopulation) {
  for (InvalidPolicy policy : {InvalidPolicy::Random, InvalidPolicy::Retry}) {
    GaSettings s = small_settings();
    s.invalid = policy;
    s.operators.mutation_rate = 0.2;
    const TreeGA ga(s);
    const RobotProblem problem = fake_problem(nullptr, 5);
    Population pop = ga.initial_population(problem, 13);
    std::int64_t during = 0;
    for (int g = 0; g < 8; ++g) {
      pop = ga.evolve(std::move(pop), problem);
      during += pop.invalid_last.intersection;
      for (const Individual& ind : pop.individuals) EXPECT_LE(ind.robot.size(), 5u) << to_string(policy);
    }
    EXPECT_GT(during, 0) << to_string(policy);
    EXPECT_EQ(pop.invalid_total.intersection - during, ga.initial_population(problem, 13).invalid_total.intersection);
  }
}

const char* kQuadruped = R"(STRUCTURE Hbody P2(Hl1) P4(Hl2) Hb2 P2(Hl3) P4(Hl4)
PARAMETERS
  Hl1.powered(true, 60, 60, 100, 40, 1, 0)
  Hl2.powered(true, 60, 60, 100, 40, 1, 0)
  Hl3.powered(true, 60, 60, 100, 40, 1, 0)
  Hl4.powered(true, 60, 60, 100, 40, 1, 0))";

TEST(TreeGA, FromSeedsThePopulationWithTheRobotAndItsMutants) {
  GaSettings s = small_settings();
  s.seed_robot = parse_robot(kQuadruped);
  const TreeGA ga(s);
  const Population pop = ga.initial_population(fake_problem(), 14);
  EXPECT_EQ(pop.individuals[0].robot, *s.seed_robot);
  for (std::size_t i = 1; i < pop.individuals.size(); ++i) EXPECT_NE(pop.individuals[i].robot, *s.seed_robot);
}

TEST(TreeGA, EvolveFreezesTheStructureAndOtherParameters) {
  GaSettings s = small_settings();
  s.seed_robot = parse_robot(kQuadruped);
  s.operators.mask = GeneMask::parameters_only("phase");
  s.operators.mutation_rate = 0.3;
  const TreeGA ga(s);
  const RobotProblem problem = fake_problem();
  Population pop = ga.initial_population(problem, 15);
  for (int g = 0; g < 5; ++g) pop = ga.evolve(std::move(pop), problem);
  std::set<double> phases;
  for (const Individual& ind : pop.individuals) {
    ASSERT_TRUE(same_structure(ind.robot, *s.seed_robot));
    for (std::size_t i = 0; i < ind.robot.size(); ++i) {
      EXPECT_EQ(ind.robot[i].name, (*s.seed_robot)[i].name);
      HingeParams p = ind.robot[i].params;
      phases.insert(p.phase_deg);
      p.phase_deg = (*s.seed_robot)[i].params.phase_deg;
      EXPECT_EQ(p, (*s.seed_robot)[i].params);
    }
  }
  EXPECT_GT(phases.size(), 3u);  // the phases did evolve
  s.seed_robot.reset();
  EXPECT_THROW(TreeGA{s}, std::invalid_argument);  // --evolve needs --from
}

TEST(TreeGA, WorkerCountDoesNotChangeARealRun) {
  SimulationOptions sim = default_simulation_options();
  sim.time_s = 1.0;
  GaSettings s = small_settings();
  s.population_size = 6;
  s.replace = 2;
  const TreeGA ga(s);
  auto run = [&](int workers) {
    const RobotProblem problem = RobotProblem::simulated(sim, workers, find_fitness("distance"));
    Population p = ga.initial_population(problem, 16);
    for (int g = 0; g < 3; ++g) p = ga.evolve(std::move(p), problem);
    return p;
  };
  const Population one = run(1);
  const Population two = run(2);
  EXPECT_EQ(one, two);
  EXPECT_GT(one.best.fitness, 0.0);
}

}  // namespace
}  // namespace adam
