#include "adam/simulation.hpp"
#include "adam/controller.hpp"
#include "adam/sim_model.hpp"
#include "adam/mujoco_engine.hpp"
#include "adam/splitmix.hpp"
#include "adam/terrain.hpp"

#include <ode/ode.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include "detail/ode_body.hpp"
#include "detail/ode_runtime.hpp"
#include "detail/support_points.hpp"

namespace adam {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;
constexpr int kMaxContactsCap = 16;
constexpr int kMaxTrials = 1000;
constexpr double kMaxSteps = 1e9;

std::string num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}


Eigen::Matrix3d from_ode(const dReal* r) {
  Eigen::Matrix3d m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m(i, j) = r[4 * i + j];
  return m;
}

Eigen::Vector3d vec(const dReal* v) { return {v[0], v[1], v[2]}; }

Pose body_pose(dBodyID b) { return {from_ode(dBodyGetRotation(b)), vec(dBodyGetPosition(b))}; }

std::array<double, 7> pose7(const Pose& p) {
  const Eigen::Quaterniond q(p.rotation);
  return {p.position.x(), p.position.y(), p.position.z(), q.w(), q.x(), q.y(), q.z()};
}

void hash_bytes(std::uint64_t& h, const void* data, std::size_t n) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= 1099511628211ull;
  }
}

enum class HingeKind : std::uint8_t { Rigid, Powered, Elastic };

struct Hinge {
  HingeKind kind = HingeKind::Rigid;
  dJointID joint = nullptr;
  dJointFeedback feedback{};
  SimJoint spec;                         // the compiled hinge: stops, servo, oscillator, spring
  bool explicit_spring = false;          // elastic torque applied explicitly (else implicit stop)
  double angle_rad = 0;                  // unwrapped, relative to the initial angle
  double raw_angle_rad = 0;              // last dJointGetHingeAngle
  int body2 = -1;                        // body of cube 1 (for the feedback lever arm)
};

}  // namespace

SimulationOptions default_simulation_options() { return SimulationOptions{}; }

const char* to_string(TrialStatistic s) {
  switch (s) {
    case TrialStatistic::Mean: return "mean";
    case TrialStatistic::Median: return "median";
    case TrialStatistic::Min: return "min";
  }
  return "?";
}

const char* to_string(Engine e) { return e == Engine::Mujoco ? "mujoco" : "ode"; }

Engine parse_engine(const std::string& name) {
  if (name == "ode") return Engine::Ode;
  if (name == "mujoco") return Engine::Mujoco;
  throw std::invalid_argument("engine: expected ode or mujoco, got '" + name + "'");
}

const char* to_string(MujocoIntegrator i) {
  switch (i) {
    case MujocoIntegrator::Implicit: return "implicit";
    case MujocoIntegrator::Euler: return "euler";
    case MujocoIntegrator::Rk4: return "rk4";
  }
  return "?";
}

MujocoIntegrator parse_mujoco_integrator(const std::string& name) {
  for (MujocoIntegrator i : {MujocoIntegrator::Implicit, MujocoIntegrator::Euler, MujocoIntegrator::Rk4})
    if (name == to_string(i)) return i;
  throw std::invalid_argument("MuJoCo integrator: expected implicit, euler or rk4, got '" + name + "'");
}

TrialStatistic parse_trial_statistic(const std::string& name) {
  for (TrialStatistic s : {TrialStatistic::Mean, TrialStatistic::Median, TrialStatistic::Min})
    if (name == to_string(s)) return s;
  throw std::invalid_argument("trial statistic: expected mean, median or min, got '" + name + "'");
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
  auto bad = [](const char* field, const char* expected, double got) {
    return std::string(field) + ": expected " + expected + ", got " + num(got);
  };
  if (!(o.time_s >= 0 && std::isfinite(o.time_s))) return bad("time_s", "a finite time >= 0", o.time_s);
  if (!(o.dt_s > 0 && o.dt_s <= 1)) return bad("dt_s", "a step in (0, 1] s", o.dt_s);
  if (o.quick_iterations < 1) return bad("quick_iterations", ">= 1", o.quick_iterations);
  if (!(o.quick_sor_w > 0 && o.quick_sor_w < 2)) return bad("quick_sor_w", "a value in (0, 2)", o.quick_sor_w);
  if (!std::isfinite(o.gravity_mps2)) return bad("gravity_mps2", "a finite value", o.gravity_mps2);
  if (!(o.cube_size_m > 0 && std::isfinite(o.cube_size_m))) return bad("cube_size_m", "> 0", o.cube_size_m);
  if (!(o.cube_mass_kg > 0 && std::isfinite(o.cube_mass_kg))) return bad("cube_mass_kg", "> 0", o.cube_mass_kg);
  if (!(o.world_erp >= 0 && o.world_erp <= 1)) return bad("world_erp", "a value in [0, 1]", o.world_erp);
  if (!(o.world_cfm >= 0 && std::isfinite(o.world_cfm))) return bad("world_cfm", ">= 0", o.world_cfm);
  if (!(o.motor_gain_per_s >= 0 && std::isfinite(o.motor_gain_per_s)))
    return bad("motor_gain_per_s", "a finite gain >= 0", o.motor_gain_per_s);
  if (!(o.friction >= 0)) return bad("friction", ">= 0 (infinity allowed)", o.friction);
  if (!(o.contact_erp >= 0 && o.contact_erp <= 1)) return bad("contact_erp", "a value in [0, 1]", o.contact_erp);
  if (!(o.contact_cfm >= 0 && std::isfinite(o.contact_cfm))) return bad("contact_cfm", ">= 0", o.contact_cfm);
  if (!(o.contact_max_correcting_vel > 0)) return bad("contact_max_correcting_vel", "> 0", o.contact_max_correcting_vel);
  if (!(o.contact_surface_layer >= 0 && std::isfinite(o.contact_surface_layer)))
    return bad("contact_surface_layer", "a finite depth >= 0", o.contact_surface_layer);
  if (o.max_contacts < 1 || o.max_contacts > kMaxContactsCap) return bad("max_contacts", "1..16", o.max_contacts);
  if (!(o.max_speed_mps > 0)) return bad("max_speed_mps", "> 0", o.max_speed_mps);
  if (!(o.max_angular_speed_rad_s > 0)) return bad("max_angular_speed_rad_s", "> 0", o.max_angular_speed_rad_s);
  if (!(o.max_accel_mps2 > 0)) return bad("max_accel_mps2", "> 0", o.max_accel_mps2);
  if (!(o.max_energy_gain >= 0)) return bad("max_energy_gain", ">= 0 (infinity: no energy guard)", o.max_energy_gain);
  if (!(o.energy_gain_slack >= 0 && std::isfinite(o.energy_gain_slack)))
    return bad("energy_gain_slack", "a finite share >= 0", o.energy_gain_slack);
  if (!(o.control_hz > 0 && std::isfinite(o.control_hz))) return bad("control_hz", "a finite rate > 0", o.control_hz);
  if (!(o.record_rate_hz >= 0 && std::isfinite(o.record_rate_hz)))
    return bad("record_rate_hz", "a finite rate >= 0", o.record_rate_hz);
  if (!(o.max_motor_torque_nm >= 0)) return bad("max_motor_torque_nm", ">= 0 (infinity: no limit)", o.max_motor_torque_nm);
  if (!(o.max_motor_speed_rad_s > 0)) return bad("max_motor_speed_rad_s", "> 0 (infinity: no limit)", o.max_motor_speed_rad_s);
  if (!(o.settle_s >= 0 && std::isfinite(o.settle_s))) return bad("settle_s", "a finite time >= 0", o.settle_s);
  if (o.trials < 1 || o.trials > kMaxTrials) return bad("trials", "1..1000", o.trials);
  if (o.mujoco_substeps < 1 || o.mujoco_substeps > 1000) return bad("mujoco_substeps", "1..1000", o.mujoco_substeps);
  if (static_cast<int>(o.engine) > static_cast<int>(Engine::Mujoco))
    return bad("engine", "ode or mujoco", static_cast<int>(o.engine));
  if (static_cast<int>(o.mujoco_integrator) > static_cast<int>(MujocoIntegrator::Rk4))
    return bad("mujoco_integrator", "implicit, euler or rk4", static_cast<int>(o.mujoco_integrator));
  if (static_cast<int>(o.statistic) > static_cast<int>(TrialStatistic::Min))
    return bad("statistic", "mean, median or min", static_cast<int>(o.statistic));
  if (!(o.trial_yaw_deg >= 0 && o.trial_yaw_deg <= 180)) return bad("trial_yaw_deg", "a range in [0, 180] degrees", o.trial_yaw_deg);
  if (!(o.trial_drop_m >= 0 && std::isfinite(o.trial_drop_m))) return bad("trial_drop_m", "a finite height >= 0", o.trial_drop_m);
  if (!(o.trial_friction >= 1 && o.trial_friction <= 100)) return bad("trial_friction", "a factor in [1, 100]", o.trial_friction);
  if (!(o.target_distance_m >= 0 && std::isfinite(o.target_distance_m)))
    return bad("target_distance_m", "a finite distance >= 0 (0: no target)", o.target_distance_m);
  if (!(o.target_bearing_deg >= 0 && o.target_bearing_deg <= 180))
    return bad("target_bearing_deg", "a range in [0, 180] degrees", o.target_bearing_deg);
  if (static_cast<int>(o.terrain) > static_cast<int>(TerrainKind::Steps))
    return bad("terrain", "flat, rough or steps", static_cast<int>(o.terrain));
  if (o.terrain != TerrainKind::Flat && !(o.terrain_height_m > 0 && o.terrain_height_m <= 10))
    return bad("terrain_height_m", "a height in (0, 10] cube sizes for rough and steps", o.terrain_height_m);
  if (!(o.sensor_noise >= 0 && o.sensor_noise <= 10)) return bad("sensor_noise", "a share of each sensor's scale in [0, 10]", o.sensor_noise);
  if (!(o.motor_noise_deg >= 0 && o.motor_noise_deg <= 360)) return bad("motor_noise_deg", "a deviation in [0, 360] degrees", o.motor_noise_deg);
  // A run is a count of steps: refuse what no machine could step (and what overflows the count).
  if (o.time_s / o.dt_s > kMaxSteps || o.settle_s / o.dt_s > kMaxSteps)
    return "time_s / dt_s: expected at most " + num(kMaxSteps) + " steps, got " + num(std::max(o.time_s, o.settle_s) / o.dt_s);
  return {};
}

