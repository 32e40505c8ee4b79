#include "adam/sim_model.hpp"

#include "detail/ode_body.hpp"

#include <ode/ode.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
#include <stdexcept>

namespace adam {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;
constexpr double kMaxStopRad = kPi - 1e-6;  // ODE ignores stops outside (-pi, pi)

std::string num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

/// Union-find over cube indices 2*module + k; the smallest index is a set's root.
class DisjointSets {
 public:
  explicit DisjointSets(std::size_t n) : m_parent(n) { std::iota(m_parent.begin(), m_parent.end(), 0); }
  int find(int x) {
    while (m_parent[x] != x) x = m_parent[x] = m_parent[m_parent[x]];
    return x;
  }
  void unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a != b) m_parent[std::max(a, b)] = std::min(a, b);
  }

 private:
  std::vector<int> m_parent;
};


}  // namespace

double SimJoint::target_rad(double t_s) const {
  return std::clamp(amplitude_rad * std::sin(omega_rps * t_s + phase_rad), -lo_rad, hi_rad);
}

std::string check_hinge(const Module& m) {
  const HingeParams& p = m.params;
  auto bad = [&](const char* field, const std::string& expected, double got) {
    return "module " + m.name + ": " + field + ": expected " + expected + ", got " + num(got);
  };
  if (!std::isfinite(p.init_angle_deg)) return bad("initAngle", "a finite angle", p.init_angle_deg);
  if (p.powered) {
    if (!(p.lo_stop_deg >= 0 && p.lo_stop_deg * kDegToRad < kMaxStopRad))
      return bad("loStop", "a deviation in [0, 180) degrees", p.lo_stop_deg);
    if (!(p.hi_stop_deg >= 0 && p.hi_stop_deg * kDegToRad < kMaxStopRad))
      return bad("hiStop", "a deviation in [0, 180) degrees", p.hi_stop_deg);
    if (!(p.fmax >= 0 && std::isfinite(p.fmax))) return bad("Fmax", "a finite torque >= 0", p.fmax);
    if (!std::isfinite(p.amplitude_deg)) return bad("amplitude", "a finite angle", p.amplitude_deg);
    if (!std::isfinite(p.frequency_hz)) return bad("frequency", "a finite frequency", p.frequency_hz);
    if (!std::isfinite(p.phase_deg)) return bad("phase", "a finite angle", p.phase_deg);
  } else if (p.soft) {
    if (!(p.spring >= 0 && std::isfinite(p.spring))) return bad("spring", "a finite constant >= 0", p.spring);
    if (!(p.damping >= 0 && std::isfinite(p.damping))) return bad("damping", "a finite constant >= 0", p.damping);
  }
  return {};
}

