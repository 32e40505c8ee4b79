#include "cli/sim_options.hpp"
#include "cli/common.hpp"
#include "adam/terrain.hpp"

#include "adam/evolution_run.hpp"
#include "adam/placement.hpp"
#include "adam/protocol.hpp"
#include "adam/validation.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <stdexcept>

namespace adam::cli {

void require_valid_robot(const RobotSpec& robot, double cube_size_m) {
  PlacementOptions po;
  po.cube_size_m = cube_size_m;
  throw_if_invalid(robot, validate(place(robot, po)));
}

std::string invalid_robot_message(const RobotSpec& robot, double cube_size_m) {
  try {
    require_valid_robot(robot, cube_size_m);
  } catch (const ValidationError& e) {
    return e.what();
  }
  return {};
}

std::string sig(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

namespace {
/// A limit: a number >= 0 (> 0 when `positive`), or `inf` for none. CLI11's ranges stop at
/// the largest finite double, so `--max-torque inf`, which the help offers, needs this.
CLI::Validator limit_or_inf(bool positive) {
  return CLI::Validator(
      [positive](std::string& v) -> std::string {
        char* end = nullptr;
        const double x = std::strtod(v.c_str(), &end);
        if (v.empty() || end != v.c_str() + v.size() || std::isnan(x)) return "'" + v + "' is not a number";
        if (positive ? !(x > 0) : !(x >= 0))
          return v + " is out of range: expected a number " + (positive ? "> 0" : ">= 0") + " (inf: no limit)";
        return std::string();
      },
      positive ? "POSITIVE" : "NONNEGATIVE");
}
}  // namespace

void apply_legacy_physics(SimulationOptions& o) {
  const double inf = std::numeric_limits<double>::infinity();
  o.stepper = Stepper::Quick;
  o.dt_s = 0.01;
  o.contact_max_correcting_vel = 1e30;
  o.max_motor_torque_nm = inf;
  o.max_motor_speed_rad_s = inf;
  o.settle_s = 0;
  o.trials = 1;
  o.trial_yaw_deg = 0;
  o.trial_drop_m = 0;
  o.max_energy_gain = inf;
  o.reduce_ground_contacts = false;
}

SimulationFlags& add_simulation_options(CLI::App& app, SimulationOptions& o, SimulationFlags& f, bool seed_alias) {
  app.add_option("--engine", f.engine,
                 "physics engine: ode (Adam's own, the default) or mujoco (the same robot, controller and trials in "
                 "MuJoCo 2.2; ODE's solver options do not apply)")
      ->transform(CLI::IsMember({"ode", "mujoco"}, CLI::ignore_case));
  app.add_option("--mujoco-integrator", f.integrator, "MuJoCo's integrator: implicit (the default), euler or rk4")
      ->transform(CLI::IsMember({"implicit", "euler", "rk4"}, CLI::ignore_case));
  app.add_option("--mujoco-substeps", o.mujoco_substeps, "MuJoCo steps per control step --dt (engine mujoco)")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  f.time = app.add_option("--time", o.time_s, "measured simulated time per trial (s), after settling")
               ->check(CLI::NonNegativeNumber)
               ->capture_default_str();
  app.add_option("--dt", o.dt_s, "step size (s); above 0.01 is outside the convergence study")
      ->check(CLI::Range(1e-6, 1.0))
      ->capture_default_str();
  app.add_flag("--exact", f.exact, "ODE's dWorldStep (Dantzig LCP; the default)");
  app.add_flag("--quick", f.quick, "ODE's QuickStep (iterative, cheaper for large robots; its gaits may not survive the exact solver)");
  app.add_option("--iterations", o.quick_iterations, "QuickStep iterations per step")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  app.add_option("--trials", o.trials, "trials per evaluation (K), each with its own perturbation")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  app.add_option(seed_alias ? "--trial-seed,--seed" : "--trial-seed", o.trial_seed, "seed of the trials' perturbations")
      ->check(CLI::NonNegativeNumber)  // an unsigned -1 would silently be 18446744073709551615
      ->capture_default_str();
  app.add_option("--statistic", f.statistic, "how K trials score: mean, median or min (default " +
                                                 std::string(to_string(o.statistic)) + ")")
      ->transform(CLI::IsMember({"mean", "median", "min"}, CLI::ignore_case));
  app.add_option("--trial-friction", o.trial_friction,
                 "each trial's friction is mu times a factor drawn log-uniformly in [1/F, F] (1: every trial at mu)")
      ->check(CLI::Range(1.0, 100.0))
      ->capture_default_str();
  app.add_option("--settle", o.settle_s, "seconds the motors hold the initial angles before the measured time")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--max-torque", o.max_motor_torque_nm, "servo stall torque, caps every Fmax (N m; inf: none)")
      ->check(limit_or_inf(false))
      ->capture_default_str();
  app.add_option("--max-speed", o.max_motor_speed_rad_s, "servo no-load speed (rad/s; inf: none)")
      ->check(limit_or_inf(true))
      ->capture_default_str();
  app.add_option("--control-hz", o.control_hz,
                 "how often a closed-loop controller (CONTROLLER(cpg|neural)) senses and updates (Hz; "
                 "docs/controllers.md); the open-loop sine is evaluated every step")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--sensor-noise", o.sensor_noise,
                 "Gaussian noise on every reading of a closed-loop controller, as a share of the sensor's scale "
                 "(docs/controllers.md, \"Noise\"); 0: none")
      ->check(CLI::Range(0.0, 10.0))
      ->capture_default_str();
  app.add_option("--motor-noise", o.motor_noise_deg,
                 "Gaussian noise on every powered hinge's target (standard deviation, degrees), drawn anew at each "
                 "control step, for every controller; 0: none")
      ->check(CLI::Range(0.0, 360.0))
      ->capture_default_str();
  app.add_option("--target", o.target_distance_m,
                 "directed task: each trial has a target this far from the head's start (m, times the cube size) "
                 "and scores the progress towards it (docs/simulation.md, \"Targets\"); 0: no target")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--target-bearing", o.target_bearing_deg,
                 "each trial's target bearing from the script's +x axis is drawn uniformly in [-B, B] degrees")
      ->check(CLI::Range(0.0, 180.0))
      ->capture_default_str();
  app.add_option("--terrain", f.terrain,
                 "the ground: flat (the default), rough:H (random bumps a cube across) or steps:H (terraces two "
                 "cubes across), H in cube sizes below z = 0; each trial draws its own (docs/simulation.md, "
                 "\"Terrains\")");
  app.add_option("--max-energy-gain", o.max_energy_gain,
                 "energy guard: a trial is invalid once the robot has more energy than its motors gave it, by this "
                 "share of their positive work (plus 0.05 M g s); inf: off")
      ->check(limit_or_inf(false))
      ->capture_default_str();
  app.add_option("--ground-contacts", f.ground_contacts,
                 "ODE's contacts with the flat ground under the exact solver: reduced (each body's set cut to at most "
                 "4 points that span its support) or all (up to 4 per cube; QuickStep always keeps all; "
                 "docs/simulation.md, \"Ground contacts\"); default " +
                     std::string(o.reduce_ground_contacts ? "reduced" : "all"))
      ->check(CLI::IsMember({"reduced", "all"}));
  app.add_flag("--legacy-physics", f.legacy,
               "the physics before the fidelity protocol: QuickStep at 0.01 s, no actuator limits, no contact "
               "correction cap, no settling, no energy guard, one unperturbed trial, every ground contact");
  // --help in groups, the same in every command (docs/cli.md).
  for (const char* name : {"--time", "--trials", "--trial-seed", "--statistic", "--trial-friction", "--settle",
                           "--sensor-noise", "--motor-noise"})
    app.get_option(name)->group(kGroupProtocol);
  for (const char* name : {"--target", "--target-bearing", "--terrain"}) app.get_option(name)->group(kGroupTask);
  for (const char* name : {"--engine", "--mujoco-integrator", "--mujoco-substeps", "--dt", "--exact", "--quick",
                           "--iterations", "--ground-contacts", "--max-torque", "--max-speed", "--control-hz", "--max-energy-gain",
                           "--legacy-physics"})
    app.get_option(name)->group(kGroupPhysics);
  return f;
}

