// An evolution run as a research tool: settings, output folder, log, checkpoints, resume.
//
// Output folder (RunControl::out_dir), written in this order:
//   settings.json           every setting of the run, written first (a run killed before its
//                           first checkpoint restarts from it)
//   log.csv                 one row per generation: generation,evaluations,best,mean,median,
//                           worst, then invalid_intersection,invalid_too_large,
//                           invalid_simulation, diversity (distinct structures / N),
//                           mean_modules, evaluated (simulations this generation),
//                           best_held_out (the best robot's held-out median), qd_score and
//                           coverage (of the archive, training scores), sim_wall_s (in the
//                           evaluator this generation), wall_s (since the start of the run,
//                           resumes included)
//   evaluations.csv         one row per evaluation: generation, evaluation (from 1), valid,
//                           fitness, distance_m, modules, cell (its archive cell)
//   best.adam               the best robot so far; best_genNNNN.adam at each improvement
//   refine.csv              with --refine: one row per refined individual (memetic.hpp)
//   checkpoint.json         the population (with RNG state and counters) after the last
//                           completed generation, written atomically (temp file + rename)
//   population/             the final population, rank_NNN.adam fittest first, and
//                           population.csv (rank, fitness, valid, modules, file)
//   archive.csv, archive/   at the end of a complete run: every elite of the archive
//                           (archive.hpp), re-scored on held-out trials: cell, one column per
//                           feature, fitness, held_out, modules, evaluation, file (the elite's
//                           script, archive/cell_NNNNN.adam); archive.json the QD-scores
//                           (training and held-out), coverage and the archive's definition
//   fidelity.json           at the end of a complete run: the final best robot's fidelity
//                           check (fidelity.hpp)
// Each generation appends its log row, then writes best files, then the checkpoint. A
// resume truncates the log to the checkpoint's generation, so a run killed at any moment
// continues bit-identically and loses at most the generation in progress. Wall-clock
// columns are the only ones that differ between an interrupted and an uninterrupted run.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "adam/archive.hpp"
#include "adam/memetic.hpp"
#include "adam/population.hpp"
#include "adam/simulation.hpp"
#include "adam/search_algorithm.hpp"
#include "adam/tree_ga.hpp"

