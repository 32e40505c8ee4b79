// adam bench suite: the refinement benchmark suite (benchmarks/suite.hpp). Resumable: runs
// already in OUT/runs.csv are skipped, so an interrupted suite continues where it stopped.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include "cli/commands.hpp"
#include "cli/common.hpp"
#include "cli/mpi_cli.hpp"
#include "cli/sim_options.hpp"

#if ADAM_HAVE_SUITE
#include "suite.hpp"
#endif

namespace adam::cli {
namespace {

std::atomic<bool> g_suite_stop{false};

/// A new results folder for a suite given no --out: runs/suite-YYYYMMDD-HHMMSS.
std::string default_suite_folder() {
  char stamp[32];
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  localtime_r(&now, &tm);
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", &tm);
  const std::string base = std::string("runs/suite-") + stamp;
  std::string dir = base;
  for (int k = 2; std::filesystem::exists(dir); ++k) dir = base + "-" + std::to_string(k);
  return dir;
}

#if ADAM_HAVE_SUITE
#if ADAM_HAVE_SUITE
// --mpi: a job is one whole (task, method, seed) run; rank 0 appends the records.
wire::Bytes encode_job(const suite::SuiteJob& j) {
  wire::Writer w;
  w.str(j.task.name);
  w.str(j.task.script);
  w.str(j.task.params);
  w.f64(j.task.time_s);
  w.f64(j.task.target_distance_m);
  w.str(j.task.terrain);
  w.str(j.method);
  w.u64(j.seed);
  w.i32(j.budget);
  wire::put(w, j.simulation);
  return w.take();
}

/// One run; `stop` ends it within an evaluation (on a worker rank: mpi::job_stop(), set
/// when rank 0 stops and cancels its jobs; the record is then kInterrupted and dropped).
wire::Bytes run_job(const wire::Bytes& in, const std::atomic<bool>* stop) {
  wire::Reader r(in);
  suite::Task t;
  t.name = r.str();
  t.script = r.str();
  t.params = r.str();
  t.time_s = r.f64();
  t.target_distance_m = r.f64();
  t.terrain = r.str();
  const std::string method = r.str();
  const std::uint64_t seed = r.u64();
  const int budget = r.i32();
  const SimulationOptions simulation = wire::get_simulation_options(r);
  r.expect_end();
  const suite::RunRecord rec = suite::run_one(t, method, seed, budget, simulation, stop);
  wire::Writer w;
  w.str(rec.task);
  w.str(rec.method);
  w.u64(rec.seed);
  w.u64(rec.best.size());
  for (double b : rec.best) w.f64(b);
  w.f64(rec.start_fitness);
  w.f64(rec.wall_s);
  w.str(rec.status);
  w.str(rec.robot);
  w.u64(rec.heldout.size());
  for (const auto& [budget, score] : rec.heldout) {
    w.i32(budget);
    w.f64(score);
  }
  return w.take();
}

suite::RunRecord decode_record(const wire::Bytes& in) {
  wire::Reader r(in);
  suite::RunRecord rec;
  rec.task = r.str();
  rec.method = r.str();
  rec.seed = r.u64();
  const std::uint64_t n = r.u64();
  if (n > in.size()) throw wire::FormatError("suite record: " + std::to_string(n) + " scores in a short message");
  for (std::uint64_t i = 0; i < n; ++i) rec.best.push_back(r.f64());
  rec.start_fitness = r.f64();
  rec.wall_s = r.f64();
  rec.status = r.str();
  rec.robot = r.str();
  const std::uint64_t h = r.u64();
  if (h > in.size()) throw wire::FormatError("suite record: " + std::to_string(h) + " held-out scores in a short message");
  for (std::uint64_t i = 0; i < h; ++i) {
    const int budget = r.i32();
    rec.heldout.emplace_back(budget, r.f64());
  }
  r.expect_end();
  return rec;
}
#endif

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string x; std::getline(ss, x, ',');)
    if (!x.empty()) out.push_back(x);
  return out;
}
#endif

}  // namespace