SimModel compile(const RobotSpec& robot, const Placement& pl, const SimulationOptions& opt) {
  const std::size_t n = robot.size();
  if (n == 0) throw std::invalid_argument("expected a robot with at least one module, got 0");
  if (pl.module_count() != n || pl.cubes.size() != 2 * n)
    throw std::invalid_argument("expected a placement of " + std::to_string(n) + " modules, got " +
                                std::to_string(pl.module_count()));
  if (std::string e = check_options(opt); !e.empty()) throw std::invalid_argument(e);
  for (const Module& m : robot.modules())
    if (std::string e = check_hinge(m); !e.empty()) throw std::invalid_argument(e);

  SimModel model;
  model.cube_size_m = pl.cube_size_m;
  model.cube_mass_kg = opt.cube_mass_kg;
  const double s = pl.cube_size_m;
  for (std::size_t i = 0; i < n; ++i) {
    model.cube_names.push_back(robot[i].name + ".cube0");
    model.cube_names.push_back(robot[i].name + ".cube1");
  }

  // Rigid groups: every attachment joins the parent's AT cube with the child's WITH cube;
  // a rigid hinge joins its module's two cubes.
  DisjointSets sets(2 * n);
  for (std::size_t i = 0; i < n; ++i) {
    const Module& m = robot[i];
    if (!m.params.is_jointed()) sets.unite(static_cast<int>(2 * i), static_cast<int>(2 * i + 1));
    if (m.parent >= 0) sets.unite(2 * m.parent + cube_of_face(m.at), static_cast<int>(2 * i) + cube_of_face(m.with));
  }
  model.cube_body.assign(2 * n, -1);
  std::vector<int> root_body(2 * n, -1);
  for (int c = 0; c < static_cast<int>(2 * n); ++c) {
    const int r = sets.find(c);
    if (root_body[r] < 0) {
      root_body[r] = static_cast<int>(model.bodies.size());
      model.bodies.emplace_back();
    }
    model.cube_body[c] = root_body[r];
    model.bodies[root_body[r]].cubes.push_back(c);
  }

  // Each body at its centre of mass with the axes of its first cube. The mass properties are
  // summed with ODE's own mass functions, in cube order, so that the ODE world gets exactly
  // the numbers it computed before the model existed (bit-identical runs).
  for (SimBody& body : model.bodies) {
    Eigen::Vector3d com = Eigen::Vector3d::Zero();
    for (int c : body.cubes) com += pl.cubes[c].position;
    com /= static_cast<double>(body.cubes.size());
    body.frame = Pose{pl.cubes[body.cubes[0]].rotation, com};
    const Pose inv = body.frame.inverse();
    dMass total;
    dMassSetZero(&total);
    for (int c : body.cubes) {
      const Pose local = inv * pl.cubes[c];
      body.cube_local.push_back(local);
      dMatrix3 r;
      detail::to_ode(local.rotation, r);
      dMass mc;
      dMassSetBoxTotal(&mc, opt.cube_mass_kg, s, s, s);
      dMassRotate(&mc, r);
      dMassTranslate(&mc, local.position.x(), local.position.y(), local.position.z());
      dMassAdd(&total, &mc);
    }
    // The centre of mass is the body origin up to round-off; ODE requires it exactly.
    dMassTranslate(&total, -total.c[0], -total.c[1], -total.c[2]);
    body.mass_kg = total.mass;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) body.inertia(i, j) = total.I[4 * i + j];
    model.total_mass_kg += total.mass;
    // Named after the first module whose cube 0 it holds (a module's own side), else after
    // the cube 1 it starts with.
    for (int c : body.cubes)
      if (c % 2 == 0) {
        body.name = robot[static_cast<std::size_t>(c / 2)].name;
        break;
      }
    if (body.name.empty()) body.name = model.cube_names[static_cast<std::size_t>(body.cubes[0])];
  }

  model.module_joint.assign(n, -1);
  for (std::size_t i = 0; i < n; ++i) {
    const HingeParams& p = robot[i].params;
    if (!p.is_jointed()) continue;
    SimJoint j;
    j.module = static_cast<int>(i);
    j.name = robot[i].name;
    j.body1 = model.cube_body[2 * i];
    j.body2 = model.cube_body[2 * i + 1];
    if (j.body1 == j.body2)
      throw std::invalid_argument("module " + robot[i].name + ": expected its cubes on two bodies, got one");
    j.anchor = pl.hinge_anchor(i);
    j.axis = pl.hinge_axis(i).normalized();
    if (p.powered) {
      j.kind = JointKind::Powered;
      j.lo_rad = p.lo_stop_deg * kDegToRad;
      j.hi_rad = p.hi_stop_deg * kDegToRad;
      j.max_torque_nm = std::min(p.fmax, opt.max_motor_torque_nm);
      j.max_speed_rps = opt.max_motor_speed_rad_s;
      j.amplitude_rad = p.amplitude_deg * kDegToRad;
      j.omega_rps = 2 * kPi * p.frequency_hz;
      j.phase_rad = p.phase_deg * kDegToRad;
    } else {
      j.kind = JointKind::Elastic;
      j.spring = p.spring;
      j.damping = p.damping;
    }
    model.module_joint[i] = static_cast<int>(model.joints.size());
    model.joints.push_back(std::move(j));
  }

  // Every body pair not joined by a hinge may collide (cubes of one body never do).
  const std::size_t nb = model.bodies.size();
  std::vector<char> joined(nb * nb, 0);
  for (const SimJoint& j : model.joints)
    joined[j.body1 * nb + j.body2] = joined[j.body2 * nb + j.body1] = 1;
  for (int a = 0; a < static_cast<int>(nb); ++a)
    for (int b = a + 1; b < static_cast<int>(nb); ++b)
      if (!joined[a * nb + b]) model.unjointed_pairs.emplace_back(a, b);

  model.head_body = model.cube_body[0];
  model.head_local = model.bodies[model.head_body].frame.inverse().apply(pl.hinge_anchor(0));
  return model;
}

}  // namespace adam
