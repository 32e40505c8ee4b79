#include "adam/mujoco_engine.hpp"
#include "adam/terrain.hpp"
#include "adam/controller.hpp"

#include <mujoco/mujoco.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include "adam/export.hpp"
#include "mujoco_settings.hpp"

namespace adam {
namespace {

std::string num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

// MuJoCo's default handlers print on standard output (and append to MUJOCO_LOG.TXT in the
// working folder), and its error handler exits the process. Adam counts warnings from
// mjData::warning (each one makes the trial invalid) and turns errors into exceptions.
void ignore_warning(const char*) {}
[[noreturn]] void throw_error(const char* msg) { throw std::runtime_error(std::string("MuJoCo error: ") + msg); }

std::mutex& loader_mutex() {
  static std::mutex m;
  return m;
}

void install_handlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_warning = ignore_warning;
    mju_user_error = throw_error;
  });
}

const char* warning_name(int w) {
  switch (w) {
    case mjWARN_INERTIA: return "singular inertia matrix";
    case mjWARN_CONTACTFULL: return "too many contacts";
    case mjWARN_CNSTRFULL: return "too many constraints";
    case mjWARN_VGEOMFULL: return "too many visual geoms";
    case mjWARN_BADQPOS: return "bad number in qpos";
    case mjWARN_BADQVEL: return "bad number in qvel";
    case mjWARN_BADQACC: return "bad number in qacc (MuJoCo reset the state)";
    case mjWARN_BADCTRL: return "bad number in ctrl";
    default: return "warning";
  }
}

void hash_bytes(std::uint64_t& h, const void* data, std::size_t n) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= 1099511628211ull;
  }
}

std::array<double, 7> pose7(const Pose& p) {
  const Eigen::Quaterniond q(p.rotation);
  return {p.position.x(), p.position.y(), p.position.z(), q.w(), q.x(), q.y(), q.z()};
}

// MuJoCo's model of one robot, compiled once from its MJCF (under the loader's lock), the copy
// the running trial edits (friction, terrain) and the one mjData its trials reset: MuJoCo's
// model/data split. Measured before (issue 28): each trial wrote and parsed its MJCF and
// allocated a fresh mjData under the lock, 28 % of MuJoCo's time in memset and page faults.
struct CompiledModel {
  std::string xml;          // the key: the MJCF it was compiled from
  mjModel* base = nullptr;  // as compiled
  mjModel* work = nullptr;  // the running trial's copy of base
  mjData* d = nullptr;      // made for work, reset by every trial
  bool busy = false;        // a MujocoSimulation runs on work and d
  CompiledModel() = default;
  CompiledModel(const CompiledModel&) = delete;
  CompiledModel& operator=(const CompiledModel&) = delete;
  ~CompiledModel() {
    if (d) mj_deleteData(d);
    if (work) mj_deleteModel(work);
    if (base) mj_deleteModel(base);
  }
};

std::shared_ptr<CompiledModel> compile_mjcf(const std::string& xml) {
  auto c = std::make_shared<CompiledModel>();
  c->xml = xml;
  {
    // The XML parser keeps global state in MuJoCo 2.2: one load at a time (once per robot
    // and thread now, not per trial).
    std::lock_guard<std::mutex> lock(loader_mutex());
    auto vfs = std::make_unique<mjVFS>();
    mj_defaultVFS(vfs.get());
    const char* name = "adam.xml";
    if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) != 0)
      throw std::runtime_error("MuJoCo: cannot make its in-memory file");
    std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), name)], xml.data(), xml.size());
    char err[1000] = "";
    c->base = mj_loadXML(name, vfs.get(), err, sizeof err);
    mj_deleteVFS(vfs.get());
    if (!c->base) throw std::runtime_error(std::string("MuJoCo rejected the model Adam wrote: ") + err);
    // A model MuJoCo loads with a warning is not the model Adam meant: refuse it too (so every
    // robot the tests build also proves that its MJCF loads without warnings).
    if (err[0] != '\0') throw std::runtime_error(std::string("MuJoCo warned when loading the model Adam wrote: ") + err);
  }
  c->base->opt.enableflags |= mjENBL_ENERGY;
  c->work = mj_copyModel(nullptr, c->base);
  c->d = mj_makeData(c->work);
  if (!c->work || !c->d) throw std::runtime_error("MuJoCo: cannot allocate the model's copy or its data");
  return c;
}

