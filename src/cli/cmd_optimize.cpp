// adam optimize FILE --params phase[,amplitude,...]: refinement of a fixed morphology by a
// continuous method (NLopt's, random sampling, the restricted GA or a pagmo2 peer).

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <nlohmann/json.hpp>

#include "adam/continuous_algorithm.hpp"
#include "adam/evolution_run.hpp"
#include "adam/protocol.hpp"
#include "adam/parallel.hpp"
#include "adam/progress_line.hpp"
#include "adam/refine.hpp"
#include "adam/refine_restarts.hpp"
#include "cli/commands.hpp"
#include "cli/common.hpp"
#include "cli/sim_options.hpp"
#include "adam/placement.hpp"
#include "adam/validation.hpp"
#include "cli/mpi_cli.hpp"

namespace adam::cli {
namespace {

std::atomic<bool> g_stop{false};

std::string slot_name(const RobotSpec& robot, const ParamSlot& s) {
  if (s.param == TunedParam::Weight) return robot[s.module].name + ".w" + std::to_string(s.index);
  return robot[s.module].name + "." + tuned_param_name(s.param);
}

/// The unit of a tuned parameter, as a column suffix (phase_deg, frequency_hz, fmax_nm).
const char* param_unit(TunedParam p) {
  switch (p) {
    case TunedParam::Frequency: return "hz";
    case TunedParam::Fmax: return "nm";
    case TunedParam::Coupling: return "per_s";
    case TunedParam::Feedback: return "rad_per_s";
    case TunedParam::Tau: return "s";
    case TunedParam::Bias:
    case TunedParam::Weight: return "1";
    default: return "deg";
  }
}

std::string duration(double s) {
  std::ostringstream o;
  if (s >= 3600)
    o << static_cast<int>(s / 3600) << "h" << std::setw(2) << std::setfill('0') << static_cast<int>(s / 60) % 60 << "m";
  else if (s >= 60)
    o << static_cast<int>(s / 60) << "m" << std::setw(2) << std::setfill('0') << static_cast<int>(s) % 60 << "s";
  else
    o << static_cast<int>(s) << "s";
  return o.str();
}

void refuse_existing(const std::string& path, bool force) {
  if (!force && std::filesystem::exists(path))
    throw std::invalid_argument(path + " exists; pass --force to overwrite it");
}

/// The command line of adam optimize.
struct OptimizeFlags {
  std::string file, params = "phase", modules, out_path, trace_path;
  RefineOptions ro;
  SimulationFlags sim_flags;
  bool list = false, quiet = false, progress = false, force = false, debug = false, json = false;
  int restarts = 1, threads = 0;
  MpiOptions mpi_options;
};

void add_optimize_options(CLI::App& app, OptimizeFlags& f) {
  RefineOptions& ro = f.ro;
  app.add_option("FILE", f.file, "Adam script of the robot to refine");
  app.add_option("--params", f.params,
                 "parameters to tune, comma-separated, with their search bounds (script units; closed-loop genes: "
                 "docs/controllers.md):" +
                     tuned_params_help())
      ->capture_default_str();
  app.add_option("--modules", f.modules, "comma-separated powered hinges to tune (default: all powered hinges)");
  app.add_option("--algorithm", ro.algorithm, "continuous method: an NLopt algorithm, random, ga (the restricted GA) or a pagmo2 peer (see --list-algorithms)")->capture_default_str();
  app.add_option("--local-algorithm", ro.local_algorithm, "local method of G_MLSL_LDS")->capture_default_str();
  app.add_option("--evals,--budget", ro.max_evals, "evaluation budget (the start point counts; --budget: alias)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  ro.seed = 1;  // the convention's seed default (docs/cli.md), as evolve
  app.add_option("--seed", ro.seed, "seed of NLopt's random generator; the same seed gives the same result")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  ro.simulation.trials = kTuningTrials;  // not evolve's 4 (adam/refine.hpp says why)
  add_simulation_options(app, ro.simulation, f.sim_flags);
  f.sim_flags.time->check(CLI::PositiveNumber);
  app.add_option("--out,-o", f.out_path, "write the refined robot here (default: standard output)");
  app.add_option("--trace", f.trace_path, "write every evaluation as CSV here");
  app.add_flag("--force", f.force, "overwrite existing --out/--trace files");
  app.add_flag("--list-algorithms", f.list, "list the continuous methods and exit");
  auto* quiet_flag = app.add_flag("--quiet", f.quiet, "no progress line");
  app.add_flag("--progress", f.progress, "a progress line even when stderr is not a terminal")->excludes(quiet_flag);
  app.add_flag("--debug", f.debug, "print the parser's progress");
  app.add_flag("--json", f.json, "print the summary as one JSON object on standard output (needs --out)");
  app.add_option("--threads,--workers", f.threads,
                 "threads (0: all cores; --workers: alias): the restarts run in parallel, and when there are fewer "
                 "restarts than threads, each evaluation's trials too; results do not depend on it")
      ->check(CLI::Range(0, 4096))->capture_default_str();
  app.add_option("--restarts", f.restarts,
                 "independent refinements: the first from the robot, the others from random points (seeds S+k); "
                 "the best wins")->check(CLI::Range(1, 100000))->capture_default_str();
  f.mpi_options.add_to(app, "run the restarts on the other MPI ranks", "its restart moves");
}

/// The progress line of a refinement.
struct Progress {
  ProgressLine line;
  bool show = false;
  std::chrono::steady_clock::time_point t0 = std::chrono::steady_clock::now();
};

/// Where the restarts run and what they report (the command's state while they run).
struct RestartRun {
  const OptimizeFlags& f;
  const RobotSpec& robot;
  const std::vector<std::string>& names;
  MpiCommand* mpi;
  mpi::Handlers& handlers;
  Progress& progress;
  int threads;  ///< restarts at a time on this rank
};

/// Restart k's job at k, each with the command's options (and no callbacks).
std::vector<RestartJob> restart_jobs(const RestartRun& run) {
  std::vector<RestartJob> jobs(static_cast<std::size_t>(run.f.restarts));
  for (int k = 0; k < run.f.restarts; ++k) {
    RestartJob& j = jobs[static_cast<std::size_t>(k)];
    j.robot = run.robot;
    j.params = run.f.params;
    j.modules = run.names;
    j.options = run.f.ro;
    j.options.on_eval = nullptr;
    j.options.stop = nullptr;
    j.restart = k;
  }
  return jobs;
}

/// --mpi: the restarts on the farm.
void run_restarts_mpi(const RestartRun& run, const std::vector<RestartJob>& jobs, std::vector<RefineResult>& results) {
  const RefineOptions& ro = run.f.ro;
  std::vector<wire::Bytes> payloads;
  for (const RestartJob& j : jobs) payloads.push_back(encode_restart(j));
  int finished = 0;
  const auto out = run.mpi->farm(run.handlers).run(
      mpi::kRefineKind, payloads, std::vector<double>(jobs.size(), ro.max_evals),
      [&](std::size_t, const wire::Bytes&) {
        if (run.progress.show)
          run.progress.line.update(ro.algorithm + ": " + std::to_string(++finished) + "/" + std::to_string(run.f.restarts) + " restarts done");
      },
      &g_stop);
  for (std::size_t k = 0; k < out.size(); ++k)
    if (!out[k].empty()) results[k] = decode_refine_result(out[k]);
}

/// run.threads threads take the restarts in order; results[k] is restart k's wherever it
/// ran. The progress line counts evaluations and restarts over all of them.
void run_restarts_in_parallel(const RestartRun& run, const std::vector<RestartJob>& jobs,
                              std::vector<RefineResult>& results) {
  const RefineOptions& ro = run.f.ro;
  std::mutex mu;
  int evals = 0, finished = 0;
  double best = 0;
  bool any = false;
  auto on_eval = [&](const RefineEval& e) {
    if (!run.progress.show) return;
    std::lock_guard<std::mutex> lock(mu);
    ++evals;
    if (e.valid && (!any || e.fitness > best)) best = e.fitness, any = true;
    char text[256];
    std::snprintf(text, sizeof text, "%s: %d/%d evaluations, %d/%d restarts done, %d threads  best %.4g m",
                  ro.algorithm.c_str(), evals, ro.max_evals * run.f.restarts, finished, run.f.restarts, run.threads, best);
    run.progress.line.update(text);
  };
  parallel_for(
      jobs.size(), run.threads,
      [&](std::size_t k) {
        results[k] = run_restart(jobs[k], on_eval, &g_stop);
        std::lock_guard<std::mutex> lock(mu);
        ++finished;
      },
      &g_stop);
}

/// Every restart's result, restart k's at k (an empty trace: it did not run).
std::vector<RefineResult> run_restarts(const RestartRun& run) {
  const std::vector<RestartJob> jobs = restart_jobs(run);
  std::vector<RefineResult> results(jobs.size());
  if (run.mpi) {
    run_restarts_mpi(run, jobs, results);
  } else if (run.threads <= 1) {
    for (std::size_t k = 0; k < jobs.size() && !g_stop.load(); ++k) results[k] = run_restart(jobs[k], run.f.ro.on_eval, &g_stop);
  } else {
    run_restarts_in_parallel(run, jobs, results);
  }
  return results;
}

/// --trace: every evaluation (with --restarts, each row's restart first).
void write_trace(const std::string& path, const RobotSpec& robot, const ParameterMap& map, const RefineResult& r,
                 const std::vector<int>& restart_of) {
  std::ofstream t(path);
  if (!t) throw std::runtime_error("cannot write " + path);
  t << (restart_of.empty() ? "" : "restart,") << "evaluation,fitness_m,valid,best_m";
  for (const auto& s : map.slots()) t << "," << slot_name(robot, s) << "_" << param_unit(s.param);
  t << ",reason\n";
  t << std::setprecision(17);
  for (std::size_t i = 0; i < r.trace.size(); ++i) {
    const RefineEval& e = r.trace[i];
    if (!restart_of.empty()) t << restart_of[i] << ",";
    t << e.index << "," << e.fitness << "," << (e.valid ? 1 : 0) << "," << e.best;
    for (double v : e.x) t << "," << v;
    t << "," << e.reason << "\n";
  }
  if (!t) throw std::runtime_error("cannot write " + path);
}

/// The refined robot's text: the input script with the new values as overrides (else the
/// robot written out), after a provenance header as evolve's best.adam has it.
std::string refined_text(const OptimizeFlags& f, const ScriptSpec& script, const RobotSpec& robot, const RefineResult& r) {
  const RefineOptions& ro = f.ro;
  std::string text = write_script(script_with_overrides(script, robot, r.best_robot));
  const bool kept = expand(parse_script(text, f.file)) == r.best_robot;
  if (!kept) text = write_robot(r.best_robot);  // never wrong
  // Provenance, as evolve's best.adam has it; the input's comments may now be false.
  RunSettings as_run;
  as_run.simulation = ro.simulation;
  as_run.fitness = default_fitness(ro.simulation);  // what optimize scores: distance, or progress with targets
  std::ostringstream head;
  head << "// refined by adam optimize --params " << f.params << " --algorithm " << ro.algorithm << " --seed "
       << ro.seed << " from " << valid_utf8(input_name(f.file)) << ": " << r.evaluations << " evaluation"
       << (r.evaluations == 1 ? "" : "s") << ", fitness " << sig(r.start_fitness, 4) << " -> "
       << sig(r.best_fitness, 4) << " m (" << to_string(ro.simulation.statistic) << " of "
       << ro.simulation.trials << " trial" << (ro.simulation.trials == 1 ? "" : "s") << ")\n"
       << "// reproduce: " << simulate_command(as_run, "FILE") << "\n"
       << protocol_comment(as_run.fitness, as_run.simulation)
       << (kept ? "// the comments below are the input's: they describe the robot before these values changed\n"
                : "// the input's comments are not kept: these parameters cannot be written as overrides of "
                  "its script\n");
  return head.str() + text;
}

/// The text on standard output, or in `path` (written to a temporary file, then renamed).
void write_output(const std::string& path, const std::string& text) {
  if (path.empty()) {
    std::cout << text;
    return;
  }
  const std::string tmp = path + ".tmp";
  {
    std::ofstream o(tmp);
    o << text;
    if (!o) throw std::runtime_error("cannot write " + tmp);
  }
  std::filesystem::rename(tmp, path);
}

/// What the summary says of a finished refinement.
struct Outcome {
  RefineResult r;
  double wall_s = 0;
  double held_median = 0;
  bool interrupted = false;
  int cores = 1;
};

void print_json_summary(const OptimizeFlags& f, const RobotSpec& robot, const ParameterMap& map, const Outcome& o) {
  const RefineOptions& ro = f.ro;
  const RefineResult& r = o.r;
  // In the order print_json prints them (nlohmann::json sorts keys).
  nlohmann::json j = {{"algorithm", ro.algorithm},
                      {"best_score_m", r.best_fitness},
                      {"evaluations", r.evaluations},
                      {"file", f.file},
                      {"fitness", default_fitness(ro.simulation)},
                      {"held_out_median_m", o.held_median},
                      {"held_out_trials", 8},
                      {"interrupted", o.interrupted},
                      {"out", f.out_path},
                      {"params", f.params},
                      {"score_unit", "m"},
                      {"seed", ro.seed},
                      {"simulations", static_cast<long long>(r.evaluations) * ro.simulation.trials},
                      {"start_score_m", r.start_fitness},
                      {"status", r.status},
                      {"threads", o.cores},
                      {"values", map.dimension()},
                      {"wall_time_s", o.wall_s}};
  if (!f.trace_path.empty()) j["trace"] = f.trace_path;
  if (map.reference_module() >= 0) j["reference_phase_module"] = robot[map.reference_module()].name;
  print_json(j);
}

/// The summary on stderr (and, interrupted, how to go on); returns the exit code.
int report_outcome(const OptimizeFlags& f, const RobotSpec& robot, const ParameterMap& map, const Outcome& o) {
  const RefineOptions& ro = f.ro;
  const RefineResult& r = o.r;
  std::cerr << "adam optimize: " << ro.algorithm << " (seed " << ro.seed << ") tuned " << map.dimension() << " value"
            << (map.dimension() == 1 ? "" : "s") << " (" << f.params << ") in " << r.evaluations << " evaluation"
            << (r.evaluations == 1 ? "" : "s") << " (" << static_cast<long long>(r.evaluations) * ro.simulation.trials
            << " simulation" << (r.evaluations * ro.simulation.trials == 1 ? "" : "s") << "), " << sig(o.wall_s, 3)
            << " s: fitness " << sig(r.start_fitness, 4) << " -> " << sig(r.best_fitness, 4) << " m (" << r.status
            << "); held-out median " << sig(o.held_median, 4) << " m over " << kHeldOutTrials << " trials";
  if (map.reference_module() >= 0) std::cerr << "; reference phase: " << robot[map.reference_module()].name;
  std::cerr << "\n";
  if (o.interrupted) {
    std::cerr << "adam optimize: interrupted after " << r.evaluations << " of " << ro.max_evals * f.restarts
              << " evaluations; the best robot so far is "
              << (f.out_path.empty() ? std::string("on standard output") : "in " + f.out_path)
              << (f.trace_path.empty() ? std::string() : ", the evaluations done in " + f.trace_path)
              << "; to continue, refine it again: adam optimize " << (f.out_path.empty() ? std::string("OUT.adam") : f.out_path)
              << " --params " << f.params << " --evals N --out OTHER.adam\n";
    return kExitInterrupted;
  }
  return kExitOk;
}

/// Refines the robot of FILE and reports it.
int optimize(OptimizeFlags& f, CLI::App& app, MpiCommand* mpi, mpi::Handlers& handlers, int cores) {
  RefineOptions& ro = f.ro;
  const ScriptSpec script = load_script(f.file, f.debug);
  const RobotSpec robot = expand(script);
  // Every command that scores a robot validates it first (an intersecting robot is no robot).
  require_valid_robot(robot, ro.simulation.cube_size_m);
  std::vector<std::string> names;
  std::stringstream ss(f.modules);
  for (std::string m; std::getline(ss, m, ',');)
    if (!m.empty()) names.push_back(m);
  const ParameterMap map(robot, parse_tuned_params(f.params), names);
  // Before any evaluation: a folder that is not there would lose the whole run at the end.
  if (!f.out_path.empty()) refuse_existing(f.out_path, f.force), check_output_file("--out", f.out_path);
  if (!f.trace_path.empty()) refuse_existing(f.trace_path, f.force), check_output_file("--trace", f.trace_path);
  try {
    finish_simulation_options(ro.simulation, f.sim_flags, app);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(option_message(e.what()));
  }

  Progress progress;
  progress.show = !f.quiet && (f.progress || progress.line.tty());
  ro.on_eval = [&](const RefineEval& e) {
    if (!progress.show) return;
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - progress.t0).count();
    const double rate = e.index / std::max(el, 1e-9);
    char text[256];
    std::snprintf(text, sizeof text, "%s: eval %d/%d  best %.4g m  %.2f evals/s  ETA %s", ro.algorithm.c_str(), e.index,
                  ro.max_evals, e.best, rate, duration((ro.max_evals - e.index) / std::max(rate, 1e-9)).c_str());
    progress.line.update(text);
  };
  ro.stop = &g_stop;
  std::optional<StopOnSignals> signals;
  signals.emplace(g_stop, "adam optimize: stopping after this evaluation (the best so far is kept); signal again to abort");
  Outcome o;
  o.cores = cores;
  std::vector<int> restart_of;  // with --restarts: the trace row's restart
  // Threads: restarts first (each restart is one thread's sequence of evaluations); threads
  // left over run the trials of each evaluation. Neither changes a result (a restart
  // depends only on (robot, settings, k), a trial only on (robot, options, k)).
  const int restart_threads = mpi ? 1 : std::min(cores, f.restarts);
  ro.trial_threads = mpi ? cores : std::max(1, cores / restart_threads);
  if (f.restarts == 1 && !mpi) {
    o.r = refine(robot, map, ro);
  } else {
    const std::optional<CombinedRestarts> c =
        combine_restarts(run_restarts({f, robot, names, mpi, handlers, progress, restart_threads}));
    if (!c) {
      if (!g_stop.load()) throw std::runtime_error("no restart finished");
      progress.line.end();
      std::cerr << "adam optimize: interrupted before a restart finished; nothing written\n";
      return kExitInterrupted;
    }
    o.r = c->result;
    restart_of = c->restart_of;
    progress.line.end();
    std::fprintf(stderr, "adam optimize: %zu restarts, the best is restart %d\n", c->finished, c->best);
  }
  signals.reset();
  progress.line.end();
  o.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - progress.t0).count();

