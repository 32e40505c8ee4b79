// adam fidelity FILE [--time T] [--trials K] [--json]: is the robot's fitness physics?
// The protocol's score against held-out trials at dt, dt/2, dt/4, the exact solver and 4x
// the iterations, an energy audit, and a verdict (exit 1 when not trustworthy).
#include <iostream>
#include <nlohmann/json.hpp>

#include "adam/evolution_run.hpp"
#include "adam/fidelity.hpp"
#include "adam/fitness.hpp"
#include "adam/protocol.hpp"
#include "adam/reports.hpp"
#include "adam/placement.hpp"
#include "adam/validation.hpp"
#include "cli/commands.hpp"
#include "cli/common.hpp"
#include "cli/sim_options.hpp"

namespace adam::cli {

int run_fidelity(int argc, char** argv) {
  CLI::App app{"Check that a robot's fitness is physics: held-out trials at finer steps and the exact solver, "
               "an energy audit, a verdict (exit 1 when not trustworthy).",
               "adam fidelity"};
  SimulationOptions opt = default_simulation_options();
  SimulationFlags flags;
  std::string file;
  int held = 8, threads = 0;
  bool json = false, ignore_protocol = false;
  std::string fitness_name;
  app.add_option("FILE", file, "Adam script (- reads standard input)")->required();
  std::string fitness_help = "score every trial by this fitness function, as evolve --fitness does (default: the one "
                             "FILE's protocol records, else progress with --target and distance without):";
  for (const FitnessFunction& f : fitness_functions()) fitness_help += std::string("\n  ") + f.name + ": " + f.description;
  app.add_option("--fitness", fitness_name, fitness_help);
  add_simulation_options(app, opt, flags, /*seed_alias=*/true);
  // --trials here is the held-out count; the protocol's own K is --protocol-trials.
  app.remove_option(app.get_option("--trials"));
  app.add_option("--trials", held, "held-out trials per variant")->check(CLI::Range(1, 1000))->capture_default_str();
  app.add_option("--protocol-trials", opt.trials, "trials of the protocol whose score is checked (K)")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  app.add_option("--threads", threads, "worker threads (0: one per core)")->check(CLI::Range(0, 4096))->capture_default_str();
  app.add_flag("--ignore-protocol", ignore_protocol,
               "score by the defaults and the options given here, not by the protocol FILE records (its `// "
               "protocol:` line, written by evolve and optimize)");
  app.add_flag("--json", json, "print one JSON object");
  if (int rc = parse_args(app, argc, argv); rc >= 0) return rc;
  return guarded("fidelity", [&] {
    try {
      if (flags.legacy && !app.count("--protocol-trials")) opt.trials = 1;
      finish_simulation_options(opt, flags, app);
      if (!fitness_name.empty()) find_fitness(fitness_name);  // a known name, before any work
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(option_message(e.what()));
    }
    // The protocol the robot's file records (evolve's best.adam, archive elites, optimize's
    // output): the check is then the one the run made, unless options given here say otherwise.
    const ProtocolUse use = apply_recorded_protocol(file, app, opt, fitness_name, ignore_protocol || flags.legacy,
                                                    {{"trials", "--protocol-trials"}});
    if (fitness_name.empty()) fitness_name = default_fitness(opt);
    if (fitness_name == "progress" && !(opt.target_distance_m > 0))
      throw std::invalid_argument("--fitness progress needs targets: give --target DISTANCE");
    std::cerr << protocol_note("fidelity", file, use) << "\n";
    const RobotSpec robot = expand(load_script(file, false));
    require_valid_robot(robot, opt.cube_size_m);  // check's message, exit 1
    const FitnessFunction& f = find_fitness(fitness_name);
    const FidelityReport rep = check_fidelity(robot, opt, held, threads, {}, fidelity_score(f));
    const std::string unit = rep.score_unit;
    if (json) {
      print_json(fidelity_report_json(file, rep, opt, f, held,
                                      use.recorded ? std::optional<int>(use.line) : std::nullopt));
    } else {
      std::cout << input_name(file) << ": score " << sig(rep.score) << " " << unit << " (fitness " << rep.fitness << ", "
                << to_string(opt.statistic) << " of "
                << opt.trials << " training trial" << (opt.trials == 1 ? "" : "s") << ", " << sig(opt.time_s)
                << " s after " << sig(opt.settle_s) << " s of settling, "
                << (opt.engine == Engine::Mujoco ? "MuJoCo"
                                                 : opt.stepper == Stepper::Exact ? "ODE, exact solver" : "ODE, QuickStep")
                << " at dt " << sig(opt.dt_s) << " s)\n"
                << "held-out trials: " << held << " per variant\n"
                << "  variant          median      [q1, q3]           min    retention\n";
      for (const FidelityVariant& v : rep.variants) {
        char line[200];
        std::snprintf(line, sizeof line, "  %-14s %8s %s  [%7s, %7s]  %7s %s  %7s %s%s\n", v.name.c_str(),
                      sig(v.median, 4).c_str(), unit.c_str(), sig(v.q1, 4).c_str(), sig(v.q3, 4).c_str(),
                      sig(v.min, 4).c_str(), unit.c_str(),
                      sig(v.retention, 3).c_str(), v.result.valid ? (v.passes ? "ok" : "LOW") : "INVALID",
                      v.in_verdict ? "" : " (other engine: not in the verdict; ok at a retention of 0.6 or more)");
        std::cout << line;
      }
      std::cout << "energy audit (default step, held-out trials, mean per trial):\n"
                << "  motors' positive work   " << sig(rep.motor_work_j) << " J\n";
      if (rep.ground_audited)
        std::cout << "  ground's net work       " << sig(rep.ground_work_j) << " J (worst trial "
                  << sig(100 * rep.worst_ground_share, 3) << " % of the motors')\n"
                  << "  unexplained energy      " << sig(rep.unexplained_work_j) << " J (worst trial gains "
                  << sig(100 * rep.worst_unexplained_share, 3) << " % of the motors' work from nowhere)\n";
      else
        std::cout << "  ground's net work, unexplained energy, airborne share: audited in ODE only (the energy "
                     "guard still bounds energy from nowhere)\n";
      std::cout << "  deepest ground contact  " << sig(rep.max_penetration_m * 1000, 3) << " mm\n";
      if (rep.ground_audited) std::cout << "  airborne                " << sig(100 * rep.airborne_fraction, 3) << " % of steps\n";
      std::cout << "  fastest body            " << sig(rep.max_body_speed_mps, 3) << " m/s\n"
                << "  energy beyond motors    " << sig(rep.max_excess_energy_j, 3) << " J (most in a trial)\n"
                << "verdict: " << (rep.trustworthy ? "trustworthy" : "NOT trustworthy") << "\n";
      for (const std::string& r : rep.reasons) std::cout << "  - " << r << "\n";
    }
    return rep.trustworthy ? kExitOk : kExitFailure;
  }, json);
}

}  // namespace adam::cli