// The model compiled last on this thread: an evaluation's trials (and fidelity's held-out
// trials, which a thread runs one after another) share it. Never shared between threads.
thread_local std::shared_ptr<CompiledModel> t_compiled;

std::shared_ptr<CompiledModel> compiled_for(const std::string& xml) {
  if (t_compiled && !t_compiled->busy && t_compiled->xml == xml) return t_compiled;
  auto c = compile_mjcf(xml);
  if (!t_compiled || !t_compiled->busy) t_compiled = c;  // a busy one stays until its trial ends
  return c;
}

}  // namespace

void clear_mujoco_model_cache() { t_compiled.reset(); }

struct MujocoSimulation::Impl {
  SimModel model;
  SimulationOptions opt;
  std::shared_ptr<CompiledModel> compiled;  // owns mm and d
  mjModel* mm = nullptr;
  mjData* d = nullptr;
  std::vector<int> body_id;     // [model bodies] MuJoCo body id
  struct Motor {
    const SimJoint* joint;
    int qadr, dadr, actuator;   // actuator -1: no torque (Fmax 0)
    double v_before = 0;        // hinge speed before the step (rad/s)
  };
  double kv = 0;                // the servo's gain (N m s/rad)
  bool implicit = true;         // MuJoCo's implicit integrator
  std::vector<Motor> motors;    // powered hinges
  std::vector<int> module_qadr;  // [modules] qpos address of the module's hinge, -1 rigid
  int floor_geom = 0;
  double sink_z = -1.0;         // a body's centre below this sank through the ground
  int root_dof = 0;             // dof address of the free joint (linear part first)

  std::int64_t steps = 0;
  bool holding = false;
  double energy = 0, motor_work = 0, motor_net_work = 0;
  double energy_start = 0, max_excess = 0, guard_slack_j = 0;
  double max_penetration = 0, max_speed2 = 0;
  std::vector<Eigen::Vector3d> prev_body_v;  // [MuJoCo bodies] centre-of-mass velocity after the last substep
  std::vector<mjtNum> jac;                    // [3 x nv] scratch
  bool valid = true;
  std::string reason;
  double wall_s = 0;
  int warnings_at_start = 0;
  std::array<double, 3> head_start{};
  Trajectory traj;
  double next_record_s = 0;

  // Closed loop (docs/controllers.md), as in the ODE engine; nullptr for the open-loop sine.
  std::unique_ptr<Controller> controller;
  Sensors sensors;
  std::vector<int> joint_qadr, joint_dadr;  // [SimModel joints]
  std::vector<int> geom_cube;               // [MuJoCo geoms] cube index, -1 for the floor
  std::int64_t control_period = 1;
  Imu imu;
  std::unique_ptr<Noise> noise;              // sensor and motor noise; nullptr without (the default)
  void sense();

  ~Impl() {
    if (compiled) compiled->busy = false;
  }
  double time() const { return static_cast<double>(steps) * opt.dt_s; }
  int warnings() const {
    int n = 0;
    for (int w = 0; w < mjNWARNING; ++w) n += d->warning[w].number;
    return n;
  }
  double mechanical_energy() const { return d->energy[0] + d->energy[1]; }
  Pose body_pose(int b) const {
    const int id = body_id[b];
    Pose p;
    for (int i = 0; i < 3; ++i) {
      p.position[i] = d->xpos[3 * id + i];
      for (int j = 0; j < 3; ++j) p.rotation(i, j) = d->xmat[9 * id + 3 * i + j];
    }
    return p;
  }
  void build(const RobotSpec& robot, const Placement& pl, const SimulationOptions& evaluation, double yaw_rad,
             double lift_m);
  void control();
  double h = 0.01;              // MuJoCo's step: dt / substeps
  void after_substep();
  void record();
};

