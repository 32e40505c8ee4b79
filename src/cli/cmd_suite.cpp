// adam bench suite: the refinement benchmark suite (optim/suite, adam/suite.hpp). Resumable: runs
// already in OUT/runs.csv are skipped, so an interrupted suite continues where it stopped.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include "adam/suite.hpp"
#include "adam/suite_farm.hpp"
#include "cli/commands.hpp"
#include "cli/common.hpp"
#include "cli/mpi_cli.hpp"
#include "cli/sim_options.hpp"

namespace adam::cli {
namespace {

std::atomic<bool> g_suite_stop{false};

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string x; std::getline(ss, x, ',');)
    if (!x.empty()) out.push_back(x);
  return out;
}

/// The command's flags.
struct SuiteFlags {
  std::string out, data = "data", tasks, methods;
  int seeds = 15, budget = 200, workers = 0;
  SimulationOptions simulation = default_simulation_options();
  SimulationFlags sim_flags;
  bool quiet = false, progress = false, report_only = false, list = false, fidelity = false;
};

void add_suite_flags(CLI::App& app, SuiteFlags& f) {
  app.add_option("--out,-o", f.out,
                 "results folder; runs.csv is appended, so the same --out continues an interrupted suite (default: a "
                 "new folder runs/suite-DATE-TIME)");
  app.add_option("--data", f.data, "folder of the task robots")->capture_default_str();
  app.add_option("--tasks", f.tasks, "comma-separated tasks (default: all; see --list)");
  app.add_option("--methods", f.methods, "comma-separated methods (default: all; see --list)");
  app.add_option("--seeds", f.seeds,
                 "seeds per task and method (each draws its own training and held-out trials); 15 is the least for "
                 "the tests of table.md to find a difference after Holm's correction")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--evals,--budget", f.budget,
                 "evaluations per run (--budget: alias); each is --trials simulations, and the best-so-far solution "
                 "is scored on " + std::to_string(kHeldOutTrials) +
                     " held-out trials at 1, 2, 5, 10, ... evaluations and at the budget")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  add_simulation_options(app, f.simulation, f.sim_flags);
  f.sim_flags.time->check(CLI::PositiveNumber);
  f.sim_flags.time->description("measured simulated time per trial (s), after settling; papers/refinement/results used 12");
  app.get_option("--trial-seed")
      ->description("seed S of the trials' perturbations: run seed k (1 to --seeds) uses trial seed S + k - 1, so "
                    "every run seed draws its own trials");
  app.add_option("--threads,--workers", f.workers, "parallel runs (0: all cores; --workers: alias)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_flag("--report-only", f.report_only, "only rewrite table.md and the plots from runs.csv");
  app.add_flag("--fidelity", f.fidelity,
               "no new runs: check the final robot of every run in --out with adam fidelity (the run's own trials; "
               "dt/2, dt/4, the other engine) into fidelity.csv and fidelity.md; resumable")
      ->excludes("--report-only");
  app.add_flag("--list", f.list, "list tasks and methods and exit");
  auto* quiet_flag = app.add_flag("--quiet", f.quiet, "no progress line");
  app.add_flag("--progress", f.progress, "progress even when stderr is not a terminal (a line per finished run)")
      ->excludes(quiet_flag);
}

/// --list: every task (the closed-loop ones with their environment) and method.
void print_list(const std::vector<suite::Task>& all_tasks, const std::vector<suite::Task>& closed_loop,
                const std::vector<std::string>& all_methods) {
  for (const auto& t : all_tasks) std::cout << "task   " << t.name << "  (" << t.script << ", " << t.params << ")\n";
  for (const auto& t : closed_loop) {
    std::cout << "task   " << t.name << "  (" << t.script << ", " << t.params;
    if (t.target_distance_m > 0) std::cout << ", --target " << t.target_distance_m;
    if (!t.terrain.empty()) std::cout << ", --terrain " << t.terrain;
    std::cout << "; closed loop, only when named)\n";
  }
  for (const auto& m : all_methods) std::cout << "method " << m << "\n";
}

/// The tasks and methods --tasks and --methods name (default: the default tasks, every method),
/// and every one the suite knows (for the report).
void select(suite::SuiteOptions& o, const SuiteFlags& f, const std::vector<suite::Task>& all_tasks,
            const std::vector<suite::Task>& closed_loop, const std::vector<std::string>& all_methods) {
  for (const std::string& name : f.tasks.empty() ? std::vector<std::string>{} : split(f.tasks)) {
    bool found = false;
    for (const auto* list : {&all_tasks, &closed_loop})
      for (const auto& t : *list)
        if (t.name == name) o.tasks.push_back(t), found = true;
    if (!found) throw std::invalid_argument("unknown task '" + name + "' (see --list)");
  }
  if (o.tasks.empty()) o.tasks = all_tasks;
  o.methods = f.methods.empty() ? all_methods : split(f.methods);
  for (const auto& m : o.methods)
    if (std::find(all_methods.begin(), all_methods.end(), m) == all_methods.end())
      throw std::invalid_argument("unknown method '" + m + "' (see --list)");
  // Outside the clone, data/ is not there: say which option finds the task robots.
  for (const auto& t : o.tasks)
    if (!f.report_only && !std::filesystem::exists(t.script))
      throw std::invalid_argument("task " + t.name + ": no script " + t.script + " (the task robots are read from "
                                  "--data, default data/ in the current folder: give --data CLONE/data)");
  o.known_tasks = all_tasks;
  o.known_tasks.insert(o.known_tasks.end(), closed_loop.begin(), closed_loop.end());
  o.known_methods = all_methods;
}

