// adam bench sim [--json] [--steps N] [--repeats R]: simulation throughput of Adam against
// raw ODE and MuJoCo on the benchmark robots (the measuring code is adam_sim_measure in
// src/sim/measure, adam/sim_measure.hpp). adam bench accuracy [--json] [--time T] [--trials K]
// [--svg FILE]: error against cost of the engine configurations (adam/accuracy.hpp).
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <string>
#include <algorithm>
#include <nlohmann/json.hpp>

#include "adam/accuracy.hpp"
#include "adam/parallel.hpp"
#include "adam/sim_measure.hpp"
#include "cli/commands.hpp"
#include "cli/common.hpp"

namespace adam::cli {
namespace {

/// The flags of `bench accuracy`.
struct AccuracyFlags {
  double time_s = 0.5;
  int trials = 4;
  int threads = 2;
  std::string svg;
};

/// Runs `fn` and, with --json, turns what it throws into the error object on standard output.
template <class Fn>
int json_guarded(bool json, const std::function<int(const std::string&, int)>& json_error, Fn&& fn) {
  if (!json) {
    fn();
    return kExitOk;
  }
  try {
    fn();
  } catch (const std::invalid_argument& e) {
    return json_error(e.what(), kExitUsage);
  } catch (const std::exception& e) {
    return json_error(e.what(), kExitFailure);
  }
  return kExitOk;
}

int bench_accuracy(bool json, const AccuracyFlags& a, const std::function<int(const std::string&, int)>& json_error) {
  return guarded("bench accuracy", [&] {
    bench::AccuracyReport report;
    auto measure = [&] {
      // A folder that is not there would lose minutes of measurement at the end: refuse it first.
      if (!a.svg.empty()) check_output_file("--svg", a.svg);
      std::vector<std::string> notes;
      const auto robots = bench::accuracy_robots(&notes);
      for (const auto& n : notes) std::cerr << "adam bench accuracy: " << n << "\n";
      const int threads = thread_count(a.threads);
      // The first robot's line comes after a minute or so: say what runs meanwhile.
      std::cerr << "adam bench accuracy: " << robots.size() << " robots x " << bench::accuracy_configs().size()
                << " configurations, " << a.trials << " trials of " << a.time_s << " s each, on " << threads
                << " thread" << (threads == 1 ? "" : "s") << "; a line per robot as it finishes (1-2 minutes in all at "
                << "the defaults on 2 cores)\n";
      report = bench::run_accuracy(robots, a.time_s, a.trials,
                                   [](const std::string& line) { std::cerr << "adam bench accuracy: " << line << "\n"; },
                                   threads);
      report.notes = notes;
      if (!a.svg.empty()) bench::write_accuracy_svg(report, a.svg);
    };
    if (int rc = json_guarded(json, json_error, measure); rc != kExitOk) return rc;
    std::cout << (json ? bench::accuracy_json(report) + "\n" : bench::accuracy_text(report));
    return kExitOk;
  });
}

int bench_sim(bool json, int steps, int repeats, const std::function<int(const std::string&, int)>& json_error) {
  return guarded("bench sim", [&] {
    std::vector<bench::SimBenchRow> rows;
    if (int rc = json_guarded(json, json_error, [&] { rows = bench::run_sim_bench(steps, repeats); }); rc != kExitOk)
      return rc;
    std::cout << (json ? bench::sim_bench_json(rows) + "\n" : bench::sim_bench_text(rows, steps, repeats));
    return kExitOk;
  });
}

}  // namespace

int run_bench(int argc, char** argv) {
  CLI::App app{"Benchmark suites.", "adam bench"};
  app.require_subcommand(1);
  CLI::App* sim = app.add_subcommand("sim", "simulation steps/s: Adam, raw ODE and MuJoCo on worms and the quadruped");
  bool json = false;
  int steps = 1000, repeats = 3;
  sim->add_flag("--json", json,
               "print one JSON array of rows on standard output (an error: one object, {\"error\": {\"message\"}})");
  sim->add_option("--steps", steps, "steps per measured run")->check(CLI::PositiveNumber)->capture_default_str();
  sim->add_option("--repeats", repeats, "runs per robot and simulator; the best counts")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  CLI::App* accuracy = app.add_subcommand(
      "accuracy",
      "error against cost of ODE and MuJoCo configurations (Erez, Tassa and Todorov 2015), each engine against "
      "its own converged reference");
  bool acc_json = false;
  AccuracyFlags acc;
  accuracy->add_flag("--json", acc_json,
                     "print one JSON array of rows on standard output (an error: one object, {\"error\": {\"message\"}})");
  accuracy->add_option("--time", acc.time_s, "measured window per trial (s), after the protocol's 1 s settle")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  accuracy->add_option("--trials", acc.trials, "K: held-out trials per configuration (held_out(defaults, K))")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  accuracy->add_option("--threads", acc.threads,
                       "threads the trials are spread over (0: all cores; the results do not depend on it, the "
                       "timings do)")
      ->check(CLI::Range(0, 4096))
      ->capture_default_str();
  accuracy->add_option("--svg", acc.svg, "also write one log-log panel per robot (error against cost) to FILE");
  accuracy->footer(
      "Robots worm5, worm20, quadruped and data/evolved.adam (skipped with a note when absent). Configurations:\n"
      "ODE QuickStep 10 and 40 iterations at dt 0.01, 0.005, 0.0025; ODE exact at 0.01 (Adam's default), 0.005;\n"
      "MuJoCo implicit at 0.01, 0.005, 0.0025; euler at 0.005, 0.0025; rk4 at 0.01, 0.005 (one MuJoCo step per\n"
      "control step); implicit x4: --engine mujoco's default, controls every 0.01 s, 4 MuJoCo steps of 0.0025 s.\n"
      "The engines differ in their contact model, so they do not converge to the same motion: each\n"
      "configuration is compared with its own engine's converged reference, ODE exact at dt 0.00125 and\n"
      "MuJoCo implicit at dt 0.000625 (their rows have error 0).\n"
      "error = mean over the K held-out trials of |head_end - reference's head_end| / cube edge;\n"
      "fitness_error = |median fitness - reference's| / max(reference's median, 0.1 m).\n"
      "Cost: steps_per_s and wall_s_per_sim_s (wall seconds per simulated second), build and settle included\n"
      "(cpu_s_per_sim_s: the same in thread CPU time, steadier on a loaded machine).\n"
      "Per robot: whether the default lies on the Pareto front (lowest cost for its error over both engines'\n"
      "configurations) and, for robots of >= 20 modules, speedup_vs_mujoco_at_equal_accuracy = the cost of the\n"
      "cheapest MuJoCo configuration with error <= the default's over the default's cost (\"none\" when no\n"
      "MuJoCo configuration is that accurate). Progress on standard error, one line per robot.");
  // main.cpp hands `bench suite` and `bench mpi` to their own commands before this one.
  app.footer(
      "Also:\n"
      "  suite                       refinement suite: NLopt, GA, random search, CMA-ES on the task robots "
      "(adam bench suite --help)\n"
      "  mpi                         evaluations/s over MPI ranks, run under mpirun (adam bench mpi --help)");
  if (argc < 2 || (argv[1][0] != '-' && std::string(argv[1]) != "sim" && std::string(argv[1]) != "accuracy")) {
    std::cerr << "adam bench: "
              << (argc < 2 ? std::string("expected a bench subcommand")
                           : "unknown bench subcommand '" + std::string(argv[1]) + "'" +
                                 [&] {
                                   const std::string hint = nearest_word(argv[1], {"sim", "accuracy", "suite", "mpi"});
                                   return hint.empty() ? std::string() : " (did you mean " + hint + "?)";
                                 }())
              << "; the subcommands are sim, accuracy, suite and mpi (adam bench --help)\n";
    return kExitUsage;
  }
  // --json given: a bad option or value is an error object too (parse_args prints it).
  if (int rc = parse_args(app, argc, argv); rc >= 0) return rc;
  // --json: standard output holds one JSON value whatever happens (docs/cli.md), the rows or,
  // when the measurement fails, {"error": {"message": ...}}; the message also goes to stderr.
  const bool is_accuracy = accuracy->parsed();
  if (is_accuracy) json = acc_json;
  const std::string command = is_accuracy ? "bench accuracy" : "bench sim";
  auto json_error = [&](const std::string& message, int code) {
    std::cerr << "adam " << command << ": " << message << "\n";
    if (json) print_json(error_json(message));
    return code;
  };
  if (is_accuracy) return bench_accuracy(json, acc, json_error);
  return bench_sim(json, steps, repeats, json_error);
}

}  // namespace adam::cli