struct Simulation::Impl {
  SimulationOptions opt;
  dWorldID world = nullptr;
  dSpaceID space = nullptr;
  dJointGroupID contacts = nullptr;
  dGeomID plane = nullptr;          // the ground; with a terrain, the fallback floor below its grid
  Terrain terrain;                   // the trial's terrain (flat: no heightfield)
  dHeightfieldDataID hfield_data = nullptr;
  dGeomID hfield = nullptr;          // the terrain's heightfield, in no space like the plane
  double sink_z = -1.0;              // a body's centre below this sank through the ground
  dThreadingImplementationID threading = nullptr;

  std::vector<dBodyID> bodies;
  std::vector<double> body_mass;              // [bodies] (kg), as given to ODE
  std::vector<Eigen::Matrix3d> body_inertia;  // [bodies] about the centre of mass, body axes
  double total_mass = 0;
  std::vector<int> cube_body;        // [2*modules]
  std::vector<Pose> cube_in_body;    // [2*modules]
  std::vector<Hinge> hinges;         // [modules]
  std::vector<int> powered;          // modules with a powered hinge
  std::vector<int> jointed;          // modules with any hinge joint
  std::vector<int> elastic;          // modules with an explicitly applied spring torque
  std::vector<Eigen::Vector3d> prev_velocity;  // [bodies]
  // Self-collision prefilter (see self_contact_possible): each body's cubes bounded by one box
  // in the body frame, and the body pairs that ODE would test (not joined by a hinge).
  std::vector<std::array<double, 6>> body_box;  // [bodies] centre, half extents (with a margin) in the body frame (m)
  std::vector<std::pair<int, int>> unjointed_pairs;
  std::vector<std::array<double, 6>> body_aabb;  // [bodies] scratch: world box of this step, lo xyz, hi xyz (m)
  Eigen::Vector3d head_local = Eigen::Vector3d::Zero();  // head origin in its body's frame
  std::array<double, 3> head_start{};
  double cube_size = 1.0;
  int joint_count = 0;
  int contact_count = 0;  // contact joints of the last step

  std::uint32_t rng_state = 0;
  std::int64_t steps = 0;
  double energy = 0;
  bool holding = false;        // settling: powered hinges hold their initial angles
  // Audit of the measured time.
  double motor_work = 0;
  double motor_net_work = 0;   // signed (audit)
  double ground_work = 0;
  double energy_start = 0;     // kinetic + potential energy at the start of the measured time (audit)
  double max_penetration = 0;
  std::int64_t airborne_steps = 0;
  double max_speed2 = 0;
  double max_excess = 0;       // running maximum of energy - energy_start - motor_net_work (J)
  double guard_slack_j = 0;    // energy_gain_slack * M g s
  int plane_contacts = 0;      // ground contact points of the last step
  std::vector<dJointFeedback> ground_feedback;  // [geoms * max_contacts] (audit only)
  std::vector<dBodyID> ground_feedback_body;
  std::vector<Eigen::Vector3d> audit_v0, audit_w0;  // [bodies] velocities before the step (audit only)
  int body_index(dBodyID b) const { return static_cast<int>(reinterpret_cast<std::intptr_t>(dBodyGetData(b))); }
  bool valid = true;
  std::string reason;
  double wall_s = 0;
  std::int64_t messages_at_start = 0;
  double next_record_s = 0;
  Trajectory traj;
  dContact contact_buf[kMaxContactsCap];
  // Reduced ground contacts (options.reduce_ground_contacts, with the exact solver only:
  // QuickStep's cost is linear in the rows, and it is the legacy physics, whose runs on MPI
  // workers and resumed from settings.json must not depend on a field those codecs do not
  // carry yet). reduce_ground: both hold. Each body's plane contacts of
  // this step, before the reduction, and scratch for it.
  bool reduce_ground = false;
  std::vector<std::vector<dContact>> ground_sets;  // [bodies]
  std::vector<Eigen::Vector3d> support_pos;
  std::vector<double> support_depth;

