#include "detail/rollout.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace adam::detail {
namespace {

std::string num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

std::array<double, 7> pose7(const Pose& p) {
  const Eigen::Quaterniond q(p.rotation);
  return {p.position.x(), p.position.y(), p.position.z(), q.w(), q.x(), q.y(), q.z()};
}

}  // namespace

Rollout::Rollout(const RobotSpec& robot, SimModel model, const SimulationOptions& options, const Terrain& terrain,
                 const EngineMaker& make_engine, const Eigen::Vector3d& head_start, bool external)
    : m_model(std::move(model)), m_opt(options) {
  if (external) {
    auto c = std::make_unique<ExternalController>(robot, m_model);
    m_external = c.get();
    m_controller = std::move(c);
  } else {
    m_controller = Controller::make(robot, m_model);
  }
  m_engine = make_engine(m_model, m_controller != nullptr);
  m_flat = terrain.flat();
  m_sink_z = -(m_model.cube_size_m + terrain.depth_m);
  for (std::size_t j = 0; j < m_model.joints.size(); ++j)
    if (m_model.joints[j].kind == JointKind::Powered) m_powered.push_back(static_cast<int>(j));
  m_prev_velocity.assign(m_model.bodies.size(), Eigen::Vector3d::Zero());
  m_bodies.resize(m_model.bodies.size());

  m_traj.cube_size_m = m_model.cube_size_m;
  if (m_opt.record_rate_hz > 0) record_terrain(m_traj, terrain);  // the ground of a recording, for the replay page
  m_traj.cube_local.resize(m_model.cube_body.size());
  for (const SimBody& b : m_model.bodies) {
    m_traj.body_cubes.push_back(b.cubes);
    for (std::size_t k = 0; k < b.cubes.size(); ++k) m_traj.cube_local[b.cubes[k]] = pose7(b.cube_local[k]);
  }
  m_head_start = {head_start.x(), head_start.y(), head_start.z()};
  if (m_opt.record_rate_hz > 0) record();
  m_energy_start = m_engine->mechanical_energy();
  // A microjoule at least: without gravity the slack would be 0 and round-off alone would trip it.
  m_guard_slack_j =
      std::max(1e-6, m_opt.energy_gain_slack * m_model.total_mass_kg * m_opt.gravity_mps2 * m_model.cube_size_m);

  m_control_period = control_period_steps(m_opt);
  if (Noise::wanted(m_opt)) m_noise = std::make_unique<Noise>(m_opt, m_model.joints.size());
  if (m_controller) m_sensors = Sensors::for_model(m_model);
}

void Rollout::sense() {
  Sensors& s = m_sensors;
  s.t_s = time();
  for (std::size_t j = 0; j < m_model.joints.size(); ++j) {
    s.angle_rad[j] = m_engine->joint_angle(static_cast<int>(j));
    s.rate_rps[j] = m_engine->joint_rate(static_cast<int>(j));
  }
  m_engine->touching(s.touch);
  const PointState head = m_engine->head_state();
  // The acceleration's interval: a control period, except an outside policy's last step,
  // which the end of the measured time may cut short.
  const std::int64_t since = m_sensed_step >= 0 ? m_steps - m_sensed_step : m_control_period;
  m_imu.read(s, head.rotation, head.angular_velocity, head.position, head.velocity,
             static_cast<double>(since) * m_opt.dt_s, m_steps == 0);
  if (m_noise) m_noise->perturb(s, m_model.cube_size_m);
  m_sensed_step = m_steps;
}

const Sensors& Rollout::sense_now() {
  if (!m_controller) throw std::logic_error("rollout: the open-loop sine senses nothing");
  if (m_sensed_step != m_steps) sense();
  return m_sensors;
}

void Rollout::control() {
  // The servo's law: commanded speed alpha (target - q), clamped to the no-load speed.
  const double t = time();
  const double vmax = m_opt.max_motor_speed_rad_s;
  const bool closed = m_controller && !m_holding;
  const bool tick = !m_holding && m_steps % m_control_period == 0;  // a control step
  if (closed && tick) {
    if (m_sensed_step != m_steps) sense();  // else an outside policy read this step's sensors before it acted
    m_controller->step(m_sensors);
  }
  if (m_noise && tick) m_noise->draw_motors();
  for (int j : m_powered) {
    double target = m_holding ? 0.0 : closed ? m_controller->target_rad(j, t) : m_model.joints[j].target_rad(t);
    if (m_noise && !m_holding) target += m_noise->motor_rad(static_cast<std::size_t>(j));
    m_engine->set_motor_speed(j, std::clamp(m_opt.motor_gain_per_s * (target - m_engine->joint_angle(j)), -vmax, vmax));
  }
}

void Rollout::fail(const std::string& what, double t_end) {
  m_valid = false;
  m_reason = what + " at t = " + num(t_end) + " s";
}

