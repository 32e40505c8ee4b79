#include "adam/simulation.hpp"
#include "adam/controller.hpp"
#include "adam/enum_names.hpp"
#include "adam/sim_model.hpp"
#include "adam/option_table.hpp"
#include "adam/splitmix.hpp"
#include "adam/terrain.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include "detail/engine.hpp"
#include "detail/rollout.hpp"
#include "detail/trial.hpp"

namespace adam {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;
constexpr double kMaxSteps = 1e9;

std::string num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}


}  // namespace

SimulationOptions default_simulation_options() { return SimulationOptions{}; }

constexpr EnumName<TrialStatistic> kTrialStatistics[] = {
    {TrialStatistic::Mean, "mean"}, {TrialStatistic::Median, "median"}, {TrialStatistic::Min, "min"}};
constexpr EnumName<Engine> kEngines[] = {{Engine::Ode, "ode"}, {Engine::Mujoco, "mujoco"}};
constexpr EnumName<MujocoIntegrator> kIntegrators[] = {
    {MujocoIntegrator::Implicit, "implicit"}, {MujocoIntegrator::Euler, "euler"}, {MujocoIntegrator::Rk4, "rk4"}};

const char* to_string(TrialStatistic s) { return enum_name(s, kTrialStatistics); }

const char* to_string(Engine e) { return enum_name(e, kEngines); }

Engine parse_engine(const std::string& name) { return parse_enum_name(name, kEngines, "engine"); }

const char* to_string(MujocoIntegrator i) { return enum_name(i, kIntegrators); }

MujocoIntegrator parse_mujoco_integrator(const std::string& name) {
  return parse_enum_name(name, kIntegrators, "MuJoCo integrator");
}

TrialStatistic parse_trial_statistic(const std::string& name) {
  return parse_enum_name(name, kTrialStatistics, "trial statistic");
}

double apply_statistic(TrialStatistic s, std::vector<double> v) {
  if (v.empty()) return 0.0;
  switch (s) {
    case TrialStatistic::Mean: {
      double sum = 0;
      for (double x : v) sum += x;
      return sum / static_cast<double>(v.size());
    }
    case TrialStatistic::Median: {
      std::sort(v.begin(), v.end());
      const std::size_t n = v.size();
      return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
    }
    case TrialStatistic::Min: return *std::min_element(v.begin(), v.end());
  }
  return 0.0;
}

std::string check_options(const SimulationOptions& o) {
  auto bad = [](const std::string& field, const std::string& expected, double got) {
    return field + ": expected " + expected + ", got " + num(got);
  };
  for (const OptionField& f : option_fields()) {
    if (f.expected.empty()) continue;
    const double v = f.number(o);
    const bool ok = f.type == OptionType::Choice ? v >= 0 && v < static_cast<double>(f.names.size())
                                                 : f.type == OptionType::Switch || f.admits(v);
    if (!ok) return bad(f.key, f.expected, v);
  }
  if (o.terrain != TerrainKind::Flat && !(o.terrain_height_m > 0 && o.terrain_height_m <= 10))
    return bad("terrain_height_m", "a height in (0, 10] cube sizes for rough and steps", o.terrain_height_m);
  // A run is a count of steps: refuse what no machine could step (and what overflows the count).
  if (o.time_s / o.dt_s > kMaxSteps || o.settle_s / o.dt_s > kMaxSteps)
    return "time_s / dt_s: expected at most " + num(kMaxSteps) + " steps, got " + num(std::max(o.time_s, o.settle_s) / o.dt_s);
  return {};
}

namespace {

/// Turns a placement about the vertical through the world origin (the head's x, y) and lifts it.
void move_placement(Placement& pl, double yaw_rad, double lift_m) {
  const Pose t{Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix(), Eigen::Vector3d(0, 0, lift_m)};
  for (Pose& p : pl.module_frames) p = t * p;
  for (Pose& p : pl.cubes) p = t * p;
}

/// compile(), a refusal (std::invalid_argument) naming the class that asked.
SimModel compiled(const RobotSpec& robot, const Placement& placement, const SimulationOptions& options) {
  try {
    return compile(robot, placement, options);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("Simulation: ") + e.what());
  }
}

/// The rollout of a trial in ODE: the world built at the trial's placement (moved to `start`
/// when given, as simulate_trial() always does, so that a trial's bits do not depend on
/// whether its start happens to be the identity).
std::unique_ptr<detail::Rollout> ode_rollout(const RobotSpec& robot, Placement placement,
                                             const SimulationOptions& trial, const TrialStart* start, bool external) {
  if (start) move_placement(placement, start->yaw_rad, start->lift_m);
  const Terrain terrain = make_terrain(trial);
  const Eigen::Vector3d h0 = placement.hinge_anchor(0);
  return std::make_unique<detail::Rollout>(
      robot, compiled(robot, placement, trial), trial, terrain,
      [&](const SimModel& model, bool touch) { return detail::make_ode_engine(model, trial, terrain, h0, touch); }, h0,
      external);
}