void MujocoSimulation::Impl::build(const RobotSpec& robot, const Placement& pl, const SimulationOptions& evaluation,
                                   double yaw_rad, double lift_m) {
  try {
    model = compile(robot, pl, evaluation);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("MujocoSimulation: ") + e.what());
  }
  install_handlers();
  // The trial's terrain (its seed); its size, all the MJCF says of it, is the evaluation's.
  const Terrain terrain = make_terrain(opt);
  sink_z = -(model.cube_size_m + terrain.depth_m);
  compiled = compiled_for(mjcf(model, evaluation, "adam", &terrain));
  compiled->busy = true;
  mm = compiled->work;
  d = compiled->d;
  mj_copyModel(mm, compiled->base);
  // The trial's friction on every geom (the MJCF's default class gives all of them the
  // evaluation's, friction="mu 0 0").
  const double mu = detail::mujoco_settings(opt).friction;
  for (int g = 0; g < mm->ngeom; ++g) mm->geom_friction[3 * g] = mu;
  if (!terrain.flat()) {
    // MuJoCo's hfield data: row r at y = -radius + r * spacing, column c at x likewise,
    // normalised to [0, 1] of the elevation (tested against ODE: tests/sim/terrain_test.cpp).
    const int id = mj_name2id(mm, mjOBJ_HFIELD, "terrain");
    float* data = mm->hfield_data + mm->hfield_adr[id];
    for (int r = 0; r < terrain.samples; ++r)
      for (int c = 0; c < terrain.samples; ++c)
        data[r * terrain.samples + c] = static_cast<float>((terrain.sample(c, r) + terrain.depth_m) / terrain.depth_m);
  }
  kv = detail::mujoco_settings(opt).servo_kv;
  h = opt.dt_s / opt.mujoco_substeps;
  implicit = opt.mujoco_integrator == MujocoIntegrator::Implicit;
  mj_resetData(mm, d);
  body_id.resize(model.bodies.size());
  for (std::size_t b = 0; b < model.bodies.size(); ++b)
    body_id[b] = mj_name2id(mm, mjOBJ_BODY, model.bodies[b].name.c_str());
  floor_geom = mj_name2id(mm, mjOBJ_GEOM, "floor");
  const int root = mj_name2id(mm, mjOBJ_JOINT, "root");
  root_dof = mm->jnt_dofadr[root];
  // The trial's start: the root body turned about the vertical through the origin and lifted
  // (the hinges' qpos are 0, their initial angles, in every trial).
  const Eigen::AngleAxisd turn(yaw_rad, Eigen::Vector3d::UnitZ());
  Eigen::Vector3d h0 = pl.hinge_anchor(0);
  if (yaw_rad != 0 || lift_m != 0) {
    mjtNum* q = d->qpos + mm->jnt_qposadr[root];
    const Eigen::Vector3d p = turn * Eigen::Vector3d(q[0], q[1], q[2]) + Eigen::Vector3d(0, 0, lift_m);
    const Eigen::Quaterniond r = Eigen::Quaterniond(turn) * Eigen::Quaterniond(q[3], q[4], q[5], q[6]);
    q[0] = p.x(), q[1] = p.y(), q[2] = p.z();
    q[3] = r.w(), q[4] = r.x(), q[5] = r.y(), q[6] = r.z();
    h0 = turn * h0 + Eigen::Vector3d(0, 0, lift_m);
  }
  module_qadr.assign(model.module_count(), -1);
  for (const SimJoint& j : model.joints) {
    const int jid = mj_name2id(mm, mjOBJ_JOINT, j.name.c_str());
    if (jid < 0) throw std::runtime_error("MuJoCo: joint " + j.name + " missing from the compiled model");
    module_qadr[static_cast<std::size_t>(j.module)] = mm->jnt_qposadr[jid];
    if (j.kind == JointKind::Powered)
      motors.push_back({&j, mm->jnt_qposadr[jid], mm->jnt_dofadr[jid], mj_name2id(mm, mjOBJ_ACTUATOR, j.name.c_str())});
  }
  controller = Controller::make(robot, model);
  control_period = control_period_steps(opt);
  if (Noise::wanted(opt)) noise = std::make_unique<Noise>(opt, model.joints.size());
  if (controller) {
    sensors = Sensors::for_model(model);
    for (const SimJoint& j : model.joints) {
      const int jid = mj_name2id(mm, mjOBJ_JOINT, j.name.c_str());
      joint_qadr.push_back(mm->jnt_qposadr[jid]);
      joint_dadr.push_back(mm->jnt_dofadr[jid]);
    }
    geom_cube.assign(static_cast<std::size_t>(mm->ngeom), -1);
    for (std::size_t c = 0; c < model.cube_names.size(); ++c)
      if (const int g = mj_name2id(mm, mjOBJ_GEOM, model.cube_names[c].c_str()); g >= 0)
        geom_cube[static_cast<std::size_t>(g)] = static_cast<int>(c);
  }
  mj_forward(mm, d);
  warnings_at_start = warnings();
  traj.cube_size_m = model.cube_size_m;
  if (opt.record_rate_hz > 0) record_terrain(traj, terrain);  // the ground of a recording, for the replay page
  traj.cube_local.resize(model.cube_body.size());
  for (const SimBody& b : model.bodies) {
    traj.body_cubes.push_back(b.cubes);
    for (std::size_t k = 0; k < b.cubes.size(); ++k) traj.cube_local[b.cubes[k]] = pose7(b.cube_local[k]);
  }
  head_start = {h0.x(), h0.y(), h0.z()};
  if (opt.record_rate_hz > 0) record();
  energy_start = mechanical_energy();
  // A microjoule at least: without gravity the slack would be 0 and round-off alone would trip it.
  guard_slack_j = std::max(1e-6, opt.energy_gain_slack * model.total_mass_kg * opt.gravity_mps2 * model.cube_size_m);
}