void finish_simulation_options(SimulationOptions& o, const SimulationFlags& f, const CLI::App& app) {
  if (f.legacy) {
    SimulationOptions given = o;
    apply_legacy_physics(o);
    // Options given explicitly win over the preset.
    if (app.count("--trials")) o.trials = given.trials;
    if (app.count("--settle")) o.settle_s = given.settle_s;
    if (app.count("--max-torque")) o.max_motor_torque_nm = given.max_motor_torque_nm;
    if (app.count("--max-speed")) o.max_motor_speed_rad_s = given.max_motor_speed_rad_s;
    if (app.count("--dt")) o.dt_s = given.dt_s;
    if (app.count("--max-energy-gain")) o.max_energy_gain = given.max_energy_gain;
  }
  if (f.exact && f.quick) throw std::invalid_argument("--exact and --quick: expected one stepper, got both");
  if (f.exact) o.stepper = Stepper::Exact;
  if (f.quick) o.stepper = Stepper::Quick;
  if (!f.statistic.empty()) o.statistic = parse_trial_statistic(f.statistic);
  if (!f.engine.empty()) o.engine = parse_engine(f.engine);
  if (!f.ground_contacts.empty()) o.reduce_ground_contacts = f.ground_contacts == "reduced";
  if (!f.terrain.empty()) parse_terrain(f.terrain, o.terrain, o.terrain_height_m);
  if (!f.integrator.empty()) o.mujoco_integrator = parse_mujoco_integrator(f.integrator);
  if (std::string e = check_options(o); !e.empty()) throw std::invalid_argument(e);
  if (o.dt_s > kMaxStudiedDt * (1 + 1e-9))
    std::cerr << "adam: warning: --dt " << o.dt_s << " is above " << kMaxStudiedDt
              << " s, the largest step of the convergence study (docs/simulation.md); "
                 "check the figures with `adam fidelity`\n";
}