bool Rollout::step() {
  if (!m_valid) return false;
  control();
  // Messages name the time at the end of the step.
  const double t_end = static_cast<double>(m_steps + 1) * m_opt.dt_s;
  for (int k = 0, n = m_engine->substeps(); k < n && m_valid; ++k) {
    if (std::string e = m_engine->substep(); !e.empty()) {
      fail(e, t_end);
      break;
    }
    after_substep(t_end);
  }
  ++m_steps;
  if (m_valid && m_opt.record_rate_hz > 0 && time() + 0.5 * m_opt.dt_s >= m_next_record_s) {
    m_engine->refresh_poses();
    record();
  }
  return m_valid;
}

void Rollout::after_substep(double t_end) {
  PhysicsEngine& e = *m_engine;
  const double dt = e.substep_s();
  // Motor energy: |power|, positive work, net work.
  const double work_before = m_motor_work, net_before = m_motor_net_work;
  for (int j : m_powered) {
    const double power = e.motor_power(j);
    m_energy += std::fabs(power) * dt;
    m_motor_work += std::max(0.0, power) * dt;
    m_motor_net_work += power * dt;
  }
  m_max_penetration = std::max(m_max_penetration, e.ground_depth());
  // Airborne (audit, flat ground): no ground contact and every cube clear of the ground by
  // 1 % of an edge (a resting body leaves contact for a step now and then as contacts push it out).
  if (m_opt.audit && m_flat && e.ground_contact_count() == 0 && e.lowest_point_z() > 0.01 * m_model.cube_size_m)
    ++m_airborne_steps;
  // The ground's work (audit): each contact's power on its body at the step's mean velocity.
  if (m_opt.audit)
    for (double p : e.ground_powers()) m_ground_work += p * dt;
  // Energy guard: energy the motors did not give (docs/simulation.md, "Energy guard"), with
  // the work up to the state the engine's energy is of.
  const bool guard = m_opt.max_energy_gain < std::numeric_limits<double>::infinity() && e.motor_power_exact();
  if (guard || m_opt.audit) {
    const bool lag = e.energy_lags_step();
    const double work = lag ? work_before : m_motor_work;
    const double excess = e.mechanical_energy() - m_energy_start - (lag ? net_before : m_motor_net_work);
    m_max_excess = std::max(m_max_excess, excess);
    if (guard && excess > m_opt.max_energy_gain * work + m_guard_slack_j) {
      m_reason = "energy from nowhere: the robot has " + num(excess) + " J more than its motors gave it (" + num(work) +
                 " J of positive work) at t = " + num(t_end) + " s, an integrator or contact error (energy guard)";
      m_valid = false;
      return;
    }
  }
  // Sanity guard. The common case (every body finite and well inside the bounds) is decided
  // on a sum and on squared norms; anything near a bound takes the exact tests below, so
  // the decisions and their messages are those of the plain tests.
  e.body_states(m_bodies);
  const double max_v2 = m_opt.max_speed_mps * m_opt.max_speed_mps * (1 - 1e-9);
  const double max_w2 = m_opt.max_angular_speed_rad_s * m_opt.max_angular_speed_rad_s * (1 - 1e-9);
  const double max_dv2 = (m_opt.max_accel_mps2 * dt) * (m_opt.max_accel_mps2 * dt) * (1 - 1e-9);
  for (std::size_t b = 0; b < m_bodies.size(); ++b) {
    const BodyState& s = m_bodies[b];
    const Eigen::Vector3d& p = s.position;
    const Eigen::Vector3d& v = s.velocity;
    const Eigen::Vector3d& w = s.angular_velocity;
    const auto& q = s.quaternion;
    const double sum = p[0] + p[1] + p[2] + v[0] + v[1] + v[2] + w[0] + w[1] + w[2] + q[0] + q[1] + q[2] + q[3];
    const double v2 = v.squaredNorm();
    if (std::isfinite(sum) && v2 < max_v2 && w.squaredNorm() < max_w2 && (v - m_prev_velocity[b]).squaredNorm() < max_dv2 &&
        p.z() > m_sink_z) {
      m_prev_velocity[b] = v;
      m_max_speed2 = std::max(m_max_speed2, v2);
      continue;
    }
    const std::string body = "body " + std::to_string(b);
    if (!p.allFinite() || !v.allFinite() || !w.allFinite() || !std::isfinite(q[0] + q[1] + q[2] + q[3]))
      return fail("non-finite (NaN or infinite) state of " + body, t_end);
    if (v.norm() > m_opt.max_speed_mps)
      return fail(body + " speed " + num(v.norm()) + " m/s above the bound " + num(m_opt.max_speed_mps), t_end);
    if (w.norm() > m_opt.max_angular_speed_rad_s)
      return fail(body + " angular speed " + num(w.norm()) + " rad/s above the bound " + num(m_opt.max_angular_speed_rad_s),
                  t_end);
    // A huge step lets bodies tunnel through the ground; whatever it scores is no physics.
    if (p.z() <= m_sink_z) return fail(body + " sank through the ground (centre at z = " + num(p.z()) + " m)", t_end);
    const double accel = (v - m_prev_velocity[b]).norm() / dt;
    if (accel > m_opt.max_accel_mps2)
      return fail(body + " acceleration " + num(accel) + " m/s^2 above the bound " + num(m_opt.max_accel_mps2), t_end);
    m_prev_velocity[b] = v;
    m_max_speed2 = std::max(m_max_speed2, v.squaredNorm());
  }
}

