// The one table of simulation options (adam/option_table.hpp). A new option is an entry
// here (with its field in adam/simulation.hpp) and its use; docs/architecture.md shows one.
#include "adam/option_table.hpp"

#include <cmath>
#include <stdexcept>

#include "adam/terrain.hpp"

namespace adam {

// A field added to SimulationOptions needs its entry below, or settings.json, the MPI wire
// format and the checks would not know it: this fires so that the table gets updated.
#if defined(__x86_64__) && defined(__linux__)
static_assert(sizeof(SimulationOptions) == 328, "SimulationOptions changed: add the field's entry to option_fields()");
#endif

namespace {

using O = SimulationOptions;
using json = nlohmann::json;
// `before` of a field whose old runs had today's default.
const char* const kDefault = "default";


template <typename Enum>
int code_of(Enum e) {
  return static_cast<int>(e);
}

// Keys and flags as run folders and scripts since the first release spell them. The order
// is that of the checks and of `adam simulate` command lines: the fields with a flag first.
std::vector<OptionField> fields_with_flags() {
  return {
      {.key = "time_s", .concern = "protocol", .real = &O::time_s, .lo = 0, .finite = true,
       .expected = "a finite time >= 0", .cli = OptionCli::Shared, .flag = "--time",
       .help = "measured simulated time per trial (s), after settling"},
      {.key = "stepper", .concern = "solver", .type = OptionType::Choice, .names = {"quick", "exact"},
       .code = [](const O& o) { return code_of(o.stepper); },
       .set_code = [](O& o, int c) { o.stepper = static_cast<Stepper>(c); }, .expected = "quick or exact",
       .cli = OptionCli::Own, .flag = "--exact/--quick"},
      {.key = "dt_s", .concern = "solver", .real = &O::dt_s, .lo = 0, .hi = 1, .lo_open = true,
       .expected = "a step in (0, 1] s", .cli = OptionCli::Shared, .flag = "--dt",
       .help = "step size (s); above 0.01 is outside the convergence study"},
      {.key = "cube_size_m", .concern = "world", .real = &O::cube_size_m, .lo = 0, .lo_open = true, .finite = true,
       .expected = "> 0", .cli = OptionCli::Own, .flag = "--cube-size"},
      // Runs made before the second engine ran in ODE.
      {.key = "engine", .concern = "solver", .type = OptionType::Choice, .names = {"ode", "mujoco"},
       .code = [](const O& o) { return code_of(o.engine); },
       .set_code = [](O& o, int c) { o.engine = static_cast<Engine>(c); }, .expected = "ode or mujoco",
       .before = "\"ode\"", .cli = OptionCli::Shared, .flag = "--engine",
       .help = "physics engine: ode (Adam's own) or mujoco (the same robot, controller and trials in MuJoCo 2.2; "
               "ODE's solver options do not apply)"},
      {.key = "mujoco_integrator", .concern = "solver", .type = OptionType::Choice,
       .names = {"implicit", "euler", "rk4"}, .code = [](const O& o) { return code_of(o.mujoco_integrator); },
       .set_code = [](O& o, int c) { o.mujoco_integrator = static_cast<MujocoIntegrator>(c); },
       .expected = "implicit, euler or rk4", .before = "\"implicit\"", .cli = OptionCli::Shared,
       .flag = "--mujoco-integrator", .help = "MuJoCo's integrator"},
      {.key = "mujoco_substeps", .concern = "solver", .type = OptionType::Integer, .integer = &O::mujoco_substeps,
       .lo = 1, .hi = 1000, .expected = "1..1000", .before = kDefault, .cli = OptionCli::Shared,
       .flag = "--mujoco-substeps", .help = "MuJoCo steps per control step --dt (engine mujoco)"},
      // Runs made before reduced ground contacts had every contact.
      {.key = "ground_contacts", .concern = "solver", .type = OptionType::Choice, .names = {"all", "reduced"},
       .code = [](const O& o) { return o.reduce_ground_contacts ? 1 : 0; },
       .set_code = [](O& o, int c) { o.reduce_ground_contacts = c == 1; }, .expected = "reduced or all",
       .before = "\"all\"", .cli = OptionCli::Shared, .flag = "--ground-contacts",
       .help = "ODE's contacts with the flat ground under the exact solver: reduced (each body's set cut to at most "
               "4 points that span its support) or all (up to 4 per cube; QuickStep always keeps all; "
               "docs/simulation.md, \"Ground contacts\")"},
      {.key = "quick_iterations", .concern = "solver", .type = OptionType::Integer, .integer = &O::quick_iterations,
       .lo = 1, .expected = ">= 1", .cli = OptionCli::Shared, .flag = "--iterations",
       .help = "QuickStep iterations per step"},
      {.key = "trials", .concern = "protocol", .type = OptionType::Integer, .integer = &O::trials, .lo = 1,
       .hi = kMaxTrials, .expected = "1.." + std::to_string(kMaxTrials), .before = "1", .cli = OptionCli::Shared, .flag = "--trials",
       .help = "trials per evaluation (K), each with its own perturbation"},
      {.key = "trial_seed", .concern = "protocol", .type = OptionType::Seed, .seed = &O::trial_seed, .lo = 0,
       .expected = "a number >= 0", .before = "1", .cli = OptionCli::Shared, .flag = "--trial-seed",
       .help = "seed of the trials' perturbations"},
      {.key = "statistic", .concern = "protocol", .type = OptionType::Choice, .names = {"mean", "median", "min"},
       .code = [](const O& o) { return code_of(o.statistic); },
       .set_code = [](O& o, int c) { o.statistic = static_cast<TrialStatistic>(c); },
       .expected = "mean, median or min", .before = "\"mean\"", .cli = OptionCli::Shared, .flag = "--statistic",
       .help = "how K trials score: mean, median or min"},
      {.key = "trial_friction", .concern = "protocol", .real = &O::trial_friction, .lo = 1, .hi = 100,
       .expected = "a factor in [1, 100]", .before = "1.0", .cli = OptionCli::Shared, .flag = "--trial-friction",
       .help = "each trial's friction is mu times a factor drawn log-uniformly in [1/F, F] (1: every trial at mu)"},
      // Runs made before the fidelity protocol have none of the settling, the actuator's
      // limits and the trials' perturbations: they resume with the physics they were made
      // with (no actuator limits, no settling, one unperturbed trial).
      {.key = "settle_s", .concern = "protocol", .real = &O::settle_s, .lo = 0, .finite = true,
       .expected = "a finite time >= 0", .before = "0.0", .cli = OptionCli::Shared, .flag = "--settle",
       .help = "seconds the motors hold the initial angles before the measured time"},
      {.key = "max_motor_torque_nm", .concern = "actuator", .real = &O::max_motor_torque_nm, .lo = 0,
       .expected = ">= 0 (infinity: no limit)", .infinity_as_null = true, .before = "null", .cli = OptionCli::Shared,
       .flag = "--max-torque", .help = "servo stall torque, caps every Fmax (N m; inf: none)"},
      // Folders made before the keys named their unit (rad/s) call them *_rps.
      {.key = "max_motor_speed_rad_s", .concern = "actuator", .real = &O::max_motor_speed_rad_s, .lo = 0,
       .lo_open = true, .expected = "> 0 (infinity: no limit)", .infinity_as_null = true, .before = "null",
       .old_key = "max_motor_speed_rps", .cli = OptionCli::Shared, .flag = "--max-speed",
       .help = "servo no-load speed (rad/s; inf: none)"},
      // Runs made before closed-loop controllers had open-loop robots only, which it does not touch.
      {.key = "control_hz", .concern = "actuator", .real = &O::control_hz, .lo = 0, .lo_open = true, .finite = true,
       .expected = "a finite rate > 0", .before = kDefault, .cli = OptionCli::Shared, .flag = "--control-hz",
       .help = "how often a closed-loop controller (CONTROLLER(cpg|neural)) senses and updates (Hz; "
               "docs/controllers.md); the open-loop sine is evaluated every step"},
      // Runs made before targets and noise had neither.
      {.key = "sensor_noise", .concern = "protocol", .real = &O::sensor_noise, .lo = 0, .hi = 10,
       .expected = "a share of each sensor's scale in [0, 10]", .before = "0.0", .cli = OptionCli::Shared,
       .flag = "--sensor-noise",
       .help = "Gaussian noise on every reading of a closed-loop controller, as a share of the sensor's scale "
               "(docs/controllers.md, \"Noise\"); 0: none"},
      {.key = "motor_noise_deg", .concern = "protocol", .real = &O::motor_noise_deg, .lo = 0, .hi = 360,
       .expected = "a deviation in [0, 360] degrees", .before = "0.0", .cli = OptionCli::Shared,
       .flag = "--motor-noise",
       .help = "Gaussian noise on every powered hinge's target (standard deviation, degrees), drawn anew at each "
               "control step, for every controller; 0: none"},
      {.key = "target_distance_m", .concern = "task", .real = &O::target_distance_m, .lo = 0, .finite = true,
       .expected = "a finite distance >= 0 (0: no target)", .before = "0.0", .cli = OptionCli::Shared,
       .flag = "--target",
       .help = "directed task: each trial has a target this far from the head's start (m, times the cube size) "
               "and scores the progress towards it (docs/simulation.md, \"Targets\"); 0: no target"},
      {.key = "target_bearing_deg", .concern = "task", .real = &O::target_bearing_deg, .lo = 0, .hi = 180,
       .expected = "a range in [0, 180] degrees", .before = kDefault, .cli = OptionCli::Shared,
       .flag = "--target-bearing",
       .help = "each trial's target bearing from the script's +x axis is drawn uniformly in [-B, B] degrees"},
      // The terrain's height is part of its text ("rough:0.6"); see terrain_height_m below.
      {.key = "terrain", .concern = "task", .type = OptionType::Choice, .names = {"flat", "rough", "steps"},
       .code = [](const O& o) { return code_of(o.terrain); },
       .set_code = [](O& o, int c) { o.terrain = static_cast<TerrainKind>(c); },
       .text = [](const O& o) { return terrain_name(o.terrain, o.terrain_height_m); },
       .read_text = [](O& o, const std::string& t) { parse_terrain(t, o.terrain, o.terrain_height_m); },
       .expected = "flat, rough or steps", .before = "\"flat\"", .cli = OptionCli::Shared, .flag = "--terrain",
       .help = "the ground: flat, rough:H (random bumps a cube across) or steps:H (terraces two cubes across), H in "
               "cube sizes below z = 0; each trial draws its own (docs/simulation.md, \"Terrains\")"},
      // Runs made before the energy guard resume without it.
      {.key = "max_energy_gain", .concern = "guards", .real = &O::max_energy_gain, .lo = 0,
       .expected = ">= 0 (infinity: no energy guard)", .infinity_as_null = true, .before = "null",
       .cli = OptionCli::Shared, .flag = "--max-energy-gain",
       .help = "energy guard: a trial is invalid once the robot has more energy than its motors gave it, by this "
               "share of their positive work (plus 0.05 M g s); inf: off"},
      {.key = "record_rate_hz", .concern = "recording", .real = &O::record_rate_hz, .lo = 0, .finite = true,
       .expected = "a finite rate >= 0", .saved = false, .cli = OptionCli::Own, .flag = "--rate"},
  };
}

std::vector<OptionField> fields_without_flags() {
  return {
      {.key = "quick_sor_w", .concern = "solver", .real = &O::quick_sor_w, .lo = 0, .hi = 2, .lo_open = true,
       .hi_open = true, .expected = "a value in (0, 2)"},
      {.key = "rng_seed", .concern = "solver", .type = OptionType::Seed, .seed = &O::rng_seed},
      {.key = "world_erp", .concern = "solver", .real = &O::world_erp, .lo = 0, .hi = 1,
       .expected = "a value in [0, 1]"},
      {.key = "world_cfm", .concern = "solver", .real = &O::world_cfm, .lo = 0, .finite = true, .expected = ">= 0"},
      {.key = "gravity_mps2", .concern = "world", .real = &O::gravity_mps2, .finite = true,
       .expected = "a finite value"},
      {.key = "cube_mass_kg", .concern = "world", .real = &O::cube_mass_kg, .lo = 0, .lo_open = true,
       .finite = true, .expected = "> 0"},
      {.key = "motor_gain_per_s", .concern = "actuator", .real = &O::motor_gain_per_s, .lo = 0, .finite = true,
       .expected = "a finite gain >= 0"},
      {.key = "friction", .concern = "contacts", .real = &O::friction, .lo = 0,
       .expected = ">= 0 (infinity allowed)"},
      {.key = "contact_erp", .concern = "contacts", .real = &O::contact_erp, .lo = 0, .hi = 1,
       .expected = "a value in [0, 1]"},
      {.key = "contact_cfm", .concern = "contacts", .real = &O::contact_cfm, .lo = 0, .finite = true,
       .expected = ">= 0"},
      {.key = "max_contacts", .concern = "contacts", .type = OptionType::Integer, .integer = &O::max_contacts,
       .lo = 1, .hi = kMaxContactsPerPair, .expected = "1.." + std::to_string(kMaxContactsPerPair)},
      {.key = "contact_max_correcting_vel", .concern = "contacts", .real = &O::contact_max_correcting_vel, .lo = 0,
       .lo_open = true, .expected = "> 0", .before = kDefault},
      {.key = "contact_surface_layer", .concern = "contacts", .real = &O::contact_surface_layer, .lo = 0,
       .finite = true, .expected = "a finite depth >= 0", .before = "0.0"},
      {.key = "max_speed_mps", .concern = "guards", .real = &O::max_speed_mps, .lo = 0, .lo_open = true,
       .expected = "> 0"},
      {.key = "max_angular_speed_rad_s", .concern = "guards", .real = &O::max_angular_speed_rad_s, .lo = 0,
       .lo_open = true, .expected = "> 0", .old_key = "max_angular_speed_rps"},
      {.key = "max_accel_mps2", .concern = "guards", .real = &O::max_accel_mps2, .lo = 0, .lo_open = true,
       .expected = "> 0"},
      {.key = "energy_gain_slack", .concern = "guards", .real = &O::energy_gain_slack, .lo = 0, .finite = true,
       .expected = "a finite share >= 0", .before = kDefault},
      {.key = "trial_yaw_deg", .concern = "protocol", .real = &O::trial_yaw_deg, .lo = 0, .hi = 180,
       .expected = "a range in [0, 180] degrees", .before = "0.0"},
      {.key = "trial_drop_m", .concern = "protocol", .real = &O::trial_drop_m, .lo = 0, .finite = true,
       .expected = "a finite height >= 0", .before = "0.0"},
      // Checked with the terrain (check_options): a height only rough and steps need.
      {.key = "terrain_height_m", .concern = "task", .real = &O::terrain_height_m, .saved = false},
      {.key = "audit", .concern = "recording", .type = OptionType::Switch, .on = &O::audit, .saved = false},
  };
}

json real_json(const OptionField& f, double v) {
  if (f.infinity_as_null && !std::isfinite(v)) return nullptr;
  return v;
}

std::string choice_list(const std::vector<std::string>& names) {
  std::string s;
  for (std::size_t i = 0; i < names.size(); ++i)
    s += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
  return s;
}

/// Sets a Choice from its text (read_text throws for a bad one) or name; false: no such name.
bool read_choice(const OptionField& f, SimulationOptions& o, const std::string& t) {
  if (f.read_text) {
    f.read_text(o, t);
    return true;
  }
  for (std::size_t i = 0; i < f.names.size(); ++i)
    if (f.names[i] == t) {
      f.set_code(o, static_cast<int>(i));
      return true;
    }
  return false;
}

}  // namespace

const std::vector<OptionField>& option_fields() {
  static const std::vector<OptionField> kTable = [] {
    std::vector<OptionField> t = fields_with_flags();
    for (OptionField& f : fields_without_flags()) t.push_back(std::move(f));
    return t;
  }();
  return kTable;
}

const OptionField* find_option_field(std::string_view key) {
  for (const OptionField& f : option_fields())
    if (f.key == key) return &f;
  return nullptr;
}

bool OptionField::admits(double v) const {
  if (std::isnan(v)) return false;
  if (finite && !std::isfinite(v)) return false;
  if (lo_open ? !(v > lo) : !(v >= lo)) return false;
  return hi_open ? v < hi : v <= hi;
}

double OptionField::number(const SimulationOptions& o) const {
  switch (type) {
    case OptionType::Real: return o.*real;
    case OptionType::Integer: return o.*integer;
    case OptionType::Seed: return static_cast<double>(o.*seed);
    case OptionType::Switch: return o.*on ? 1 : 0;
    case OptionType::Choice: return code(o);
  }
  return 0;
}

json OptionField::to_json(const SimulationOptions& o) const {
  switch (type) {
    case OptionType::Real: return real_json(*this, o.*real);
    case OptionType::Integer: return o.*integer;
    case OptionType::Seed: return o.*seed;
    case OptionType::Switch: return o.*on;
    case OptionType::Choice: return text ? text(o) : names.at(static_cast<std::size_t>(code(o)));
  }
  return nullptr;
}

void OptionField::from_json(SimulationOptions& o, const json& v) const {
  switch (type) {
    case OptionType::Real:
      o.*real = infinity_as_null && v.is_null() ? std::numeric_limits<double>::infinity() : v.get<double>();
      return;
    case OptionType::Integer: o.*integer = v.get<int>(); return;
    case OptionType::Seed: o.*seed = v.get<std::uint64_t>(); return;
    case OptionType::Switch: o.*on = v.get<bool>(); return;
    case OptionType::Choice: {
      const std::string t = v.get<std::string>();
      if (!read_choice(*this, o, t))
        throw std::invalid_argument("settings: " + key + ": expected " + choice_list(names) + ", got " + t);
      return;
    }
  }
}

void OptionField::set_text(SimulationOptions& o, const std::string& value) const {
  if (!read_choice(*this, o, value))
    throw std::invalid_argument(flag + ": expected " + choice_list(names) + ", got " + value);
}

json options_to_json(const SimulationOptions& options) {
  json j = json::object();
  for (const OptionField& f : option_fields())
    if (f.saved) j[f.key] = f.to_json(options);
  return j;
}

SimulationOptions options_from_json(const json& j) {
  SimulationOptions o = default_simulation_options();
  for (const OptionField& f : option_fields()) {
    if (!f.saved) continue;
    if (j.contains(f.key))
      f.from_json(o, j.at(f.key));
    else if (!f.old_key.empty() && j.contains(f.old_key))
      f.from_json(o, j.at(f.old_key));
    else if (f.before == kDefault)
      continue;
    else if (!f.before.empty())
      f.from_json(o, json::parse(f.before));
    else
      f.from_json(o, j.at(f.key));  // throws: the key is required
  }
  return o;
}

}  // namespace adam
