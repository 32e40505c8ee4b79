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
#include "detail/engine.hpp"
#include "detail/rollout.hpp"
#include "mujoco_settings.hpp"

namespace adam {
namespace {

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

// MuJoCo behind the engine interface (detail/engine.hpp): physics only. One trial's copy of
// the compiled model and its data; the servo's speed command as MuJoCo's velocity actuator;
// `substeps` MuJoCo steps per control step; the servos' power, the ground contacts' power
// (the audit), each body's state for the guard. After mj_step MuJoCo's derived quantities
// (positions of bodies and contacts, the energy, the contact forces) are those of the step's
// forward pass, the state before the step; the new velocities are qvel.
class MujocoEngine final : public detail::PhysicsEngine {
 public:
  MujocoEngine(const SimModel& model, const SimulationOptions& evaluation, const SimulationOptions& trial,
               const Terrain& terrain, double yaw_rad, double lift_m, bool touch);
  ~MujocoEngine() override {
    if (compiled) compiled->busy = false;
  }

  int substeps() const override { return opt.mujoco_substeps; }
  double substep_s() const override { return h; }
  void set_motor_speed(int joint, double speed_rps) override {
    if (const int a = joint_actuator[static_cast<std::size_t>(joint)]; a >= 0) d->ctrl[a] = speed_rps;
  }
  std::string substep() override;
  void refresh_poses() override { mj_kinematics(mm, d); }
  void refresh() override {
    try {
      mj_forward(mm, d);
    } catch (const std::runtime_error&) {
      mj_kinematics(mm, d);  // a state MuJoCo cannot take forward is already an invalid trial
    }
  }

  int body_count() const override { return mm->nbody - 1; }
  double joint_angle(int joint) const override { return d->qpos[joint_qadr[static_cast<std::size_t>(joint)]]; }
  double joint_rate(int joint) const override { return d->qvel[joint_dadr[static_cast<std::size_t>(joint)]]; }
  Pose body_pose(int b) const override {
    const int id = body_id[static_cast<std::size_t>(b)];
    Pose p;
    for (int i = 0; i < 3; ++i) {
      p.position[i] = d->xpos[3 * id + i];
      for (int j = 0; j < 3; ++j) p.rotation(i, j) = d->xmat[9 * id + 3 * i + j];
    }
    return p;
  }
  Eigen::Vector3d body_velocity(int b) const override;
  Eigen::Vector3d head_position() const override { return body_pose(head_body).apply(head_local); }
  detail::PointState head_state() const override;
  void body_states(std::vector<detail::BodyState>& out) override;
  double mechanical_energy() const override { return d->energy[0] + d->energy[1]; }
  bool energy_lags_step() const override { return true; }
  // RK4 applies the servos' torques at four stages; their work is not known from the one
  // actuator_force MuJoCo keeps, so the energy guard is off there (docs/simulation.md).
  bool motor_power_exact() const override { return opt.mujoco_integrator != MujocoIntegrator::Rk4; }
  double motor_power(int joint) const override { return joint_power[static_cast<std::size_t>(joint)]; }

  int contact_count() const override { return d->ncon; }
  int ground_contact_count() const override { return ground_contacts; }
  double ground_depth() const override { return step_depth; }
  const std::vector<double>& ground_powers() const override { return ground_power; }
  double lowest_point_z() const override;
  void touching(std::vector<std::uint8_t>& cubes) const override;
  std::uint64_t state_hash() const override {
    std::uint64_t hash = 14695981039346656037ull;
    detail::hash_bytes(hash, d->qpos, sizeof(mjtNum) * static_cast<std::size_t>(mm->nq));
    detail::hash_bytes(hash, d->qvel, sizeof(mjtNum) * static_cast<std::size_t>(mm->nv));
    return hash;
  }
  int warnings() const override { return total_warnings() - warnings_at_start; }

  mjModel* mm = nullptr;
  mjData* d = nullptr;

