// Memetic evolution (optim/memetic.hpp): NLopt refinement of the best robots inside the GA.
#include "adam/memetic.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <thread>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "adam/evaluation.hpp"
#include "adam/evolution_run.hpp"
#include "adam/fitness.hpp"
#include "adam/script.hpp"
#include "optim/run_files.hpp"
#include "adam/selection.hpp"

namespace adam {
namespace {

namespace fs = std::filesystem;

RobotSpec quadruped() {
  std::ifstream in(std::string(ADAM_DATA_DIR) + "/quadruped.adam");
  std::ostringstream s;
  s << in.rdbuf();
  return expand(parse_script(s.str(), "quadruped.adam"));
}

/// The quadruped with frozen structure, only phases evolving, refined every 2 generations.
RunSettings memetic_run(int generations) {
  RunSettings s;
  s.ga.population_size = 6;
  s.ga.replace = 2;
  s.ga.seed_robot = quadruped();
  s.ga.operators.mask = GeneMask::parameters_only("phase");
  s.simulation.time_s = 3.0;
  s.simulation.trials = 2;  // the machinery with trials, at half the default cost
  s.generations = generations;
  s.seed = 5;
  s.threads = 2;
  s.refine.algorithm = "GN_DIRECT_L";
  s.refine.evals = 12;
  s.refine.every = 2;
  s.refine.top = 2;
  return s;
}

TEST(Memetic, SettingsAreChecked) {
  MemeticSettings m;
  EXPECT_EQ(m.check(), "");  // disabled
  m.algorithm = "LN_BOBYQA";
  EXPECT_EQ(m.check(), "");
  m.algorithm = "NOPE";
  EXPECT_NE(m.check().find("NOPE"), std::string::npos);
  m.algorithm = "LN_SBPLX";
  m.every = 0;
  EXPECT_NE(m.check().find("refine-every"), std::string::npos);
  m.every = 1;
  m.params = "phase,wobble";
  EXPECT_NE(m.check().find("wobble"), std::string::npos);
  RunSettings s = memetic_run(2);
  s.refine.evals = 0;
  EXPECT_THROW(run_evolution(s, RunControl{}), std::invalid_argument);
}

TEST(Memetic, RefinedRobotsAreWrittenBackWithTheirTrueFitness) {
  // Three quadrupeds near the equal-phase start (push-ups): refinement must find better
  // phases, and what is written back must be what a fresh simulation of that robot scores.
  Population pop;
  pop.seed = 11;
  pop.generation = 4;
  const SimulationOptions sim = [] {
    SimulationOptions o = default_simulation_options();
    o.time_s = 3.0;
    o.trials = 2;
    return o;
  }();
  const FitnessFunction& f = find_fitness("distance");
  std::vector<RobotSpec> robots;
  for (int i = 0; i < 3; ++i) {
    RobotSpec r = quadruped();
    for (std::size_t m = r.size(); m-- > 0;)
      if (r[m].params.powered) {
        r.params(m).phase_deg += 5.0 * i;  // three different, equally poor robots
        break;
      }
    robots.push_back(r);
  }
  const std::vector<SimResult> start = evaluate_many(robots, sim, 2);
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(start[i].valid);
    Individual ind;
    ind.robot = robots[i];
    ind.evaluated = ind.valid = true;
    ind.fitness = score(f, start[i]);
    pop.individuals.push_back(ind);
  }
  const int third = rank_order(pop).back();
  pop.best = pop.individuals[static_cast<std::size_t>(rank_order(pop).front())];
  pop.best_generation = 0;
  MemeticSettings m;
  m.algorithm = "GN_DIRECT_L";
  m.evals = 30;
  m.top = 2;
  const MemeticStep step = refine_population(pop, m, sim, f, 2);
  ASSERT_FALSE(step.interrupted);
  ASSERT_EQ(step.rows.size(), 2u);
  for (const MemeticRow& row : step.rows) {
    EXPECT_EQ(row.generation, 4);
    EXPECT_EQ(row.evaluations, 30);
    EXPECT_TRUE(row.improved) << row.status;
    EXPECT_GT(row.after, row.before);
  }
  EXPECT_EQ(pop.evaluations, 60);
  EXPECT_EQ(pop.best_generation, 4);
  for (int i = 0; i < 3; ++i) {
    const Individual& ind = pop.individuals[static_cast<std::size_t>(i)];
    if (i == third) {  // rank 3 is left as it was
      EXPECT_EQ(ind.robot, robots[static_cast<std::size_t>(i)]);
      continue;
    }
    EXPECT_NE(ind.robot, robots[static_cast<std::size_t>(i)]);
    EXPECT_EQ(ind.born, 4);
    const SimResult again = evaluate_many({ind.robot}, sim, 1).front();
    EXPECT_EQ(score(f, again), ind.fitness);
    EXPECT_EQ(again.state_hash, ind.state_hash);
    EXPECT_EQ(again.energy_j, ind.energy_j);
  }
  EXPECT_EQ(pop.best.fitness, pop.individuals[static_cast<std::size_t>(rank_order(pop).front())].fitness);

