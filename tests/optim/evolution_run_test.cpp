#include "adam/evolution_run.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "adam/script.hpp"
#include "optim/run_files.hpp"
#include "optim/small_ga.hpp"

namespace adam {
namespace {

namespace fs = std::filesystem;

RunSettings small_run(int generations) {
  RunSettings s;
  s.ga = test::small_ga(6, 2, 12);
  s.simulation.time_s = 1.0;
  s.generations = generations;
  s.seed = 77;
  s.threads = 2;
  return s;
}

TEST(EvolutionRun, SettingsRoundTripThroughJson) {
  RunSettings s = small_run(9);
  s.fitness = "efficiency";
  s.ga.invalid = InvalidPolicy::Retry;
  s.ga.seed_robot = parse_robot("STRUCTURE Ha Hb PARAMETERS Hb.powered(true, 60, 60, 100, 30, 1, 0)");
  s.ga.operators.mask = GeneMask::parameters_only("phase,fmax");
  s.simulation.dt_s = 0.005;
  s.simulation.target_distance_m = 8;
  s.simulation.target_bearing_deg = 90;
  s.simulation.sensor_noise = 0.02;
  s.simulation.motor_noise_deg = 3;
  s.simulation.terrain = TerrainKind::Rough;
  s.simulation.terrain_height_m = 0.1 + 0.2;  // not a short decimal: the JSON keeps it exactly
  const RunSettings back = settings_from_json(settings_to_json(s));
  EXPECT_EQ(settings_to_json(back), settings_to_json(s));
  EXPECT_EQ(*back.ga.seed_robot, *s.ga.seed_robot);
  EXPECT_EQ(back.ga.operators.mask, s.ga.operators.mask);
  EXPECT_EQ(back.simulation.dt_s, 0.005);
  EXPECT_EQ(back.simulation.target_distance_m, 8.0);
  EXPECT_EQ(back.simulation.target_bearing_deg, 90.0);
  EXPECT_EQ(back.simulation.sensor_noise, 0.02);
  EXPECT_EQ(back.simulation.motor_noise_deg, 3.0);
  EXPECT_EQ(back.simulation.terrain, TerrainKind::Rough);
  EXPECT_EQ(back.simulation.terrain_height_m, 0.1 + 0.2);
}

TEST(EvolutionRun, ResumedRunIsBitIdenticalToAnUninterruptedOne) {
  const fs::path whole = test::fresh_dir("optim_whole"), split = test::fresh_dir("optim_split");
  RunControl c;
  c.out_dir = whole.string();
  const RunResult a = run_evolution(small_run(4), c);
  ASSERT_FALSE(a.interrupted);

  c.out_dir = split.string();
  const RunResult half = run_evolution(small_run(2), c);
  EXPECT_EQ(half.population.generation, 2);
  const RunResult b = resume_evolution(split.string(), 4, 1, c);  // and with one worker instead of two
  EXPECT_EQ(b.population.generation, 4);
  EXPECT_EQ(b.population, a.population);
  EXPECT_EQ(test::log_without_wall_time(split), test::log_without_wall_time(whole));
  EXPECT_EQ(test::read_text(split / "best.adam"), test::read_text(whole / "best.adam"));
  EXPECT_EQ(test::read_text(split / "population" / "population.csv"), test::read_text(whole / "population" / "population.csv"));
}

TEST(EvolutionRun, StopFlagCheckpointsAndTheRunContinuesIdentically) {
  const fs::path whole = test::fresh_dir("optim_stop_whole"), cut = test::fresh_dir("optim_stop_cut");
  RunControl c;
  c.out_dir = whole.string();
  const RunResult a = run_evolution(small_run(4), c);

  std::atomic<bool> stop{false};
  c.out_dir = cut.string();
  c.stop = &stop;
  c.on_generation = [&](const ProgressReport& p) {
    if (p.stats.generation == 1) stop = true;  // as SIGINT would during generation 1
  };
  const RunResult first = run_evolution(small_run(4), c);
  EXPECT_TRUE(first.interrupted);
  EXPECT_EQ(first.population.generation, 1);
  stop = false;
  c.on_generation = nullptr;
  const RunResult rest = resume_evolution(cut.string(), std::nullopt, std::nullopt, c);
  EXPECT_FALSE(rest.interrupted);
  EXPECT_EQ(rest.population, a.population);
  EXPECT_EQ(test::log_without_wall_time(cut), test::log_without_wall_time(whole));
}

TEST(EvolutionRun, KilledRunsRestartOrContinueFromWhatIsOnDisk) {
  const fs::path whole = test::fresh_dir("optim_kill_whole"), killed = test::fresh_dir("optim_kill_early"), late = test::fresh_dir("optim_kill_late");
  RunControl c;
  c.out_dir = whole.string();
  const RunResult a = run_evolution(small_run(3), c);

  // Killed before the first checkpoint: only settings.json (and an empty log) exist.
  c.out_dir = killed.string();
  run_evolution(small_run(3), c);
  fs::remove(killed / "checkpoint.json");
  fs::remove_all(killed / "population");
  std::ofstream(killed / "log.csv") << "generation,garbage\n";
  const RunResult b = resume_evolution(killed.string(), std::nullopt, std::nullopt, c);
  EXPECT_EQ(b.population, a.population);
  EXPECT_EQ(test::log_without_wall_time(killed), test::log_without_wall_time(whole));

  // Killed after writing the log row of generation 3 but before its checkpoint.
  c.out_dir = late.string();
  run_evolution(small_run(2), c);
  const std::string checkpoint = test::read_text(late / "checkpoint.json");
  resume_evolution(late.string(), 3, std::nullopt, c);
  std::ofstream(late / "checkpoint.json") << checkpoint;  // back to generation 2; the log has row 3
  const RunResult d = resume_evolution(late.string(), 3, std::nullopt, c);
  EXPECT_EQ(d.population, a.population);
  EXPECT_EQ(test::log_without_wall_time(late), test::log_without_wall_time(whole));
}

TEST(EvolutionRun, ResumeRemovesTemporaryFilesOfKilledProcesses) {
  const fs::path dir = test::fresh_dir("optim_stale_tmp");
  RunControl c;
  c.out_dir = dir.string();
  run_evolution(small_run(1), c);
  // A process that has ended: its pid names the leftovers of a kill before a rename.
  const pid_t dead = ::fork();
  if (dead == 0) ::_exit(0);
  ASSERT_GT(dead, 0);
  ::waitpid(dead, nullptr, 0);
  const std::string tag = ".tmp" + std::to_string(dead);
  std::ofstream(dir / ("checkpoint.json" + tag)) << "{half";
  std::ofstream(dir / "population" / ("rank_001.adam" + tag)) << "STRUC";
  // Not ours: a live process's temporary (this one's parent) and a user's file.
  const std::string live = "log.csv.tmp" + std::to_string(::getppid());
  std::ofstream(dir / live) << "x";
  std::ofstream(dir / "notes.tmp") << "mine";
  resume_evolution(dir.string(), 2, std::nullopt, c);
  EXPECT_FALSE(fs::exists(dir / ("checkpoint.json" + tag)));
  EXPECT_FALSE(fs::exists(dir / "population" / ("rank_001.adam" + tag)));
  EXPECT_TRUE(fs::exists(dir / live));
  EXPECT_TRUE(fs::exists(dir / "notes.tmp"));
}

TEST(EvolutionRun, BestFileReproducesTheLoggedBestExactly) {
  const fs::path dir = test::fresh_dir("optim_best");
  RunControl c;
  c.out_dir = dir.string();
  const RunSettings s = small_run(3);
  const RunResult r = run_evolution(s, c);
  const RobotSpec best = load_robot((dir / "best.adam").string());
  EXPECT_EQ(best, r.population.best.robot);
  const SimResult again = simulate(best, settings_from_json(test::read_text(dir / "settings.json")).simulation);
  ASSERT_TRUE(again.valid);
  EXPECT_EQ(score(find_fitness(s.fitness), again), r.population.best.fitness);
  EXPECT_EQ(r.rows.back().best, r.population.best.fitness);
  EXPECT_TRUE(fs::exists(dir / ("best_gen000" + std::to_string(r.population.best_generation) + ".adam")));
  // The log's best column is the last row's "best" field, written as the shortest exact text.
  const std::string log = test::read_text(dir / "log.csv");
  EXPECT_NE(log.find("," + format_number(r.population.best.fitness) + ","), std::string::npos);
}

TEST(EvolutionRun, AnExistingFolderIsRefusedUnlessForced) {
  const fs::path dir = test::fresh_dir("optim_exists");
  fs::create_directories(dir);
  std::ofstream(dir / "notes.txt") << "mine\n";
  RunControl c;
  c.out_dir = dir.string();
  EXPECT_THROW(run_evolution(small_run(1), c), OutputFolderExists);
  EXPECT_FALSE(fs::exists(dir / "settings.json"));
  c.force = true;
  EXPECT_NO_THROW(run_evolution(small_run(1), c));
  EXPECT_TRUE(fs::exists(dir / "checkpoint.json"));
  EXPECT_TRUE(fs::exists(dir / "notes.txt"));  // --force replaces Adam's files only
  EXPECT_THROW(resume_evolution((dir / "nothing").string(), std::nullopt, std::nullopt, c), std::invalid_argument);
}

}  // namespace
}  // namespace adam
