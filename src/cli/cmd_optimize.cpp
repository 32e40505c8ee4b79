// adam optimize FILE --params phase[,amplitude,...]: NLopt refinement of a fixed morphology.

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

/// The script with the refined values appended as main-section settings, which override
/// everything else: body parts stay as the user wrote them.
ScriptSpec patched_script(const ScriptSpec& script, const RobotSpec& before, const RobotSpec& after) {
  ScriptSpec out = script;
  for (std::size_t i = 0; i < after.size(); ++i) {
    const HingeParams& a = after[i].params;
    const HingeParams& b = before[i].params;
    if (a.init_angle_deg != b.init_angle_deg) {
      ParamCall c;
      c.target = after[i].name;
      c.function = ParamCall::Function::InitAngle;
      c.args = {a.init_angle_deg};
      out.main.params.push_back(c);
    }
    if (a.phase_deg != b.phase_deg || a.amplitude_deg != b.amplitude_deg || a.frequency_hz != b.frequency_hz ||
        a.lo_stop_deg != b.lo_stop_deg || a.hi_stop_deg != b.hi_stop_deg || a.fmax != b.fmax) {
      ParamCall c;
      c.target = after[i].name;
      c.function = ParamCall::Function::Powered;
      c.args = {a.powered ? 1.0 : 0.0, a.lo_stop_deg, a.hi_stop_deg, a.fmax, a.amplitude_deg, a.frequency_hz,
                a.phase_deg};
      out.main.params.push_back(c);
    }
  }
  return out;
}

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

}  // namespace

