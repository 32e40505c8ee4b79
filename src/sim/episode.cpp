#include "adam/episode.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "adam/controller.hpp"
#include "adam/sim_model.hpp"
#include "detail/rollout.hpp"
#include "detail/trial.hpp"

namespace adam {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();

std::string num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

/// Calls add(owner, what, value, low, high) for every observation entry, in the documented
/// order (adam/episode.hpp): written once, so that names, bounds and values cannot disagree.
template <class Add>
void each_entry(const SimModel& model, const SimulationOptions& o, const Sensors& s, Add&& add) {
  for (std::size_t j = 0; j < model.joints.size(); ++j) {
    add(model.joints[j].name, ".angle", s.angle_rad[j], -kInf, kInf);
    add(model.joints[j].name, ".rate", s.rate_rps[j], -kInf, kInf);
  }
  for (std::size_t c = 0; c < model.cube_names.size(); ++c)
    add(model.cube_names[c], ".touch", static_cast<double>(s.touch[c]), 0.0, 1.0);
  static const std::string head;  // the head's IMU and the task: no owner in the name
  // Noise is added to roll and pitch unwrapped, so their ranges hold only without it; the
  // bearing is wrapped and the distance kept >= 0 either way (controller.cpp, Noise).
  const bool noisy = o.sensor_noise > 0;
  add(head, "roll", s.roll_rad, noisy ? -kInf : -kPi, noisy ? kInf : kPi);
  add(head, "pitch", s.pitch_rad, noisy ? -kInf : -kPi / 2, noisy ? kInf : kPi / 2);
  add(head, "yaw_rate", s.yaw_rate_rps, -kInf, kInf);
  add(head, "accel_x", s.accel_mps2.x(), -kInf, kInf);
  add(head, "accel_y", s.accel_mps2.y(), -kInf, kInf);
  add(head, "accel_z", s.accel_mps2.z(), -kInf, kInf);
  add(head, "bearing", s.bearing_rad, -kPi, kPi);
  add(head, "distance", s.distance_m, 0.0, kInf);
  add(head, "t", s.t_s, 0.0, o.time_s);
}

/// The model of `robot` at rest; a robot that does not compile is refused naming Episode.
SimModel compile_at_rest(const RobotSpec& robot, const SimulationOptions& options) {
  try {
    return compile(robot, detail::rest_placement(robot, options), options);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("Episode: the robot cannot be compiled: ") + e.what());
  }
}

}  // namespace

struct Episode::Impl {
  RobotSpec robot;
  SimulationOptions options;
  SimModel model;
  std::vector<double> action_low, action_high, observation_low, observation_high;
  std::vector<std::string> names;
  std::int64_t period = 1;     // physics steps per control period
  std::int64_t end_steps = 0;  // of the measured time, counted as Rollout::run counts them

  // The running trial (from reset() on).
  detail::Trial trial;
  std::unique_ptr<Simulation> sim;
  double fitness = 0;  // at the last observation
  bool ended = false;

  Observation observe() {
    Observation out;
    out.reserve(names.size());
    each_entry(model, options, sim->rollout().sense_now(),
               [&out](const std::string&, const char*, double v, double, double) { out.push_back(v); });
    return out;
  }
  StepInfo info() const {
    const SimResult r = detail::trial_result(sim->result(), trial);
    return {r.valid, r.reason, r.time_s, r.fitness};
  }
};

Episode::Episode(const RobotSpec& robot, const SimulationOptions& options) : m(std::make_unique<Impl>()) {
  if (std::string e = check_options(options); !e.empty()) throw std::invalid_argument("Episode: " + e);
  m->robot = robot;
  m->options = options;
  m->model = compile_at_rest(robot, options);
  const ExternalController stops(robot, m->model);  // the clamp every step applies
  m->action_low = stops.low();
  m->action_high = stops.high();
  each_entry(m->model, options, Sensors::for_model(m->model),
             [this](const std::string& owner, const char* what, double, double low, double high) {
               m->names.push_back(owner + what);
               m->observation_low.push_back(low);
               m->observation_high.push_back(high);
             });
  m->period = control_period_steps(options);
  m->end_steps = std::llround(options.time_s / options.dt_s);
}

Episode::~Episode() = default;
Episode::Episode(Episode&&) noexcept = default;
Episode& Episode::operator=(Episode&&) noexcept = default;

Observation Episode::reset(std::uint64_t trial_seed, int trial) {
  if (trial < 0) throw std::invalid_argument("Episode: trial: expected an index >= 0, got " + std::to_string(trial));
  SimulationOptions o = m->options;
  o.trial_seed = trial_seed;
  m->sim.reset();  // the last trial's world goes before the next is built
  m->trial = detail::make_trial(m->robot, o, trial_setup(o, trial));
  m->sim.reset(new Simulation(m->robot, m->trial.placement, o, m->trial.options, &m->trial.start, true));
  detail::begin_trial(*m->sim, m->trial);  // when settling made it invalid, the first step terminates
  m->ended = false;
  m->fitness = m->info().fitness;
  return m->observe();
}

StepResult Episode::step(const std::vector<double>& action) {
  if (!m->sim) throw std::logic_error("Episode: step before reset");
  detail::Rollout& rollout = m->sim->rollout();
  if (m->ended)
    throw std::logic_error("Episode: step after the trial ended (" +
                           std::string(rollout.valid() ? "truncated" : "terminated") + " at t = " + num(rollout.time()) +
                           " s): reset first");
  rollout.external()->set_targets(action);
  const auto t0 = std::chrono::steady_clock::now();
  const std::int64_t until = std::min(rollout.steps() + m->period, m->end_steps);
  while (rollout.steps() < until && rollout.step()) {
  }
  rollout.add_wall_time(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  StepResult out;
  out.observation = m->observe();  // before anything is brought up to date, as a control step reads them
  out.terminated = !rollout.valid();
  out.truncated = !out.terminated && rollout.steps() >= m->end_steps;
  m->ended = out.terminated || out.truncated;
  // At the end, run() steps no more and brings the state up to date as the end of a run does.
  // Not before: a pass of MuJoCo's kinematics between steps changes its next steps' bits, so
  // until then MuJoCo's head (and fitness) is of its last substep's start, as its sensors are.
  if (m->ended) m->sim->run(m->options.time_s);
  out.info = m->info();
  out.reward = out.terminated ? 0.0 : out.info.fitness - m->fitness;
  m->fitness = out.info.fitness;
  return out;
}

SimResult Episode::result() const {
  if (!m->sim) throw std::logic_error("Episode: result before reset");
  return detail::trial_result(m->sim->result(), m->trial);
}

int Episode::action_size() const { return static_cast<int>(m->action_low.size()); }
const std::vector<double>& Episode::action_low() const { return m->action_low; }
const std::vector<double>& Episode::action_high() const { return m->action_high; }
int Episode::observation_size() const { return static_cast<int>(m->names.size()); }
const std::vector<double>& Episode::observation_low() const { return m->observation_low; }
const std::vector<double>& Episode::observation_high() const { return m->observation_high; }
const std::vector<std::string>& Episode::observation_names() const { return m->names; }
const SimModel& Episode::model() const { return m->model; }
const SimulationOptions& Episode::options() const { return m->options; }

}  // namespace adam
