#include "adam/sim_measure.hpp"

#include "detail/ode_body.hpp"
#include "detail/ode_runtime.hpp"

#include <ode/ode.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <ctime>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include "adam/export.hpp"
#include "adam/placement.hpp"
#include "adam/sim_model.hpp"
#include "adam/script.hpp"

#include <mujoco/mujoco.h>
#include <unistd.h>

namespace adam::bench {
namespace {


constexpr const char* kQuadruped = R"(
leg {
  STRUCTURE
    H_leg H_foot
  PARAMETERS
    H_leg.initAngle(-60)
    H_foot.initAngle(-60)
    H_leg.powered(true, -60, 60, 100, 60, 0.2, 0)
    H_foot.soft(true, 50, 0)
}
STRUCTURE
  H_body0 P6(leg) H_body1 P6(leg) P4 H_body2 P4 H_body3 P6(leg) H_body4 P6(leg) P4 H_body5
PARAMETERS
)";


}  // namespace

RobotSpec worm(int modules) {
  std::vector<Module> ms(static_cast<std::size_t>(modules));
  for (int i = 0; i < modules; ++i) {
    Module& m = ms[static_cast<std::size_t>(i)];
    m.name = "H" + std::to_string(i + 1);
    m.parent = i - 1;
    m.params.powered = true;
    m.params.lo_stop_deg = m.params.hi_stop_deg = 60;
    m.params.fmax = 100;
    m.params.amplitude_deg = 40;
    m.params.frequency_hz = 1;
    m.params.phase_deg = -60.0 * (i % 6);
  }
  return RobotSpec::from_modules(ms);
}

RobotSpec quadruped() { return parse_robot(kQuadruped, "<quadruped>"); }

std::vector<std::pair<std::string, RobotSpec>> benchmark_robots() {
  std::vector<std::pair<std::string, RobotSpec>> out;
  for (int n : {2, 5, 10, 20, 50}) out.emplace_back("worm" + std::to_string(n), worm(n));
  out.emplace_back("quadruped", quadruped());
  return out;
}

// ---------------------------------------------------------------------------------------
// Raw ODE: the bodies and joints Adam builds, stepped with nothing around the ODE calls.

struct RawOdeWorld::Impl {
  SimulationOptions opt;
  SimModel model;
  dWorldID world = nullptr;
  dSpaceID space = nullptr;  // the robot's geoms
  dGeomID plane = nullptr;   // in no space
  dJointGroupID group = nullptr;
  std::vector<dBodyID> bodies;
  std::vector<std::pair<dJointID, const SimJoint*>> motors;
  struct Spring { dJointID joint; double k, c; };
  std::vector<Spring> springs;                   // elastic hinges with an explicit torque
  std::int64_t steps = 0;
  dGeomID head = nullptr;  // box of cube 0
  int contacts = 0;        // created by the last step
  std::uint32_t rng_state = 0;  // QuickStep's reordering generator of this world
  dContact buf[16];

  ~Impl() {
    if (group) dJointGroupDestroy(group);
    if (plane) dGeomDestroy(plane);
    if (space) dSpaceDestroy(space);
    if (world) dWorldDestroy(world);
  }
  static void near(void* data, dGeomID a, dGeomID b) {
    auto* s = static_cast<Impl*>(data);
    dBodyID ba = dGeomGetBody(a), bb = dGeomGetBody(b);
    if (ba && bb && dAreConnectedExcluding(ba, bb, dJointTypeContact)) return;
    const int n = dCollide(a, b, s->opt.max_contacts, &s->buf[0].geom, sizeof(dContact));
    for (int i = 0; i < n; ++i) {
      s->buf[i].surface.mode = dContactApprox1 | dContactSoftERP | dContactSoftCFM;
      s->buf[i].surface.mu = s->opt.friction;
      s->buf[i].surface.soft_erp = s->opt.contact_erp;
      s->buf[i].surface.soft_cfm = s->opt.contact_cfm;
      dJointAttach(dJointCreateContact(s->world, s->group, &s->buf[i]), ba, bb);
    }
    s->contacts += n;
  }
};

