// The refinement benchmark suite (`adam bench suite`): tasks x methods x seeds at equal
// evaluation budgets, run in parallel workers, resumable.
//
// Every method scores candidates with evaluate_candidate() (optim/include/adam/refine.hpp), so all of
// them see the same bounds, the same penalties and the same simulation. A run records the
// best training score after each evaluation (its anytime curve) and, at each held-out budget
// (heldout_budgets()), the held-out score of its best-so-far solution: the median of
// kHeldOutTrials trials that no training evaluation of any method of that seed saw. Tables,
// plots and tests use the held-out scores (docs/suite.md). A method that stops before the
// budget keeps its best, without restarts. pagmo2's CMA-ES is the peer; xNES, SADE, DE and
// PSO from pagmo2 are more peers.
#pragma once

#include <atomic>
#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "adam/simulation.hpp"

namespace adam::suite {

/// One refinement task: a robot, the parameters tuned, the simulated time.
struct Task {
  std::string name;    ///< "quad_phase"
  std::string script;  ///< path of the robot's script
  std::string params;  ///< "phase" or "phase,amplitude"
  double time_s = 10;  ///< simulated time per evaluation (the papers/refinement results used 12)
  // The task's environment (docs/suite.md, "Closed-loop tasks"): when set it replaces the
  // suite's --target and --terrain for this task's runs.
  double target_distance_m = 0;  ///< a directed task's target distance (0: the suite's)
  std::string terrain;           ///< "rough:0.6" etc. (empty: the suite's)
};

/// The default tasks (scripts in the data folder): the quadruped's phases; its phases and
/// amplitudes; its phases, amplitudes and frequencies; the worm's and the evolved robot's
/// phases; the phases of an evolved champion that passes `adam fidelity`.
std::vector<Task> default_tasks(const std::string& data_dir, double time_s);
/// The closed-loop tasks (not run by default; --tasks names them): the snake of snake.adam
/// under the open-loop sine, a CPG and a CTRNN (snake.adam, cpg_snake.adam,
/// neural_snake.adam), each in three environments: directed (a target 20 cubes away in any
/// direction, progress), rough (rough:0.6, distance) and flat (distance):
/// {directed,rough,flat}_{sine,cpg,neural}.
std::vector<Task> closed_loop_tasks(const std::string& data_dir, double time_s);
/// The default methods: each NLopt algorithm, the GA restricted to the parameters ("ga"),
/// uniform random search ("random") and pagmo2's CMA-ES, xNES, SADE, DE and PSO
/// ("pagmo_cmaes", ...; settings in docs/suite.md).
std::vector<std::string> default_methods();
/// The method every other is tested against: pagmo2's CMA-ES.
inline constexpr const char* kPeer = "pagmo_cmaes";

/// The budgets at which a run of `budget` evaluations is scored on held-out trials:
/// 1, 2, 5, 10, 20, 50, ... up to the budget, and the budget itself.
std::vector<int> heldout_budgets(int budget);
/// The budgets table.md reports for runs of `budget` evaluations: those of 50, 100, 200 and
/// 500 that do not exceed it, and the budget itself.
std::vector<int> report_budgets(int budget);

/// One finished run.
struct RunRecord {
  std::string task, method;
  std::uint64_t seed = 0;
  std::vector<double> best;  ///< [budget] best training score after evaluation 1..budget
  /// (budget, held-out score of the best-so-far solution), at heldout_budgets(best.size())
  std::vector<std::pair<int, double>> heldout;
  /// The script of the best-so-far robot at the budget (write_robot()), written to
  /// OUT/robots/TASK_METHOD_SEED.adam so that `adam fidelity` can check any cell
  std::string robot;
  double start_fitness = 0;  ///< score of the unrefined robot
  double wall_s = 0;
  std::string status;
};

/// The trial seed of run seed k (1, 2, ...) in a suite given --trial-seed S: S + k - 1. Every
/// run seed draws its own trials, and the default S = 1 gives trial seed k, the trials of the
/// suites made before --trial-seed existed (papers/refinement/results).
std::uint64_t run_trial_seed(std::uint64_t trial_seed, std::uint64_t run_seed);

/// Runs one (task, method, seed) with `budget` evaluations, scoring with `simulation` (the
/// shared simulation options; task.time_s replaces its time_s and run_trial_seed() its
/// trial_seed). Thread safe. When `stop` is set the run ends within an evaluation with status
/// "INTERRUPTED" (such a record is never saved).
RunRecord run_one(const Task& task, const std::string& method, std::uint64_t seed, int budget,
                  const SimulationOptions& simulation, const std::atomic<bool>* stop = nullptr);
/// The status of a run cut short by SuiteOptions::stop.
inline constexpr const char* kInterrupted = "INTERRUPTED";

/// One (task, method, seed) to run with `budget` evaluations.
struct SuiteJob {
  Task task;
  std::string method;
  std::uint64_t seed = 0;
  int budget = 0;
  SimulationOptions simulation = default_simulation_options();  ///< as run_one() takes it
};
/// Runs jobs elsewhere (adam bench suite --mpi): must call done(i, record) on the calling
/// thread for each finished job i, and return when all are done or `stop` is set (records
/// with status kInterrupted, of runs cut short by the stop, are dropped).
using SuiteRunner = std::function<void(const std::vector<SuiteJob>& jobs,
                                       const std::function<void(std::size_t, const RunRecord&)>& done)>;

/// Options of the whole suite.
struct SuiteOptions {
  std::vector<Task> tasks;
  std::vector<std::string> methods;
  int seeds = 15;
  int budget = 200;
  std::vector<int> report_budgets{50, 100, 200};  ///< each one of heldout_budgets(budget)
  int workers = 0;              ///< <= 0: all cores
  /// The shared simulation options of every run (run_one()), recorded in out_dir/settings.json:
  /// a suite continued with other options is refused.
  SimulationOptions simulation = default_simulation_options();
  std::string out_dir;          ///< runs.csv (appended, resumable), table.md, plots
  bool progress = false;        ///< a progress line on stderr
  const std::atomic<bool>* stop = nullptr;
  SuiteRunner runner;           ///< empty: `workers` threads of this process run the jobs
  /// Every task and method the suite knows (cmd_suite fills them): the report is the folder's,
  /// so a task or method with runs in runs.csv is tabled after the command's own even when
  /// the command does not name it (empty: only the command's tasks and methods).
  std::vector<Task> known_tasks;
  std::vector<std::string> known_methods;
};

/// Runs every (task, method, seed) not already in out_dir/runs.csv, appending each finished
/// run and writing its final robot to out_dir/robots/, then writes the report (write_report()). A runs.csv from before held-out scores were
/// kept (no heldout column) is refused. Returns the number of runs executed in this call. When `stop` is set, the
/// runs in progress end within an evaluation and are not recorded; out_dir/.lock is removed.
/// out_dir/settings.json records options.simulation (its trial_seed is --trial-seed S) and
/// the trial-seed rule; when it exists and differs, run_suite throws std::invalid_argument
/// naming the options that differ, before running anything. A folder with runs but no
/// settings.json (a suite from before they were recorded) is continued with a warning on
/// stderr, and settings.json is written.
int run_suite(const SuiteOptions& options);

/// One line of out_dir/fidelity.csv: the fidelity check (check_fidelity()) of one run's final
/// robot on that run's own trials, the training ones and the held-out ones the suite scored it
/// on (so `heldout` is the suite's held-out score at the budget).
struct FidelityRecord {
  std::string task, method;
  std::uint64_t seed = 0;
  bool trustworthy = false;
  double score = 0;          ///< the training score the check measured (worst of the trials)
  double heldout = 0;        ///< held-out median at the suite's dt
  double dt2 = NAN, dt4 = NAN;  ///< held-out medians at dt/2 and dt/4
  double other_engine = NAN; ///< held-out median in the other engine (reported, not in the verdict)
  double min_retention = NAN;  ///< lowest retention of the variants in the verdict
  std::string reasons;       ///< why not trustworthy, joined by "; " (empty when it is)
};

/// Checks the final robot (out_dir/robots/) of every run of the options' tasks and methods,
/// seeds 1 to options.seeds, whose curve in out_dir/runs.csv reaches options.budget, with
/// check_fidelity() on that run's trials, `workers` checks at a time, and appends one line per
/// run to out_dir/fidelity.csv (resumable: runs already there are skipped; a stop ends it
/// between checks). out_dir/settings.json must describe options.simulation. Then rewrites the
/// report (and out_dir/fidelity.md, a table per task and method). Returns the number checked in this call.
int run_fidelity(const SuiteOptions& options);

/// Reads out_dir/fidelity.csv (missing: empty; a line cut by a kill is skipped).
std::vector<FidelityRecord> read_fidelity(const std::string& path);

/// Why `recorded` (the text of a settings.json) does not describe a suite with `simulation`,
/// with the options' names ("--trials: recorded 4, given 2"), or empty when it does. Throws
/// std::invalid_argument when the text is not such a record.
std::string settings_difference(const std::string& recorded, const SimulationOptions& simulation);
/// The text of out_dir/settings.json for `simulation`.
std::string settings_json(const SimulationOptions& simulation);

/// Reads out_dir/runs.csv. Missing file: empty. Throws std::invalid_argument for a file
/// from before held-out scores were kept (its header has no heldout column).
std::vector<RunRecord> read_runs(const std::string& path);
/// Writes, from the runs in out_dir/runs.csv (the first line of each task, method and seed
/// whose curve reaches options.budget; only tasks with every method and seed, the others
/// named in table.md with their counts): table.md (held-out medians with bootstrap intervals,
/// Mann-Whitney U against the peer and the best method, Holm-corrected over the table,
/// Vargha-Delaney A12), stats.csv (the same numbers), one SVG per task of the training
/// curves (TASK.svg) and of the held-out fixed-budget curves (TASK_fixed_budget.svg), the
/// fixed-target ECDF over tasks (ecdf.svg) and report.html with them.
void write_report(const SuiteOptions& options);

}  // namespace adam::suite
