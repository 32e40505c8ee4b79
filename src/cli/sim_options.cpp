#include "cli/sim_options.hpp"
#include "cli/common.hpp"
#include "adam/option_table.hpp"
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
/// The range of an option table field as a CLI11 check, in the words of check_options():
/// "--dt: 0 is out of range: expected a step in (0, 1] s". CLI11's own ranges stop at the
/// largest finite double, so a limit whose help offers `inf` needs this.
CLI::Validator range_of(const OptionField& field) {
  return CLI::Validator(
      [&field](std::string& v) -> std::string {
        char* end = nullptr;
        const double x = std::strtod(v.c_str(), &end);
        if (v.empty() || end != v.c_str() + v.size() || std::isnan(x)) return "'" + v + "' is not a number";
        if (field.finite && !std::isfinite(x)) return v + " is not a finite number";
        if (!field.admits(x)) return v + " is out of range: expected " + field.expected;
        return std::string();
      },
      field.expected);
}

const char* group_of(const OptionField& field) {
  if (field.concern == "protocol") return kGroupProtocol;
  if (field.concern == "task") return kGroupTask;
  return kGroupPhysics;
}
}  // namespace

SimulationFlags& add_simulation_options(CLI::App& app, SimulationOptions& o, SimulationFlags& f, bool seed_alias) {
  // Every shared flag from the option table (adam/option_table.hpp), in its order; --help
  // shows them in groups, the same in every command (docs/cli.md).
  for (const OptionField& field : option_fields()) {
    if (field.cli != OptionCli::Shared) continue;
    const std::string name = seed_alias && field.key == "trial_seed" ? field.flag + ",--seed" : field.flag;
    CLI::Option* opt = nullptr;
    switch (field.type) {
      case OptionType::Real: opt = app.add_option(name, o.*field.real, field.help); break;
      case OptionType::Integer: opt = app.add_option(name, o.*field.integer, field.help); break;
      case OptionType::Seed: opt = app.add_option(name, o.*field.seed, field.help); break;
      case OptionType::Switch: opt = app.add_flag(name, o.*field.on, field.help); break;
      case OptionType::Choice: {
        opt = app.add_option(name, f.choices[field.key], field.help + " (default " + field.to_json(o).get<std::string>() + ")");
        if (!field.read_text) opt->transform(CLI::IsMember(field.names, CLI::ignore_case));
        break;
      }
    }
    if (field.type != OptionType::Choice && field.type != OptionType::Switch)
      opt->check(range_of(field))->capture_default_str();
    opt->group(group_of(field));
    if (field.key == "time_s") f.time = opt;
  }
  app.add_flag("--exact", f.exact, "ODE's dWorldStep (Dantzig LCP; the default)")->group(kGroupPhysics);
  app.add_flag("--quick", f.quick, "ODE's QuickStep (iterative, cheaper for large robots; its gaits may not survive the exact solver)")
      ->group(kGroupPhysics);
  app.add_flag("--legacy-physics", f.legacy,
               "the physics before the fidelity protocol: QuickStep at 0.01 s, no actuator limits, no contact "
               "correction cap, no settling, no energy guard, one unperturbed trial, every ground contact")
      ->group(kGroupPhysics);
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
  for (const auto& [key, value] : f.choices)
    if (!value.empty()) find_option_field(key)->set_text(o, value);
  if (std::string e = check_options(o); !e.empty()) throw std::invalid_argument(e);
  if (o.dt_s > kMaxStudiedDt * (1 + 1e-9))
    std::cerr << "adam: warning: --dt " << o.dt_s << " is above " << kMaxStudiedDt
              << " s, the largest step of the convergence study (docs/simulation.md); "
                 "check the figures with `adam fidelity`\n";
}

int parse_simulation_args(const std::string& command, CLI::App& app, int argc, char** argv, SimulationOptions& options,
                          const SimulationFlags& flags, const std::function<std::string(const std::string&)>& message) {
  if (int rc = parse_args(app, argc, argv); rc >= 0) return rc;
  try {
    finish_simulation_options(options, flags, app);
  } catch (const std::invalid_argument& e) {
    std::cerr << "adam " << command << ": " << message(e.what()) << "\n";
    return kExitUsage;
  }
  return -1;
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