namespace adam {

/// Everything that determines a run (and a few things that do not: threads, from_file).
struct RunSettings {
  GaSettings ga;                      ///< ga.seed_robot holds the --from robot itself
  SimulationOptions simulation = default_simulation_options();
  std::string fitness = "distance";   ///< a name of fitness_functions()
  std::uint64_t seed = 1;             ///< the run's random seed
  std::int64_t generations = 100;     ///< generations after the initial population
  std::int64_t max_evaluations = 0;   ///< --evals: the run stops when it has made this many; 0: no budget
  SearchSettings search;              ///< --algorithm and its settings
  ArchiveSettings archive;            ///< the quality-diversity archive every algorithm fills
  int threads = 0;                    ///< evaluation workers, <= 0: all cores (results do not depend on it)
  MemeticSettings refine;             ///< --refine: NLopt refinement of the best every few generations
  std::string from_file;              ///< where the seed robot came from (informational)
};

/// JSON text of the settings (settings.json).
std::string settings_to_json(const RunSettings& settings);
/// Reads settings_to_json's text. Throws std::invalid_argument on malformed input.
RunSettings settings_from_json(const std::string& text);

/// The simulation options as settings.json records them: JSON text of one object with the
/// fields' names (time_s, dt_s, stepper, trials, trial_seed, ...; an actuator limit that is
/// off is null). Also the record of `adam bench suite` (OUT/settings.json).
std::string simulation_options_to_json(const SimulationOptions& options);
/// The options of such an object (as settings.json's "simulation" is read on --resume; keys
/// of older folders accepted). Throws nlohmann::json::exception or std::invalid_argument.
SimulationOptions simulation_options_from_json(const std::string& text);
/// The shared command-line options (src/cli/sim_options.cpp, `adam simulate`'s --cube-size)
/// of the keys of simulation_options_to_json(), in the order commands print them: {key,
/// option}. "stepper" is "--exact/--quick". Keys not listed have no option (--legacy-physics
/// and the settings of the convergence study set them).
const std::vector<std::pair<const char*, const char*>>& simulation_option_flags();
/// The option of one key, nullptr when it has none.
const char* simulation_option_flag(const std::string& key);

/// Thrown when the output folder exists and --force was not given (a usage error, exit 2).
class OutputFolderExists : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// What the progress callback sees after each generation.
struct ProgressReport {
  GenerationStats stats;
  std::int64_t target_generations = 0;
  std::int64_t max_evaluations = 0;  ///< the run's budget (0: none)
  double wall_s = 0.0;         ///< since the start of the run (resumes included)
  double evals_per_s = 0.0;    ///< in this session
  double eta_s = 0.0;          ///< for the remaining generations (or budget), at this session's pace
  bool improved = false;       ///< the best so far improved in this generation
};

/// How a run is driven (nothing here changes its results).
struct RunControl {
  std::string out_dir;                 ///< empty: nothing is written
  bool force = false;                  ///< replace Adam's files in an existing out_dir
  const std::atomic<bool>* stop = nullptr;  ///< set (e.g. by SIGINT): checkpoint and return
  std::function<void(const ProgressReport&)> on_generation;
  /// Test hooks: replace the FCL gate / evaluate_many (empty: the real ones).
  GeometryGate gate;
  BatchEvaluator evaluator;
};

/// Outcome of run_evolution / resume_evolution.
struct RunResult {
  Population population;
  bool interrupted = false;            ///< stopped by RunControl::stop before the last generation (or the budget)
  std::vector<GenerationStats> rows;   ///< the log rows produced by this call
  double wall_s = 0.0;                 ///< of this call
  double sim_wall_s = 0.0;             ///< of this call, inside the evaluator
  double total_wall_s = 0.0;           ///< of the whole run, earlier sessions included
  RunSettings settings;                ///< the settings the run used (the recorded ones on resume)
  bool complete_already = false;       ///< resume: the checkpoint had reached the target; nothing ran
  bool restarted = false;              ///< resume: no checkpoint, the run started again from generation 0
  double qd_score_held_out = 0.0;      ///< of the final archive on held-out trials (a complete run with a folder)
};

/// Starts a run. Throws OutputFolderExists, std::invalid_argument for unusable settings,
/// std::runtime_error when a file cannot be written.
RunResult run_evolution(const RunSettings& settings, const RunControl& control);

/// Continues the run in `dir` (RunControl::out_dir is ignored) up to `generations` in all
/// (default: the recorded number), with `threads` workers (default: the recorded number)
/// and a budget of `max_evaluations` in all (default: the recorded one).
/// Without a checkpoint the run restarts from settings.json (RunResult::restarted). When the
/// checkpoint has reached the target, no generation runs and settings.json is not rewritten
/// (RunResult::complete_already); the final files (population/, best.adam) are. Throws std::invalid_argument when `dir` holds no run.
RunResult resume_evolution(const std::string& dir, std::optional<std::int64_t> generations,
                           std::optional<int> threads, const RunControl& control,
                           std::optional<std::int64_t> max_evaluations = std::nullopt);

/// Reading a run folder (the files above) for a command's report; none of these throws.
/// True when resume_evolution(dir) would start the run again from generation 0: DIR holds
/// settings.json but no checkpoint (killed before its initial population was complete).
bool resume_restarts(const std::string& dir);
/// The settings recorded in DIR/settings.json; nullopt when the file is missing or malformed.
std::optional<RunSettings> recorded_settings(const std::string& dir);
/// The SimulationOptions recorded in DIR/settings.json (the defaults when it cannot be read:
/// resume_evolution then says what is wrong).
SimulationOptions recorded_simulation(const std::string& dir);
/// The unit of the fitness function recorded in DIR/settings.json ("m" when it cannot be read).
std::string recorded_fitness_unit(const std::string& dir);
/// The best robot's held-out median: the column best_held_out of the last row of DIR/log.csv
/// (NaN when it cannot be read).
double last_held_out(const std::string& dir);
/// The verdict of the champion's fidelity check, DIR/fidelity.json (written at the end of a
/// complete run).
struct RecordedFidelity {
  bool trustworthy = false;
  std::vector<std::string> reasons;  ///< why not, when not
};
/// nullopt when DIR has no fidelity.json, or one that does not parse (being written by
/// another process: no verdict to report).
std::optional<RecordedFidelity> recorded_fidelity(const std::string& dir);

/// The `adam simulate` command line that reproduces a robot's evaluation under `settings`;
/// simulation settings it has no option for are named after it when they differ from the
/// defaults.
std::string simulate_command(const RunSettings& settings, const std::string& file);

/// Writes `text` to `path` atomically (temporary file in the same folder + rename).
/// Throws std::runtime_error on failure.
void write_file_atomically(const std::string& path, const std::string& text);

}  // namespace adam