  bool ode_broken = false;  // an internal error of ODE left its space locked mid-collision

  // Closed loop (docs/controllers.md); controller is nullptr for the open-loop sine, and
  // then nothing below is read or written.
  std::unique_ptr<Controller> controller;
  Sensors sensors;
  std::vector<int> joint_module;          // [joints] module of each SimModel joint
  std::vector<int> module_joint;          // [modules] SimModel joint, -1 for a rigid hinge
  std::vector<std::uint8_t> touch_now;    // [cubes] in contact in the last collision pass
  std::int64_t control_period = 1;        // steps per control step
  int imu_body = 0;                       // the head module's cube 0 body
  Imu imu;
  std::unique_ptr<Noise> noise;           // sensor and motor noise; nullptr without (the default)
  void sense();

  ~Impl() {
    // After an internal error ODE's space stays locked and destroying it would assert again:
    // the world is leaked (a few kB, once per such rare run) rather than the process aborted.
    if (ode_broken) return;
    if (contacts) dJointGroupDestroy(contacts);
    if (plane) dGeomDestroy(plane);   // in no space
    if (hfield) dGeomDestroy(hfield);
    if (hfield_data) dGeomHeightfieldDataDestroy(hfield_data);
    if (space) dSpaceDestroy(space);  // destroys the robot's geoms (cleanup mode on)
    if (world) dWorldDestroy(world);  // destroys bodies and joints
    if (threading) dThreadingFreeImplementation(threading);
  }

  double time() const { return static_cast<double>(steps) * opt.dt_s; }

  static void near_callback(void* data, dGeomID a, dGeomID b) {
    auto* self = static_cast<Impl*>(data);
    if (a == self->plane || a == self->hfield) std::swap(a, b);  // ground contacts: the robot's geom first, so f1 is on the robot
    dBodyID ba = dGeomGetBody(a), bb = dGeomGetBody(b);
    // Geoms of one body are never paired by ODE; bodies joined by a hinge are not tested.
    if (ba && bb && dAreConnectedExcluding(ba, bb, dJointTypeContact)) return;
    dContact* c = self->contact_buf;
    const int n = dCollide(a, b, self->opt.max_contacts, &c[0].geom, sizeof(dContact));
    const bool ground = b == self->plane || b == self->hfield;
    if (n > 0 && self->controller) {  // touch: the cubes of both geoms (geom data: cube + 1)
      for (dGeomID g : {a, b})
        if (const auto cube = reinterpret_cast<std::intptr_t>(dGeomGetData(g)); cube > 0)
          self->touch_now[static_cast<std::size_t>(cube - 1)] = 1;
    }
    // Contacts with the plane wait in their body's set, to be reduced to its support
    // (flush_ground_contacts) once every cube has met the plane.
    const bool defer = b == self->plane && self->reduce_ground;
    for (int i = 0; i < n; ++i) {
      c[i].surface.mode = dContactApprox1 | dContactSoftERP | dContactSoftCFM;
      c[i].surface.mu = self->opt.friction;
      c[i].surface.soft_erp = self->opt.contact_erp;
      c[i].surface.soft_cfm = self->opt.contact_cfm;
      if (defer) {
        self->max_penetration = std::max(self->max_penetration, static_cast<double>(c[i].geom.depth));
        self->ground_sets[static_cast<std::size_t>(self->body_index(ba))].push_back(c[i]);
        continue;
      }
      dJointID j = dJointCreateContact(self->world, self->contacts, &c[i]);
      dJointAttach(j, ba, bb);
      if (!ground) continue;
      self->max_penetration = std::max(self->max_penetration, static_cast<double>(c[i].geom.depth));
      self->audit_ground_joint(j, ba);
    }
    if (!defer) self->contact_count += n;
  }

  /// Counts a contact joint of the ground and, with the audit, gives it a feedback slot.
  void audit_ground_joint(dJointID j, dBodyID body) {
    if (opt.audit && plane_contacts < static_cast<int>(ground_feedback.size())) {
      dJointSetFeedback(j, &ground_feedback[plane_contacts]);
      ground_feedback_body[plane_contacts] = body;
    }
    ++plane_contacts;
  }
  /// Creates the contact joints of the plane: each body's set reduced to the points that
  /// span its support (detail/support_points.hpp), bodies in index order.
  void flush_ground_contacts();

  void build(const RobotSpec& robot, const Placement& pl);
  /// Kinetic plus potential energy of the robot (J).
  double mechanical_energy() const {
    double e = 0;
    for (std::size_t i = 0; i < bodies.size(); ++i) {
      const dBodyID b = bodies[i];
      const Eigen::Vector3d v = vec(dBodyGetLinearVel(b)), w = vec(dBodyGetAngularVel(b));
      const Eigen::Matrix3d r = from_ode(dBodyGetRotation(b));
      const Eigen::Vector3d wb = r.transpose() * w;  // body axes, where the inertia holds
      e += 0.5 * body_mass[i] * v.squaredNorm() + 0.5 * wb.dot(body_inertia[i] * wb) +
           body_mass[i] * opt.gravity_mps2 * dBodyGetPosition(b)[2];
    }
    // The springs of elastic hinges store 1/2 k q^2 (both forms: the explicit torque -k q and
    // the implicit stop at q = 0 model the same spring).
    for (int i : jointed)
      if (hinges[i].kind == HingeKind::Elastic) e += 0.5 * hinges[i].spec.spring * hinges[i].angle_rad * hinges[i].angle_rad;
    return e;
  }
  bool self_contact_possible();
  bool step_once();
  double inertia_about(int body, const Eigen::Vector3d& point, const Eigen::Vector3d& axis) const;
  void control();
  void after_step();
  void record();
};

