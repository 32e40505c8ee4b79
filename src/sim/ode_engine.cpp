// ODE 0.16 behind the engine interface (detail/engine.hpp; docs/simulation.md, "World").
// Physics only: the world built from the compiled model, collision (the ground, reduced to
// each body's support, then the robot with itself behind a bounding-box prefilter), the
// step, the hinges' unwrapped angles, the motors' power from their joint feedback and, with
// the audit, each ground contact's power from its feedback. The rollout above it decides
// everything else.
#include <ode/ode.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "adam/sim_model.hpp"
#include "adam/simulation.hpp"
#include "adam/terrain.hpp"
#include "detail/engine.hpp"
#include "detail/ode_body.hpp"
#include "detail/ode_runtime.hpp"
#include "detail/support_points.hpp"

namespace adam::detail {
namespace {

constexpr double kPi = 3.14159265358979323846;

Eigen::Matrix3d from_ode(const dReal* r) {
  Eigen::Matrix3d m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m(i, j) = r[4 * i + j];
  return m;
}

Eigen::Vector3d vec(const dReal* v) { return {v[0], v[1], v[2]}; }

Pose ode_pose(dBodyID b) { return {from_ode(dBodyGetRotation(b)), vec(dBodyGetPosition(b))}; }

struct Hinge {
  dJointID joint = nullptr;
  dJointFeedback feedback{};
  SimJoint spec;                  // the compiled hinge: stops, servo, oscillator, spring
  bool explicit_spring = false;   // elastic torque applied explicitly (else implicit stop)
  double angle_rad = 0;           // unwrapped, relative to the initial angle
  double raw_angle_rad = 0;       // last dJointGetHingeAngle
  double power_w = 0;             // powered: the motor's power over the last step
};

class OdeEngine final : public PhysicsEngine {
 public:
  OdeEngine(const SimModel& model, const SimulationOptions& options, const Terrain& terrain,
            const Eigen::Vector3d& head_world, bool touch);
  ~OdeEngine() override;

  int substeps() const override { return 1; }
  double substep_s() const override { return opt.dt_s; }
  void set_motor_speed(int joint, double speed_rps) override {
    dJointSetHingeParam(hinges[static_cast<std::size_t>(joint)].joint, dParamVel, speed_rps);
  }
  std::string substep() override;
  void refresh_poses() override {}
  void refresh() override {}

  int body_count() const override { return static_cast<int>(bodies.size()); }
  double joint_angle(int joint) const override { return hinges[static_cast<std::size_t>(joint)].angle_rad; }
  double joint_rate(int joint) const override {
    return dJointGetHingeAngleRate(hinges[static_cast<std::size_t>(joint)].joint);  // dq/dt (the sign of the angle)
  }
  Pose body_pose(int body) const override { return ode_pose(bodies[static_cast<std::size_t>(body)]); }
  Eigen::Vector3d body_velocity(int body) const override {
    return vec(dBodyGetLinearVel(bodies[static_cast<std::size_t>(body)]));
  }
  Eigen::Vector3d head_position() const override { return ode_pose(bodies[head_body]).apply(head_local); }
  PointState head_state() const override;
  void body_states(std::vector<BodyState>& out) override;
  double mechanical_energy() const override;
  bool energy_lags_step() const override { return false; }
  bool motor_power_exact() const override { return true; }
  double motor_power(int joint) const override { return hinges[static_cast<std::size_t>(joint)].power_w; }

  int contact_count() const override { return contacts_made; }
  int ground_contact_count() const override { return plane_contacts; }
  double ground_depth() const override { return step_depth; }
  const std::vector<double>& ground_powers() const override { return ground_power; }
  double lowest_point_z() const override;
  void touching(std::vector<std::uint8_t>& cubes) const override { cubes = touch_now; }
  std::uint64_t state_hash() const override;
  int warnings() const override { return static_cast<int>(ode_messages_on_thread() - messages_at_start); }

 private:
  static void near_callback(void* data, dGeomID a, dGeomID b);
  void audit_ground_joint(dJointID j, dBodyID body);
  void flush_ground_contacts();
  bool self_contact_possible();
  void after_step();
  double inertia_about(int body, const Eigen::Vector3d& point, const Eigen::Vector3d& axis) const;
  int body_index(dBodyID b) const { return static_cast<int>(reinterpret_cast<std::intptr_t>(dBodyGetData(b))); }