 private:
  int total_warnings() const {
    int n = 0;
    for (int w = 0; w < mjNWARNING; ++w) n += d->warning[w].number;
    return n;
  }
  bool is_ground(int geom) const { return geom == floor_geom || geom == floor_below_geom; }
  void audit_ground();

  SimulationOptions opt;
  std::shared_ptr<CompiledModel> compiled;  // owns mm and d
  std::vector<int> body_id;                  // [model bodies] MuJoCo body id
  std::vector<int> joint_qadr, joint_dadr, joint_actuator;  // [model joints]; actuator -1: none (Fmax 0, or elastic)
  std::vector<double> joint_power;           // [model joints] the servo's power over the last step (W)
  std::vector<double> v_before;              // [model joints] hinge speed before the step (rad/s)
  std::vector<int> geom_cube;                // [MuJoCo geoms] cube index, -1 for the ground
  double kv = 0;                             // the servo's gain (N m s/rad)
  bool implicit = true;                      // MuJoCo's implicit integrator
  double h = 0.01;                           // MuJoCo's step: dt / substeps
  int floor_geom = -1, floor_below_geom = -1;
  int head_body = 0;
  Eigen::Vector3d head_local = Eigen::Vector3d::Zero();
  int warnings_at_start = 0;
  bool audit = false;
  int ground_contacts = 0;                   // of the last step
  double step_depth = 0;
  std::vector<double> ground_power;          // [ground contacts of the last step] (audit)
  std::vector<mjtNum> qvel_before, qvel_mean;  // [nv] (audit)
  std::vector<mjtNum> jacp, jacr;            // [3 x nv] scratch
};

MujocoEngine::MujocoEngine(const SimModel& model, const SimulationOptions& evaluation, const SimulationOptions& trial,
                           const Terrain& terrain, double yaw_rad, double lift_m, bool touch)
    : opt(trial), audit(trial.audit) {
  (void)touch;  // contacts are MuJoCo's own: touching() reads them whenever asked
  install_handlers();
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
  floor_below_geom = mj_name2id(mm, mjOBJ_GEOM, "floor_below");
  const int root = mj_name2id(mm, mjOBJ_JOINT, "root");
  // The trial's start: the root body turned about the vertical through the origin and lifted
  // (the hinges' qpos are 0, their initial angles, in every trial).
  if (yaw_rad != 0 || lift_m != 0) {
    const Eigen::AngleAxisd turn(yaw_rad, Eigen::Vector3d::UnitZ());
    mjtNum* q = d->qpos + mm->jnt_qposadr[root];
    const Eigen::Vector3d p = turn * Eigen::Vector3d(q[0], q[1], q[2]) + Eigen::Vector3d(0, 0, lift_m);
    const Eigen::Quaterniond r = Eigen::Quaterniond(turn) * Eigen::Quaterniond(q[3], q[4], q[5], q[6]);
    q[0] = p.x(), q[1] = p.y(), q[2] = p.z();
    q[3] = r.w(), q[4] = r.x(), q[5] = r.y(), q[6] = r.z();
  }
  for (const SimJoint& j : model.joints) {
    const int jid = mj_name2id(mm, mjOBJ_JOINT, j.name.c_str());
    if (jid < 0) throw std::runtime_error("MuJoCo: joint " + j.name + " missing from the compiled model");
    joint_qadr.push_back(mm->jnt_qposadr[jid]);
    joint_dadr.push_back(mm->jnt_dofadr[jid]);
    joint_actuator.push_back(j.kind == JointKind::Powered ? mj_name2id(mm, mjOBJ_ACTUATOR, j.name.c_str()) : -1);
  }
  joint_power.assign(model.joints.size(), 0.0);
  v_before.assign(model.joints.size(), 0.0);
  geom_cube.assign(static_cast<std::size_t>(mm->ngeom), -1);
  for (std::size_t c = 0; c < model.cube_names.size(); ++c)
    if (const int g = mj_name2id(mm, mjOBJ_GEOM, model.cube_names[c].c_str()); g >= 0)
      geom_cube[static_cast<std::size_t>(g)] = static_cast<int>(c);
  head_body = model.head_body;
  head_local = model.head_local;
  jacp.resize(static_cast<std::size_t>(3 * mm->nv));
  jacr.resize(static_cast<std::size_t>(3 * mm->nv));
  mj_forward(mm, d);
  warnings_at_start = total_warnings();
}

std::string MujocoEngine::substep() {
  for (std::size_t j = 0; j < joint_actuator.size(); ++j)
    if (joint_actuator[j] >= 0) v_before[j] = d->qvel[joint_dadr[j]];
  if (audit) qvel_before.assign(d->qvel, d->qvel + mm->nv);
  try {
    mj_step(mm, d);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  if (total_warnings() > warnings_at_start) {
    int which = 0;
    for (int k = 0; k < mjNWARNING; ++k)
      if (d->warning[k].number > 0) which = k;
    return std::string("MuJoCo: ") + warning_name(which);
  }
  // The torque each servo applied over the step times the hinge's mean speed (ODE's audit
  // takes its motor's feedback the same way). MuJoCo reports the torque at the old velocity;
  // the implicit integrator applied the servo's damping at the new one: kv (v1 - v0) less.
  for (std::size_t j = 0; j < joint_actuator.size(); ++j) {
    if (joint_actuator[j] < 0) continue;
    const double v = d->qvel[joint_dadr[j]];
    double torque = d->actuator_force[joint_actuator[j]];
    if (implicit) torque -= kv * (v - v_before[j]);
    joint_power[j] = torque * 0.5 * (v + v_before[j]);
  }
  ground_contacts = 0;
  step_depth = 0;
  for (int c = 0; c < d->ncon; ++c) {
    const mjContact& k = d->contact[c];
    if (!is_ground(k.geom1) && !is_ground(k.geom2)) continue;
    ++ground_contacts;
    step_depth = std::max(step_depth, -k.dist);
  }
  if (audit) audit_ground();
  return {};
}

void MujocoEngine::audit_ground() {
  // Each ground contact's force and torque on the robot's body (mj_contactForce: in the
  // contact frame, whose rows are the normal, pointing from geom1 to geom2, and two tangents;
  // the force geom1 exerts on geom2) times the velocity of the body at the contact point, at
  // the step's mean velocity as in ODE's audit (F dt (v0 + v1) / 2 is the kinetic energy the
  // impulse changes).
  ground_power.clear();
  qvel_mean.resize(static_cast<std::size_t>(mm->nv));
  for (int i = 0; i < mm->nv; ++i) qvel_mean[static_cast<std::size_t>(i)] = 0.5 * (qvel_before[static_cast<std::size_t>(i)] + d->qvel[i]);
  for (int c = 0; c < d->ncon; ++c) {
    const mjContact& k = d->contact[c];
    const bool robot_second = is_ground(k.geom1);
    if (!robot_second && !is_ground(k.geom2)) continue;
    mjtNum local[6];
    mj_contactForce(mm, d, c, local);
    Eigen::Vector3d f = Eigen::Vector3d::Zero(), t = Eigen::Vector3d::Zero();
    for (int a = 0; a < 3; ++a)
      for (int i = 0; i < 3; ++i) {
        f[i] += local[a] * k.frame[3 * a + i];
        t[i] += local[3 + a] * k.frame[3 * a + i];
      }
    if (!robot_second) f = -f, t = -t;  // the ground is geom2: the robot feels the reaction
    const int body = mm->geom_bodyid[robot_second ? k.geom2 : k.geom1];
    mj_jac(mm, d, jacp.data(), jacr.data(), k.pos, body);
    Eigen::Vector3d v = Eigen::Vector3d::Zero(), w = Eigen::Vector3d::Zero();
    for (int i = 0; i < 3; ++i)
      for (int n = 0; n < mm->nv; ++n) {
        v[i] += jacp[static_cast<std::size_t>(i * mm->nv + n)] * qvel_mean[static_cast<std::size_t>(n)];
        w[i] += jacr[static_cast<std::size_t>(i * mm->nv + n)] * qvel_mean[static_cast<std::size_t>(n)];
      }
    ground_power.push_back(f.dot(v) + t.dot(w));
  }
}

Eigen::Vector3d MujocoEngine::body_velocity(int b) const {
  mjtNum v6[6];
  mj_objectVelocity(mm, d, mjOBJ_BODY, body_id[static_cast<std::size_t>(b)], v6, 0);
  return {v6[3], v6[4], v6[5]};
}

detail::PointState MujocoEngine::head_state() const {
  const int id = body_id[static_cast<std::size_t>(head_body)];
  const Pose head = body_pose(head_body);
  mjtNum v6[6];
  mj_objectVelocity(mm, d, mjOBJ_BODY, id, v6, 0);  // world frame: angular, then linear at the body origin
  const Eigen::Vector3d w(v6[0], v6[1], v6[2]), v0(v6[3], v6[4], v6[5]);
  return {head.rotation, w, head.apply(head_local), v0 + w.cross(head.rotation * head_local)};
}

void MujocoEngine::body_states(std::vector<detail::BodyState>& out) {
  // Every body's centre of mass after the step: its velocities from the body's Jacobians
  // (the kinematics of the step's forward pass) and the new qvel.
  out.resize(body_id.size());
  for (std::size_t i = 0; i < body_id.size(); ++i) {
    const int b = body_id[i];
    mj_jacBodyCom(mm, d, jacp.data(), jacr.data(), b);
    detail::BodyState& s = out[i];
    s.velocity.setZero();
    s.angular_velocity.setZero();
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < mm->nv; ++k) {
        s.velocity[r] += jacp[static_cast<std::size_t>(r * mm->nv + k)] * d->qvel[k];
        s.angular_velocity[r] += jacr[static_cast<std::size_t>(r * mm->nv + k)] * d->qvel[k];
      }
    s.position = {d->xipos[3 * b], d->xipos[3 * b + 1], d->xipos[3 * b + 2]};
    s.quaternion = {d->xquat[4 * b], d->xquat[4 * b + 1], d->xquat[4 * b + 2], d->xquat[4 * b + 3]};
  }
}

double MujocoEngine::lowest_point_z() const {
  double lowest = std::numeric_limits<double>::infinity();
  for (int g = 0; g < mm->ngeom; ++g) {
    if (geom_cube[static_cast<std::size_t>(g)] < 0) continue;
    const mjtNum* r = d->geom_xmat + 9 * g + 6;  // the z row
    const mjtNum* size = mm->geom_size + 3 * g;  // half extents
    lowest = std::min(lowest, d->geom_xpos[3 * g + 2] -
                                  (std::fabs(r[0]) * size[0] + std::fabs(r[1]) * size[1] + std::fabs(r[2]) * size[2]));
  }
  return lowest;
}

void MujocoEngine::touching(std::vector<std::uint8_t>& cubes) const {
  std::fill(cubes.begin(), cubes.end(), std::uint8_t{0});
  for (int i = 0; i < d->ncon; ++i)
    for (int g : {d->contact[i].geom1, d->contact[i].geom2})
      if (const int c = geom_cube[static_cast<std::size_t>(g)]; c >= 0) cubes[static_cast<std::size_t>(c)] = 1;
}

}  // namespace

struct MujocoSimulation::Impl {
  std::unique_ptr<detail::Rollout> rollout;
  MujocoEngine* engine = nullptr;  // owned by rollout
};

void clear_mujoco_model_cache() { t_compiled.reset(); }

MujocoSimulation::MujocoSimulation(const RobotSpec& robot, const Placement& placement, const SimulationOptions& options)
    : MujocoSimulation(robot, placement, options, options, 0, 0) {}

MujocoSimulation::MujocoSimulation(const RobotSpec& robot, const Placement& placement, const SimulationOptions& options,
                                   const SimulationOptions& trial, double yaw_rad, double lift_m)
    : m(std::make_unique<Impl>()) {
  const auto t0 = std::chrono::steady_clock::now();
  SimModel model = detail::compile_for("MujocoSimulation", robot, placement, options);
  // The trial's terrain (its seed); its size, all the MJCF says of it, is the evaluation's.
  const Terrain terrain = make_terrain(trial);
  Eigen::Vector3d h0 = placement.hinge_anchor(0);
  if (yaw_rad != 0 || lift_m != 0) h0 = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()) * h0 + Eigen::Vector3d(0, 0, lift_m);
  Impl& s = *m;
  s.rollout = std::make_unique<detail::Rollout>(
      robot, std::move(model), trial, terrain,
      [&](const SimModel& compiled, bool touch) {
        auto e = std::make_unique<MujocoEngine>(compiled, options, trial, terrain, yaw_rad, lift_m, touch);
        s.engine = e.get();
        return e;
      },
      h0);
  s.rollout->add_wall_time(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
}

MujocoSimulation::~MujocoSimulation() = default;
MujocoSimulation::MujocoSimulation(MujocoSimulation&&) noexcept = default;
MujocoSimulation& MujocoSimulation::operator=(MujocoSimulation&&) noexcept = default;

bool MujocoSimulation::step() { return m->rollout->step(); }
SimResult MujocoSimulation::run(double time_s) { return m->rollout->run(time_s); }
bool MujocoSimulation::settle(double seconds) { return m->rollout->settle(seconds); }
SimResult MujocoSimulation::result() const { return m->rollout->result(); }
bool MujocoSimulation::valid() const { return m->rollout->valid(); }
const std::string& MujocoSimulation::invalid_reason() const { return m->rollout->reason(); }
const Trajectory& MujocoSimulation::trajectory() const { return m->rollout->trajectory(); }
const SimModel& MujocoSimulation::model() const { return m->rollout->model(); }
Eigen::Vector3d MujocoSimulation::head_position() const { return m->engine->head_position(); }
const Sensors* MujocoSimulation::sensors() const { return m->rollout->sensors(); }
void MujocoSimulation::set_target(const Eigen::Vector2d& world_xy) { m->rollout->set_target(world_xy); }
double MujocoSimulation::hinge_angle_rad(std::size_t module) const { return m->rollout->hinge_angle_rad(module); }
Pose MujocoSimulation::cube_pose(std::size_t module, int k) const { return m->rollout->cube_pose(module, k); }

std::vector<MujocoSimulation::BodyInfo> MujocoSimulation::bodies() const {
  const mjModel* mm = m->engine->mm;
  const mjData* d = m->engine->d;
  std::vector<BodyInfo> out;
  for (int b = 1; b < mm->nbody; ++b) {
    BodyInfo info;
    info.name = mj_id2name(mm, mjOBJ_BODY, b);
    info.mass_kg = mm->body_mass[b];
    Eigen::Matrix3d r;
    for (int i = 0; i < 3; ++i) {
      info.com[i] = d->xipos[3 * b + i];
      for (int j = 0; j < 3; ++j) r(i, j) = d->ximat[9 * b + 3 * i + j];
    }
    const Eigen::Vector3d principal(mm->body_inertia[3 * b], mm->body_inertia[3 * b + 1], mm->body_inertia[3 * b + 2]);
    info.inertia = r * principal.asDiagonal() * r.transpose();
    out.push_back(std::move(info));
  }
  return out;
}

std::vector<MujocoSimulation::JointInfo> MujocoSimulation::joints() const {
  const mjModel* mm = m->engine->mm;
  const mjData* d = m->engine->d;
  std::vector<JointInfo> out;
  for (int j = 0; j < mm->njnt; ++j) {
    if (mm->jnt_type[j] != mjJNT_HINGE) continue;
    JointInfo info;
    info.name = mj_id2name(mm, mjOBJ_JOINT, j);
    for (int i = 0; i < 3; ++i) {
      info.anchor[i] = d->xanchor[3 * j + i];
      info.axis[i] = d->xaxis[3 * j + i];
    }
    if (mm->jnt_limited[j]) {
      info.lo_rad = -mm->jnt_range[2 * j];
      info.hi_rad = mm->jnt_range[2 * j + 1];
    }
    out.push_back(std::move(info));
  }
  return out;
}

}  // namespace adam