RawOdeWorld::RawOdeWorld(const RobotSpec& robot, const SimulationOptions& opt) : m(std::make_unique<Impl>()) {
  // Adam's Simulation has set up ODE for this thread already in any program that links it;
  // doing it here too keeps the anchor self-contained.
  dInitODE2(0);
  dAllocateODEDataForThread(dAllocateMaskAll);
  m->opt = opt;
  // QuickStep reorders its constraints with random numbers. Adam gives each Simulation its
  // own generator (detail::quick_step, seeded from rng_seed); the raw world does the same, so
  // every world is the same run. Drawing from the thread's leftover state, repeats were
  // different runs (worm20's head ended 13.2, 17.5 and 19.7 m away in three worlds).
  m->rng_state = static_cast<std::uint32_t>(opt.rng_seed);
  PlacementOptions po;
  po.cube_size_m = opt.cube_size_m;
  // The compiled model Adam's Simulation is built from (adam/sim_model.hpp).
  m->model = compile(robot, place(robot, po), opt);
  const SimModel& model = m->model;
  const double s = model.cube_size_m;
  m->world = dWorldCreate();
  dWorldSetGravity(m->world, 0, 0, -opt.gravity_mps2);
  dWorldSetERP(m->world, opt.world_erp);
  dWorldSetCFM(m->world, opt.world_cfm);
  dWorldSetQuickStepNumIterations(m->world, opt.quick_iterations);
  dWorldSetQuickStepW(m->world, opt.quick_sor_w);
  dWorldSetContactSurfaceLayer(m->world, 0.0);
  // Adam's collision scheme: the robot in a simple space, the plane in none.
  m->space = dSimpleSpaceCreate(nullptr);
  m->group = dJointGroupCreate(0);
  m->plane = dCreatePlane(nullptr, 0, 0, 1, 0);
  for (const SimBody& b : model.bodies) {
    std::vector<dGeomID> geoms;
    m->bodies.push_back(detail::create_ode_body(m->world, m->space, b, s, &geoms));
    for (std::size_t k = 0; k < b.cubes.size(); ++k)
      if (b.cubes[k] == 0) m->head = geoms[k];
  }
  for (const SimJoint& sj : model.joints) {
    dJointID j = dJointCreateHinge(m->world, nullptr);
    dJointAttach(j, m->bodies[sj.body1], m->bodies[sj.body2]);
    dJointSetHingeAnchor(j, sj.anchor.x(), sj.anchor.y(), sj.anchor.z());
    dJointSetHingeAxis(j, sj.axis.x(), sj.axis.y(), sj.axis.z());
    if (sj.kind == JointKind::Powered) {
      dJointSetHingeParam(j, dParamLoStop, -sj.lo_rad);
      dJointSetHingeParam(j, dParamHiStop, sj.hi_rad);
      dJointSetHingeParam(j, dParamFMax, sj.max_torque_nm);
      m->motors.emplace_back(j, &sj);
    } else {
      // Adam's rule (simulation.cpp): explicit torque while the hinge's fastest mode is
      // resolved, else the implicit zero-width stop.
      auto inertia = [&](int b) {
        const SimBody& body = model.bodies[static_cast<std::size_t>(b)];
        const Eigen::Vector3d axis = sj.axis, ab = body.frame.rotation.transpose() * axis;
        const Eigen::Vector3d rr = body.frame.position - sj.anchor;
        return ab.dot(body.inertia * ab) + body.mass_kg * (rr - rr.dot(axis) * axis).squaredNorm();
      };
      const double inv_i = 1 / inertia(sj.body1) + 1 / inertia(sj.body2);
      const double hk = opt.dt_s * sj.spring, d = hk + sj.damping;
      if (sj.spring * inv_i * opt.dt_s * opt.dt_s < 0.25 && sj.damping * inv_i * opt.dt_s < 0.5) {
        if (d > 0) m->springs.push_back({j, sj.spring, sj.damping});
      } else if (d > 0) {
        dJointSetHingeParam(j, dParamLoStop, 0);
        dJointSetHingeParam(j, dParamHiStop, 0);
        dJointSetHingeParam(j, dParamStopERP, hk / d);
        dJointSetHingeParam(j, dParamStopCFM, 1 / d);
      }
    }
  }
}

RawOdeWorld::~RawOdeWorld() = default;