  SimulationOptions opt;
  double cube_size = 1.0;
  dWorldID world = nullptr;
  dSpaceID space = nullptr;
  dJointGroupID contacts = nullptr;
  dGeomID plane = nullptr;   // the ground; with a terrain, the fallback floor below its grid
  Terrain terrain;           // the trial's terrain: the heightfield's callback reads it while colliding
  dHeightfieldDataID hfield_data = nullptr;
  dGeomID hfield = nullptr;  // the terrain's heightfield, in no space like the plane
  dThreadingImplementationID threading = nullptr;
  bool ode_broken = false;   // an internal error of ODE left its space locked mid-collision

  std::vector<dBodyID> bodies;
  std::vector<double> body_mass;              // [bodies] (kg), as given to ODE
  std::vector<Eigen::Matrix3d> body_inertia;  // [bodies] about the centre of mass, body axes
  std::vector<Hinge> hinges;                  // [SimModel joints]
  std::vector<int> elastic;                   // joints with an explicitly applied spring torque
  std::size_t head_body = 0;
  Eigen::Vector3d head_local = Eigen::Vector3d::Zero();  // head origin in its body's frame
  // Self-collision prefilter (see self_contact_possible): each body's cubes bounded by one box
  // in the body frame, and the body pairs that ODE would test (not joined by a hinge).
  std::vector<std::array<double, 6>> body_box;   // [bodies] centre, half extents (with a margin) in the body frame (m)
  std::vector<std::pair<int, int>> unjointed_pairs;
  std::vector<std::array<double, 6>> body_aabb;  // [bodies] scratch: world box of this step, lo xyz, hi xyz (m)