SimResult Rollout::run(double time_s) {
  // Step count from the time, so that the end time is steps * dt exactly. The wall clock is
  // read around the whole loop: two reads per step cost 1-2 % of a small robot's step.
  const auto t0 = std::chrono::steady_clock::now();
  const auto target = static_cast<std::int64_t>(std::llround(time_s / m_opt.dt_s));
  while (m_steps < target && step()) {
  }
  m_engine->refresh();
  m_wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result();
}

bool Rollout::settle(double seconds) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto target = m_steps + static_cast<std::int64_t>(std::llround(seconds / m_opt.dt_s));
  m_holding = true;
  while (m_steps < target && step()) {
  }
  m_holding = false;
  m_wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!m_valid) return false;
  // The measured time starts here, from the settled pose.
  m_engine->refresh();  // kinematics and energy of the settled state
  m_steps = 0;
  m_sensed_step = -1;
  m_energy = m_motor_work = m_motor_net_work = m_ground_work = m_max_penetration = m_max_speed2 = m_max_excess = 0;
  m_energy_start = m_engine->mechanical_energy();
  m_airborne_steps = 0;
  const Eigen::Vector3d h = m_engine->head_position();
  m_head_start = {h.x(), h.y(), h.z()};
  if (m_opt.record_rate_hz > 0) {
    m_traj.times_s.clear();
    m_traj.frames.clear();
    record();
  }
  return true;
}

SimResult Rollout::result() const {
  SimResult r;
  r.valid = m_valid;
  r.reason = m_reason;
  r.head_start = m_head_start;
  const Eigen::Vector3d h = m_engine->head_position();
  r.head_end = {h.x(), h.y(), h.z()};
  r.fitness = m_valid ? std::hypot(h.x(), h.y()) : 0.0;
  r.time_s = time();
  r.steps = m_steps;
  r.energy_j = m_energy;
  r.wall_time_s = m_wall_s;
  r.state_hash = m_engine->state_hash();
  r.bodies = m_engine->body_count();
  r.joints = static_cast<int>(m_model.joints.size());
  r.engine_warnings = m_engine->warnings();
  r.motor_work_j = m_motor_work;
  r.ground_work_j = m_ground_work;
  // What the motors and the ground do not account for: energy the integrator or the joint
  // and self-contact corrections made (positive) or took (negative).
  if (m_opt.audit)
    r.unexplained_work_j = (m_engine->mechanical_energy() - m_energy_start) - m_motor_net_work - m_ground_work;
  r.max_penetration_m = m_max_penetration;
  // Of the engine's steps (MuJoCo takes `substeps` per control step).
  const auto physics_steps = m_steps * m_engine->substeps();
  r.airborne_fraction = physics_steps > 0 ? static_cast<double>(m_airborne_steps) / static_cast<double>(physics_steps) : 0.0;
  r.max_body_speed_mps = std::sqrt(m_max_speed2);
  r.max_excess_energy_j = m_max_excess;
  return r;
}

void Rollout::invalidate(const std::string& reason) {
  if (!m_valid) return;
  m_valid = false;
  m_reason = reason;
}

double Rollout::hinge_angle_rad(std::size_t module) const {
  const int j = m_model.module_joint.at(module);
  return j < 0 ? 0.0 : m_engine->joint_angle(j);
}

double Rollout::hinge_target_rad(std::size_t module) const {
  const int j = m_model.module_joint.at(module);
  if (j < 0 || m_model.joints[static_cast<std::size_t>(j)].kind != JointKind::Powered) return 0.0;
  if (m_controller && !m_holding) return m_controller->target_rad(j, time());
  return m_model.joints[static_cast<std::size_t>(j)].target_rad(time());
}

Pose Rollout::cube_pose(std::size_t module, int k) const {
  const std::size_t c = 2 * module + static_cast<std::size_t>(k);
  const int b = m_model.cube_body.at(c);
  const SimBody& body = m_model.bodies[static_cast<std::size_t>(b)];
  const auto at = std::find(body.cubes.begin(), body.cubes.end(), static_cast<int>(c)) - body.cubes.begin();
  return m_engine->body_pose(b) * body.cube_local[static_cast<std::size_t>(at)];
}

void Rollout::set_target(const Eigen::Vector2d& world_xy) {
  m_imu.set_target(world_xy);
  m_traj.has_target = true;
  m_traj.target_xy = {world_xy.x(), world_xy.y()};
}

void Rollout::record() {
  m_traj.times_s.push_back(time());
  auto& frame = m_traj.frames.emplace_back();
  frame.reserve(m_model.bodies.size());
  for (std::size_t b = 0; b < m_model.bodies.size(); ++b) frame.push_back(pose7(m_engine->body_pose(static_cast<int>(b))));
  m_next_record_s = static_cast<double>(m_traj.times_s.size()) / m_opt.record_rate_hz;
}

}  // namespace adam::detail