ProtocolUse apply_recorded_protocol(const std::string& file, const CLI::App& app, SimulationOptions& o,
                                    std::string& fitness, bool ignore,
                                    const std::vector<std::pair<std::string, std::string>>& flag_names) {
  ProtocolUse use;
  const std::optional<RecordedProtocol> p = read_protocol(read_input(file), input_name(file));
  if (!p) return use;
  use.line = p->line;
  use.fitness = p->fitness;
  if (ignore) {
    use.ignored = true;
    return use;
  }
  use.recorded = true;
  nlohmann::json rec = nlohmann::json::parse(simulation_options_to_json(p->simulation));
  const nlohmann::json cur = nlohmann::json::parse(simulation_options_to_json(o));
  auto given = [&](const std::string& flag) {
    const CLI::Option* opt = app.get_option_no_throw(flag);
    return opt && opt->count() > 0;
  };
  for (auto& [key, value] : rec.items()) {
    std::string flag;
    for (const auto& [k, f] : flag_names)
      if (k == key) flag = f;
    if (flag.empty())
      if (const char* f = simulation_option_flag(key)) flag = f;
    if (flag.empty()) continue;  // no option for it here: the recorded value
    const bool from_line = key == "stepper" ? given("--exact") || given("--quick") : given(flag);
    if (from_line && cur.contains(key)) {
      if (value != cur.at(key)) use.replaced += (use.replaced.empty() ? "" : ", ") + flag;
      value = cur.at(key);
    }
  }
  SimulationOptions merged = simulation_options_from_json(rec.dump());
  // Fields the record does not hold (the audit, a recording) stay the command's.
  merged.audit = o.audit;
  merged.record_rate_hz = o.record_rate_hz;
  o = merged;
  const bool default_task_fitness = p->fitness == default_fitness(p->simulation);
  if (!given("--fitness")) fitness = default_task_fitness ? default_fitness(o) : p->fitness;
  RunSettings shown;
  shown.fitness = p->fitness;
  shown.simulation = p->simulation;
  std::string flags = simulate_command(shown, "FILE");
  const std::string head = "adam simulate FILE";
  flags = flags.substr(head.size());
  for (const auto& [k, f] : flag_names)
    if (const char* old = simulation_option_flag(k)) {
      const std::string from = std::string(" ") + old + " ";
      if (const std::size_t at = flags.find(from); at != std::string::npos) flags.replace(at, from.size(), " " + f + " ");
    }
  // The fitness is named apart ("fitness efficiency; --target 5 ...").
  const std::string named = " --fitness " + p->fitness;
  if (const std::size_t at = flags.find(named); at != std::string::npos) flags.erase(at, named.size());
  use.options = flags.empty() ? std::string() : flags.substr(1);
  return use;
}

std::string protocol_note(const std::string& command, const std::string& file, const ProtocolUse& use) {
  const std::string name = input_name(file);
  if (use.ignored)
    return "adam " + command + ": the protocol " + name + " records (line " + std::to_string(use.line) +
           ") is set aside (--ignore-protocol or --legacy-physics): the defaults and the options given here apply";
  if (!use.recorded)
    return "adam " + command + ": " + name + " records no protocol: scored by the defaults and the options given here";
  return "adam " + command + ": scored by the protocol " + name + " records (line " + std::to_string(use.line) +
         "): fitness " + use.fitness + (use.options.empty() ? std::string() : "; " + use.options) +
         (use.replaced.empty() ? std::string() : "; given here instead: " + use.replaced) +
         " (options given here win; --ignore-protocol: the defaults)";
}

}  // namespace adam::cli