void MujocoSimulation::Impl::sense() {
  Sensors& s = sensors;
  s.t_s = time();
  for (std::size_t j = 0; j < joint_qadr.size(); ++j) {
    s.angle_rad[j] = d->qpos[joint_qadr[j]];
    s.rate_rps[j] = d->qvel[joint_dadr[j]];
  }
  std::fill(s.touch.begin(), s.touch.end(), std::uint8_t{0});
  for (int i = 0; i < d->ncon; ++i)
    for (int g : {d->contact[i].geom1, d->contact[i].geom2})
      if (const int c = geom_cube[static_cast<std::size_t>(g)]; c >= 0) s.touch[static_cast<std::size_t>(c)] = 1;
  const int id = body_id[static_cast<std::size_t>(model.head_body)];
  const Pose head = body_pose(model.head_body);
  mjtNum v6[6];
  mj_objectVelocity(mm, d, mjOBJ_BODY, id, v6, 0);  // world frame: angular, then linear at the body origin
  const Eigen::Vector3d w(v6[0], v6[1], v6[2]), v0(v6[3], v6[4], v6[5]);
  imu.read(s, head.rotation, w, head.apply(model.head_local), v0 + w.cross(head.rotation * model.head_local),
           static_cast<double>(control_period) * opt.dt_s, steps == 0);
  if (noise) noise->perturb(s, model.cube_size_m);
}

void MujocoSimulation::Impl::control() {
  // Adam's servo (docs/simulation.md, "The MuJoCo engine"): MuJoCo's velocity actuator, a
  // damper of gain kv toward the commanded speed u, its torque clamped to the stall torque.
  const double t = time();
  const double vmax = opt.max_motor_speed_rad_s;
  const bool closed = controller && !holding;
  const bool tick = !holding && steps % control_period == 0;  // a control step
  if (closed && tick) {
    sense();
    controller->step(sensors);
  }
  if (noise && tick) noise->draw_motors();
  for (Motor& mo : motors) {
    if (mo.actuator < 0) continue;
    const auto joint = static_cast<int>(mo.joint - model.joints.data());
    double target = holding ? 0.0 : closed ? controller->target_rad(joint, t) : mo.joint->target_rad(t);
    if (noise && !holding) target += noise->motor_rad(static_cast<std::size_t>(joint));
    d->ctrl[mo.actuator] = std::clamp(opt.motor_gain_per_s * (target - d->qpos[mo.qadr]), -vmax, vmax);
  }
}