void Simulation::Impl::build(const RobotSpec& robot, const Placement& pl) {
  // The robot as plain data (adam/sim_model.hpp); this world is built from it alone.
  SimModel model;
  try {
    model = compile(robot, pl, opt);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("Simulation: ") + e.what());
  }
  const std::size_t n = robot.size();
  cube_size = model.cube_size_m;
  const double s = cube_size;
  cube_body = model.cube_body;

  detail::ensure_ode_thread();
  messages_at_start = detail::ode_messages_on_thread();
  world = dWorldCreate();
  // A world without its own threading implementation steps through ODE's process-wide
  // default one, whose job queue has no locks: two worlds stepped in two threads corrupt it
  // ("ODE INTERNAL ERROR 1", seen in Determinism.SameHashAtOneAndTwoWorkers). Each world
  // therefore gets a self-threaded implementation of its own.
  threading = dThreadingAllocateSelfThreadedImplementation();
  dWorldSetStepThreadingImplementation(world, dThreadingImplementationGetFunctions(threading), threading);
  dWorldSetGravity(world, 0, 0, -opt.gravity_mps2);
  dWorldSetERP(world, opt.world_erp);
  dWorldSetCFM(world, opt.world_cfm);
  dWorldSetQuickStepNumIterations(world, opt.quick_iterations);
  dWorldSetQuickStepW(world, opt.quick_sor_w);
  dWorldSetAutoDisableFlag(world, 0);
  dWorldSetContactSurfaceLayer(world, opt.contact_surface_layer);
  if (opt.contact_max_correcting_vel < 1e30) dWorldSetContactMaxCorrectingVel(world, opt.contact_max_correcting_vel);
  // The robot's geoms in a simple space of their own, the plane in none: the plane is
  // collided with the robot's space (dSpaceCollide2), then the robot with itself
  // (dSpaceCollide). Measured against a hash space holding everything (docs/simulation.md):
  // the hash space allocates its cell table on every call, and a robot has too few geoms
  // for its O(n) to beat the simple space's n^2/2 bounding-box tests.
  space = dSimpleSpaceCreate(nullptr);
  contacts = dJointGroupCreate(0);
  terrain = make_terrain(opt);
  sink_z = -(cube_size + terrain.depth_m);
  plane = dCreatePlane(nullptr, 0, 0, 1, terrain.flat() ? 0.0 : -(terrain.depth_m + cube_size));
  if (opt.record_rate_hz > 0) record_terrain(traj, terrain);  // the ground of a recording, for the replay page
  if (!terrain.flat()) {
    // ODE's heightfield has its height along its local y and its samples in local x and z;
    // turned so that local y is world z (and local z is world -y), sample (x, z) of the
    // heightfield is the terrain's (ix, samples - 1 - iz). Tested: a box rests on the
    // terrace under it (tests/sim/terrain_test.cpp).
    hfield_data = dGeomHeightfieldDataCreate();
    const double side = 2 * terrain.half_extent_m;
    dGeomHeightfieldDataBuildCallback(
        hfield_data, &terrain,
        [](void* data, int x, int z) -> dReal {
          const auto* t = static_cast<const Terrain*>(data);
          return t->sample(x, t->samples - 1 - z);
        },
        side, side, terrain.samples, terrain.samples, 1.0, 0.0, cube_size, 0);
    dGeomHeightfieldDataSetBounds(hfield_data, -terrain.depth_m, 0.0);
    hfield = dCreateHeightfield(nullptr, hfield_data, 1);
    dMatrix3 r = {1, 0, 0, 0, 0, 0, -1, 0, 0, 1, 0, 0};
    dGeomSetRotation(hfield, r);
    dGeomSetPosition(hfield, 0, 0, 0);
  }
  rng_state = static_cast<std::uint32_t>(opt.rng_seed ^ (opt.rng_seed >> 32));

  // One ODE body per model body, one box geom per cube.
  const std::size_t nb = model.bodies.size();
  cube_in_body.resize(2 * n);
  bodies.resize(nb);
  body_mass.resize(nb);
  body_inertia.resize(nb);
  traj.cube_size_m = s;
  traj.body_cubes.clear();
  traj.cube_local.resize(2 * n);
  for (std::size_t b = 0; b < nb; ++b) {
    const SimBody& mb = model.bodies[b];
    traj.body_cubes.push_back(mb.cubes);
    for (std::size_t k = 0; k < mb.cubes.size(); ++k) {
      cube_in_body[mb.cubes[k]] = mb.cube_local[k];
      traj.cube_local[mb.cubes[k]] = pose7(mb.cube_local[k]);
    }
    std::vector<dGeomID> geoms;
    bodies[b] = detail::create_ode_body(world, space, mb, s, &geoms);
    for (std::size_t k = 0; k < geoms.size(); ++k)
      dGeomSetData(geoms[k], reinterpret_cast<void*>(static_cast<std::intptr_t>(mb.cubes[k] + 1)));
    dBodySetData(bodies[b], reinterpret_cast<void*>(static_cast<std::intptr_t>(b)));
    body_mass[b] = mb.mass_kg;
    body_inertia[b] = mb.inertia;
    total_mass += mb.mass_kg;
  }
  prev_velocity.assign(bodies.size(), Eigen::Vector3d::Zero());
  reduce_ground = opt.reduce_ground_contacts && opt.stepper == Stepper::Exact;
  if (reduce_ground) {
    ground_sets.resize(nb);
    for (auto& set : ground_sets) set.reserve(2 * kMaxContactsCap);
  }

  // The bounding box of each body's cubes in its own frame. The margin covers round-off
  // between this box and ODE's own geom boxes (1e-6 s, far above 1e-16 relative error), so
  // the prefilter only ever skips pairs whose geom boxes are disjoint.
  body_box.resize(nb);
  for (std::size_t b = 0; b < nb; ++b) {
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (const Pose& local : model.bodies[b].cube_local) {
      const Eigen::Vector3d half = 0.5 * s * local.rotation.cwiseAbs().rowwise().sum();
      lo = lo.cwiseMin(local.position - half);
      hi = hi.cwiseMax(local.position + half);
    }
    const Eigen::Vector3d c = 0.5 * (lo + hi), h = 0.5 * (hi - lo) + Eigen::Vector3d::Constant(1e-6 * s);
    body_box[b] = {c.x(), c.y(), c.z(), h.x(), h.y(), h.z()};
  }
  body_aabb.resize(nb);

  // Hinge joints. ODE 0.16's hinge angle is the rotation of body 1 relative to body 2 about
  // the joint axis (measured: tests/sim/simulation_test.cpp, HingeAngleSignAgreesWithPlacement).
  // With body 1 = cube 0, body 2 = cube 1 and axis +y of the module it is the rotation of
  // cube 1 about -y, which is the q of docs/script.md.
  hinges.resize(n);
  for (const SimJoint& j : model.joints) {
    const auto i = static_cast<std::size_t>(j.module);
    Hinge& h = hinges[i];
    const int b1 = j.body1, b2 = j.body2;
    h.joint = dJointCreateHinge(world, nullptr);
    dJointAttach(h.joint, bodies[b1], bodies[b2]);
    dJointSetHingeAnchor(h.joint, j.anchor.x(), j.anchor.y(), j.anchor.z());
    dJointSetHingeAxis(h.joint, j.axis.x(), j.axis.y(), j.axis.z());
    h.body2 = b2;
    ++joint_count;
    jointed.push_back(static_cast<int>(i));
    h.spec = j;
    if (j.kind == JointKind::Powered) {
      h.kind = HingeKind::Powered;
      dJointSetHingeParam(h.joint, dParamLoStop, -j.lo_rad);
      dJointSetHingeParam(h.joint, dParamHiStop, j.hi_rad);
      dJointSetHingeParam(h.joint, dParamFMax, j.max_torque_nm);
      dJointSetHingeParam(h.joint, dParamVel, 0);
      dJointSetFeedback(h.joint, &h.feedback);
      powered.push_back(static_cast<int>(i));
    } else {
      h.kind = HingeKind::Elastic;
      // Torque -k q - c dq/dt. Applied explicitly (symplectic in ODE's integrator, no numerical
      // damping) while the fastest mode of the hinge is well resolved: w dt < 0.5 with
      // w^2 = k (1/I1 + 1/I2), I the bodies' inertias about the axis, and c dt (1/I1 + 1/I2) < 0.5.
      // Stiffer hinges use the implicit form, a zero-width stop with ERP = h k / (h k + c),
      // CFM = 1 / (h k + c) (ODE manual, "springs"): stable for any k, with some numerical damping.
      const double inv_i = 1.0 / inertia_about(b1, j.anchor, j.axis) + 1.0 / inertia_about(b2, j.anchor, j.axis);
      const double dt = opt.dt_s;
      h.explicit_spring = j.spring * inv_i * dt * dt < 0.25 && j.damping * inv_i * dt < 0.5;
      const double hk = dt * j.spring, denom = hk + j.damping;
      if (!h.explicit_spring && denom > 0) {
        dJointSetHingeParam(h.joint, dParamLoStop, 0);
        dJointSetHingeParam(h.joint, dParamHiStop, 0);
        dJointSetHingeParam(h.joint, dParamStopERP, hk / denom);
        dJointSetHingeParam(h.joint, dParamStopCFM, 1.0 / denom);
        dJointSetHingeParam(h.joint, dParamBounce, 0);
      }
      if (h.explicit_spring && denom > 0) elastic.push_back(static_cast<int>(i));
    }
  }

  // Body pairs ODE's self-collision pass would hand to dCollide: every pair not joined by a
  // hinge (geoms of one body are never paired).
  unjointed_pairs = model.unjointed_pairs;


  if (opt.audit) {
    const std::size_t slots = 2 * n * static_cast<std::size_t>(opt.max_contacts);
    ground_feedback.resize(slots);
    ground_feedback_body.resize(slots, nullptr);
  }

  // The head's frame is fixed to the body of its cube 0.
  const Pose head_body = body_pose(bodies[cube_body[0]]);
  head_local = head_body.inverse().apply(pl.hinge_anchor(0));
  const Eigen::Vector3d h0 = pl.hinge_anchor(0);
  head_start = {h0.x(), h0.y(), h0.z()};
  if (opt.record_rate_hz > 0) record();
  energy_start = mechanical_energy();
  // A microjoule at least: without gravity the slack would be 0 and round-off alone would trip it.
  guard_slack_j = std::max(1e-6, opt.energy_gain_slack * total_mass * opt.gravity_mps2 * cube_size);

  controller = Controller::make(robot, model);
  module_joint = model.module_joint;
  control_period = control_period_steps(opt);
  if (Noise::wanted(opt)) noise = std::make_unique<Noise>(opt, model.joints.size());
  if (controller) {
    sensors = Sensors::for_model(model);
    joint_module.clear();
    for (const SimJoint& j : model.joints) joint_module.push_back(j.module);
    touch_now.assign(2 * n, 0);
    imu_body = model.head_body;
  }
}

