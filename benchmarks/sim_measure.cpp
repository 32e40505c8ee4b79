#include "sim_measure.hpp"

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

#include "adam/placement.hpp"
#include "adam/script.hpp"

#include <mujoco/mujoco.h>
#include <unistd.h>

namespace adam::bench {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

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

/// Rigid groups of cubes, as Adam's Simulation forms them (DESIGN.md).
struct Groups {
  std::vector<int> cube_group;              // [2*modules]
  std::vector<std::vector<int>> members;    // [groups] cube indices
  std::vector<Pose> frame;                  // [groups] world pose: first cube's axes, centre of mass
};

Groups make_groups(const RobotSpec& robot, const Placement& pl) {
  const std::size_t n = robot.size();
  std::vector<int> parent(2 * n);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  auto unite = [&](int a, int b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  };
  for (std::size_t i = 0; i < n; ++i) {
    if (!robot[i].params.is_jointed()) unite(static_cast<int>(2 * i), static_cast<int>(2 * i + 1));
    if (robot[i].parent >= 0)
      unite(2 * robot[i].parent + cube_of_face(robot[i].at), static_cast<int>(2 * i) + cube_of_face(robot[i].with));
  }
  Groups g;
  g.cube_group.assign(2 * n, -1);
  std::vector<int> id(2 * n, -1);
  for (int c = 0; c < static_cast<int>(2 * n); ++c) {
    const int r = find(c);
    if (id[r] < 0) {
      id[r] = static_cast<int>(g.members.size());
      g.members.emplace_back();
    }
    g.cube_group[c] = id[r];
    g.members[id[r]].push_back(c);
  }
  for (const auto& mem : g.members) {
    Eigen::Vector3d com = Eigen::Vector3d::Zero();
    for (int c : mem) com += pl.cubes[c].position;
    g.frame.push_back({pl.cubes[mem[0]].rotation, com / static_cast<double>(mem.size())});
  }
  return g;
}

void to_ode(const Eigen::Matrix3d& r, dMatrix3 out) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) out[4 * i + j] = r(i, j);
    out[4 * i + 3] = 0;
  }
}