int run_optimize(int argc, char** argv) {
  CLI::App app{"Refine the continuous oscillator parameters of a fixed morphology with NLopt.", "adam optimize"};
  std::string file, params = "phase", modules, out_path, trace_path;
  RefineOptions ro;
  SimulationFlags sim_flags;
  bool list = false, quiet = false, progress = false, force = false, debug = false;
  app.add_option("FILE", file, "Adam script of the robot to refine");
  app.add_option("--params", params,
                 "parameters to tune, comma-separated, with their search bounds (script units; closed-loop genes: "
                 "docs/controllers.md):" +
                     tuned_params_help())
      ->capture_default_str();
  app.add_option("--modules", modules, "comma-separated powered hinges to tune (default: all powered hinges)");
  app.add_option("--algorithm", ro.algorithm, "NLopt algorithm (see --list-algorithms)")->capture_default_str();
  app.add_option("--local-algorithm", ro.local_algorithm, "local method of G_MLSL_LDS")->capture_default_str();
  app.add_option("--evals,--budget", ro.max_evals, "evaluation budget (the start point counts; --budget: alias)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  ro.seed = 1;  // the convention's seed default (docs/cli.md), as evolve
  app.add_option("--seed", ro.seed, "seed of NLopt's random generator; the same seed gives the same result")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  // 8 trials, not evolve's 4: a tuner that evaluates neighbouring points of one body again
  // and again over-fits a small fixed set of starts. Measured on the quadruped's phases
  // (papers/refinement): with 4, 2 of 5 tuned gaits were trustworthy; with 8, 5 of 5.
  ro.simulation.trials = 8;
  add_simulation_options(app, ro.simulation, sim_flags);
  sim_flags.time->check(CLI::PositiveNumber);
  app.add_option("--out,-o", out_path, "write the refined robot here (default: standard output)");
  app.add_option("--trace", trace_path, "write every evaluation as CSV here");
  app.add_flag("--force", force, "overwrite existing --out/--trace files");
  app.add_flag("--list-algorithms", list, "list the NLopt algorithms and exit");
  auto* quiet_flag = app.add_flag("--quiet", quiet, "no progress line");
  app.add_flag("--progress", progress, "a progress line even when stderr is not a terminal")->excludes(quiet_flag);
  app.add_flag("--debug", debug, "print the parser's progress");
  bool json = false;
  app.add_flag("--json", json, "print the summary as one JSON object on standard output (needs --out)");
  int restarts = 1, threads = 0;
  app.add_option("--threads,--workers", threads,
                 "threads (0: all cores; --workers: alias): the restarts run in parallel, and when there are fewer "
                 "restarts than threads, each evaluation's trials too; results do not depend on it")
      ->check(CLI::Range(0, 4096))
      ->capture_default_str();
  MpiOptions mpi_options;
  app.add_option("--restarts", restarts,
                 "independent refinements: the first from the robot, the others from random points (seeds S+k); "
                 "the best wins")->check(CLI::Range(1, 100000))->capture_default_str();
  mpi_options.add_to(app, "run the restarts on the other MPI ranks", "its restart moves");
  if (int rc = parse_args(app, argc, argv); rc >= 0) return rc;
  if (mpi_options.refuse_without_flag("optimize")) return kExitUsage;
  std::unique_ptr<MpiCommand> mpi;
  mpi::Handlers handlers;
  const int cores = thread_count(threads);
  // --mpi: a rank runs one restart at a time, its evaluations' trials on --threads threads.
  // Rank 0 runs a restart itself only when no worker is left; a worker's restart ends when
  // rank 0 stops (Ctrl-C) and cancels it, keeping its best so far.
  handlers[mpi::kRefineKind] = refine_handler(cores, &g_stop);
  if (mpi_options.enabled && !list && !file.empty()) {
    mpi = std::make_unique<MpiCommand>("optimize", mpi_options.timeout_s, 1);
    if (mpi->worker()) {
      handlers[mpi::kRefineKind] = refine_handler(cores, mpi::job_stop());
      return mpi->serve(handlers);
    }
  }
  if (list) {
    for (const auto& a : refine_algorithms()) std::cout << a << "\n";
    return kExitOk;
  }
  if (file.empty()) return report_error(json, "adam optimize: FILE is required (run with --help for usage)", kExitUsage);
  if (json && out_path.empty())
    return report_error(json, "adam optimize: --json prints the summary on standard output: give the robot's file with --out",
                        kExitUsage);
  const int rc = guarded("optimize", [&] {
    const ScriptSpec script = load_script(file, debug);
    const RobotSpec robot = expand(script);
    // Every command that scores a robot validates it first (an intersecting robot is no robot).
    require_valid_robot(robot, ro.simulation.cube_size_m);
    std::vector<std::string> names;
    std::stringstream ss(modules);
    for (std::string m; std::getline(ss, m, ',');)
      if (!m.empty()) names.push_back(m);
    const ParameterMap map(robot, parse_tuned_params(params), names);
    // Before any evaluation: a folder that is not there would lose the whole run at the end.
    if (!out_path.empty()) refuse_existing(out_path, force), check_output_file("--out", out_path);
    if (!trace_path.empty()) refuse_existing(trace_path, force), check_output_file("--trace", trace_path);
    try {
      finish_simulation_options(ro.simulation, sim_flags, app);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(option_message(e.what()));
    }

    ProgressLine line;
    const bool show = !quiet && (progress || line.tty());
    const auto t0 = std::chrono::steady_clock::now();
    ro.on_eval = [&](const RefineEval& e) {
      if (!show) return;
      const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double rate = e.index / std::max(el, 1e-9);
      char text[256];
      std::snprintf(text, sizeof text, "%s: eval %d/%d  best %.4g m  %.2f evals/s  ETA %s", ro.algorithm.c_str(), e.index,
                    ro.max_evals, e.best, rate, duration((ro.max_evals - e.index) / std::max(rate, 1e-9)).c_str());
      line.update(text);
    };
    ro.stop = &g_stop;
    std::optional<StopOnSignals> signals;
    signals.emplace(g_stop, "adam optimize: stopping after this evaluation (the best so far is kept); signal again to abort");
    RefineResult r;
    std::vector<int> restart_of;  // with --restarts: the trace row's restart
    // Threads: restarts first (each restart is one thread's sequence of evaluations); threads
    // left over run the trials of each evaluation. Neither changes a result (a restart
    // depends only on (robot, settings, k), a trial only on (robot, options, k)).
    const int restart_threads = mpi ? 1 : std::min(cores, restarts);
    ro.trial_threads = mpi ? cores : std::max(1, cores / restart_threads);
    if (restarts == 1 && !mpi) {
      r = refine(robot, map, ro);
    } else {
      std::vector<RestartJob> jobs(static_cast<std::size_t>(restarts));
      for (int k = 0; k < restarts; ++k) {
        RestartJob& j = jobs[static_cast<std::size_t>(k)];
        j.robot = robot;
        j.params = params;
        j.modules = names;
        j.options = ro;
        j.options.on_eval = nullptr;
        j.options.stop = nullptr;
        j.restart = k;
      }
      std::vector<RefineResult> results(jobs.size());
      if (mpi) {
        std::vector<wire::Bytes> payloads;
        for (const RestartJob& j : jobs) payloads.push_back(encode_restart(j));
        int finished = 0;
        const auto out = mpi->farm(handlers).run(
            mpi::kRefineKind, payloads, std::vector<double>(jobs.size(), ro.max_evals),
            [&](std::size_t, const wire::Bytes&) {
              if (show) line.update(ro.algorithm + ": " + std::to_string(++finished) + "/" + std::to_string(restarts) + " restarts done");
            },
            &g_stop);
        for (std::size_t k = 0; k < out.size(); ++k)
          if (!out[k].empty()) results[k] = decode_refine_result(out[k]);
      } else if (restart_threads <= 1) {
        for (std::size_t k = 0; k < jobs.size() && !g_stop.load(); ++k) results[k] = run_restart(jobs[k], ro.on_eval, &g_stop);
      } else {
        // restart_threads threads take the restarts in order; results[k] is restart k's
        // wherever it ran. The progress line counts evaluations and restarts over all of them.
        std::mutex mu;
        int evals = 0, finished = 0;
        double best = 0;
        bool any = false;
        auto on_eval = [&](const RefineEval& e) {
          if (!show) return;
          std::lock_guard<std::mutex> lock(mu);
          ++evals;
          if (e.valid && (!any || e.fitness > best)) best = e.fitness, any = true;
          char text[256];
          std::snprintf(text, sizeof text, "%s: %d/%d evaluations, %d/%d restarts done, %d threads  best %.4g m",
                        ro.algorithm.c_str(), evals, ro.max_evals * restarts, finished, restarts, restart_threads, best);
          line.update(text);
        };
        parallel_for(
            jobs.size(), restart_threads,
            [&](std::size_t k) {
              results[k] = run_restart(jobs[k], on_eval, &g_stop);
              std::lock_guard<std::mutex> lock(mu);
              ++finished;
            },
            &g_stop);
      }
      std::vector<RefineResult> done;
      std::vector<int> index;
      for (std::size_t k = 0; k < results.size(); ++k)
        if (!results[k].trace.empty()) done.push_back(results[k]), index.push_back(static_cast<int>(k));
      if (done.empty()) {
        if (!g_stop.load()) throw std::runtime_error("no restart finished");
        line.end();
        std::cerr << "adam optimize: interrupted before a restart finished; nothing written\n";
        return kExitInterrupted;
      }
      r = done[best_restart(done)];
      int total = 0;
      std::vector<RefineEval> trace;
      for (std::size_t i = 0; i < done.size(); ++i) {
        total += done[i].evaluations;
        for (const RefineEval& e : done[i].trace) trace.push_back(e), restart_of.push_back(index[i]);
      }
      r.start_fitness = done[0].start_fitness;  // restart 0 starts from the robot
      r.trace = std::move(trace);
      r.evaluations = total;
      line.end();
      std::fprintf(stderr, "adam optimize: %zu restarts, the best is restart %d\n", done.size(),
                   index[best_restart(done)]);
    }
    signals.reset();
    line.end();
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    if (!trace_path.empty()) {
      std::ofstream t(trace_path);
      if (!t) throw std::runtime_error("cannot write " + trace_path);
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
      if (!t) throw std::runtime_error("cannot write " + trace_path);
    }
    ScriptSpec refined = patched_script(script, robot, r.best_robot);
    std::string text = write_script(refined);
    const bool kept = expand(parse_script(text, file)) == r.best_robot;
    if (!kept) text = write_robot(r.best_robot);  // never wrong
    // Provenance, as evolve's best.adam has it; the input's comments may now be false.
    {
      RunSettings as_run;
      as_run.simulation = ro.simulation;
      as_run.fitness = default_fitness(ro.simulation);  // what optimize scores: distance, or progress with targets
      std::ostringstream head;
      head << "// refined by adam optimize --params " << params << " --algorithm " << ro.algorithm << " --seed "
           << ro.seed << " from " << valid_utf8(input_name(file)) << ": " << r.evaluations << " evaluation"
           << (r.evaluations == 1 ? "" : "s") << ", fitness " << sig(r.start_fitness, 4) << " -> "
           << sig(r.best_fitness, 4) << " m (" << to_string(ro.simulation.statistic) << " of "
           << ro.simulation.trials << " trial" << (ro.simulation.trials == 1 ? "" : "s") << ")\n"
           << "// reproduce: " << simulate_command(as_run, "FILE") << "\n"
           << protocol_comment(as_run.fitness, as_run.simulation)
           << (kept ? "// the comments below are the input's: they describe the robot before these values changed\n"
                    : "// the input's comments are not kept: these parameters cannot be written as overrides of "
                      "its script\n");
      text = head.str() + text;
    }
    if (out_path.empty()) {
      std::cout << text;
    } else {
      const std::string tmp = out_path + ".tmp";
      {
        std::ofstream o(tmp);
        o << text;
        if (!o) throw std::runtime_error("cannot write " + tmp);
      }
      std::filesystem::rename(tmp, out_path);
    }
    // The training score is the best of many chaotic evaluations: report what the tuned robot
    // does on trials it was never selected on next to it.
    const double held_median = simulate_trials(r.best_robot, held_out_median(ro.simulation), cores).fitness;
    const bool interrupted = g_stop.load();
    if (json) {
      nlohmann::json j = {{"file", file},
                          {"out", out_path},
                          {"algorithm", ro.algorithm},
                          {"seed", ro.seed},
                          {"params", params},
                          {"values", map.dimension()},
                          {"evaluations", r.evaluations},
                          {"simulations", static_cast<long long>(r.evaluations) * ro.simulation.trials},
                          {"wall_time_s", wall},
                          {"threads", cores},
                          {"fitness", default_fitness(ro.simulation)},
                          {"score_unit", "m"},
                          {"start_score_m", r.start_fitness},
                          {"best_score_m", r.best_fitness},
                          {"held_out_median_m", held_median},
                          {"held_out_trials", 8},
                          {"status", r.status},
                          {"interrupted", interrupted}};
      if (!trace_path.empty()) j["trace"] = trace_path;
      if (map.reference_module() >= 0) j["reference_phase_module"] = robot[map.reference_module()].name;
      print_json(j);
    }
    std::cerr << "adam optimize: " << ro.algorithm << " (seed " << ro.seed << ") tuned " << map.dimension() << " value"
              << (map.dimension() == 1 ? "" : "s") << " (" << params << ") in " << r.evaluations << " evaluation"
              << (r.evaluations == 1 ? "" : "s") << " (" << static_cast<long long>(r.evaluations) * ro.simulation.trials
              << " simulation" << (r.evaluations * ro.simulation.trials == 1 ? "" : "s") << "), " << sig(wall, 3)
              << " s: fitness " << sig(r.start_fitness, 4) << " -> " << sig(r.best_fitness, 4) << " m (" << r.status
              << "); held-out median " << sig(held_median, 4) << " m over 8 trials";
    if (map.reference_module() >= 0) std::cerr << "; reference phase: " << robot[map.reference_module()].name;
    std::cerr << "\n";
    if (interrupted) {
      std::cerr << "adam optimize: interrupted after " << r.evaluations << " of " << ro.max_evals * restarts
                << " evaluations; the best robot so far is "
                << (out_path.empty() ? std::string("on standard output") : "in " + out_path)
                << (trace_path.empty() ? std::string() : ", the evaluations done in " + trace_path)
                << "; to continue, refine it again: adam optimize " << (out_path.empty() ? std::string("OUT.adam") : out_path)
                << " --params " << params << " --evals N --out OTHER.adam\n";
      return kExitInterrupted;
    }
    return kExitOk;
  }, json);
  return mpi ? mpi->finish(rc) : rc;
}

}  // namespace adam::cli