void MujocoSimulation::Impl::after_substep() {
  const double dt = h;
  if (const int w = warnings(); w > warnings_at_start) {
    int which = 0;
    for (int k = 0; k < mjNWARNING; ++k)
      if (d->warning[k].number > 0) which = k;
    reason = std::string("MuJoCo: ") + warning_name(which) + " at t = " + num(time()) + " s";
    valid = false;
    return;
  }
  // Quantities of the step's forward pass (the state before the step): the energy, the
  // actuators' force and velocity, the contacts.
  const double excess = mechanical_energy() - energy_start - motor_net_work;
  max_excess = std::max(max_excess, excess);
  // RK4 applies the servos' torques at four stages; their work is not known from the one
  // actuator_force MuJoCo keeps, so the guard is off there (docs/simulation.md).
  if (opt.max_energy_gain < std::numeric_limits<double>::infinity() && opt.mujoco_integrator != MujocoIntegrator::Rk4 &&
      excess > opt.max_energy_gain * motor_work + guard_slack_j) {
    reason = "energy from nowhere: the robot has " + num(excess) + " J more than its motors gave it (" +
             num(motor_work) + " J of positive work) at t = " + num(time()) + " s, an integrator or contact error (energy guard)";
    valid = false;
    return;
  }
  // The torque each servo applied over the step times the hinge's new speed (ODE's audit
  // takes its motor's feedback the same way). MuJoCo reports the torque at the old velocity;
  // the implicit integrator applied the servo's damping at the new one: kv (v1 - v0) less.
  for (const Motor& mo : motors) {
    if (mo.actuator < 0) continue;
    const double v = d->qvel[mo.dadr];
    double torque = d->actuator_force[mo.actuator];
    if (implicit) torque -= kv * (v - mo.v_before);
    const double power = torque * 0.5 * (v + mo.v_before);
    energy += std::fabs(power) * dt;
    motor_work += std::max(0.0, power) * dt;
    motor_net_work += power * dt;
  }
  for (int c = 0; c < d->ncon; ++c) {
    const mjContact& k = d->contact[c];
    if (k.geom1 == floor_geom || k.geom2 == floor_geom) max_penetration = std::max(max_penetration, -k.dist);
  }
  // Sanity guard on the new state.
  for (int i = 0; i < mm->nq; ++i)
    if (!std::isfinite(d->qpos[i])) {
      reason = "non-finite (NaN or infinite) position at t = " + num(time()) + " s";
      valid = false;
      return;
    }
  for (int i = 0; i < mm->nv; ++i)
    if (!std::isfinite(d->qvel[i])) {
      reason = "non-finite (NaN or infinite) velocity at t = " + num(time()) + " s";
      valid = false;
      return;
    }
  // Every body's centre of mass, as ODE's guard checks every body (issue 28: this engine
  // checked the root's speed and acceleration only). The state after the step: its
  // velocities with the kinematics of the step's forward pass (positions before the step;
  // MuJoCo updates them in the next one), the centre's velocity from the body's Jacobian.
  prev_body_v.resize(static_cast<std::size_t>(mm->nbody), Eigen::Vector3d::Zero());
  jac.resize(static_cast<std::size_t>(3 * mm->nv));
  for (std::size_t i = 0; i < body_id.size(); ++i) {  // Adam's bodies, named by their index as in ODE
    const int b = body_id[i];
    mj_jacBodyCom(mm, d, jac.data(), nullptr, b);
    Eigen::Vector3d v = Eigen::Vector3d::Zero();
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < mm->nv; ++k) v[i] += jac[static_cast<std::size_t>(i * mm->nv + k)] * d->qvel[k];
    const double speed = v.norm();
    if (speed > opt.max_speed_mps) {
      reason = "body " + std::to_string(i) + " speed " + num(speed) + " m/s above the bound " +
               num(opt.max_speed_mps) + " at t = " + num(time()) + " s";
      valid = false;
      return;
    }
    const double accel = (v - prev_body_v[static_cast<std::size_t>(b)]).norm() / dt;
    if (accel > opt.max_accel_mps2) {
      reason = "body " + std::to_string(i) + " acceleration " + num(accel) + " m/s^2 above the bound " +
               num(opt.max_accel_mps2) + " at t = " + num(time()) + " s";
      valid = false;
      return;
    }
    prev_body_v[static_cast<std::size_t>(b)] = v;
    max_speed2 = std::max(max_speed2, speed * speed);
  }
  // Angular speeds: of the free joint's body and of every hinge relative to its parent.
  for (int i = 0; i < mm->nv; ++i) {
    if (i >= root_dof && i < root_dof + 3) continue;  // the free joint's linear velocity
    if (std::fabs(d->qvel[i]) > opt.max_angular_speed_rad_s) {
      reason = "angular speed " + num(std::fabs(d->qvel[i])) + " rad/s above the bound " +
               num(opt.max_angular_speed_rad_s) + " at t = " + num(time()) + " s";
      valid = false;
      return;
    }
  }
  for (int b = 1; b < mm->nbody; ++b)
    if (d->xipos[3 * b + 2] <= sink_z) {
      reason = "body " + std::to_string(b - 1) + " sank through the ground (centre at z = " + num(d->xipos[3 * b + 2]) +
               " m) at t = " + num(time()) + " s";
      valid = false;
      return;
    }
}