  // Again: the two refined robots are passed over; the third is the one refined now.
  const MemeticStep again = refine_population(pop, m, sim, f, 2);
  ASSERT_EQ(again.rows.size(), 1u);
  EXPECT_EQ(again.rows[0].rank, 3);
  EXPECT_EQ(pop.evaluations, 90);
  // And a third time there is nothing left to refine.
  EXPECT_TRUE(refine_population(pop, m, sim, f, 2).rows.empty());
  // The record of refined robots survives a checkpoint.
  EXPECT_EQ(population_from_json(population_to_json(pop)).refined, pop.refined);
}

TEST(Memetic, RobotsWithNothingToTuneAreSkipped) {
  Population pop;
  Individual ind;
  ind.robot = parse_robot("STRUCTURE Ha Hb PARAMETERS Hb.powered(true, 60, 60, 100, 30, 1, 0)");
  ind.evaluated = ind.valid = true;
  ind.fitness = 0.5;
  pop.individuals.push_back(ind);
  MemeticSettings m;
  m.algorithm = "LN_BOBYQA";
  m.evals = 5;
  const MemeticStep step = refine_population(pop, m, default_simulation_options(), find_fitness("distance"), 1);
  ASSERT_EQ(step.rows.size(), 1u);
  EXPECT_FALSE(step.rows[0].improved);
  EXPECT_EQ(step.rows[0].evaluations, 0);
  EXPECT_EQ(step.rows[0].status.rfind("skipped: ", 0), 0u) << step.rows[0].status;
  EXPECT_EQ(pop.evaluations, 0);
  EXPECT_EQ(pop.individuals[0], ind);
}

TEST(Memetic, RunIsReproducibleAndResumesBitIdentically) {
  const fs::path whole = test::fresh_dir("memetic_whole"), split = test::fresh_dir("memetic_split");
  RunControl c;
  c.out_dir = whole.string();
  const RunResult a = run_evolution(memetic_run(4), c);
  ASSERT_FALSE(a.interrupted);
  // refine.csv: after generations 2 and 4; every refinement counted as evaluations.
  const std::string rows = test::read_text(whole / "refine.csv");
  EXPECT_EQ(rows.rfind(std::string(memetic_csv_header()) + "\n2,1,", 0), 0u) << rows;
  EXPECT_NE(rows.find("\n4,"), std::string::npos) << rows;
  const auto refinements = std::count(rows.begin(), rows.end(), '\n') - 1;
  EXPECT_GE(a.population.evaluations, 6 + 4 * 2 + 12 * refinements);

  c.out_dir = split.string();
  RunSettings first = memetic_run(3);
  run_evolution(first, c);
  const RunResult b = resume_evolution(split.string(), 4, 1, c);  // one worker instead of two
  EXPECT_EQ(b.population, a.population);
  EXPECT_EQ(test::read_text(split / "refine.csv"), rows);
  EXPECT_EQ(test::read_text(split / "best.adam"), test::read_text(whole / "best.adam"));
  const RunSettings back = settings_from_json(test::read_text(split / "settings.json"));
  EXPECT_EQ(back.refine.algorithm, "GN_DIRECT_L");
  EXPECT_EQ(back.refine.top, 2);
}

TEST(Memetic, AStopDuringRefinementDiscardsTheGenerationInProgress) {
  const fs::path dir = test::fresh_dir("memetic_stop");
  std::atomic<bool> stop{false};
  RunControl c;
  c.out_dir = dir.string();
  c.stop = &stop;
  RunSettings s = memetic_run(4);
  s.refine.evals = 10000;  // the stop must come during the refinement after generation 2
  s.refine.top = 1;
  s.refine.algorithm = "GN_CRS2_LM";
  // After generation 1 is recorded, a timer sets the flag 0.3 s later: by then generation 2
  // is bred and its refinement (minutes of budget) is running; it stops at its next
  // evaluation and nothing of generation 2 is recorded.
  std::thread timer;
  c.on_generation = [&](const ProgressReport& p) {
    if (p.stats.generation == 1)
      timer = std::thread([&] {
        std::this_thread::sleep_for(std::chrono::milliseconds(300));
        stop = true;
      });
  };
  const RunResult r = run_evolution(s, c);
  timer.join();
  EXPECT_TRUE(r.interrupted);
  EXPECT_EQ(r.population.generation, 1);
  EXPECT_EQ(test::read_text(dir / "refine.csv"), std::string(memetic_csv_header()) + "\n");
  EXPECT_LT(r.wall_s, 60.0);  // it did stop (the budget alone would take many minutes)
  // The checkpoint holds generation 1, which a resume continues from (here: up to 1).
  const RunResult resumed = resume_evolution(dir.string(), 1, std::nullopt, RunControl{});
  EXPECT_EQ(resumed.population, r.population);
}

}  // namespace
}  // namespace adam