double Simulation::Impl::inertia_about(int body, const Eigen::Vector3d& point, const Eigen::Vector3d& axis) const {
  dMass mass;
  dBodyGetMass(bodies[body], &mass);
  Eigen::Matrix3d inertia = from_ode(mass.I);  // about the centre of mass, body axes
  const Pose pose = body_pose(bodies[body]);
  const Eigen::Vector3d a = pose.rotation.transpose() * axis;
  const Eigen::Vector3d r = pose.position - point;
  const double d2 = (r - r.dot(axis) * axis).squaredNorm();
  return a.dot(inertia * a) + mass.mass * d2;
}

void Simulation::Impl::sense() {
  Sensors& s = sensors;
  s.t_s = time();
  for (std::size_t j = 0; j < joint_module.size(); ++j) {
    const Hinge& h = hinges[static_cast<std::size_t>(joint_module[j])];
    s.angle_rad[j] = h.angle_rad;
    s.rate_rps[j] = dJointGetHingeAngleRate(h.joint);  // dq/dt (the sign of the angle, see after_step)
  }
  s.touch = touch_now;
  const dBodyID head = bodies[static_cast<std::size_t>(imu_body)];
  dVector3 v, p;
  dBodyGetRelPointVel(head, head_local.x(), head_local.y(), head_local.z(), v);
  dBodyGetRelPointPos(head, head_local.x(), head_local.y(), head_local.z(), p);
  imu.read(s, from_ode(dBodyGetRotation(head)), vec(dBodyGetAngularVel(head)), vec(p), vec(v),
           static_cast<double>(control_period) * opt.dt_s, steps == 0);
  if (noise) noise->perturb(s, cube_size);
}

void Simulation::Impl::control() {
  for (int i : elastic) {
    const Hinge& h = hinges[i];
    dJointAddHingeTorque(h.joint, -h.spec.spring * h.angle_rad - h.spec.damping * dJointGetHingeAngleRate(h.joint));
  }
  const double t = time();
  const double vmax = opt.max_motor_speed_rad_s;
  const bool closed = controller && !holding;
  const bool tick = !holding && steps % control_period == 0;  // a control step
  if (closed && tick) {
    sense();
    controller->step(sensors);
  }
  if (noise && tick) noise->draw_motors();
  for (int i : powered) {
    Hinge& h = hinges[i];
    double target = holding ? 0.0
                    : closed ? controller->target_rad(module_joint[static_cast<std::size_t>(i)], t)
                             : h.spec.target_rad(t);
    if (noise && !holding) target += noise->motor_rad(static_cast<std::size_t>(module_joint[static_cast<std::size_t>(i)]));
    dJointSetHingeParam(h.joint, dParamVel, std::clamp(opt.motor_gain_per_s * (target - h.angle_rad), -vmax, vmax));
  }
}