/// --fidelity: the checks of the folder's robots (not with --mpi).
int check_robots(const suite::SuiteOptions& o, const std::string& out, bool mpi) {
  if (mpi) throw std::invalid_argument("--fidelity runs its checks on this machine (--workers): drop --mpi");
  int n = 0;
  {
    StopOnSignals signals(g_suite_stop, "adam bench suite: stopping the fidelity checks (finished ones are kept); "
                                        "signal again to abort");
    n = suite::run_fidelity(o);
  }
  std::cout << n << " robot" << (n == 1 ? "" : "s") << " checked; results in " << out << "/fidelity.csv, table in "
            << out << "/fidelity.md\n";
  if (g_suite_stop.load()) {
    std::cerr << "adam bench suite: interrupted; the finished checks are in " << out
              << "/fidelity.csv; the same command continues them\n";
    return kExitInterrupted;
  }
  return kExitOk;
}

/// The runs, then what the user reads: where the results are, how to continue after a stop.
int run_cells(const suite::SuiteOptions& o, const std::string& out, bool out_given, int argc, char** argv) {
  int n = 0;
  {
    StopOnSignals signals(g_suite_stop, "adam bench suite: stopping the runs in progress (finished runs are kept); "
                                        "signal again to abort");
    n = suite::run_suite(o);
  }
  std::cout << n << " run" << (n == 1 ? "" : "s") << " done; results in " << out << "/runs.csv, table in " << out
            << "/table.md\n";
  if (g_suite_stop.load()) {
    // The same command with this --out continues: finished runs are skipped.
    std::string again = "adam bench suite";
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (a == "--quiet") continue;
      again += " " + a;
    }
    if (!out_given) again += " --out " + out;
    std::cerr << "adam bench suite: interrupted; the runs in progress were dropped, the finished ones are in "
              << out << "/runs.csv; continue with: " << again << "\n";
    return kExitInterrupted;
  }
  return kExitOk;
}

}  // namespace

int run_bench_suite(int argc, char** argv) {
  CLI::App app{"Refinement suite: tasks x methods x seeds at equal evaluation budgets (docs/refinement.md).",
               "adam bench suite"};
  SuiteFlags f;
  add_suite_flags(app, f);
  MpiOptions mpi_options;
  mpi_options.add_to(app, "run the (task, method, seed) runs on the other MPI ranks", "its runs move");
  if (int rc = parse_args(app, argc, argv); rc >= 0) return rc;
  if (mpi_options.refuse_without_flag("bench suite")) return kExitUsage;
  std::unique_ptr<MpiCommand> mpi;
  mpi::Handlers handlers;
  // Rank 0 runs a job itself only when no worker is left: its stop is the suite's.
  handlers[mpi::kSuiteRunKind] = [](const wire::Bytes& in) { return suite::run_encoded_job(in, &g_suite_stop); };
  if (mpi_options.enabled && !f.list && !f.report_only && !f.fidelity) {
    mpi = std::make_unique<MpiCommand>("bench suite", mpi_options.timeout_s, 1);
    if (mpi->worker()) {
      handlers[mpi::kSuiteRunKind] = [](const wire::Bytes& in) { return suite::run_encoded_job(in, mpi::job_stop()); };
      return mpi->serve(handlers);
    }
  }
  const int rc = guarded("bench suite", [&] {
    std::string& out = f.out;
    const bool out_given = !out.empty();
    if (!out_given && f.report_only) throw std::invalid_argument("--report-only rewrites the tables of a results folder: give it with --out");
    if (!out_given && f.fidelity) throw std::invalid_argument("--fidelity checks the robots of a results folder: give it with --out");
    if (!out_given && !f.list) out = default_out_folder("suite");
    suite::SuiteOptions o;
    o.out_dir = out;
    o.seeds = f.seeds;
    o.budget = f.budget;
    o.workers = f.workers;
    o.progress = f.progress || (!f.quiet && isatty(STDERR_FILENO));
    o.report_budgets = suite::report_budgets(f.budget);
    try {
      finish_simulation_options(f.simulation, f.sim_flags, app);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(option_message(e.what()));
    }
    o.simulation = f.simulation;
    const auto all_tasks = suite::default_tasks(f.data, f.simulation.time_s);
    const auto closed_loop = suite::closed_loop_tasks(f.data, f.simulation.time_s);
    const auto all_methods = suite::default_methods();
    if (f.list) {
      print_list(all_tasks, closed_loop, all_methods);
      return kExitOk;
    }
    select(o, f, all_tasks, closed_loop, all_methods);
    if (f.report_only) {
      suite::write_report(o);
      std::cout << out << "/table.md\n";
      return kExitOk;
    }
    if (!out_given) std::cerr << "adam bench suite: no --out given; the results go to " << out << "\n";
    o.stop = &g_suite_stop;
    if (f.fidelity) return check_robots(o, out, mpi_options.enabled);
    if (mpi) o.runner = suite::farm_runner(mpi->farm(handlers), &g_suite_stop);
    return run_cells(o, out, out_given, argc, argv);
  });
  return mpi ? mpi->finish(rc) : rc;
}

}  // namespace adam::cli