void MujocoSimulation::Impl::record() {
  traj.times_s.push_back(time());
  auto& frame = traj.frames.emplace_back();
  for (std::size_t b = 0; b < body_id.size(); ++b) frame.push_back(pose7(body_pose(static_cast<int>(b))));
  next_record_s = static_cast<double>(traj.times_s.size()) / opt.record_rate_hz;
}

MujocoSimulation::MujocoSimulation(const RobotSpec& robot, const Placement& placement, const SimulationOptions& options)
    : m(std::make_unique<Impl>()) {
  const auto t0 = std::chrono::steady_clock::now();
  m->opt = options;
  m->build(robot, placement, options, 0, 0);
  m->wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

MujocoSimulation::MujocoSimulation(const RobotSpec& robot, const Placement& placement, const SimulationOptions& options,
                                   const SimulationOptions& trial, double yaw_rad, double lift_m)
    : m(std::make_unique<Impl>()) {
  const auto t0 = std::chrono::steady_clock::now();
  m->opt = trial;
  m->build(robot, placement, options, yaw_rad, lift_m);
  m->wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

MujocoSimulation::~MujocoSimulation() = default;
MujocoSimulation::MujocoSimulation(MujocoSimulation&&) noexcept = default;
MujocoSimulation& MujocoSimulation::operator=(MujocoSimulation&&) noexcept = default;

bool MujocoSimulation::step() {
  Impl& s = *m;
  if (!s.valid) return false;
  // Controls are set once per step dt (as in ODE); MuJoCo takes `substeps` steps of dt / substeps.
  s.control();
  for (int k = 0; k < s.opt.mujoco_substeps && s.valid; ++k) {
    for (Impl::Motor& mo : s.motors) mo.v_before = s.d->qvel[mo.dadr];
    try {
      mj_step(s.mm, s.d);
    } catch (const std::runtime_error& e) {
      s.valid = false;
      s.reason = std::string(e.what()) + " at t = " + num(s.time()) + " s";
      break;
    }
    s.after_substep();
  }
  ++s.steps;
  if (s.valid && s.opt.record_rate_hz > 0 && s.time() + 0.5 * s.opt.dt_s >= s.next_record_s) {
    mj_kinematics(s.mm, s.d);
    s.record();
  }
  return s.valid;
}

SimResult MujocoSimulation::run(double time_s) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto target = static_cast<std::int64_t>(std::llround(time_s / m->opt.dt_s));
  while (m->steps < target && step()) {
  }
  mj_kinematics(m->mm, m->d);
  m->wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result();
}

bool MujocoSimulation::settle(double seconds) {
  Impl& s = *m;
  const auto t0 = std::chrono::steady_clock::now();
  const auto target = s.steps + static_cast<std::int64_t>(std::llround(seconds / s.opt.dt_s));
  s.holding = true;
  while (s.steps < target && step()) {
  }
  s.holding = false;
  s.wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!s.valid) return false;
  mj_forward(s.mm, s.d);  // kinematics and energy of the settled state
  s.steps = 0;
  s.energy = s.motor_work = s.motor_net_work = s.max_penetration = s.max_speed2 = s.max_excess = 0;
  s.energy_start = s.mechanical_energy();
  const Eigen::Vector3d h = head_position();
  s.head_start = {h.x(), h.y(), h.z()};
  if (s.opt.record_rate_hz > 0) {
    s.traj.times_s.clear();
    s.traj.frames.clear();
    s.record();
  }
  return true;
}

