// The readers of a run folder's files (evolution_run.hpp, "Reading a run folder"), on small
// folders written here by hand: what adam evolve and adam view report from a run.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "adam/evolution_run.hpp"
#include "optim/run_files.hpp"

namespace adam {
namespace {

namespace fs = std::filesystem;

TEST(RunFolder, RecordedSettingsAreThoseOfSettingsJson) {
  const fs::path dir = test::fresh_dir("run_folder_settings");
  fs::create_directories(dir);
  RunSettings s;
  s.fitness = "efficiency";
  s.simulation.dt_s = 0.005;
  s.simulation.trials = 3;
  std::ofstream(dir / "settings.json") << settings_to_json(s);
  ASSERT_TRUE(recorded_settings(dir.string()).has_value());
  EXPECT_EQ(settings_to_json(*recorded_settings(dir.string())), settings_to_json(s));
  EXPECT_EQ(recorded_simulation(dir.string()).dt_s, 0.005);
  EXPECT_EQ(recorded_simulation(dir.string()).trials, 3);
  EXPECT_EQ(recorded_fitness_unit(dir.string()), "m/J");
  EXPECT_TRUE(resume_restarts(dir.string()));  // settings but no checkpoint: generation 0 again
  std::ofstream(dir / "checkpoint.json") << "{}";
  EXPECT_FALSE(resume_restarts(dir.string()));
}

TEST(RunFolder, UnreadableSettingsGiveTheDefaults) {
  const fs::path dir = test::fresh_dir("run_folder_bad_settings");
  fs::create_directories(dir);
  EXPECT_FALSE(recorded_settings(dir.string()).has_value());  // no settings.json
  EXPECT_FALSE(resume_restarts(dir.string()));                 // and so no run to restart
  EXPECT_EQ(recorded_fitness_unit(dir.string()), "m");
  std::ofstream(dir / "settings.json") << "{\"seed\": ";
  EXPECT_FALSE(recorded_settings(dir.string()).has_value());
  EXPECT_EQ(recorded_simulation(dir.string()).dt_s, default_simulation_options().dt_s);
  EXPECT_EQ(recorded_fitness_unit(dir.string()), "m");
}

TEST(RunFolder, HeldOutIsTheLastRowsColumn) {
  const fs::path dir = test::fresh_dir("run_folder_log");
  fs::create_directories(dir);
  EXPECT_TRUE(std::isnan(last_held_out(dir.string())));  // no log.csv
  std::ofstream(dir / "log.csv") << "generation,best,best_held_out,wall_s\n0,1.5,0.25,3\n1,2.5,1.125,4\n\n";
  EXPECT_EQ(last_held_out(dir.string()), 1.125);  // the last non-empty row
  std::ofstream(dir / "log.csv") << "generation,best,best_held_out\n0,1.5,nan\n";
  EXPECT_TRUE(std::isnan(last_held_out(dir.string())));
  std::ofstream(dir / "log.csv") << "generation,best,best_held_out\n0,1.5,\n";  // a row cut short
  EXPECT_TRUE(std::isnan(last_held_out(dir.string())));
  std::ofstream(dir / "log.csv") << "generation,best\n0,1.5\n";  // a log without the column
  EXPECT_TRUE(std::isnan(last_held_out(dir.string())));
  std::ofstream(dir / "log.csv") << "generation,best,best_held_out\n";  // the header alone
  EXPECT_TRUE(std::isnan(last_held_out(dir.string())));
}

TEST(RunFolder, FidelityVerdictOfFidelityJson) {
  const fs::path dir = test::fresh_dir("run_folder_fidelity");
  fs::create_directories(dir);
  EXPECT_FALSE(recorded_fidelity(dir.string()).has_value());
  std::ofstream(dir / "fidelity.json") << R"({"trustworthy": false, "reasons": ["a", "b c"], "score_m": 1})";
  const std::optional<RecordedFidelity> f = recorded_fidelity(dir.string());
  ASSERT_TRUE(f.has_value());
  EXPECT_FALSE(f->trustworthy);
  EXPECT_EQ(f->reasons, (std::vector<std::string>{"a", "b c"}));
  std::ofstream(dir / "fidelity.json") << R"({"trustworthy": true, "reasons": []})";
  ASSERT_TRUE(recorded_fidelity(dir.string()).has_value());
  EXPECT_TRUE(recorded_fidelity(dir.string())->trustworthy);
  std::ofstream(dir / "fidelity.json") << R"({"trustworthy": tr)";  // being written
  EXPECT_FALSE(recorded_fidelity(dir.string()).has_value());
}

}  // namespace
}  // namespace adam