double target(const HingeParams& p, double t) {
  return std::clamp(p.amplitude_deg * kDeg * std::sin(2 * kPi * p.frequency_hz * t + p.phase_deg * kDeg),
                    -p.lo_stop_deg * kDeg, p.hi_stop_deg * kDeg);
}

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
  RobotSpec robot;
  dWorldID world = nullptr;
  dSpaceID space = nullptr;  // the robot's geoms
  dGeomID plane = nullptr;   // in no space
  dJointGroupID group = nullptr;
  std::vector<dBodyID> bodies;
  std::vector<std::pair<dJointID, int>> motors;  // joint, module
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
  m->robot = robot;
  // QuickStep reorders its constraints with random numbers. Adam gives each Simulation its
  // own generator (detail::quick_step, seeded from rng_seed); the raw world does the same, so
  // every world is the same run. Drawing from the thread's leftover state, repeats were
  // different runs (worm20's head ended 13.2, 17.5 and 19.7 m away in three worlds).
  m->rng_state = static_cast<std::uint32_t>(opt.rng_seed);
  PlacementOptions po;
  po.cube_size_m = opt.cube_size_m;
  const Placement pl = place(robot, po);
  const Groups g = make_groups(robot, pl);
  const double s = opt.cube_size_m;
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
  for (std::size_t b = 0; b < g.members.size(); ++b) {
    const Pose inv = g.frame[b].inverse();
    dBodyID body = dBodyCreate(m->world);
    dMass total;
    dMassSetZero(&total);
    for (int c : g.members[b]) {
      const Pose local = inv * pl.cubes[c];
      dMatrix3 r;
      to_ode(local.rotation, r);
      dMass mc;
      dMassSetBoxTotal(&mc, opt.cube_mass_kg, s, s, s);
      dMassRotate(&mc, r);
      dMassTranslate(&mc, local.position.x(), local.position.y(), local.position.z());
      dMassAdd(&total, &mc);
      dGeomID geom = dCreateBox(m->space, s, s, s);
      if (c == 0) m->head = geom;
      dGeomSetBody(geom, body);
      dGeomSetOffsetPosition(geom, local.position.x(), local.position.y(), local.position.z());
      dGeomSetOffsetRotation(geom, r);
    }
    dMassTranslate(&total, -total.c[0], -total.c[1], -total.c[2]);
    dBodySetMass(body, &total);
    dMatrix3 r;
    to_ode(g.frame[b].rotation, r);
    dBodySetPosition(body, g.frame[b].position.x(), g.frame[b].position.y(), g.frame[b].position.z());
    dBodySetRotation(body, r);
    m->bodies.push_back(body);
  }
  for (std::size_t i = 0; i < robot.size(); ++i) {
    const HingeParams& p = robot[i].params;
    if (!p.is_jointed()) continue;
    dJointID j = dJointCreateHinge(m->world, nullptr);
    dJointAttach(j, m->bodies[g.cube_group[2 * i]], m->bodies[g.cube_group[2 * i + 1]]);
    const Eigen::Vector3d a = pl.hinge_anchor(i), x = pl.hinge_axis(i);
    dJointSetHingeAnchor(j, a.x(), a.y(), a.z());
    dJointSetHingeAxis(j, x.x(), x.y(), x.z());
    if (p.powered) {
      dJointSetHingeParam(j, dParamLoStop, -p.lo_stop_deg * kDeg);
      dJointSetHingeParam(j, dParamHiStop, p.hi_stop_deg * kDeg);
      dJointSetHingeParam(j, dParamFMax, p.fmax);
      m->motors.emplace_back(j, static_cast<int>(i));
    } else {
      // Adam's rule (simulation.cpp): explicit torque while the hinge's fastest mode is
      // resolved, else the implicit zero-width stop.
      auto inertia = [&](dBodyID body) {
        dMass mass;
        dBodyGetMass(body, &mass);
        Eigen::Matrix3d in;
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 3; ++c) in(r, c) = mass.I[4 * r + c];
        const dReal* rot = dBodyGetRotation(body);
        Eigen::Matrix3d rm;
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 3; ++c) rm(r, c) = rot[4 * r + c];
        const dReal* pos = dBodyGetPosition(body);
        const Eigen::Vector3d axis = x.normalized(), ab = rm.transpose() * axis;
        const Eigen::Vector3d rr = Eigen::Vector3d(pos[0], pos[1], pos[2]) - a;
        return ab.dot(in * ab) + mass.mass * (rr - rr.dot(axis) * axis).squaredNorm();
      };
      const double inv_i = 1 / inertia(m->bodies[g.cube_group[2 * i]]) + 1 / inertia(m->bodies[g.cube_group[2 * i + 1]]);
      const double hk = opt.dt_s * p.spring, d = hk + p.damping;
      if (p.spring * inv_i * opt.dt_s * opt.dt_s < 0.25 && p.damping * inv_i * opt.dt_s < 0.5) {
        if (d > 0) m->springs.push_back({j, p.spring, p.damping});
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
  for (auto [j, i] : m->motors)
    dJointSetHingeParam(j, dParamVel,
                        m->opt.motor_gain_per_s * (target(m->robot[i].params, t) - dJointGetHingeAngle(j)));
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

std::string mjcf(const RobotSpec& robot, const SimulationOptions& opt) {
  PlacementOptions po;
  po.cube_size_m = opt.cube_size_m;
  const Placement pl = place(robot, po);
  const Groups g = make_groups(robot, pl);
  const double h = opt.cube_size_m / 2;
  // Tree of groups over hinge edges, rooted at the head's cube 0.
  std::vector<std::vector<std::pair<int, int>>> edges(g.members.size());  // (other group, module)
  for (std::size_t i = 0; i < robot.size(); ++i)
    if (robot[i].params.is_jointed()) {
      const int a = g.cube_group[2 * i], b = g.cube_group[2 * i + 1];
      edges[a].emplace_back(b, static_cast<int>(i));
      edges[b].emplace_back(a, static_cast<int>(i));
    }
  std::ostringstream xml;
  xml.precision(17);
  auto quat = [](const Eigen::Matrix3d& r) {
    const Eigen::Quaterniond q(r);
    std::ostringstream os;
    os.precision(17);
    os << q.w() << ' ' << q.x() << ' ' << q.y() << ' ' << q.z();
    return os.str();
  };
  auto v3 = [](const Eigen::Vector3d& v) {
    std::ostringstream os;
    os.precision(17);
    os << v.x() << ' ' << v.y() << ' ' << v.z();
    return os.str();
  };
  xml << "<mujoco model=\"adam\">\n<compiler angle=\"radian\"/>\n<option timestep=\"" << opt.dt_s
      << "\" gravity=\"0 0 " << -opt.gravity_mps2 << "\"/>\n"
      // MuJoCo 2.2 preallocates contacts and constraint rows; its default (100) overflows for
      // worms of 20 modules and more. 8 contacts per cube and 6 rows per contact cover every case.
      << "<size nconmax=\"" << 16 * robot.size() + 8 << "\" njmax=\"" << 100 * robot.size() + 50 << "\"/>\n<worldbody>\n"
      << "<geom name=\"floor\" type=\"plane\" size=\"0 0 1\" friction=\"" << opt.friction << " 0.005 0.0001\"/>\n";
  std::ostringstream act;
  // Iterative depth-first writing of nested bodies.
  struct Item { int group, parent, via; bool close; };
  std::vector<Item> stack = {{g.cube_group[0], -1, -1, false}};
  while (!stack.empty()) {
    const Item it = stack.back();
    stack.pop_back();
    if (it.close) {
      xml << "</body>\n";
      continue;
    }
    const Pose world = g.frame[it.group];
    const Pose rel = it.parent < 0 ? world : g.frame[it.parent].inverse() * world;
    xml << "<body name=\"b" << it.group << "\" pos=\"" << v3(rel.position) << "\" quat=\"" << quat(rel.rotation) << "\">\n";
    const Pose inv = world.inverse();
    if (it.parent < 0) xml << "<freejoint/>\n";
    else {
      const HingeParams& p = robot[it.via].params;
      // Child = this group. DESIGN.md's q turns cube 1 by -q about +y: if this group holds
      // cube 1 of the module the MuJoCo axis is -y, else +y.
      const bool holds_cube1 = g.cube_group[2 * it.via + 1] == it.group;
      const Eigen::Vector3d axis = inv.rotation * pl.hinge_axis(it.via) * (holds_cube1 ? -1.0 : 1.0);
      xml << "<joint name=\"j" << it.via << "\" type=\"hinge\" pos=\"" << v3(inv.apply(pl.hinge_anchor(it.via)))
          << "\" axis=\"" << v3(axis) << "\"";
      if (p.powered) {
        xml << " limited=\"true\" range=\"" << -p.lo_stop_deg * kDeg << ' ' << p.hi_stop_deg * kDeg << "\"";
        act << "<velocity name=\"a" << it.via << "\" joint=\"j" << it.via << "\" kv=\"20\" forcelimited=\"true\" forcerange=\""
            << -p.fmax << ' ' << p.fmax << "\"/>\n";
      } else {
        xml << " stiffness=\"" << p.spring << "\" damping=\"" << p.damping << "\"";
      }
      xml << "/>\n";
    }
    for (int c : g.members[it.group]) {
      const Pose local = inv * pl.cubes[c];
      xml << "<geom type=\"box\" size=\"" << h << ' ' << h << ' ' << h << "\" mass=\"" << opt.cube_mass_kg
          << "\" pos=\"" << v3(local.position) << "\" quat=\"" << quat(local.rotation) << "\" friction=\""
          << opt.friction << " 0.005 0.0001\"/>\n";
    }
    stack.push_back({it.group, it.parent, it.via, true});
    for (auto [other, module] : edges[it.group])
      if (other != it.parent) stack.push_back({other, it.group, module, false});
  }
  xml << "</worldbody>\n<actuator>\n" << act.str() << "</actuator>\n</mujoco>\n";
  return xml.str();
}

struct MujocoWorld::Impl {
  mjModel* model = nullptr;
  mjData* data = nullptr;
  SimulationOptions opt;
  std::vector<HingeParams> params;  // [actuators]
  std::vector<int> qadr;            // [actuators]
  std::vector<double> sign;         // [actuators] qpos = sign * q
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
  const std::string xml = mjcf(robot, opt);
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
    const int module = std::stoi(name.substr(1));
    m->params.push_back(robot[static_cast<std::size_t>(module)].params);
    m->qadr.push_back(m->model->jnt_qposadr[j]);
    // Sign: the joint axis was written as -y for the cube-1 side; qpos then equals q.
    m->sign.push_back(1.0);
  }
}

MujocoWorld::~MujocoWorld() = default;

void MujocoWorld::step() {
  const double t = m->data->time;
  for (std::size_t a = 0; a < m->params.size(); ++a)
    m->data->ctrl[a] = m->opt.motor_gain_per_s * (target(m->params[a], t) - m->sign[a] * m->data->qpos[m->qadr[a]]);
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
  opt.max_motor_speed_rps = std::numeric_limits<double>::infinity();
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