  std::uint32_t rng_state = 0;
  std::int64_t messages_at_start = 0;
  dContact contact_buf[kMaxContactsPerPair];
  int contacts_made = 0;     // contact joints of the last step
  int plane_contacts = 0;    // ground contact points of the last step
  double step_depth = 0;     // deepest ground contact of the last step
  bool audit = false;
  std::vector<dJointFeedback> ground_feedback;  // [geoms * max_contacts] (audit only)
  std::vector<dBodyID> ground_feedback_body;
  std::vector<double> ground_power;             // [ground contacts of the last step] (audit only)
  std::vector<Eigen::Vector3d> audit_v0, audit_w0;  // [bodies] velocities before the step (audit only)
  // Reduced ground contacts (options.reduce_ground_contacts, with the exact solver only:
  // QuickStep's cost is linear in the rows, and it is the legacy physics). Each body's plane
  // contacts of this step, before the reduction, and scratch for it.
  bool reduce_ground = false;
  std::vector<std::vector<dContact>> ground_sets;  // [bodies]
  std::vector<Eigen::Vector3d> support_pos;
  std::vector<double> support_depth;
  bool track_touch = false;
  std::vector<std::uint8_t> touch_now;  // [cubes] in contact in the last collision pass
};

OdeEngine::OdeEngine(const SimModel& model, const SimulationOptions& options, const Terrain& terrain_in,
                     const Eigen::Vector3d& head_world, bool touch)
    : opt(options), cube_size(model.cube_size_m), terrain(terrain_in), audit(options.audit), track_touch(touch) {
  const std::size_t n = model.module_count();
  const double s = cube_size;
  ensure_ode_thread();
  messages_at_start = ode_messages_on_thread();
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
  plane = dCreatePlane(nullptr, 0, 0, 1, terrain.flat() ? 0.0 : -(terrain.depth_m + cube_size));
  if (!terrain.flat()) {
    // ODE's heightfield has its height along its local y and its samples in local x and z;
    // turned so that local y is world z (and local z is world -y), sample (x, z) of the
    // heightfield is the terrain's (ix, samples - 1 - iz). Tested: a box rests on the
    // terrace under it (tests/sim/terrain_test.cpp). ODE calls back while colliding, so the
    // engine keeps its own copy of the terrain.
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
  bodies.resize(nb);
  body_mass.resize(nb);
  body_inertia.resize(nb);
  for (std::size_t b = 0; b < nb; ++b) {
    const SimBody& mb = model.bodies[b];
    std::vector<dGeomID> geoms;
    bodies[b] = create_ode_body(world, space, mb, s, &geoms);
    for (std::size_t k = 0; k < geoms.size(); ++k)
      dGeomSetData(geoms[k], reinterpret_cast<void*>(static_cast<std::intptr_t>(mb.cubes[k] + 1)));
    dBodySetData(bodies[b], reinterpret_cast<void*>(static_cast<std::intptr_t>(b)));
    body_mass[b] = mb.mass_kg;
    body_inertia[b] = mb.inertia;
  }
  reduce_ground = opt.reduce_ground_contacts && opt.stepper == Stepper::Exact;
  if (reduce_ground) {
    ground_sets.resize(nb);
    for (auto& set : ground_sets) set.reserve(2 * kMaxContactsPerPair);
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
  hinges.resize(model.joints.size());
  for (std::size_t i = 0; i < model.joints.size(); ++i) {
    const SimJoint& j = model.joints[i];
    Hinge& h = hinges[i];
    const int b1 = j.body1, b2 = j.body2;
    h.joint = dJointCreateHinge(world, nullptr);
    dJointAttach(h.joint, bodies[b1], bodies[b2]);
    dJointSetHingeAnchor(h.joint, j.anchor.x(), j.anchor.y(), j.anchor.z());
    dJointSetHingeAxis(h.joint, j.axis.x(), j.axis.y(), j.axis.z());
    h.spec = j;
    if (j.kind == JointKind::Powered) {
      dJointSetHingeParam(h.joint, dParamLoStop, -j.lo_rad);
      dJointSetHingeParam(h.joint, dParamHiStop, j.hi_rad);
      dJointSetHingeParam(h.joint, dParamFMax, j.max_torque_nm);
      dJointSetHingeParam(h.joint, dParamVel, 0);
      dJointSetFeedback(h.joint, &h.feedback);
    } else {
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
  if (audit) {
    const std::size_t slots = 2 * n * static_cast<std::size_t>(opt.max_contacts);
    ground_feedback.resize(slots);
    ground_feedback_body.resize(slots, nullptr);
    ground_power.reserve(slots);
  }
  // The head's frame is fixed to the body of its cube 0.
  head_body = static_cast<std::size_t>(model.cube_body[0]);
  head_local = ode_pose(bodies[head_body]).inverse().apply(head_world);
  if (track_touch) touch_now.assign(2 * n, 0);
}

OdeEngine::~OdeEngine() {
  // After an internal error ODE's space stays locked and destroying it would assert again:
  // the world is leaked (a few kB, once per such rare run) rather than the process aborted.
  if (ode_broken) return;
  if (contacts) dJointGroupDestroy(contacts);
  if (plane) dGeomDestroy(plane);  // in no space
  if (hfield) dGeomDestroy(hfield);
  if (hfield_data) dGeomHeightfieldDataDestroy(hfield_data);
  if (space) dSpaceDestroy(space);  // destroys the robot's geoms (cleanup mode on)
  if (world) dWorldDestroy(world);  // destroys bodies and joints
  if (threading) dThreadingFreeImplementation(threading);
}

double OdeEngine::inertia_about(int body, const Eigen::Vector3d& point, const Eigen::Vector3d& axis) const {
  dMass mass;
  dBodyGetMass(bodies[body], &mass);
  Eigen::Matrix3d inertia = from_ode(mass.I);  // about the centre of mass, body axes
  const Pose pose = ode_pose(bodies[body]);
  const Eigen::Vector3d a = pose.rotation.transpose() * axis;
  const Eigen::Vector3d r = pose.position - point;
  const double d2 = (r - r.dot(axis) * axis).squaredNorm();
  return a.dot(inertia * a) + mass.mass * d2;
}

void OdeEngine::near_callback(void* data, dGeomID a, dGeomID b) {
  auto* self = static_cast<OdeEngine*>(data);
  if (a == self->plane || a == self->hfield) std::swap(a, b);  // ground contacts: the robot's geom first, so f1 is on the robot
  dBodyID ba = dGeomGetBody(a), bb = dGeomGetBody(b);
  // Geoms of one body are never paired by ODE; bodies joined by a hinge are not tested.
  if (ba && bb && dAreConnectedExcluding(ba, bb, dJointTypeContact)) return;
  dContact* c = self->contact_buf;
  const int n = dCollide(a, b, self->opt.max_contacts, &c[0].geom, sizeof(dContact));
  const bool ground = b == self->plane || b == self->hfield;
  if (n > 0 && self->track_touch) {  // touch: the cubes of both geoms (geom data: cube + 1)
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
      self->step_depth = std::max(self->step_depth, static_cast<double>(c[i].geom.depth));
      self->ground_sets[static_cast<std::size_t>(self->body_index(ba))].push_back(c[i]);
      continue;
    }
    dJointID j = dJointCreateContact(self->world, self->contacts, &c[i]);
    dJointAttach(j, ba, bb);
    if (!ground) continue;
    self->step_depth = std::max(self->step_depth, static_cast<double>(c[i].geom.depth));
    self->audit_ground_joint(j, ba);
  }
  if (!defer) self->contacts_made += n;
}

/// Counts a contact joint of the ground and, with the audit, gives it a feedback slot.
void OdeEngine::audit_ground_joint(dJointID j, dBodyID body) {
  if (audit && plane_contacts < static_cast<int>(ground_feedback.size())) {
    dJointSetFeedback(j, &ground_feedback[plane_contacts]);
    ground_feedback_body[plane_contacts] = body;
  }
  ++plane_contacts;
}

/// Creates the contact joints of the plane: each body's set reduced to the points that
/// span its support (detail/support_points.hpp), bodies in index order.
void OdeEngine::flush_ground_contacts() {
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
    const std::vector<int> keep = support_points(support_pos, support_depth, Eigen::Vector3d::UnitZ(), 1e-6 * cube_size);
    for (int i : keep) {
      dJointID j = dJointCreateContact(world, contacts, &set[static_cast<std::size_t>(i)]);
      dJointAttach(j, bodies[b], nullptr);
      audit_ground_joint(j, bodies[b]);
    }
    contacts_made += static_cast<int>(keep.size());
    set.clear();
  }
}

bool OdeEngine::self_contact_possible() {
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

std::string OdeEngine::substep() {
  ensure_ode_thread();
  for (int i : elastic) {
    const Hinge& h = hinges[static_cast<std::size_t>(i)];
    dJointAddHingeTorque(h.joint, -h.spec.spring * h.angle_rad - h.spec.damping * dJointGetHingeAngleRate(h.joint));
  }
  contacts_made = 0;
  plane_contacts = 0;
  step_depth = 0;
  if (audit) {
    audit_v0.resize(bodies.size());
    audit_w0.resize(bodies.size());
    for (std::size_t b = 0; b < bodies.size(); ++b) {
      audit_v0[b] = vec(dBodyGetLinearVel(bodies[b]));
      audit_w0[b] = vec(dBodyGetAngularVel(bodies[b]));
    }
  }
  bool stepped = false;
  try {
    if (track_touch) std::fill(touch_now.begin(), touch_now.end(), std::uint8_t{0});
    dSpaceCollide2(reinterpret_cast<dGeomID>(space), plane, this, &OdeEngine::near_callback);
    if (reduce_ground) flush_ground_contacts();
    if (hfield) dSpaceCollide2(reinterpret_cast<dGeomID>(space), hfield, this, &OdeEngine::near_callback);
    if (self_contact_possible()) dSpaceCollide(space, this, &OdeEngine::near_callback);
    stepped = opt.stepper == Stepper::Quick ? quick_step(world, opt.dt_s, &rng_state) : dWorldStep(world, opt.dt_s) != 0;
  } catch (const OdeInternalError& e) {
    // The world may be half-updated: the trial ends here, invalid, and is never scored.
    ode_broken = true;
    return e.what();
  }
  dJointGroupEmpty(contacts);
  if (!stepped) return "ODE could not allocate its step memory";
  after_step();
  return {};
}

void OdeEngine::after_step() {
  // Angles (unwrapped) and the motors' power.
  for (Hinge& h : hinges) {
    const double raw = dJointGetHingeAngle(h.joint);
    double d = raw - h.raw_angle_rad;
    if (d > kPi) d -= 2 * kPi;
    else if (d < -kPi) d += 2 * kPi;
    h.raw_angle_rad = raw;
    h.angle_rad += d;
    if (h.spec.kind != JointKind::Powered) continue;
    // Axial torque of the joint on body 2 about the anchor: only the motor and stop rows
    // contribute (the point rows act at the anchor, the two angular rows are normal to the axis).
    dVector3 anchor, axis;
    dJointGetHingeAnchor2(h.joint, anchor);
    dJointGetHingeAxis(h.joint, axis);
    const Eigen::Vector3d c2 = vec(dBodyGetPosition(bodies[static_cast<std::size_t>(h.spec.body2)]));
    const Eigen::Vector3d r = vec(anchor) - c2;
    const Eigen::Vector3d tau = vec(h.feedback.t2) - r.cross(vec(h.feedback.f2));
    // Power into the robot: the joint turns body 2 by tau relative to body 1, at the rate
    // (w2 - w1).axis; ODE's hinge rate is (w1 - w2).axis (its angle is body 1 relative to
    // body 2, docs/simulation.md), hence the sign. (Checked: with it the energy balance of
    // the worm closes to about 1 % of its motors' positive work.)
    h.power_w = -tau.dot(vec(axis)) * dJointGetHingeAngleRate(h.joint);
  }
  // Audit: the power of each ground contact's force and torque on its body, at the step's
  // mean velocity (the kinetic energy the force changes, F dt (v0 + v1) / 2, so that an
  // impact, v1 ~ 0, counts as the loss it is).
  if (audit) {
    ground_power.clear();
    const int k = std::min(plane_contacts, static_cast<int>(ground_feedback.size()));
    for (int c = 0; c < k; ++c) {
      const dJointFeedback& f = ground_feedback[c];
      const dBodyID body = ground_feedback_body[c];
      const int b = body_index(body);
      const Eigen::Vector3d v = 0.5 * (vec(dBodyGetLinearVel(body)) + audit_v0[b]);
      const Eigen::Vector3d w = 0.5 * (vec(dBodyGetAngularVel(body)) + audit_w0[b]);
      ground_power.push_back(vec(f.f1).dot(v) + vec(f.t1).dot(w));
    }
  }
}

PointState OdeEngine::head_state() const {
  const dBodyID head = bodies[head_body];
  dVector3 v, p;
  dBodyGetRelPointVel(head, head_local.x(), head_local.y(), head_local.z(), v);
  dBodyGetRelPointPos(head, head_local.x(), head_local.y(), head_local.z(), p);
  return {from_ode(dBodyGetRotation(head)), vec(dBodyGetAngularVel(head)), vec(p), vec(v)};
}

void OdeEngine::body_states(std::vector<BodyState>& out) {
  out.resize(bodies.size());
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    BodyState& s = out[b];
    s.position = vec(dBodyGetPosition(bodies[b]));
    s.velocity = vec(dBodyGetLinearVel(bodies[b]));
    s.angular_velocity = vec(dBodyGetAngularVel(bodies[b]));
    const dReal* q = dBodyGetQuaternion(bodies[b]);
    s.quaternion = {q[0], q[1], q[2], q[3]};
  }
}

double OdeEngine::mechanical_energy() const {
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
  for (const Hinge& h : hinges)
    if (h.spec.kind == JointKind::Elastic) e += 0.5 * h.spec.spring * h.angle_rad * h.angle_rad;
  return e;
}

double OdeEngine::lowest_point_z() const {
  double lowest = std::numeric_limits<double>::infinity();
  for (int g = 0, n = dSpaceGetNumGeoms(space); g < n; ++g) {
    dReal aabb[6];
    dGeomGetAABB(dSpaceGetGeom(space, g), aabb);
    lowest = std::min(lowest, static_cast<double>(aabb[4]));
  }
  return lowest;
}

std::uint64_t OdeEngine::state_hash() const {
  std::uint64_t h = 14695981039346656037ull;
  for (dBodyID b : bodies) {
    hash_bytes(h, dBodyGetPosition(b), 3 * sizeof(dReal));
    hash_bytes(h, dBodyGetQuaternion(b), 4 * sizeof(dReal));
    hash_bytes(h, dBodyGetLinearVel(b), 3 * sizeof(dReal));
    hash_bytes(h, dBodyGetAngularVel(b), 3 * sizeof(dReal));
  }
  return h;
}

}  // namespace

std::unique_ptr<PhysicsEngine> make_ode_engine(const SimModel& model, const SimulationOptions& options,
                                               const Terrain& terrain, const Eigen::Vector3d& head_world, bool touch) {
  return std::make_unique<OdeEngine>(model, options, terrain, head_world, touch);
}

}  // namespace adam::detail
