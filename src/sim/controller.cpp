#include "adam/controller.hpp"
#include "adam/splitmix.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

namespace adam {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;

/// An angle in (-pi, pi].
double wrap_angle(double a) {
  a = std::remainder(a, 2 * kPi);
  return a <= -kPi ? a + 2 * kPi : a;
}

/// Coupled phase oscillators (Kuramoto form, as Ijspeert's salamander CPG without amplitude
/// dynamics), one per powered hinge, coupled along the tree's edges between powered hinges:
///   dtheta_i/dt = 2 pi f_i + sum_j w_ij sin(theta_j - theta_i - phi_ij) - sigma_i T_i cos(theta_i)
/// where the edge (parent p, child c) has w = c's coupling both ways, phi_cp = c's phase bias
/// (c keeps that much behind p) and phi_pc = -phi_cp; T_i is the share of the module's cubes
/// in touch (Tegotae-style local feedback, Owaki et al.). Target: A_i sin(theta_i). Between
/// control steps the phase advances at the rate of the last step, so with no coupling and
/// no feedback the targets are the open-loop sine's.
class CpgController final : public Controller {
 public:
  CpgController(const RobotSpec& robot, const SimModel& model) : Controller(robot, model) {
    m_theta.assign(m_powered.size(), 0.0);
    m_rate.assign(m_powered.size(), 0.0);
  }

  void step(const Sensors& s) override {
    const std::size_t n = m_powered.size();
    if (!m_started) {
      for (std::size_t k = 0; k < n; ++k)
        m_theta[k] = 2 * kPi * m_params[k].frequency_hz * s.t_s + m_params[k].phase_deg * kDegToRad;
      m_started = true;
    } else {
      const double dt = s.t_s - m_t;
      for (std::size_t k = 0; k < n; ++k) m_theta[k] += m_rate[k] * dt;
    }
    m_t = s.t_s;
    for (std::size_t k = 0; k < n; ++k) {
      const HingeParams& p = m_params[k];
      const auto m = static_cast<std::size_t>(m_module[k]);
      const double touch = 0.5 * (s.touch.at(2 * m) + s.touch.at(2 * m + 1));
      m_rate[k] = 2 * kPi * p.frequency_hz - p.cpg_feedback * touch * std::cos(m_theta[k]);
    }
    for (std::size_t c = 0; c < n; ++c) {
      if (m_parent[c] < 0) continue;
      const auto q = static_cast<std::size_t>(m_parent[c]);
      const double w = m_params[c].cpg_coupling, phi = m_params[c].cpg_phase_bias_deg * kDegToRad;
      m_rate[c] += w * std::sin(m_theta[q] - m_theta[c] - phi);
      m_rate[q] += w * std::sin(m_theta[c] - m_theta[q] + phi);
    }
  }

  double target_rad(int joint, double t_s) const override {
    const std::size_t k = slot(joint);
    const double theta = m_theta[k] + m_rate[k] * (t_s - m_t);
    return clamp_to_stops(k, m_params[k].amplitude_deg * kDegToRad * std::sin(theta));
  }

 private:
  std::vector<double> m_theta, m_rate;
  double m_t = 0;
  bool m_started = false;
};

/// One continuous-time neuron per powered hinge (a CTRNN with a local, tree-shaped wiring):
///   tau_i dy_i/dt = -y_i + b_i + sum_k w_ik x_ik,   o_i = tanh(y_i),   target = A_i o_i
/// with the inputs x of NeuronInput. Integrated exactly for the leak over each control
/// period (y += (1 - exp(-dt/tau)) (u - y), u held), so any tau is stable; the targets are
/// held between control steps.
class NeuralController final : public Controller {
 public:
  NeuralController(const RobotSpec& robot, const SimModel& model)
      : Controller(robot, model), m_cube(model.cube_size_m), m_g(9.81) {
    m_y.assign(m_powered.size(), 0.0);
    m_out.assign(m_powered.size(), 0.0);
    m_children.assign(m_powered.size(), {});
    for (std::size_t k = 0; k < m_powered.size(); ++k)
      if (m_parent[k] >= 0) m_children[static_cast<std::size_t>(m_parent[k])].push_back(k);
  }

