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
#include "adam/placement.hpp"
#include "adam/simulation.hpp"
#include "adam/validation.hpp"
#include "adam/viewer.hpp"
#include "cli/commands.hpp"
#include "cli/common.hpp"
#include "cli/sim_options.hpp"

namespace adam::cli {

int run_simulate(int argc, char** argv) {
  CLI::App app{"Evaluate an Adam robot in ODE as evolve scores it and report its fitness.", "adam simulate"};
  SimulationOptions opt = default_simulation_options();
  SimulationFlags flags;
  std::string file, record;
  bool json = false, debug = false, force = false, record_json = false, ignore_protocol = false;
  double rate = 30;
  std::string fitness_name;  // empty: FILE's protocol's, else progress with a target, else distance
  app.add_option("FILE", file, "Adam script (- reads standard input)")->required();
  std::string fitness_help = "score the robot by this fitness function, as evolve --fitness does (default: the one "
                             "FILE's protocol records, else progress with --target and distance without):";
  for (const FitnessFunction& f : fitness_functions()) fitness_help += std::string("\n  ") + f.name + ": " + f.description;
  app.add_option("--fitness", fitness_name, fitness_help);
  app.add_flag("--ignore-protocol", ignore_protocol,
               "score by the defaults and the options given here, not by the protocol FILE records (its `// "
               "protocol:` line, written by evolve and optimize)");
  add_simulation_options(app, opt, flags, /*seed_alias=*/true);
  auto* record_opt = app.add_option("--record,-o,--out", record, "write trial 0's body poses to this file: .json (raw trajectory) "
                                    "or .html (3-D replay page); no name: FILE's name with .html (-o/--out: aliases)")->expected(0, 1);
  app.add_flag("--force", force, "overwrite the --record file when it exists");
  app.add_option("--rate", rate, "recording rate in frames per simulated second")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--cube-size", opt.cube_size_m, "edge of a cube (m)")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_flag("--json", json, "print one JSON object");
  app.add_flag("--debug", debug, "print the parser's progress (the seed's -debug)");
  if (int rc = parse_args(app, argc, argv); rc >= 0) return rc;
  if (record_opt->count() > 0 && record.empty())
    record = (file == "-" ? std::string("stdin") : std::filesystem::path(file).stem().string()) + ".html";
  if (!record.empty()) {
    std::string ext = std::filesystem::path(record).extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    record_json = ext == ".json";
    if (ext != ".json" && ext != ".html")
      return report_error(json, "adam simulate: --record " + record +
                                    ": the recording is written as .json (the raw trajectory) or .html (the replay "
                                    "page); give a file name ending in one of them",
                          kExitUsage);
    if (!force && std::filesystem::exists(record))
      return report_error(json, "adam simulate: " + record + " exists; give --force to overwrite it, or another --record",
                          kExitUsage);
  }
  return guarded("simulate", [&] {
    const FitnessFunction* fitness = nullptr;
    ProtocolUse use;
    try {
      if (!fitness_name.empty()) find_fitness(fitness_name);  // a known name, before any work
      finish_simulation_options(opt, flags, app);
      // The protocol the robot's file records, unless options given here say otherwise.
      use = apply_recorded_protocol(file, app, opt, fitness_name, ignore_protocol || flags.legacy);
      if (fitness_name.empty()) fitness_name = default_fitness(opt);
      fitness = &find_fitness(fitness_name);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(option_message(e.what()));
    }
    if (use.recorded || use.ignored) std::cerr << protocol_note("simulate", file, use) << "\n";
    // As evolve refuses it: progress without a target scores 0 for every robot.
    if (std::string(fitness->name) == "progress" && !(opt.target_distance_m > 0))
      throw std::invalid_argument("--fitness progress needs targets: give --target DISTANCE");
    if (!record.empty()) check_output_file("--record", record);
    opt.audit = true;
    const RobotSpec robot = expand(load_script(file, debug));
    // An invalid robot is refused as check refuses it (exit 1), with no figures of a run.
    require_valid_robot(robot, opt.cube_size_m);
    SimResult r;
    if (record.empty()) {
      r = simulate(robot, opt);
    } else {
      // The protocol's trials, trial 0 recorded (recording reads poses; it changes nothing),
      // so that the recorded trial is not simulated a second time.
      SimulationOptions ro = opt;
      ro.record_rate_hz = rate;
      Trajectory traj;
      std::vector<SimResult> trials{simulate_trial(robot, ro, trial_setup(ro, 0), &traj)};
      for (int k = 1; k < opt.trials; ++k) trials.push_back(simulate_trial(robot, opt, trial_setup(opt, k)));
      r = aggregate_trials(std::move(trials), opt.statistic);
      if (!record_json)  // the replay page (adam_viewer, docs/viewer.md)
        write_replay_html(record, robot, traj, r.trials.front(), {std::filesystem::path(file).filename().string()});
      else
        write_trajectory_json(traj, record);
    }
    std::vector<double> trial_scores;
    for (const SimResult& t : r.trials) trial_scores.push_back(score(*fitness, t));
    const double total_score = score(*fitness, r);
    if (json) {
      // One score per evaluation, its key naming its unit (docs/cli.md, "Keys and units").
      nlohmann::json out = {{"file", file},
                            {"valid", r.valid},
                            {"statistic", to_string(opt.statistic)},
                            {"trial_seed", opt.trial_seed},
                            {"fitness", fitness->name},
                            {"score_unit", fitness->unit},
                            {"protocol_line", use.recorded ? nlohmann::json(use.line) : nlohmann::json(nullptr)},
                            {"head_start_m", r.head_start},
                            {"head_end_m", r.head_end},
                            {"time_s", r.time_s},
                            {"settle_s", opt.settle_s},
                            {"dt_s", opt.dt_s},
                            {"engine", to_string(opt.engine)},
                            {"stepper", opt.stepper == Stepper::Exact ? "exact" : "quick"},
                            {"steps", r.steps},
                            {"wall_time_s", r.wall_time_s},
                            {"energy_j", r.energy_j},
                            {"motor_work_j", r.motor_work_j},
                            {"ground_work_j", r.ground_work_j},
                            {"unexplained_work_j", r.unexplained_work_j},
                            {"max_penetration_m", r.max_penetration_m},
                            {"airborne_fraction", r.airborne_fraction},
                            {"max_body_speed_mps", r.max_body_speed_mps},
                            {"max_excess_energy_j", r.max_excess_energy_j},
                            {"modules", robot.size()},
                            {"bodies", r.bodies},
                            {"joints", r.joints},
                            {"engine_warnings", r.engine_warnings},
                            {"state_hash", r.state_hash}};
      out[key_with_unit("score", fitness->unit)] = total_score;
      out[key_with_unit("trial_scores", fitness->unit)] = trial_scores;
      if (r.has_target) out["target_m"] = r.target;  // trial 0's, in the frame of head_start_m and head_end_m
      out["ode_messages"] = r.engine_warnings;  // the old name (docs/cli.md); it counted MuJoCo's warnings too
      if (!r.valid) out["reason"] = r.reason;
      if (!record.empty()) out["record"] = record;
      print_json(out);
    } else {
      auto v = [](const std::array<double, 3>& p) {
        return "(" + sig(p[0], 4) + ", " + sig(p[1], 4) + ", " + sig(p[2], 4) + ")";
      };
      std::string trials;
      for (double f : trial_scores) trials += (trials.empty() ? "" : " ") + sig(f, 4);
      std::cout << input_name(file) << ": " << (r.valid ? "valid" : "INVALID: " + r.reason) << "\n"
                << "  score       " << sig(total_score, 4) << " " << fitness->unit << " (fitness " << fitness->name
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
      if (!record.empty()) std::cout << "  recorded    " << record << " (trial 0)\n";
    }
    return r.valid ? kExitOk : kExitFailure;
  }, json);
}

}  // namespace adam::cli