int run_bench_suite(int argc, char** argv) {
#if !ADAM_HAVE_SUITE
  (void)argc;
  (void)argv;
  std::cerr << "adam bench suite: this adam was built without benchmarks (ADAM_BUILD_BENCHMARKS=OFF)\n";
  return kExitFailure;
#else
  CLI::App app{"Refinement suite: tasks x methods x seeds at equal evaluation budgets (docs/refinement.md).",
               "adam bench suite"};
  std::string out, data = "data", tasks, methods;
  int seeds = 15, budget = 200, workers = 0;
  SimulationOptions simulation = default_simulation_options();
  SimulationFlags sim_flags;
  bool quiet = false, progress = false, report_only = false, list = false, fidelity = false;
  app.add_option("--out,-o", out,
                 "results folder; runs.csv is appended, so the same --out continues an interrupted suite (default: a "
                 "new folder runs/suite-DATE-TIME)");
  app.add_option("--data", data, "folder of the task robots")->capture_default_str();
  app.add_option("--tasks", tasks, "comma-separated tasks (default: all; see --list)");
  app.add_option("--methods", methods, "comma-separated methods (default: all; see --list)");
  app.add_option("--seeds", seeds,
                 "seeds per task and method (each draws its own training and held-out trials); 15 is the least for "
                 "the tests of table.md to find a difference after Holm's correction")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--evals,--budget", budget,
                 "evaluations per run (--budget: alias); each is --trials simulations, and the best-so-far solution "
                 "is scored on 8 held-out trials at 1, 2, 5, 10, ... evaluations and at the budget")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  add_simulation_options(app, simulation, sim_flags);
  sim_flags.time->check(CLI::PositiveNumber);
  sim_flags.time->description("measured simulated time per trial (s), after settling; papers/refinement/results used 12");
  app.get_option("--trial-seed")
      ->description("seed S of the trials' perturbations: run seed k (1 to --seeds) uses trial seed S + k - 1, so "
                    "every run seed draws its own trials");
  app.add_option("--threads,--workers", workers, "parallel runs (0: all cores; --workers: alias)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_flag("--report-only", report_only, "only rewrite table.md and the plots from runs.csv");
  app.add_flag("--fidelity", fidelity,
               "no new runs: check the final robot of every run in --out with adam fidelity (the run's own trials; "
               "dt/2, dt/4, the other engine) into fidelity.csv and fidelity.md; resumable")
      ->excludes("--report-only");
  app.add_flag("--list", list, "list tasks and methods and exit");
  auto* quiet_flag = app.add_flag("--quiet", quiet, "no progress line");
  app.add_flag("--progress", progress, "progress even when stderr is not a terminal (a line per finished run)")
      ->excludes(quiet_flag);
  MpiOptions mpi_options;
  mpi_options.add_to(app, "run the (task, method, seed) runs on the other MPI ranks", "its runs move");
  if (int rc = parse_args(app, argc, argv); rc >= 0) return rc;
  if (mpi_options.refuse_without_flag("bench suite")) return kExitUsage;
  std::unique_ptr<MpiCommand> mpi;
  mpi::Handlers handlers;
  // Rank 0 runs a job itself only when no worker is left: its stop is the suite's.
  handlers[mpi::kSuiteRunKind] = [](const wire::Bytes& in) { return run_job(in, &g_suite_stop); };
  if (mpi_options.enabled && !list && !report_only && !fidelity) {
    mpi = std::make_unique<MpiCommand>("bench suite", mpi_options.timeout_s, 1);
    if (mpi->worker()) {
      handlers[mpi::kSuiteRunKind] = [](const wire::Bytes& in) { return run_job(in, mpi::job_stop()); };
      return mpi->serve(handlers);
    }
  }
  const int rc = guarded("bench suite", [&] {
    const bool out_given = !out.empty();
    if (!out_given && report_only) throw std::invalid_argument("--report-only rewrites the tables of a results folder: give it with --out");
    if (!out_given && fidelity) throw std::invalid_argument("--fidelity checks the robots of a results folder: give it with --out");
    if (!out_given && !list) out = default_suite_folder();
    suite::SuiteOptions o;
    o.out_dir = out;
    o.seeds = seeds;
    o.budget = budget;
    o.workers = workers;
    o.progress = progress || (!quiet && isatty(STDERR_FILENO));
    o.report_budgets.clear();
    for (int b : {50, 100, 200, 500})
      if (b <= budget) o.report_budgets.push_back(b);
    if (o.report_budgets.empty() || o.report_budgets.back() != budget) o.report_budgets.push_back(budget);
    try {
      finish_simulation_options(simulation, sim_flags, app);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(option_message(e.what()));
    }
    o.simulation = simulation;
    const auto all_tasks = suite::default_tasks(data, simulation.time_s);
    const auto closed_loop = suite::closed_loop_tasks(data, simulation.time_s);
    const auto all_methods = suite::default_methods();
    if (list) {
      for (const auto& t : all_tasks) std::cout << "task   " << t.name << "  (" << t.script << ", " << t.params << ")\n";
      for (const auto& t : closed_loop) {
        std::cout << "task   " << t.name << "  (" << t.script << ", " << t.params;
        if (t.target_distance_m > 0) std::cout << ", --target " << t.target_distance_m;
        if (!t.terrain.empty()) std::cout << ", --terrain " << t.terrain;
        std::cout << "; closed loop, only when named)\n";
      }
      for (const auto& m : all_methods) std::cout << "method " << m << "\n";
      return kExitOk;
    }
    for (const std::string& name : tasks.empty() ? std::vector<std::string>{} : split(tasks)) {
      bool found = false;
      for (const auto* list : {&all_tasks, &closed_loop})
        for (const auto& t : *list)
          if (t.name == name) o.tasks.push_back(t), found = true;
      if (!found) throw std::invalid_argument("unknown task '" + name + "' (see --list)");
    }
    if (o.tasks.empty()) o.tasks = all_tasks;
    o.methods = methods.empty() ? all_methods : split(methods);
    for (const auto& m : o.methods)
      if (std::find(all_methods.begin(), all_methods.end(), m) == all_methods.end())
        throw std::invalid_argument("unknown method '" + m + "' (see --list)");
    // Outside the clone, data/ is not there: say which option finds the task robots.
    for (const auto& t : o.tasks)
      if (!report_only && !std::filesystem::exists(t.script))
        throw std::invalid_argument("task " + t.name + ": no script " + t.script + " (the task robots are read from "
                                    "--data, default data/ in the current folder: give --data CLONE/data)");
    o.known_tasks = all_tasks;
    o.known_tasks.insert(o.known_tasks.end(), closed_loop.begin(), closed_loop.end());
    o.known_methods = all_methods;
    if (report_only) {
      suite::write_report(o);
      std::cout << out << "/table.md\n";
      return kExitOk;
    }
    if (!out_given) std::cerr << "adam bench suite: no --out given; the results go to " << out << "\n";
    o.stop = &g_suite_stop;
    if (fidelity) {
      if (mpi_options.enabled) throw std::invalid_argument("--fidelity runs its checks on this machine (--workers): drop --mpi");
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
    if (mpi) {
      mpi::Farm& farm = mpi->farm(handlers);
      o.runner = [&farm](const std::vector<suite::SuiteJob>& jobs,
                         const std::function<void(std::size_t, const suite::RunRecord&)>& done) {
        std::vector<wire::Bytes> payloads;
        std::vector<double> units;
        for (const suite::SuiteJob& j : jobs) {
          payloads.push_back(encode_job(j));
          units.push_back(j.budget);
        }
        farm.run(mpi::kSuiteRunKind, payloads, units,
                 [&](std::size_t i, const wire::Bytes& b) { done(i, decode_record(b)); }, &g_suite_stop);
      };
    }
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
  });
  return mpi ? mpi->finish(rc) : rc;
#endif
}

}  // namespace adam::cli
