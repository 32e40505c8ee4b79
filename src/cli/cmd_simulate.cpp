// adam simulate FILE [--time T] [--trials K] [--trial-seed S] [--fitness NAME] [--json] [--record out.html]:
// evaluate a robot exactly as evolve scores it (settle, K perturbed trials, the statistic)
// and report its fitness, each trial, the motors' energy and the energy audit.
#include <cctype>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "adam/fidelity.hpp"
#include "adam/fitness.hpp"
#include "adam/protocol.hpp"
#include "adam/reports.hpp"
#include "adam/placement.hpp"
#include "adam/simulation.hpp"
#include "adam/validation.hpp"
#include "adam/viewer.hpp"
#include "cli/commands.hpp"
#include "cli/common.hpp"
#include "cli/sim_options.hpp"

namespace adam::cli {

namespace {

/// The command line of adam simulate.
struct SimulateFlags {
  SimulationOptions opt = default_simulation_options();
  SimulationFlags flags;
  std::string file, record;
  bool json = false, debug = false, force = false, record_json = false, ignore_protocol = false;
  double rate = 30;
  std::string fitness_name;  // empty: FILE's protocol's, else progress with a target, else distance
  CLI::Option* record_opt = nullptr;
};

void add_simulate_options(CLI::App& app, SimulateFlags& f) {
  app.add_option("FILE", f.file, "Adam script (- reads standard input)")->required();
  std::string fitness_help = "score the robot by this fitness function, as evolve --fitness does (default: the one "
                             "FILE's protocol records, else progress with --target and distance without):";
  for (const FitnessFunction& ff : fitness_functions()) fitness_help += std::string("\n  ") + ff.name + ": " + ff.description;
  app.add_option("--fitness", f.fitness_name, fitness_help);
  app.add_flag("--ignore-protocol", f.ignore_protocol,
               "score by the defaults and the options given here, not by the protocol FILE records (its `// "
               "protocol:` line, written by evolve and optimize)");
  add_simulation_options(app, f.opt, f.flags, /*seed_alias=*/true);
  f.record_opt = app.add_option("--record,-o,--out", f.record, "write trial 0's body poses to this file: .json (raw trajectory) "
                                "or .html (3-D replay page); no name: FILE's name with .html (-o/--out: aliases)")->expected(0, 1);
  app.add_flag("--force", f.force, "overwrite the --record file when it exists");
  app.add_option("--rate", f.rate, "recording rate in frames per simulated second")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--cube-size", f.opt.cube_size_m, "edge of a cube (m)")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_flag("--json", f.json, "print one JSON object");
  app.add_flag("--debug", f.debug, "print the parser's progress (the seed's -debug)");
}

/// --record's file: FILE's name with .html when none is given; the usage error of a name
/// that cannot be written ("" when it can).
std::string check_record(SimulateFlags& f) {
  if (f.record_opt->count() > 0 && f.record.empty())
    f.record = (f.file == "-" ? std::string("stdin") : std::filesystem::path(f.file).stem().string()) + ".html";
  if (f.record.empty()) return {};
  std::string ext = std::filesystem::path(f.record).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  f.record_json = ext == ".json";
  if (ext != ".json" && ext != ".html")
    return "adam simulate: --record " + f.record +
           ": the recording is written as .json (the raw trajectory) or .html (the replay "
           "page); give a file name ending in one of them";
  if (!f.force && std::filesystem::exists(f.record))
    return "adam simulate: " + f.record + " exists; give --force to overwrite it, or another --record";
  return {};
}

/// The evaluation, trial 0 recorded with --record.
SimResult evaluate(const SimulateFlags& f, const RobotSpec& robot) {
  const SimulationOptions& opt = f.opt;
  if (f.record.empty()) return simulate(robot, opt);
  Trajectory traj;
  SimResult r = simulate_recorded(robot, opt, f.rate, traj);
  if (!f.record_json)  // the replay page (adam_viewer, docs/viewer.md)
    write_replay_html(f.record, robot, traj, r.trials.front(), {std::filesystem::path(f.file).filename().string()});
  else
    write_trajectory_json(traj, f.record);
  return r;
}

/// What the report shows beside the result.
struct Scored {
  const FitnessFunction* fitness = nullptr;
  ProtocolUse use;
  ScoredResult scored;
};

void print_json_report(const SimulateFlags& f, const RobotSpec& robot, const SimResult& r, const Scored& sc) {
  nlohmann::json out = simulation_json(f.file, robot, f.opt, r, sc.scored,
                                       sc.use.recorded ? std::optional<int>(sc.use.line) : std::nullopt);
  if (!f.record.empty()) out["record"] = f.record;
  print_json(out);
}

void print_text_report(const SimulateFlags& f, const SimResult& r, const Scored& sc) {
  const SimulationOptions& opt = f.opt;
  const FitnessFunction* fitness = sc.fitness;
  auto v = [](const std::array<double, 3>& p) {
    return "(" + sig(p[0], 4) + ", " + sig(p[1], 4) + ", " + sig(p[2], 4) + ")";
  };
  std::string trials;
  for (double t : sc.scored.trial_scores) trials += (trials.empty() ? "" : " ") + sig(t, 4);
  std::cout << input_name(f.file) << ": " << (r.valid ? "valid" : "INVALID: " + r.reason) << "\n"
            << "  score       " << sig(sc.scored.score, 4) << " " << fitness->unit << " (fitness " << fitness->name
            << (std::string(fitness->name) == "progress" ? " towards the targets" : "") << ", "
            << to_string(opt.statistic) << " of " << opt.trials << " trial" << (opt.trials == 1 ? "" : "s")
            << ", trial seed " << opt.trial_seed << ")\n"
            << "  trials      " << trials << " " << fitness->unit << "\n";
  if (r.has_target)
    std::cout << "  target (trial 0) (" << sig(r.target[0], 4) << ", " << sig(r.target[1], 4) << ") m, "
              << sig(opt.target_distance_m * opt.cube_size_m, 4) << " m from the start, bearing drawn in +-"
              << sig(opt.target_bearing_deg, 4) << " degrees\n";
  std::cout
            << "  head (trial 0) " << v(r.head_start) << " -> " << v(r.head_end) << " m\n"
            << "  time        " << format_number(r.time_s) << " s after " << format_number(opt.settle_s)
            << " s of settling, steps of " << format_number(opt.dt_s) << " s ("
            << (opt.engine == Engine::Mujoco ? "MuJoCo, " + std::to_string(opt.mujoco_substeps) + " substeps"
                                             : opt.stepper == Stepper::Exact ? std::string("exact") : std::string("QuickStep"))
            << "), " << r.steps << " steps in all\n"
            << "  wall time   " << sig(r.wall_time_s, 3) << " s\n"
            << "  motors      " << sig(r.energy_j, 4) << " J of |work|, " << sig(r.motor_work_j, 4)
            << " J positive (mean per trial)\n"
            << (opt.engine == Engine::Mujoco
                    ? "  ground      deepest contact " + sig(r.max_penetration_m * 1000, 3) +
                          " mm (the ground's work is audited in ODE only)\n"
                    : "  ground      " + sig(r.ground_work_j, 4) + " J net work on the robot, deepest contact " +
                          sig(r.max_penetration_m * 1000, 3) + " mm, airborne " + sig(100 * r.airborne_fraction, 3) +
                          " % of steps\n  unexplained " + sig(r.unexplained_work_j, 4) +
                          " J (change of kinetic + potential energy not done by the motors or the ground)\n")
            << "  bodies      " << r.bodies << ", hinge joints " << r.joints << "\n";
  if (r.engine_warnings > 0)
    std::cout << (opt.engine == Engine::Mujoco ? "  MuJoCo warnings " : "  ODE warnings ") << r.engine_warnings
              << " (the engine's own messages, e.g. a solver that did not converge, over all trials: counted, "
                 "their text is not kept; adam fidelity says whether the figures hold)\n";
  if (!f.record.empty()) std::cout << "  recorded    " << f.record << " (trial 0)\n";
}

/// Scores the robot of FILE and reports it.
int simulate_file(SimulateFlags& f, CLI::App& app) {
  SimulationOptions& opt = f.opt;
  Scored sc;
  try {
    if (!f.fitness_name.empty()) find_fitness(f.fitness_name);  // a known name, before any work
    finish_simulation_options(opt, f.flags, app);
    // The protocol the robot's file records, unless options given here say otherwise.
    sc.use = apply_recorded_protocol(f.file, app, opt, f.fitness_name, f.ignore_protocol || f.flags.legacy);
    if (f.fitness_name.empty()) f.fitness_name = default_fitness(opt);
    sc.fitness = &find_fitness(f.fitness_name);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(option_message(e.what()));
  }
  if (sc.use.recorded || sc.use.ignored) std::cerr << protocol_note("simulate", f.file, sc.use) << "\n";
  // As evolve refuses it: progress without a target scores 0 for every robot.
  if (std::string(sc.fitness->name) == "progress" && !(opt.target_distance_m > 0))
    throw std::invalid_argument("--fitness progress needs targets: give --target DISTANCE");
  if (!f.record.empty()) check_output_file("--record", f.record);
  opt.audit = true;
  const RobotSpec robot = expand(load_script(f.file, f.debug));
  // An invalid robot is refused as check refuses it (exit 1), with no figures of a run.
  require_valid_robot(robot, opt.cube_size_m);
  const SimResult r = evaluate(f, robot);
  sc.scored = score_result(*sc.fitness, r);
  if (f.json) print_json_report(f, robot, r, sc);
  else print_text_report(f, r, sc);
  return r.valid ? kExitOk : kExitFailure;
}

/// The command line into `f`: -1 to go on, else the exit code (--help, a usage error).
int parse_simulate(CLI::App& app, SimulateFlags& f, int argc, char** argv) {
  add_simulate_options(app, f);
  if (int rc = parse_args(app, argc, argv); rc >= 0) return rc;
  if (const std::string error = check_record(f); !error.empty()) return report_error(f.json, error, kExitUsage);
  return -1;
}

}  // namespace

int run_simulate(int argc, char** argv) {
  CLI::App app{"Evaluate an Adam robot in ODE as evolve scores it and report its fitness.", "adam simulate"};
  SimulateFlags f;
  if (const int rc = parse_simulate(app, f, argc, argv); rc >= 0) return rc;
  return guarded("simulate", [&] { return simulate_file(f, app); }, f.json);
}

}  // namespace adam::cli