  void step(const Sensors& s) override {
    const double dt = m_started ? s.t_s - m_t : 0.0;
    m_started = true;
    m_t = s.t_s;
    const std::size_t n = m_powered.size();
    std::array<double, kNeuronInputs> x{};
    std::vector<double>& u = m_input;
    u.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      const HingeParams& p = m_params[k];
      const auto j = static_cast<std::size_t>(m_powered[k]);
      const auto m = static_cast<std::size_t>(m_module[k]);
      x[kInAngle] = s.angle_rad.at(j) / (kPi / 2);
      x[kInRate] = s.rate_rps.at(j) / (2 * kPi);
      x[kInTouch] = 0.5 * (s.touch.at(2 * m) + s.touch.at(2 * m + 1));
      x[kInRoll] = s.roll_rad / (kPi / 2);
      x[kInPitch] = s.pitch_rad / (kPi / 2);
      x[kInYawRate] = s.yaw_rate_rps / (2 * kPi);
      x[kInAccel] = std::tanh(s.accel_mps2.x() / m_g);
      x[kInBearingSin] = std::sin(s.bearing_rad);
      x[kInBearingCos] = std::cos(s.bearing_rad);
      x[kInDistance] = std::tanh(s.distance_m / (10 * m_cube));
      x[kInOscillator] = std::sin(2 * kPi * p.frequency_hz * s.t_s + p.phase_deg * kDegToRad);
      x[kInParent] = m_parent[k] >= 0 ? m_out[static_cast<std::size_t>(m_parent[k])] : 0.0;
      double sum = 0;
      for (std::size_t c : m_children[k]) sum += m_out[c];
      x[kInChildren] = m_children[k].empty() ? 0.0 : sum / static_cast<double>(m_children[k].size());
      x[kInSelf] = m_out[k];
      double v = p.neuron_bias;
      for (int i = 0; i < kNeuronInputs; ++i) v += p.neuron_weights[static_cast<std::size_t>(i)] * x[static_cast<std::size_t>(i)];
      u[k] = v;
    }
    // Every neuron reads the outputs of the last step (the update is synchronous).
    for (std::size_t k = 0; k < n; ++k) {
      const double a = dt > 0 ? 1.0 - std::exp(-dt / m_params[k].neuron_tau_s) : 0.0;
      m_y[k] += a * (u[k] - m_y[k]);
    }
    for (std::size_t k = 0; k < n; ++k) m_out[k] = std::tanh(m_y[k]);
  }

  double target_rad(int joint, double) const override {
    const std::size_t k = slot(joint);
    return clamp_to_stops(k, m_params[k].amplitude_deg * kDegToRad * m_out[k]);
  }

 private:
  double m_cube, m_g;
  std::vector<double> m_y, m_out;
  std::vector<double> m_input;  ///< [powered] scratch: each neuron's summed input, kept to spare an allocation per step
  std::vector<std::vector<std::size_t>> m_children;
  double m_t = 0;
  bool m_started = false;
};

}  // namespace

