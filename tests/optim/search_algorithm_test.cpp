// The search algorithms of `adam evolve` (search_algorithm.hpp) and their archive
// (archive.hpp): budgets, determinism, resume, and the archive's cells.
#include "adam/search_algorithm.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "adam/archive.hpp"
#include "adam/evolution_run.hpp"
#include "adam/morphology.hpp"
#include "adam/script.hpp"
#include "adam/tree_ga.hpp"
#include "detail/search_algorithms.hpp"
#include "optim/fake_problem.hpp"
#include "optim/run_files.hpp"
#include "optim/small_ga.hpp"

namespace adam {
namespace {

namespace fs = std::filesystem;

RobotProblem fake_problem(std::int64_t* simulated = nullptr) {
  return RobotProblem([](const RobotSpec&) { return true; },
                      [simulated](const std::vector<RobotSpec>& robots) {
                        if (simulated) *simulated += static_cast<std::int64_t>(robots.size());
                        return test::fake_batch(robots);
                      },
                      find_fitness("distance"));
}

GaSettings small_ga() { return test::small_ga(10, 3, 20); }

SearchSettings named(const std::string& name) {
  SearchSettings s;
  s.algorithm = name;
  return s;
}

/// map-elites with parent selection `selection` and `emitters` emitters.
SearchSettings map_elites(const std::string& selection, int emitters = 0) {
  SearchSettings s = named("map-elites");
  s.selection = selection;
  s.emitters = emitters;
  return s;
}

/// Every algorithm, and map-elites once more with each other selection and with emitters.
std::vector<SearchSettings> every_search() {
  std::vector<SearchSettings> all;
  for (const std::string& name : search_algorithm_names()) all.push_back(named(name));
  for (const SearchSettings& s : {map_elites("curiosity"), map_elites("uniform", 3), map_elites("rank")})
    all.push_back(s);
  return all;
}

std::string label(const SearchSettings& s) {
  return s.algorithm + (s.selection == "uniform" ? "" : "-" + s.selection) +
         (s.emitters ? "-emitters" + std::to_string(s.emitters) : "");
}


/// One algorithm on the fake problem with the default archive and no budget.
struct FakeSearch {
  explicit FakeSearch(const std::string& name) : FakeSearch(named(name)) {}
  explicit FakeSearch(const SearchSettings& s) { algorithm = make_search_algorithm(s, small_ga()); }
  RobotProblem problem = fake_problem();
  MorphologyArchive archive{ArchiveSettings{}, 1.0};
  SearchContext ctx{problem, &archive, 0};
  std::unique_ptr<SearchAlgorithm> algorithm;
};

Individual scored(const std::string& script, double fitness) {
  Individual ind;
  ind.robot = parse_robot(script);
  ind.evaluated = ind.valid = true;
  ind.fitness = fitness;
  return ind;
}

TEST(Archive, GridCellsAreMixedRadixAndClampedAtTheEnds) {
  ArchiveSettings a;  // modules (20 unit bins from 1) x limbs (10 unit bins from 0)
  const MorphologyArchive arch(a, 1.0);
  EXPECT_EQ(arch.total_cells(), 200);
  EXPECT_EQ(arch.cell_of({1, 0}), 0);
  EXPECT_EQ(arch.cell_of({2, 0}), 10);
  EXPECT_EQ(arch.cell_of({2, 1}), 11);
  EXPECT_EQ(arch.cell_of({20, 9}), 199);
  EXPECT_EQ(arch.cell_of({75, 30}), 199);  // beyond the range: the last bins
  EXPECT_EQ(arch.cell_of({8, 3}), 73);
  a.features = {"modules", "powered"};
  a.bins = {4, 2};  // modules [1, 21) in bins of 5; powered share in halves
  const MorphologyArchive b(a, 1.0);
  EXPECT_EQ(b.total_cells(), 8);
  EXPECT_EQ(b.cell_of({5, 0.49}), 0);
  EXPECT_EQ(b.cell_of({6, 0.5}), 3);
  EXPECT_EQ(b.cell_of({21, 1.0}), 7);
}

TEST(Archive, ACellKeepsTheBetterRobotAndTheFirstOfATie) {
  const MorphologyArchive arch(ArchiveSettings{}, 1.0);
  std::vector<Elite> elites;
  const std::string two = "STRUCTURE Ha Hb PARAMETERS";
  EXPECT_TRUE(arch.insert(elites, scored(two, 3.0), 1));
  EXPECT_FALSE(arch.insert(elites, scored("STRUCTURE Hx Hy PARAMETERS", 3.0), 2));  // a tie: the first stays
  EXPECT_FALSE(arch.insert(elites, scored(two, 2.0), 3));
  ASSERT_EQ(elites.size(), 1u);
  EXPECT_EQ(elites[0].evaluation, 1);
  EXPECT_TRUE(arch.insert(elites, scored("STRUCTURE Hx Hy PARAMETERS", 4.5), 4));
  ASSERT_EQ(elites.size(), 1u);
  EXPECT_EQ(elites[0].individual.fitness, 4.5);
  EXPECT_EQ(elites[0].evaluation, 4);
  Individual invalid = scored("STRUCTURE Ha PARAMETERS", 9.0);
  invalid.valid = false;
  EXPECT_FALSE(arch.insert(elites, invalid, 5));
  EXPECT_TRUE(arch.insert(elites, scored("STRUCTURE Ha PARAMETERS", 1.0), 6));  // another cell, sorted first
  ASSERT_EQ(elites.size(), 2u);
  EXPECT_LT(elites[0].cell, elites[1].cell);
  EXPECT_DOUBLE_EQ(arch.qd_score(elites), 5.5);
  EXPECT_DOUBLE_EQ(arch.coverage(elites), 2.0 / 200.0);
  ArchiveSettings offset;
  offset.qd_offset = 2.0;
  EXPECT_DOUBLE_EQ(MorphologyArchive(offset, 1.0).qd_score(elites), 2.5);  // max(0, 1 - 2) + (4.5 - 2)
}

TEST(Archive, CvtCentroidsAreFixedByTheDefinitionAlone) {
  ArchiveSettings a;
  a.kind = ArchiveKind::Cvt;
  a.cells = 30;
  a.features = {"modules", "limbs", "powered"};
  const MorphologyArchive x(a, 1.0), y(a, 0.5);
  EXPECT_EQ(x.total_cells(), 30);
  EXPECT_EQ(x.centroids(), y.centroids());
  // The cell of a centroid is that centroid.
  const auto& table = morphology_feature_table();
  for (std::size_t c = 0; c < x.centroids().size(); ++c) {
    std::vector<double> f;
    const std::size_t idx[3] = {morphology_feature_index("modules"), morphology_feature_index("limbs"),
                                morphology_feature_index("powered")};
    for (int k = 0; k < 3; ++k) f.push_back(table[idx[k]].lo + x.centroids()[c][k] * (table[idx[k]].hi - table[idx[k]].lo));
    EXPECT_EQ(x.cell_of(f), static_cast<std::int64_t>(c));
  }
}

TEST(Archive, SettingsAreChecked) {
  ArchiveSettings a;
  a.features = {"modules", "legs"};
  EXPECT_NE(a.check().find("expected one of"), std::string::npos);
  a.features = {"modules", "modules"};
  EXPECT_NE(a.check().find("distinct"), std::string::npos);
  a.features = {"modules"};
  a.bins = {3, 4};
  EXPECT_NE(a.check().find("one per feature"), std::string::npos);
  EXPECT_THROW(MorphologyArchive(a, 1.0), std::invalid_argument);
}

TEST(SearchAlgorithms, NoAlgorithmExceedsItsBudget) {
  for (const SearchSettings& s : every_search()) {
    for (std::int64_t budget : {10, 17, 43}) {
      SCOPED_TRACE(label(s) + " budget " + std::to_string(budget));
      std::int64_t simulated = 0;
      const RobotProblem problem = fake_problem(&simulated);
      const MorphologyArchive archive(ArchiveSettings{}, 1.0);
      const SearchContext ctx{problem, &archive, budget};
      const auto algo = make_search_algorithm(s, small_ga());
      Population pop = algo->initial_population(ctx, 5);
      for (int g = 0; g < 30; ++g) pop = algo->evolve(std::move(pop), ctx);
      EXPECT_EQ(pop.evaluations, budget);
      EXPECT_EQ(simulated, budget);
      for (const Individual& ind : pop.individuals) EXPECT_TRUE(ind.evaluated);
      EXPECT_FALSE(pop.archive.empty());
    }
  }
  const RobotProblem problem = fake_problem();
  const MorphologyArchive archive(ArchiveSettings{}, 1.0);
  EXPECT_THROW(TreeGA(small_ga()).initial_population(SearchContext{problem, &archive, 9}, 1), std::invalid_argument);
}

TEST(SearchAlgorithms, SameSeedSameRun) {
  for (const SearchSettings& s : every_search()) {
    SCOPED_TRACE(label(s));
    FakeSearch f(s);
    const SearchContext& ctx = f.ctx;
    const auto& algo = f.algorithm;
    auto run = [&](std::uint64_t seed) {
      Population pop = algo->initial_population(ctx, seed);
      for (int g = 0; g < 6; ++g) pop = algo->evolve(std::move(pop), ctx);
      return pop;
    };
    const Population a = run(3), b = run(3), c = run(4);
    EXPECT_EQ(a, b);
    EXPECT_NE(population_to_json(a), population_to_json(c));
    EXPECT_EQ(population_from_json(population_to_json(a)), a);  // the archive survives a checkpoint
  }
}

TEST(SearchAlgorithms, MapElitesOnlyEverImprovesItsArchive) {
  FakeSearch me("map-elites");
  const MorphologyArchive& archive = me.archive;
  const SearchContext& ctx = me.ctx;
  const auto& algo = me.algorithm;
  Population pop = algo->initial_population(ctx, 8);
  double qd = archive.qd_score(pop.archive);
  std::size_t filled = pop.archive.size();
  for (int g = 0; g < 15; ++g) {
    const std::vector<Elite> before = pop.archive;
    pop = algo->evolve(std::move(pop), ctx);
    EXPECT_GE(archive.qd_score(pop.archive), qd);
    EXPECT_GE(pop.archive.size(), filled);
    for (const Elite& old : before)
      for (const Elite& now : pop.archive)
        if (now.cell == old.cell) {
          EXPECT_GE(now.individual.fitness, old.individual.fitness);
        }
    qd = archive.qd_score(pop.archive);
    filled = pop.archive.size();
    EXPECT_LE(pop.individuals.size(), 10u);
  }
  EXPECT_GT(filled, 3u);
  // Random sampling also fills the archive, selecting nothing from it.
  FakeSearch rnd("random");
  Population r = rnd.algorithm->initial_population(rnd.ctx, 8);
  r = rnd.algorithm->evolve(std::move(r), rnd.ctx);
  EXPECT_EQ(r.individuals.size(), 10u);
  EXPECT_FALSE(r.archive.empty());
}

TEST(SearchAlgorithms, CuriosityRewardsTheParentsOfNewElitesAndSurvivesACheckpoint) {
  SearchSettings curious = named("map-elites");
  curious.selection = "curiosity";
  FakeSearch me(curious), uniform("map-elites");
  Population pop = me.algorithm->initial_population(me.ctx, 8);
  Population upop = uniform.algorithm->initial_population(uniform.ctx, 8);
  EXPECT_EQ(pop, upop);  // generation 0 is random robots either way
  for (int g = 0; g < 12; ++g) {
    pop = me.algorithm->evolve(std::move(pop), me.ctx);
    upop = uniform.algorithm->evolve(std::move(upop), uniform.ctx);
  }
  const auto by_curiosity = [](const Elite& a, const Elite& b) { return a.curiosity < b.curiosity; };
  const auto [least, most] = std::minmax_element(pop.archive.begin(), pop.archive.end(), by_curiosity);
  EXPECT_GE(most->curiosity, 1.0);    // some elite's child entered the archive
  EXPECT_LE(least->curiosity, -0.5);  // some elite's child did not
  for (const Elite& e : upop.archive) EXPECT_EQ(e.curiosity, 0.0);  // uniform selection keeps no score
  EXPECT_NE(pop.archive, upop.archive);
  EXPECT_EQ(population_from_json(population_to_json(pop)), pop);
  EXPECT_THROW(make_search_algorithm([] {
                 SearchSettings s = named("map-elites");
                 s.selection = "fittest";
                 return s;
               }(), small_ga()),
               std::invalid_argument);
}

TEST(SearchAlgorithms, RankSelectionWeighsEachEliteByTheSquareOfItsFitnessRank) {
  std::vector<Elite> archive(3);
  const double fitness[] = {5.0, 1.0, 5.0};
  for (std::size_t i = 0; i < 3; ++i) {
    archive[i].cell = 10 * static_cast<std::int64_t>(i + 1);
    archive[i].individual = scored("STRUCTURE Ha Hb PARAMETERS", fitness[i]);
  }
  // Ranks: cell 20 (1.0) first, then the tie at 5.0 by cell: 10, then 30. Weights 4, 1, 9.
  EXPECT_EQ(detail::rank_cumulative(archive), (std::vector<double>{4.0, 5.0, 14.0}));
  EXPECT_TRUE(detail::rank_cumulative({}).empty());
  // A run with it differs from uniform's after generation 0 and is its own run.
  SearchSettings ranked = named("map-elites");
  ranked.selection = "rank";
  FakeSearch me(ranked), uniform("map-elites");
  Population pop = me.algorithm->initial_population(me.ctx, 8);
  Population upop = uniform.algorithm->initial_population(uniform.ctx, 8);
  EXPECT_EQ(pop, upop);
  for (int g = 0; g < 6; ++g) {
    pop = me.algorithm->evolve(std::move(pop), me.ctx);
    upop = uniform.algorithm->evolve(std::move(upop), uniform.ctx);
  }
  EXPECT_NE(pop.archive, upop.archive);
}

TEST(SearchAlgorithms, EmittersFollowTheirChildrenIntoTheArchive) {
  SearchSettings with = named("map-elites");
  with.emitters = 3;
  FakeSearch me(with);
  Population pop = me.algorithm->initial_population(me.ctx, 8);
  EXPECT_TRUE(pop.emitters.empty());
  int moved = 0, restarted = 0;
  for (int g = 0; g < 12; ++g) {
    const std::size_t before = pop.archive.size();
    pop = me.algorithm->evolve(std::move(pop), me.ctx);
    ASSERT_EQ(pop.emitters.size(), 3u);
    EXPECT_LE(pop.individuals.size(), 10u);
    for (std::size_t e = 0; e < 3; ++e) {
      const std::int64_t cell = pop.emitters[e];
      if (cell < 0) {
        ++restarted;
        continue;
      }
      ++moved;
      // An emitter sits on the cell of one of its own children that entered the archive.
      bool own = false;
      for (std::size_t i = e; i < pop.individuals.size(); i += 3)
        own = own || (me.archive.cell_of(me.archive.features(pop.individuals[i].robot)) == cell);
      EXPECT_TRUE(own) << "emitter " << e << " at cell " << cell;
      EXPECT_TRUE(std::any_of(pop.archive.begin(), pop.archive.end(), [cell](const Elite& x) { return x.cell == cell; }));
    }
    EXPECT_GE(pop.archive.size(), before);
  }
  EXPECT_GT(moved, 0);
  EXPECT_GT(restarted, 0);
  EXPECT_EQ(population_from_json(population_to_json(pop)), pop);
  SearchSettings ga = named("ga");
  ga.emitters = 2;
  EXPECT_THROW(make_search_algorithm(ga, small_ga()), std::invalid_argument);
}

TEST(SearchAlgorithms, AgeFitnessParetoKeepsTheNewcomerAndTheFittest) {
  FakeSearch af("afpo");
  const SearchContext& ctx = af.ctx;
  const auto& algo = af.algorithm;
  Population pop = algo->initial_population(ctx, 9);
  double best = -1;
  for (int g = 1; g <= 12; ++g) {
    const std::int64_t before = pop.evaluations;
    pop = algo->evolve(std::move(pop), ctx);
    EXPECT_EQ(pop.evaluations - before, 10);  // population_size - 1 children and one newcomer
    ASSERT_EQ(pop.individuals.size(), 10u);
    // The newcomer (age 0) is dominated by nobody, so it survives; so does the fittest.
    EXPECT_TRUE(std::any_of(pop.individuals.begin(), pop.individuals.end(),
                            [g](const Individual& i) { return i.lineage == g; }));
    double top = -1;
    for (const Individual& i : pop.individuals) top = std::max(top, i.fitness);
    EXPECT_GE(top, best);
    best = top;
    for (const Individual& i : pop.individuals) EXPECT_LE(i.lineage, g);
  }
}

RunSettings small_run(const SearchSettings& search) {
  RunSettings s;
  s.ga = small_ga();
  s.ga.population_size = 6;
  s.ga.replace = 2;
  s.search = search;
  s.simulation.time_s = 1.0;
  s.generations = std::numeric_limits<std::int64_t>::max();
  s.max_evaluations = 40;
  s.seed = 21;
  s.threads = 2;
  return s;
}

TEST(SearchAlgorithms, EveryAlgorithmResumesBitIdenticallyAndWritesItsArchive) {
  for (const SearchSettings& search : every_search()) {
    const std::string name = label(search);
    SCOPED_TRACE(name);
    const fs::path whole = test::fresh_dir("search_whole_" + name), split = test::fresh_dir("search_split_" + name);
    RunControl c;
    c.out_dir = whole.string();
    const RunResult a = run_evolution(small_run(search), c);
    ASSERT_FALSE(a.interrupted);
    EXPECT_EQ(a.population.evaluations, 40);

    std::atomic<bool> stop{false};
    RunControl cut;
    cut.out_dir = split.string();
    cut.stop = &stop;
    cut.on_generation = [&stop](const ProgressReport& p) {
      if (p.stats.generation == 2) stop = true;
    };
    const RunResult half = run_evolution(small_run(search), cut);
    EXPECT_TRUE(half.interrupted);
    RunControl go;
    const RunResult b = resume_evolution(split.string(), std::nullopt, 1, go);  // and with one worker
    EXPECT_FALSE(b.interrupted);
    EXPECT_EQ(b.population.archive, a.population.archive);
    EXPECT_EQ(b.population.best, a.population.best);
    EXPECT_EQ(test::log_without_wall_time(split), test::log_without_wall_time(whole));
    EXPECT_EQ(test::read_text(split / "archive.csv"), test::read_text(whole / "archive.csv"));
    // archive.csv: a row per elite, each naming its script, held-out scores filled in.
    std::istringstream csv(test::read_text(whole / "archive.csv"));
    std::string header, row;
    std::getline(csv, header);
    EXPECT_EQ(header, "cell,modules,limbs,fitness,held_out,evaluation,file");  // modules is a feature already
    std::size_t rows = 0;
    while (std::getline(csv, row)) {
      ++rows;
      const std::string file = row.substr(row.rfind(',') + 1);
      EXPECT_TRUE(fs::exists(whole / file)) << file;
    }
    EXPECT_EQ(rows, a.population.archive.size());
    EXPECT_TRUE(fs::exists(whole / "archive.json"));
  }
}

}  // namespace
}  // namespace adam