void Simulation::Impl::after_step() {
  const double dt = opt.dt_s;
  // Angles (unwrapped) and motor energy.
  for (int i : jointed) {
    Hinge& h = hinges[i];
    const double raw = dJointGetHingeAngle(h.joint);
    double d = raw - h.raw_angle_rad;
    if (d > kPi) d -= 2 * kPi;
    else if (d < -kPi) d += 2 * kPi;
    h.raw_angle_rad = raw;
    h.angle_rad += d;
    if (h.kind != HingeKind::Powered) continue;
    // Axial torque of the joint on body 2 about the anchor: only the motor and stop rows
    // contribute (the point rows act at the anchor, the two angular rows are normal to the axis).
    dVector3 anchor, axis;
    dJointGetHingeAnchor2(h.joint, anchor);
    dJointGetHingeAxis(h.joint, axis);
    const Eigen::Vector3d c2 = vec(dBodyGetPosition(bodies[h.body2]));
    const Eigen::Vector3d r = vec(anchor) - c2;
    const Eigen::Vector3d tau = vec(h.feedback.t2) - r.cross(vec(h.feedback.f2));
    // Power into the robot: the joint turns body 2 by tau relative to body 1, at the rate
    // (w2 - w1).axis; ODE's hinge rate is (w1 - w2).axis (its angle is body 1 relative to
    // body 2, docs/simulation.md), hence the sign. (Checked: with it the energy balance of
    // the worm closes to about 1 % of its motors' positive work.)
    const double power = -tau.dot(vec(axis)) * dJointGetHingeAngleRate(h.joint);
    energy += std::fabs(power) * dt;
    motor_work += std::max(0.0, power) * dt;
    motor_net_work += power * dt;
  }
  // Ground: airborne steps, and (audit) the power of each contact's force and torque on its
  // body at the velocities the step produced (the constraint forces act on those).
  // Airborne: no ground contact and every geom's box clear of the ground by 1 % of a cube
  // (a resting body leaves contact for a step now and then as contacts push it out).
  if (opt.audit && plane_contacts == 0 && terrain.flat()) {  // (measured above the plane only)
    double lowest = std::numeric_limits<double>::infinity();
    for (int g = 0, n = dSpaceGetNumGeoms(space); g < n; ++g) {
      dReal aabb[6];
      dGeomGetAABB(dSpaceGetGeom(space, g), aabb);
      lowest = std::min(lowest, static_cast<double>(aabb[4]));
    }
    if (lowest > 0.01 * cube_size) ++airborne_steps;
  }
  if (opt.audit) {
    const int k = std::min(plane_contacts, static_cast<int>(ground_feedback.size()));
    for (int c = 0; c < k; ++c) {
      const dJointFeedback& f = ground_feedback[c];
      const dBodyID body = ground_feedback_body[c];
      // At the step's mean velocity: the kinetic energy the force changes, F dt (v0 + v1) / 2, so
      // that an impact (v1 ~ 0) counts as the loss it is.
      const int b = body_index(body);
      const Eigen::Vector3d v = 0.5 * (vec(dBodyGetLinearVel(body)) + audit_v0[b]);
      const Eigen::Vector3d w = 0.5 * (vec(dBodyGetAngularVel(body)) + audit_w0[b]);
      ground_work += (vec(f.f1).dot(v) + vec(f.t1).dot(w)) * dt;
    }
  }
  // Energy guard: energy the motors did not give (docs/simulation.md, "Energy guard").
  if (opt.max_energy_gain < std::numeric_limits<double>::infinity() || opt.audit) {
    const double excess = mechanical_energy() - energy_start - motor_net_work;
    max_excess = std::max(max_excess, excess);
    if (excess > opt.max_energy_gain * motor_work + guard_slack_j) {
      reason = "energy from nowhere: the robot has " + num(excess) + " J more than its motors gave it (" +
               num(motor_work) + " J of positive work) at t = " + num(time()) +
               " s, an integrator or contact error (energy guard)";
      valid = false;
      return;
    }
  }
  // Sanity guard. The common case (every body finite and well inside the bounds) is decided
  // on a sum and on squared norms; anything near a bound takes the exact tests below, so
  // the decisions and their messages are those of the plain tests.
  const double max_v2 = opt.max_speed_mps * opt.max_speed_mps * (1 - 1e-9);
  const double max_w2 = opt.max_angular_speed_rad_s * opt.max_angular_speed_rad_s * (1 - 1e-9);
  const double max_dv2 = (opt.max_accel_mps2 * dt) * (opt.max_accel_mps2 * dt) * (1 - 1e-9);
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const dReal* pp = dBodyGetPosition(bodies[b]);
    const dReal* pv = dBodyGetLinearVel(bodies[b]);
    const dReal* pw = dBodyGetAngularVel(bodies[b]);
    const dReal* q = dBodyGetQuaternion(bodies[b]);
    const Eigen::Vector3d v = vec(pv);
    const double sum = pp[0] + pp[1] + pp[2] + pv[0] + pv[1] + pv[2] + pw[0] + pw[1] + pw[2] + q[0] + q[1] + q[2] + q[3];
    const double v2 = v.squaredNorm();
    if (std::isfinite(sum) && v2 < max_v2 && vec(pw).squaredNorm() < max_w2 &&
        (v - prev_velocity[b]).squaredNorm() < max_dv2 && pp[2] > sink_z) {
      prev_velocity[b] = v;
      max_speed2 = std::max(max_speed2, v2);
      continue;
    }
    const Eigen::Vector3d p = vec(pp);
    const Eigen::Vector3d w = vec(pw);
    if (!p.allFinite() || !v.allFinite() || !w.allFinite() || !std::isfinite(q[0] + q[1] + q[2] + q[3])) {
      reason = "non-finite (NaN or infinite) state of body " + std::to_string(b) + " at t = " + num(time()) + " s";
      valid = false;
      return;
    }
    if (v.norm() > opt.max_speed_mps) {
      reason = "body " + std::to_string(b) + " speed " + num(v.norm()) + " m/s above the bound " +
               num(opt.max_speed_mps) + " at t = " + num(time()) + " s";
      valid = false;
      return;
    }
    if (w.norm() > opt.max_angular_speed_rad_s) {
      reason = "body " + std::to_string(b) + " angular speed " + num(w.norm()) + " rad/s above the bound " +
               num(opt.max_angular_speed_rad_s) + " at t = " + num(time()) + " s";
      valid = false;
      return;
    }
    if (p.z() <= sink_z) {
      // A huge step lets bodies tunnel through the plane; whatever it scores is no physics.
      reason = "body " + std::to_string(b) + " sank through the ground (centre at z = " + num(p.z()) + " m) at t = " +
               num(time()) + " s";
      valid = false;
      return;
    }
    const double accel = (v - prev_velocity[b]).norm() / dt;
    if (accel > opt.max_accel_mps2) {
      reason = "body " + std::to_string(b) + " acceleration " + num(accel) + " m/s^2 above the bound " +
               num(opt.max_accel_mps2) + " at t = " + num(time()) + " s";
      valid = false;
      return;
    }
    prev_velocity[b] = v;
    max_speed2 = std::max(max_speed2, v.squaredNorm());
  }
  if (opt.record_rate_hz > 0 && time() + 0.5 * dt >= next_record_s) record();
}