/// The rollout of a trial in MuJoCo: the model compiled at the unmoved placement with the
/// evaluation's options, the trial's start set on its free joint.
std::unique_ptr<detail::Rollout> mujoco_rollout(const RobotSpec& robot, const Placement& placement,
                                                const SimulationOptions& evaluation, const SimulationOptions& trial,
                                                const TrialStart& start, bool external) {
  // The trial's terrain (its seed); its size, all the MJCF says of it, is the evaluation's.
  const Terrain terrain = make_terrain(trial);
  Eigen::Vector3d h0 = placement.hinge_anchor(0);
  if (start.yaw_rad != 0 || start.lift_m != 0)
    h0 = Eigen::AngleAxisd(start.yaw_rad, Eigen::Vector3d::UnitZ()) * h0 + Eigen::Vector3d(0, 0, start.lift_m);
  return std::make_unique<detail::Rollout>(
      robot, compiled(robot, placement, evaluation), trial, terrain,
      [&](const SimModel& model, bool) {
        return detail::make_mujoco_engine(model, evaluation, trial, terrain, start.yaw_rad, start.lift_m);
      },
      h0, external);
}

}  // namespace

// The options' engine (ode_engine.cpp, mujoco_engine.cpp) under the one rollout (rollout.cpp).
struct Simulation::Impl {
  SimulationOptions opt;
  std::unique_ptr<detail::Rollout> rollout;
};

Simulation::Simulation(const RobotSpec& robot, const Placement& placement, const SimulationOptions& options)
    : Simulation(robot, placement, options, options, nullptr, false) {}

Simulation::Simulation(const RobotSpec& robot, const Placement& placement, const SimulationOptions& evaluation,
                       const SimulationOptions& trial, const TrialStart& start)
    : Simulation(robot, placement, evaluation, trial, &start, false) {}