SimResult MujocoSimulation::result() const {
  const Impl& s = *m;
  SimResult r;
  r.valid = s.valid;
  r.reason = s.reason;
  r.head_start = s.head_start;
  const Eigen::Vector3d h = head_position();
  r.head_end = {h.x(), h.y(), h.z()};
  r.fitness = s.valid ? std::hypot(h.x(), h.y()) : 0.0;
  r.time_s = s.time();
  r.steps = s.steps;
  r.energy_j = s.energy;
  r.wall_time_s = s.wall_s;
  std::uint64_t hash = 14695981039346656037ull;
  hash_bytes(hash, s.d->qpos, sizeof(mjtNum) * static_cast<std::size_t>(s.mm->nq));
  hash_bytes(hash, s.d->qvel, sizeof(mjtNum) * static_cast<std::size_t>(s.mm->nv));
  r.state_hash = hash;
  r.bodies = s.mm->nbody - 1;
  r.joints = static_cast<int>(s.model.joints.size());
  r.ode_messages = s.warnings() - s.warnings_at_start;
  r.motor_work_j = s.motor_work;
  r.max_penetration_m = s.max_penetration;
  r.max_body_speed_mps = std::sqrt(s.max_speed2);
  r.max_excess_energy_j = s.max_excess;
  return r;
}

bool MujocoSimulation::valid() const { return m->valid; }
const std::string& MujocoSimulation::invalid_reason() const { return m->reason; }
const Trajectory& MujocoSimulation::trajectory() const { return m->traj; }
const SimModel& MujocoSimulation::model() const { return m->model; }

Eigen::Vector3d MujocoSimulation::head_position() const {
  return m->body_pose(m->model.head_body).apply(m->model.head_local);
}

const Sensors* MujocoSimulation::sensors() const { return m->controller ? &m->sensors : nullptr; }

void MujocoSimulation::set_target(const Eigen::Vector2d& world_xy) {
  m->imu.set_target(world_xy);
  m->traj.has_target = true;
  m->traj.target_xy = {world_xy.x(), world_xy.y()};
}

double MujocoSimulation::hinge_angle_rad(std::size_t module) const {
  const int a = m->module_qadr.at(module);
  return a < 0 ? 0.0 : m->d->qpos[a];
}

Pose MujocoSimulation::cube_pose(std::size_t module, int k) const {
  const std::size_t c = 2 * module + static_cast<std::size_t>(k);
  const int b = m->model.cube_body.at(c);
  const SimBody& body = m->model.bodies[static_cast<std::size_t>(b)];
  const auto at = std::find(body.cubes.begin(), body.cubes.end(), static_cast<int>(c)) - body.cubes.begin();
  return m->body_pose(b) * body.cube_local[static_cast<std::size_t>(at)];
}

std::vector<MujocoSimulation::BodyInfo> MujocoSimulation::bodies() const {
  const Impl& s = *m;
  std::vector<BodyInfo> out;
  for (int b = 1; b < s.mm->nbody; ++b) {
    BodyInfo info;
    info.name = mj_id2name(s.mm, mjOBJ_BODY, b);
    info.mass_kg = s.mm->body_mass[b];
    Eigen::Matrix3d r;
    for (int i = 0; i < 3; ++i) {
      info.com[i] = s.d->xipos[3 * b + i];
      for (int j = 0; j < 3; ++j) r(i, j) = s.d->ximat[9 * b + 3 * i + j];
    }
    const Eigen::Vector3d principal(s.mm->body_inertia[3 * b], s.mm->body_inertia[3 * b + 1], s.mm->body_inertia[3 * b + 2]);
    info.inertia = r * principal.asDiagonal() * r.transpose();
    out.push_back(std::move(info));
  }
  return out;
}

std::vector<MujocoSimulation::JointInfo> MujocoSimulation::joints() const {
  const Impl& s = *m;
  std::vector<JointInfo> out;
  for (int j = 0; j < s.mm->njnt; ++j) {
    if (s.mm->jnt_type[j] != mjJNT_HINGE) continue;
    JointInfo info;
    info.name = mj_id2name(s.mm, mjOBJ_JOINT, j);
    for (int i = 0; i < 3; ++i) {
      info.anchor[i] = s.d->xanchor[3 * j + i];
      info.axis[i] = s.d->xaxis[3 * j + i];
    }
    if (s.mm->jnt_limited[j]) {
      info.lo_rad = -s.mm->jnt_range[2 * j];
      info.hi_rad = s.mm->jnt_range[2 * j + 1];
    }
    out.push_back(std::move(info));
  }
  return out;
}

}  // namespace adam