bool Simulation::Impl::self_contact_possible() {
  // World box of each body's frame box: centre p + R c, half extents |R| h. It holds the
  // world boxes ODE computes for the body's geoms, so if no two unjointed bodies' boxes
  // overlap, no geom pair passes ODE's box test and dSpaceCollide would call back for
  // nothing but jointed pairs, which near_callback drops. Skipping it then changes nothing.
  if (unjointed_pairs.empty()) return false;
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const dReal* r = dBodyGetRotation(bodies[b]);
    const dReal* p = dBodyGetPosition(bodies[b]);
    const double* box = body_box[b].data();
    double* out = body_aabb[b].data();
    const double slack = 1e-12 * (std::fabs(p[0]) + std::fabs(p[1]) + std::fabs(p[2]));
    for (int i = 0; i < 3; ++i) {
      const dReal* row = r + 4 * i;
      const double center = p[i] + row[0] * box[0] + row[1] * box[1] + row[2] * box[2];
      const double half = std::fabs(row[0]) * box[3] + std::fabs(row[1]) * box[4] + std::fabs(row[2]) * box[5] + slack;
      out[i] = center - half;
      out[i + 3] = center + half;
    }
  }
  for (const auto& [a, b] : unjointed_pairs) {
    const double* u = body_aabb[a].data();
    const double* v = body_aabb[b].data();
    // Disjoint on some axis: the same test as ODE's box test (collideAABBs).
    if (u[0] > v[3] || u[3] < v[0] || u[1] > v[4] || u[4] < v[1] || u[2] > v[5] || u[5] < v[2]) continue;
    return true;  // if any pair may touch, ODE runs its full pass (same pairs, same order)
  }
  return false;
}

void Simulation::Impl::flush_ground_contacts() {
  for (std::size_t b = 0; b < ground_sets.size(); ++b) {
    std::vector<dContact>& set = ground_sets[b];
    if (set.empty()) continue;
    support_pos.clear();
    support_depth.clear();
    for (const dContact& c : set) {
      support_pos.push_back(vec(c.geom.pos));
      support_depth.push_back(c.geom.depth);
    }
    // The plane's normal; points closer than a micrometre per metre of cube add nothing.
    const std::vector<int> keep =
        detail::support_points(support_pos, support_depth, Eigen::Vector3d::UnitZ(), 1e-6 * cube_size);
    for (int i : keep) {
      dJointID j = dJointCreateContact(world, contacts, &set[static_cast<std::size_t>(i)]);
      dJointAttach(j, bodies[b], nullptr);
      audit_ground_joint(j, bodies[b]);
    }
    contact_count += static_cast<int>(keep.size());
    set.clear();
  }
}

void Simulation::Impl::record() {
  traj.times_s.push_back(time());
  auto& frame = traj.frames.emplace_back();
  frame.reserve(bodies.size());
  for (dBodyID b : bodies) frame.push_back(pose7(body_pose(b)));
  next_record_s = static_cast<double>(traj.times_s.size()) / opt.record_rate_hz;
}

Simulation::Simulation(const RobotSpec& robot, const Placement& placement, const SimulationOptions& options)
    : m(std::make_unique<Impl>()) {
  const auto t0 = std::chrono::steady_clock::now();
  m->opt = options;
  m->build(robot, placement);
  m->wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

Simulation::~Simulation() = default;
Simulation::Simulation(Simulation&&) noexcept = default;
Simulation& Simulation::operator=(Simulation&&) noexcept = default;

bool Simulation::Impl::step_once() {
  detail::ensure_ode_thread();
  control();
  contact_count = 0;
  plane_contacts = 0;
  if (opt.audit) {
    audit_v0.resize(bodies.size());
    audit_w0.resize(bodies.size());
    for (std::size_t b = 0; b < bodies.size(); ++b) {
      audit_v0[b] = vec(dBodyGetLinearVel(bodies[b]));
      audit_w0[b] = vec(dBodyGetAngularVel(bodies[b]));
    }
  }
  bool stepped = false;
  try {
    if (controller) std::fill(touch_now.begin(), touch_now.end(), std::uint8_t{0});
    dSpaceCollide2(reinterpret_cast<dGeomID>(space), plane, this, &Impl::near_callback);
    if (reduce_ground) flush_ground_contacts();
    if (hfield) dSpaceCollide2(reinterpret_cast<dGeomID>(space), hfield, this, &Impl::near_callback);
    if (self_contact_possible()) dSpaceCollide(space, this, &Impl::near_callback);
    stepped = opt.stepper == Stepper::Quick ? detail::quick_step(world, opt.dt_s, &rng_state)
                                            : dWorldStep(world, opt.dt_s) != 0;
  } catch (const detail::OdeInternalError& e) {
    // The world may be half-updated: the run ends here, invalid, and is never scored.
    ode_broken = true;
    ++steps;
    valid = false;
    reason = std::string(e.what()) + " at t = " + num(time()) + " s";
    return false;
  }
  dJointGroupEmpty(contacts);
  ++steps;
  if (stepped)
    after_step();
  else if (valid) {
    valid = false;
    reason = "ODE could not allocate its step memory at t = " + num(time()) + " s";
  }
  return valid;
}

bool Simulation::step() { return m->valid && m->step_once(); }

SimResult Simulation::run(double time_s) {
  // Step count from the time, so that the end time is steps * dt exactly. The wall clock is
  // read around the whole loop: two reads per step cost 1-2 % of a small robot's step.
  const auto t0 = std::chrono::steady_clock::now();
  const auto target = static_cast<std::int64_t>(std::llround(time_s / m->opt.dt_s));
  while (m->steps < target && step()) {
  }
  m->wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result();
}

SimResult Simulation::run() { return run(m->opt.time_s); }

bool Simulation::settle(double seconds) {
  Impl& s = *m;
  const auto t0 = std::chrono::steady_clock::now();
  const auto target = s.steps + static_cast<std::int64_t>(std::llround(seconds / s.opt.dt_s));
  s.holding = true;
  while (s.steps < target && step()) {
  }
  s.holding = false;
  s.wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!s.valid) return false;
  // The measured time starts here, from the settled pose.
  s.steps = 0;
  s.energy = s.motor_work = s.motor_net_work = s.ground_work = s.max_penetration = s.max_speed2 = s.max_excess = 0;
  s.energy_start = s.mechanical_energy();
  s.airborne_steps = 0;
  const Eigen::Vector3d h = head_position();
  s.head_start = {h.x(), h.y(), h.z()};
  if (s.opt.record_rate_hz > 0) {
    s.traj.times_s.clear();
    s.traj.frames.clear();
    s.record();
  }
  return true;
}

SimResult Simulation::result() const {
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
  r.state_hash = state_hash();
  r.bodies = body_count();
  r.joints = joint_count();
  r.ode_messages = static_cast<int>(detail::ode_messages_on_thread() - s.messages_at_start);
  r.motor_work_j = s.motor_work;
  r.ground_work_j = s.ground_work;
  // What the motors and the ground do not account for: energy the integrator or the joint
  // and self-contact corrections made (positive) or took (negative).
  if (s.opt.audit) r.unexplained_work_j = (s.mechanical_energy() - s.energy_start) - s.motor_net_work - s.ground_work;
  r.max_penetration_m = s.max_penetration;
  r.airborne_fraction = s.steps > 0 ? static_cast<double>(s.airborne_steps) / static_cast<double>(s.steps) : 0.0;
  r.max_body_speed_mps = std::sqrt(s.max_speed2);
  r.max_excess_energy_j = s.max_excess;
  return r;
}