  if (!f.trace_path.empty()) write_trace(f.trace_path, robot, map, o.r, restart_of);
  write_output(f.out_path, refined_text(f, script, robot, o.r));
  // The training score is the best of many chaotic evaluations: report what the tuned robot
  // does on trials it was never selected on next to it.
  o.held_median = simulate_trials(o.r.best_robot, held_out_median(ro.simulation), cores).fitness;
  o.interrupted = g_stop.load();
  if (f.json) print_json_summary(f, robot, map, o);
  return report_outcome(f, robot, map, o);
}

}  // namespace

int run_optimize(int argc, char** argv) {
  CLI::App app{"Refine the continuous oscillator parameters of a fixed morphology (NLopt by default).", "adam optimize"};
  OptimizeFlags f;
  add_optimize_options(app, f);
  if (int rc = parse_args(app, argc, argv); rc >= 0) return rc;
  if (f.mpi_options.refuse_without_flag("optimize")) return kExitUsage;
  std::unique_ptr<MpiCommand> mpi;
  mpi::Handlers handlers;
  const int cores = thread_count(f.threads);
  // --mpi: a rank runs one restart at a time, its evaluations' trials on --threads threads.
  // Rank 0 runs a restart itself only when no worker is left; a worker's restart ends when
  // rank 0 stops (Ctrl-C) and cancels it, keeping its best so far.
  handlers[mpi::kRefineKind] = refine_handler(cores, &g_stop);
  if (f.mpi_options.enabled && !f.list && !f.file.empty()) {
    mpi = std::make_unique<MpiCommand>("optimize", f.mpi_options.timeout_s, 1);
    if (mpi->worker()) {
      handlers[mpi::kRefineKind] = refine_handler(cores, mpi::job_stop());
      return mpi->serve(handlers);
    }
  }
  if (f.list) {
    for (const auto& a : continuous_algorithm_names()) std::cout << a << "\n";
    return kExitOk;
  }
  if (f.file.empty()) return report_error(f.json, "adam optimize: FILE is required (run with --help for usage)", kExitUsage);
  if (f.json && f.out_path.empty())
    return report_error(f.json, "adam optimize: --json prints the summary on standard output: give the robot's file with --out",
                        kExitUsage);
  const int rc = guarded("optimize", [&] { return optimize(f, app, mpi.get(), handlers, cores); }, f.json);
  return mpi ? mpi->finish(rc) : rc;
}

}  // namespace adam::cli