void RawOdeWorld::step() {
  const double t = static_cast<double>(m->steps) * m->opt.dt_s;
  for (const auto& sp : m->springs)
    dJointAddHingeTorque(sp.joint, -sp.k * dJointGetHingeAngle(sp.joint) - sp.c * dJointGetHingeAngleRate(sp.joint));
  for (auto [j, sj] : m->motors)
    dJointSetHingeParam(j, dParamVel, m->opt.motor_gain_per_s * (sj->target_rad(t) - dJointGetHingeAngle(j)));
  m->contacts = 0;
  dSpaceCollide2(reinterpret_cast<dGeomID>(m->space), m->plane, m.get(), &Impl::near);
  dSpaceCollide(m->space, m.get(), &Impl::near);
  detail::quick_step(m->world, m->opt.dt_s, &m->rng_state);
  dJointGroupEmpty(m->group);
  ++m->steps;
}

int RawOdeWorld::body_count() const { return static_cast<int>(m->bodies.size()); }
Eigen::Vector3d RawOdeWorld::head_cube() const {
  const dReal* p = dGeomGetPosition(m->head);
  return {p[0], p[1], p[2]};
}
int RawOdeWorld::contacts() const { return m->contacts; }

// ---------------------------------------------------------------------------------------
// MuJoCo.

struct MujocoWorld::Impl {
  mjModel* model = nullptr;
  mjData* data = nullptr;
  SimulationOptions opt;
  SimModel sim_model;
  std::vector<const SimJoint*> joints;  // [actuators]
  std::vector<int> qadr;                // [actuators] qpos = q
  ~Impl() {
    if (data) mj_deleteData(data);
    if (model) mj_deleteModel(model);
  }
};

namespace {

// MuJoCo's own warning handler prints on standard output (and appends to MUJOCO_LOG.TXT in
// the working folder): `adam bench sim --json` keeps standard output for its JSON.
void warn_on_stderr(const char* msg) { std::fprintf(stderr, "adam bench sim: MuJoCo warning: %s\n", msg); }

}  // namespace

MujocoWorld::MujocoWorld(const RobotSpec& robot, const SimulationOptions& opt) : m(std::make_unique<Impl>()) {
  mju_user_warning = warn_on_stderr;
  m->opt = opt;
  PlacementOptions po;
  po.cube_size_m = opt.cube_size_m;
  m->sim_model = compile(robot, place(robot, po), opt);
  // One MuJoCo step of dt per step() (the engine's default takes 4 per control step): the
  // benchmark is an equal-step race.
  SimulationOptions one = opt;
  one.mujoco_substeps = 1;
  const std::string xml = adam::mjcf(m->sim_model, one);
  static int counter = 0;
  std::filesystem::path dir;
  try {
    dir = std::filesystem::temp_directory_path();
  } catch (const std::filesystem::filesystem_error& e) {
    throw std::runtime_error(std::string("cannot write the MuJoCo model: no temporary folder (set TMPDIR): ") +
                             e.code().message());
  }
  const auto path = dir / ("adam_bench_" + std::to_string(::getpid()) + "_" + std::to_string(counter++) + ".xml");
  {
    std::ofstream file(path);
    file << xml;
    if (!file.flush()) throw std::runtime_error("cannot write the MuJoCo model to " + path.string());
  }
  char err[1000] = "";
  m->model = mj_loadXML(path.c_str(), nullptr, err, sizeof err);
  std::filesystem::remove(path);
  if (!m->model) throw std::runtime_error(std::string("MuJoCo rejected the generated MJCF: ") + err);
  m->data = mj_makeData(m->model);
  for (int a = 0; a < m->model->nu; ++a) {
    const int j = m->model->actuator_trnid[2 * a];
    const std::string name = mj_id2name(m->model, mjOBJ_JOINT, j);
    for (const SimJoint& sj : m->sim_model.joints)
      if (sj.name == name) m->joints.push_back(&sj);
    m->qadr.push_back(m->model->jnt_qposadr[j]);
  }
}

MujocoWorld::~MujocoWorld() = default;

void MujocoWorld::step() {
  const double t = m->data->time;
  for (std::size_t a = 0; a < m->joints.size(); ++a)
    m->data->ctrl[a] = m->opt.motor_gain_per_s * (m->joints[a]->target_rad(t) - m->data->qpos[m->qadr[a]]);
  mj_step(m->model, m->data);
}