bool Simulation::valid() const { return m->valid; }
const std::string& Simulation::invalid_reason() const { return m->reason; }
double Simulation::time_s() const { return m->time(); }
std::int64_t Simulation::steps() const { return m->steps; }
double Simulation::energy_j() const { return m->energy; }
int Simulation::body_count() const { return static_cast<int>(m->bodies.size()); }
int Simulation::joint_count() const { return m->joint_count; }
int Simulation::contact_count() const { return m->contact_count; }

int Simulation::body_of_cube(std::size_t module, int k) const {
  if (2 * module + k >= m->cube_body.size() || k < 0 || k > 1)
    throw std::invalid_argument("body_of_cube: expected module < " + std::to_string(m->cube_body.size() / 2) +
                                " and k in {0, 1}, got " + std::to_string(module) + ", " + std::to_string(k));
  return m->cube_body[2 * module + k];
}

Eigen::Vector3d Simulation::head_position() const {
  return body_pose(m->bodies[m->cube_body[0]]).apply(m->head_local);
}

Pose Simulation::cube_pose(std::size_t module, int k) const {
  const int c = static_cast<int>(2 * module) + k;
  return body_pose(m->bodies[body_of_cube(module, k)]) * m->cube_in_body[c];
}

Eigen::Vector3d Simulation::body_velocity(int body) const {
  if (body < 0 || body >= body_count())
    throw std::invalid_argument("body_velocity: expected a body in [0, " + std::to_string(body_count()) + "), got " +
                                std::to_string(body));
  return vec(dBodyGetLinearVel(m->bodies[body]));
}

double Simulation::hinge_angle_rad(std::size_t module) const { return m->hinges.at(module).angle_rad; }

double Simulation::hinge_target_rad(std::size_t module) const {
  const Hinge& h = m->hinges.at(module);
  if (h.kind != HingeKind::Powered) return 0.0;
  if (m->controller && !m->holding) return m->controller->target_rad(m->module_joint.at(module), m->time());
  return h.spec.target_rad(m->time());
}

const Sensors* Simulation::sensors() const { return m->controller ? &m->sensors : nullptr; }

void Simulation::set_target(const Eigen::Vector2d& world_xy) {
  m->imu.set_target(world_xy);
  m->traj.has_target = true;
  m->traj.target_xy = {world_xy.x(), world_xy.y()};
}

std::uint64_t Simulation::state_hash() const {
  std::uint64_t h = 14695981039346656037ull;
  for (dBodyID b : m->bodies) {
    hash_bytes(h, dBodyGetPosition(b), 3 * sizeof(dReal));
    hash_bytes(h, dBodyGetQuaternion(b), 4 * sizeof(dReal));
    hash_bytes(h, dBodyGetLinearVel(b), 3 * sizeof(dReal));
    hash_bytes(h, dBodyGetAngularVel(b), 3 * sizeof(dReal));
  }
  return h;
}

const Trajectory& Simulation::trajectory() const { return m->traj; }

void Simulation::invalidate(const std::string& reason) {
  if (!m->valid) return;
  m->valid = false;
  m->reason = reason;
}

namespace {

/// Turns a placement about the vertical through the world origin (the head's x, y) and lifts it.
void move_placement(Placement& pl, double yaw_rad, double lift_m) {
  const Pose t{Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix(), Eigen::Vector3d(0, 0, lift_m)};
  for (Pose& p : pl.module_frames) p = t * p;
  for (Pose& p : pl.cubes) p = t * p;
}

std::array<double, 3> unturn(const std::array<double, 3>& p, double yaw_rad) {
  const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  return {c * p[0] + s * p[1], -s * p[0] + c * p[1], p[2]};
}

}  // namespace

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

namespace {

template <class Engine>
SimResult run_trial(const RobotSpec& robot, const Placement& pl, const SimulationOptions& o, const Eigen::Vector2d* target,
                    Trajectory* trajectory) {
  Engine sim(robot, pl, o);
  if (target) sim.set_target(*target);
  SimResult r = sim.settle(o.settle_s) ? sim.run(o.time_s) : sim.result();
  if (trajectory) *trajectory = sim.trajectory();
  return r;
}

}  // namespace

SimResult simulate_trial(const RobotSpec& robot, const SimulationOptions& options, const TrialSetup& setup,
                         Trajectory* trajectory) {
  try {
    PlacementOptions po;
    po.cube_size_m = options.cube_size_m;
    Placement pl = place(robot, po);
    const double yaw = setup.yaw_deg * kDegToRad;
    const Placement unmoved = options.engine == Engine::Mujoco ? pl : Placement{};
    move_placement(pl, yaw, setup.drop_m);
    SimulationOptions o = options;
    o.rng_seed = setup.rng_seed;
    o.friction = options.friction * setup.friction_scale;
    // The target in the trial's frame, from the head's start (the origin's vertical), and in
    // the world, turned with the robot.
    const bool has_target = options.target_distance_m > 0;
    const double bearing = setup.target_bearing_deg * kDegToRad, reach = options.target_distance_m * options.cube_size_m;
    const Eigen::Vector2d target(reach * std::cos(bearing), reach * std::sin(bearing));
    const Eigen::Vector2d world_target = Eigen::Rotation2Dd(yaw) * target;
    const Eigen::Vector2d* t = has_target ? &world_target : nullptr;
    // MuJoCo compiles the unmoved robot once (per robot and thread) and starts each trial
    // from it turned and lifted; ODE builds its world from the trial's placement.
    SimResult r;
    if (o.engine == Engine::Mujoco) {
      MujocoSimulation sim(robot, unmoved, options, o, yaw, setup.drop_m);
      if (t) sim.set_target(*t);
      r = sim.settle(o.settle_s) ? sim.run(o.time_s) : sim.result();
      if (trajectory) *trajectory = sim.trajectory();
    } else {
      r = run_trial<Simulation>(robot, pl, o, t, trajectory);
    }
    // Positions in the trial's own frame (turned back by its yaw), so that directional
    // fitness functions mean the same in every trial.
    r.head_start = unturn(r.head_start, yaw);
    r.head_end = unturn(r.head_end, yaw);
    r.has_target = has_target;
    if (has_target) r.target = {target.x(), target.y()};
    if (r.valid) r.fitness = has_target ? target_progress(r) : std::hypot(r.head_end[0] - r.head_start[0], r.head_end[1] - r.head_start[1]);
    else r.fitness = invalid_fitness(options);
    return r;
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
    out.ode_messages += t.ode_messages;
    out.energy_j += t.energy_j / k;
    out.motor_work_j += t.motor_work_j / k;
    out.ground_work_j += t.ground_work_j / k;
    out.unexplained_work_j += t.unexplained_work_j / k;
    out.airborne_fraction += t.airborne_fraction / k;
    out.max_penetration_m = std::max(out.max_penetration_m, t.max_penetration_m);
    out.max_body_speed_mps = std::max(out.max_body_speed_mps, t.max_body_speed_mps);
    out.max_excess_energy_j = std::max(out.max_excess_energy_j, t.max_excess_energy_j);
    hash_bytes(out.state_hash, &t.state_hash, sizeof t.state_hash);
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