void Imu::read(Sensors& s, const Eigen::Matrix3d& rotation, const Eigen::Vector3d& angular_velocity,
               const Eigen::Vector3d& position, const Eigen::Vector3d& velocity, double period_s, bool first) {
  if (first) {
    const double yaw0 = std::atan2(rotation(1, 0), rotation(0, 0));
    m_mount = rotation.transpose() * Eigen::AngleAxisd(yaw0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  }
  const Eigen::Matrix3d imu = rotation * m_mount;  // IMU axes in world coordinates
  s.roll_rad = std::atan2(imu(2, 1), imu(2, 2));
  s.pitch_rad = std::asin(std::clamp(-imu(2, 0), -1.0, 1.0));
  s.yaw_rate_rps = angular_velocity.z();
  s.accel_mps2 = first ? Eigen::Vector3d::Zero() : Eigen::Vector3d(imu.transpose() * (velocity - m_velocity) / period_s);
  m_velocity = velocity;
  if (m_has_target) {
    const Eigen::Vector2d to = m_target - position.head<2>();
    const double heading = std::atan2(imu(1, 0), imu(0, 0));
    s.bearing_rad = wrap_angle(std::atan2(to.y(), to.x()) - heading);
    s.distance_m = to.norm();
  } else {
    s.bearing_rad = 0;
    s.distance_m = 0;
  }
}

bool Noise::wanted(const SimulationOptions& o) { return o.sensor_noise > 0 || o.motor_noise_deg > 0; }

Noise::Noise(const SimulationOptions& o, std::size_t joints)
    : m_state(splitmix64(o.rng_seed ^ 0x6e6f697365ull)),  // "noise"
      m_sensor(o.sensor_noise),
      m_motor_sd_rad(o.motor_noise_deg * kDegToRad),
      m_motor_rad(joints, 0.0) {}

double Noise::gauss() {
  // Box-Muller from two SplitMix64 draws; 1 - u keeps the logarithm finite.
  const double u1 = unit_interval(splitmix64(m_state += kSplitMixGamma));
  const double u2 = unit_interval(splitmix64(m_state += kSplitMixGamma));
  return std::sqrt(-2.0 * std::log(1.0 - u1)) * std::cos(2 * kPi * u2);
}

void Noise::perturb(Sensors& s, double cube_size_m) {
  if (m_sensor <= 0) return;
  const double e = m_sensor;
  for (double& q : s.angle_rad) q += e * (kPi / 2) * gauss();
  for (double& r : s.rate_rps) r += e * (2 * kPi) * gauss();
  s.roll_rad += e * (kPi / 2) * gauss();
  s.pitch_rad += e * (kPi / 2) * gauss();
  s.yaw_rate_rps += e * (2 * kPi) * gauss();
  for (int i = 0; i < 3; ++i) s.accel_mps2[i] += e * 9.81 * gauss();
  if (s.distance_m > 0) {  // a target: its sensor is noisy too (without one it reads 0)
    s.bearing_rad = wrap_angle(s.bearing_rad + e * kPi * gauss());
    s.distance_m = std::max(0.0, s.distance_m + e * 10 * cube_size_m * gauss());
  }
}

void Noise::draw_motors() {
  if (m_motor_sd_rad <= 0) return;
  for (double& m : m_motor_rad) m = m_motor_sd_rad * gauss();
}

std::int64_t control_period_steps(const SimulationOptions& options) {
  return std::max<std::int64_t>(1, std::llround(1.0 / (options.control_hz * options.dt_s)));
}

Sensors Sensors::for_model(const SimModel& model) {
  Sensors s;
  s.angle_rad.assign(model.joints.size(), 0.0);
  s.rate_rps.assign(model.joints.size(), 0.0);
  s.touch.assign(model.cube_body.size(), 0);
  return s;
}

Controller::Controller(const RobotSpec& robot, const SimModel& model) {
  if (model.module_joint.size() != robot.size())
    throw std::invalid_argument("controller: the compiled model has " + std::to_string(model.module_joint.size()) +
                                " modules, the robot " + std::to_string(robot.size()));
  std::vector<int> slot_of_module(robot.size(), -1);
  for (std::size_t i = 0; i < robot.size(); ++i) {  // preorder: a parent's slot is known before its children's
    const int j = model.module_joint[i];
    int up = robot[i].parent;
    while (up >= 0 && slot_of_module[static_cast<std::size_t>(up)] < 0) up = robot[static_cast<std::size_t>(up)].parent;
    if (j < 0 || model.joints[static_cast<std::size_t>(j)].kind != JointKind::Powered) continue;
    slot_of_module[i] = static_cast<int>(m_powered.size());
    m_powered.push_back(j);
    m_parent.push_back(up >= 0 ? slot_of_module[static_cast<std::size_t>(up)] : -1);
    m_params.push_back(robot[i].params);
    m_module.push_back(static_cast<int>(i));
    m_lo.push_back(model.joints[static_cast<std::size_t>(j)].lo_rad);
    m_hi.push_back(model.joints[static_cast<std::size_t>(j)].hi_rad);
  }
  m_slot.assign(model.joints.size(), -1);
  for (std::size_t k = 0; k < m_powered.size(); ++k) m_slot[static_cast<std::size_t>(m_powered[k])] = static_cast<int>(k);
}

std::size_t Controller::slot(int joint) const {
  const int k = joint >= 0 && static_cast<std::size_t>(joint) < m_slot.size() ? m_slot[static_cast<std::size_t>(joint)] : -1;
  if (k < 0) throw std::out_of_range("controller: joint " + std::to_string(joint) + " is not a powered joint");
  return static_cast<std::size_t>(k);
}

double Controller::clamp_to_stops(std::size_t k, double q) const { return std::clamp(q, -m_lo[k], m_hi[k]); }

ExternalController::ExternalController(const RobotSpec& robot, const SimModel& model)
    : Controller(robot, model), m_target(m_powered.size(), 0.0) {}

void ExternalController::set_targets(const std::vector<double>& targets) {
  if (targets.size() != m_powered.size())
    throw std::invalid_argument("action: expected " + std::to_string(m_powered.size()) +
                                " targets (one per powered joint), got " + std::to_string(targets.size()));
  // Checked before any is kept, so that a refused action leaves the last one in force; a NaN
  // would pass the clamp and blow the servo up.
  for (std::size_t k = 0; k < targets.size(); ++k)
    if (!std::isfinite(targets[k]))
      throw std::invalid_argument("action[" + std::to_string(k) + "]: expected a finite target (rad), got " +
                                  std::to_string(targets[k]));
  for (std::size_t k = 0; k < targets.size(); ++k) m_target[k] = clamp_to_stops(k, targets[k]);
}

std::vector<double> ExternalController::low() const {
  std::vector<double> low(m_lo.size());
  for (std::size_t k = 0; k < m_lo.size(); ++k) low[k] = -m_lo[k];
  return low;
}

std::unique_ptr<Controller> Controller::make(const RobotSpec& robot, const SimModel& model) {
  switch (robot.controller()) {
    case ControllerKind::Sine: return nullptr;
    case ControllerKind::Cpg: return std::unique_ptr<Controller>(new CpgController(robot, model));
    case ControllerKind::Neural: return std::unique_ptr<Controller>(new NeuralController(robot, model));
  }
  return nullptr;
}

}  // namespace adam