int MujocoWorld::body_count() const { return m->model->nbody - 1; }
// Geom 0 is the floor; geom 1 is the first cube of the root body (the head's group), cube 0.
Eigen::Vector3d MujocoWorld::head_cube() const {
  const mjtNum* p = m->data->geom_xpos + 3;
  return {p[0], p[1], p[2]};
}
int MujocoWorld::contacts() const { return m->data->ncon; }

// ---------------------------------------------------------------------------------------

namespace {

double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// Adam's Simulation behind the same interface (a run that turns invalid would stop
/// stepping and look fast, so it is an error here).
struct AdamWorld {
  explicit AdamWorld(const RobotSpec& r, const SimulationOptions& o) : sim(r, place(r, [&] {
    PlacementOptions po;
    po.cube_size_m = o.cube_size_m;
    return po;
  }()), o) {}
  void step() {
    if (!sim.step()) throw std::runtime_error("benchmark run turned invalid: " + sim.invalid_reason());
  }
  Eigen::Vector3d head_cube() const { return sim.cube_pose(0, 0).position; }
  int contacts() const { return sim.contact_count(); }
  Simulation sim;
};

/// Best (smallest) thread CPU time of `steps` steps over the runs so far; the motion and the
/// contacts of a run (every run of one simulator is the same, all three are deterministic).
struct Measure {
  double best_s = std::numeric_limits<double>::infinity();
  double displacement_m = 0;
  double contacts_per_step = 0;

  template <class World>
  void run(World& world, int steps) {
    const Eigen::Vector3d start = world.head_cube();
    std::int64_t contacts = 0;
    const double t0 = thread_cpu_s();
    for (int k = 0; k < steps; ++k) {
      world.step();
      contacts += world.contacts();
    }
    best_s = std::min(best_s, thread_cpu_s() - t0);
    const Eigen::Vector3d d = world.head_cube() - start;
    displacement_m = std::hypot(d.x(), d.y());
    contacts_per_step = static_cast<double>(contacts) / steps;
  }
};
}  // namespace

std::vector<SimBenchRow> run_sim_bench(int steps, int repeats) {
  // The raw-ODE anchor and the MuJoCo model implement the seed's motor law on QuickStep, with
  // no servo limits: Adam is measured with the same physics (not with the protocol's exact
  // solver, speed limit and energy guard), so the rates compare equal work.
  SimulationOptions opt = default_simulation_options();
  opt.stepper = Stepper::Quick;
  opt.max_motor_speed_rad_s = std::numeric_limits<double>::infinity();
  opt.max_motor_torque_nm = std::numeric_limits<double>::infinity();
  opt.max_energy_gain = std::numeric_limits<double>::infinity();
  std::vector<SimBenchRow> rows;
  for (const auto& [name, robot] : benchmark_robots()) {
    SimBenchRow row;
    row.robot = name;
    row.modules = static_cast<int>(robot.size());
    row.dt_s = opt.dt_s;
    row.steps = steps;
    Measure adam, raw, mujoco;
    for (int r = 0; r < repeats; ++r) {
      // Worlds are built outside the timed loops; the order rotates with r.
      for (int k = 0; k < 3; ++k) {
        switch ((r + k) % 3) {
          case 0: {
            AdamWorld w(robot, opt);
            row.bodies = w.sim.body_count();
            row.joints = w.sim.joint_count();
            adam.run(w, steps);
            break;
          }
          case 1: {
            RawOdeWorld w(robot, opt);
            raw.run(w, steps);
            break;
          }
          default: {
            MujocoWorld w(robot, opt);
            mujoco.run(w, steps);
            break;
          }
        }
      }
    }
    row.adam_steps_per_s = steps / adam.best_s;
    row.raw_ode_steps_per_s = steps / raw.best_s;
    row.mujoco_steps_per_s = steps / mujoco.best_s;
    row.adam_displacement_m = adam.displacement_m;
    row.raw_ode_displacement_m = raw.displacement_m;
    row.mujoco_displacement_m = mujoco.displacement_m;
    row.adam_contacts_per_step = adam.contacts_per_step;
    row.raw_ode_contacts_per_step = raw.contacts_per_step;
    row.mujoco_contacts_per_step = mujoco.contacts_per_step;
    rows.push_back(row);
  }
  return rows;
}

}  // namespace adam::bench