Simulation::Simulation(const RobotSpec& robot, const Placement& placement, const SimulationOptions& evaluation,
                       const SimulationOptions& trial, const TrialStart* start, bool external)
    : m(std::make_unique<Impl>()) {
  const auto t0 = std::chrono::steady_clock::now();
  m->opt = trial;
  m->rollout = trial.engine == Engine::Mujoco
                   ? mujoco_rollout(robot, placement, evaluation, trial, start ? *start : TrialStart{}, external)
                   : ode_rollout(robot, placement, trial, start, external);
  m->rollout->add_wall_time(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
}

Simulation::~Simulation() = default;
Simulation::Simulation(Simulation&&) noexcept = default;
Simulation& Simulation::operator=(Simulation&&) noexcept = default;

detail::Rollout& Simulation::rollout() { return *m->rollout; }
bool Simulation::step() { return m->rollout->step(); }
SimResult Simulation::run(double time_s) { return m->rollout->run(time_s); }
SimResult Simulation::run() { return run(m->opt.time_s); }
bool Simulation::settle(double seconds) { return m->rollout->settle(seconds); }
SimResult Simulation::result() const { return m->rollout->result(); }
bool Simulation::valid() const { return m->rollout->valid(); }
const std::string& Simulation::invalid_reason() const { return m->rollout->reason(); }
double Simulation::time_s() const { return m->rollout->time(); }
std::int64_t Simulation::steps() const { return m->rollout->steps(); }
double Simulation::energy_j() const { return m->rollout->energy_j(); }
const SimModel& Simulation::model() const { return m->rollout->model(); }
int Simulation::body_count() const { return m->rollout->engine().body_count(); }
int Simulation::joint_count() const { return static_cast<int>(m->rollout->model().joints.size()); }
int Simulation::contact_count() const { return m->rollout->engine().contact_count(); }

int Simulation::body_of_cube(std::size_t module, int k) const {
  const std::vector<int>& cube_body = m->rollout->model().cube_body;
  if (2 * module + k >= cube_body.size() || k < 0 || k > 1)
    throw std::invalid_argument("body_of_cube: expected module < " + std::to_string(cube_body.size() / 2) +
                                " and k in {0, 1}, got " + std::to_string(module) + ", " + std::to_string(k));
  return cube_body[2 * module + k];
}

Eigen::Vector3d Simulation::head_position() const { return m->rollout->engine().head_position(); }

Pose Simulation::cube_pose(std::size_t module, int k) const {
  body_of_cube(module, k);  // checks the indices
  return m->rollout->cube_pose(module, k);
}

Eigen::Vector3d Simulation::body_velocity(int body) const {
  if (body < 0 || body >= body_count())
    throw std::invalid_argument("body_velocity: expected a body in [0, " + std::to_string(body_count()) + "), got " +
                                std::to_string(body));
  return m->rollout->engine().body_velocity(body);
}

double Simulation::hinge_angle_rad(std::size_t module) const { return m->rollout->hinge_angle_rad(module); }
double Simulation::hinge_target_rad(std::size_t module) const { return m->rollout->hinge_target_rad(module); }
const Sensors* Simulation::sensors() const { return m->rollout->sensors(); }
void Simulation::set_target(const Eigen::Vector2d& world_xy) { m->rollout->set_target(world_xy); }
std::uint64_t Simulation::state_hash() const { return m->rollout->engine().state_hash(); }
const Trajectory& Simulation::trajectory() const { return m->rollout->trajectory(); }
void Simulation::invalidate(const std::string& reason) { m->rollout->invalidate(reason); }

namespace {

std::array<double, 3> unturn(const std::array<double, 3>& p, double yaw_rad) {
  const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  return {c * p[0] + s * p[1], -s * p[0] + c * p[1], p[2]};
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

double invalid_fitness(const SimulationOptions& o) {
  if (!(o.target_distance_m > 0)) return 0.0;
  const double speed = std::isfinite(o.max_speed_mps) ? o.max_speed_mps : 100.0;
  return -speed * o.time_s;
}

double target_progress(const SimResult& r) {
  if (!r.has_target) return 0.0;
  const auto gap = [&r](const std::array<double, 3>& p) { return std::hypot(r.target[0] - p[0], r.target[1] - p[1]); };
  return gap(r.head_start) - gap(r.head_end);
}

TrialSetup trial_setup(const SimulationOptions& o, int k) {
  const std::uint64_t base = splitmix64(splitmix64(o.trial_seed) ^ static_cast<std::uint64_t>(k));
  TrialSetup t;
  t.rng_seed = splitmix64(base ^ 1) ^ o.rng_seed;  // rng_seed (0) offsets every trial's QuickStep seed
  t.yaw_deg = (2 * unit_interval(splitmix64(base ^ 2)) - 1) * o.trial_yaw_deg;
  t.drop_m = unit_interval(splitmix64(base ^ 3)) * o.trial_drop_m * o.cube_size_m;
  // A draw of its own, so that the other perturbations are those of runs without it.
  if (o.trial_friction > 1)
    t.friction_scale = std::exp((2 * unit_interval(splitmix64(base ^ 4)) - 1) * std::log(o.trial_friction));
  if (o.target_distance_m > 0) t.target_bearing_deg = (2 * unit_interval(splitmix64(base ^ 5)) - 1) * o.target_bearing_deg;
  return t;
}

namespace detail {

Placement rest_placement(const RobotSpec& robot, const SimulationOptions& options) {
  PlacementOptions po;
  po.cube_size_m = options.cube_size_m;
  return place(robot, po);
}

Trial make_trial(const RobotSpec& robot, const SimulationOptions& options, const TrialSetup& setup) {
  Trial t;
  t.placement = rest_placement(robot, options);
  t.start = TrialStart{setup.yaw_deg * kDegToRad, setup.drop_m};
  t.options = options;
  t.options.rng_seed = setup.rng_seed;
  t.options.friction = options.friction * setup.friction_scale;
  // The target in the trial's frame, from the head's start (the origin's vertical), and in
  // the world, turned with the robot.
  t.has_target = options.target_distance_m > 0;
  const double bearing = setup.target_bearing_deg * kDegToRad, reach = options.target_distance_m * options.cube_size_m;
  t.target = Eigen::Vector2d(reach * std::cos(bearing), reach * std::sin(bearing));
  t.world_target = Eigen::Rotation2Dd(t.start.yaw_rad) * t.target;
  return t;
}

bool begin_trial(Simulation& sim, const Trial& trial) {
  if (trial.has_target) sim.set_target(trial.world_target);
  return sim.settle(trial.options.settle_s);
}

SimResult trial_result(SimResult r, const Trial& trial) {
  r.head_start = unturn(r.head_start, trial.start.yaw_rad);
  r.head_end = unturn(r.head_end, trial.start.yaw_rad);
  r.has_target = trial.has_target;
  if (trial.has_target) r.target = {trial.target.x(), trial.target.y()};
  if (r.valid)
    r.fitness = trial.has_target ? target_progress(r)
                                 : std::hypot(r.head_end[0] - r.head_start[0], r.head_end[1] - r.head_start[1]);
  else
    r.fitness = invalid_fitness(trial.options);  // the evaluation's: it reads neither seed nor friction
  return r;
}

}  // namespace detail

SimResult simulate_trial(const RobotSpec& robot, const SimulationOptions& options, const TrialSetup& setup,
                         Trajectory* trajectory) {
  try {
    const detail::Trial trial = detail::make_trial(robot, options, setup);
    Simulation sim(robot, trial.placement, options, trial.options, trial.start);
    SimResult r = detail::begin_trial(sim, trial) ? sim.run(trial.options.time_s) : sim.result();
    if (trajectory) *trajectory = sim.trajectory();
    return detail::trial_result(std::move(r), trial);
  } catch (const std::exception& e) {
    SimResult r;
    r.reason = e.what();
    r.has_target = options.target_distance_m > 0;
    r.fitness = invalid_fitness(options);
    return r;
  }
}

SimResult aggregate_trials(std::vector<SimResult> trials, TrialStatistic statistic) {
  SimResult out;
  out.statistic = statistic;
  out.trials = std::move(trials);
  if (out.trials.empty()) {
    out.reason = "no trials";
    return out;
  }
  const auto k = static_cast<double>(out.trials.size());
  const SimResult& first = out.trials.front();
  out.valid = true;
  out.head_start = first.head_start;
  out.head_end = first.head_end;
  out.has_target = first.has_target;
  out.target = first.target;
  out.time_s = first.time_s;
  out.bodies = first.bodies;
  out.joints = first.joints;
  out.state_hash = 14695981039346656037ull;
  std::vector<double> fit;
  for (std::size_t i = 0; i < out.trials.size(); ++i) {
    const SimResult& t = out.trials[i];
    if (!t.valid && out.valid) {
      out.valid = false;
      out.reason = (out.trials.size() > 1 ? "trial " + std::to_string(i) + ": " : std::string()) + t.reason;
    }
    fit.push_back(t.fitness);  // an invalid trial's is invalid_fitness() (0 without a target)
    out.steps += t.steps;
    out.wall_time_s += t.wall_time_s;
    out.engine_warnings += t.engine_warnings;
    out.energy_j += t.energy_j / k;
    out.motor_work_j += t.motor_work_j / k;
    out.ground_work_j += t.ground_work_j / k;
    out.unexplained_work_j += t.unexplained_work_j / k;
    out.airborne_fraction += t.airborne_fraction / k;
    out.max_penetration_m = std::max(out.max_penetration_m, t.max_penetration_m);
    out.max_body_speed_mps = std::max(out.max_body_speed_mps, t.max_body_speed_mps);
    out.max_excess_energy_j = std::max(out.max_excess_energy_j, t.max_excess_energy_j);
    detail::hash_bytes(out.state_hash, &t.state_hash, sizeof t.state_hash);
  }
  // Invalid: the least a trial scored, an invalid trial's invalid_fitness() (0 without a target).
  out.fitness = out.valid ? apply_statistic(statistic, fit) : *std::min_element(fit.begin(), fit.end());
  return out;
}

SimResult simulate(const RobotSpec& robot, const SimulationOptions& options) {
  if (std::string e = check_options(options); !e.empty()) {
    SimResult out;
    out.statistic = options.statistic;
    out.reason = e;
    return out;
  }
  std::vector<SimResult> trials;
  trials.reserve(static_cast<std::size_t>(options.trials));
  for (int i = 0; i < options.trials; ++i) trials.push_back(simulate_trial(robot, options, trial_setup(options, i)));
  return aggregate_trials(std::move(trials), options.statistic);
}

SimResult simulate_recorded(const RobotSpec& robot, const SimulationOptions& options, double rate_hz,
                            Trajectory& trajectory) {
  if (std::string e = check_options(options); !e.empty()) return simulate(robot, options);  // its refusal
  SimulationOptions recorded = options;
  recorded.record_rate_hz = rate_hz;
  std::vector<SimResult> trials{simulate_trial(robot, recorded, trial_setup(recorded, 0), &trajectory)};
  for (int k = 1; k < options.trials; ++k) trials.push_back(simulate_trial(robot, options, trial_setup(options, k)));
  return aggregate_trials(std::move(trials), options.statistic);
}

SimulationOptions held_out(SimulationOptions options, int trials) {
  // A stream of trial seeds apart from the training ones: training uses trial_seed itself.
  options.trial_seed = splitmix64(options.trial_seed ^ 0x68656c642d6f7574ull);  // "held-out"
  options.trials = trials;
  return options;
}

SimulationOptions held_out_median(SimulationOptions options, int trials) {
  options = held_out(std::move(options), trials);
  options.statistic = TrialStatistic::Median;
  return options;
}

}  // namespace adam
