#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "adam/export.hpp"
#include <nlohmann/json.hpp>
#include "adam/terrain.hpp"
#include "adam/xml_escape.hpp"
#include "mujoco_settings.hpp"

namespace adam {
namespace {


struct Num {
  double v;
};
std::ostream& operator<<(std::ostream& os, Num n) {
  std::ostringstream s;
  s.precision(17);
  s << n.v;
  return os << s.str();
}
std::string v3(const Eigen::Vector3d& v) {
  std::ostringstream os;
  os << Num{v.x()} << ' ' << Num{v.y()} << ' ' << Num{v.z()};
  return os.str();
}
std::string quat(const Eigen::Matrix3d& r) {
  const Eigen::Quaterniond q(r);
  std::ostringstream os;
  os << Num{q.w()} << ' ' << Num{q.x()} << ' ' << Num{q.y()} << ' ' << Num{q.z()};
  return os.str();
}

}  // namespace

std::string mjcf(const SimModel& model, const SimulationOptions& opt, const std::string& model_name,
                 const Terrain* terrain, const RobotSpec* robot) {
  const detail::MujocoSettings ms = detail::mujoco_settings(opt);
  const double h = model.cube_size_m / 2;
  // The bodies form a tree over the hinges (the module tree with rigid joins contracted);
  // MuJoCo nests them, rooted at the head's body.
  std::vector<std::vector<int>> edges(model.bodies.size());  // joint indices at each body
  for (std::size_t j = 0; j < model.joints.size(); ++j) {
    edges[model.joints[j].body1].push_back(static_cast<int>(j));
    edges[model.joints[j].body2].push_back(static_cast<int>(j));
  }
  // MuJoCo 2.2 preallocates contacts and constraint rows (its default of 100 overflows for
  // worms of 20 modules), and its data holds a dense njmax x njmax matrix, allocated and
  // cleared at every compile. Room for 8 contacts per cube on flat ground (box-plane and
  // box-box give at most 4) and 50 on a terrain (MuJoCo's mjMAXCONPAIR per geom pair: a
  // cube on a terrace of steps:0.4 made 25), 4 rows each (pyramidal cone, condim 3) and a
  // row for every hinge's limit. It had been 6 rows per contact: 0.6 GB and 5 s of page
  // faults per 12-module robot on a terrain, 18 MB on flat ground (issue 28). Overflowing
  // is MuJoCo's warning, which makes the trial invalid, never silent.
  const bool rough = terrain && !terrain->flat();
  const std::size_t nconmax = (rough ? 100 : 16) * model.module_count() + 8;
  const std::size_t njmax = 4 * nconmax + model.joints.size() + 50;
  std::ostringstream xml;
  xml << "<mujoco model=\"" << xml_escape(model_name) << "\">\n"
      << "  <!-- Written by adam (docs/export.md). Controller: every powered hinge's velocity\n"
      << "       actuator gets ctrl = " << Num{opt.motor_gain_per_s}
      << " * (target - qpos), target = clamp(A sin(w t + phi), -lo, hi),\n"
      << "       with A, w, phi in the custom numeric adam.<joint> and lo, hi its range; the ctrlrange\n"
      << "       is the servo's speed limit, the forcerange its torque limit. qpos = 0 at the initial angle. -->\n"
      << "  <compiler angle=\"radian\" inertiafromgeom=\"true\"/>\n"
      << "  <!-- Adam sets the controls every " << Num{opt.dt_s} << " s (" << opt.mujoco_substeps
      << " MuJoCo steps). -->\n"
      << "  <option timestep=\"" << Num{opt.dt_s / opt.mujoco_substeps} << "\" gravity=\"0 0 " << Num{-opt.gravity_mps2}
      << "\" integrator=\"" << ms.integrator << "\" cone=\"" << ms.cone << "\" iterations=\"" << ms.iterations
      << "\"/>\n"
      << "  <size nconmax=\"" << nconmax << "\" njmax=\"" << njmax << "\"/>\n"
      << "  <default>\n"
      << "    <geom condim=\"3\" friction=\"" << Num{ms.friction} << " 0 0\" solref=\"" << Num{ms.solref_timeconst_s}
      << ' ' << Num{ms.solref_dampratio} << "\"/>\n"
      << "  </default>\n";
  xml << "  <custom>\n"
      << "    <numeric name=\"adam.motor_gain\" data=\"" << Num{opt.motor_gain_per_s} << "\"/>\n";
  for (const SimJoint& j : model.joints)
    if (j.kind == JointKind::Powered)
      xml << "    <numeric name=\"adam." << xml_escape(j.name) << "\" data=\"" << Num{j.amplitude_rad} << ' '
          << Num{j.omega_rps} << ' ' << Num{j.phase_rad} << "\"/>\n";
  // A closed-loop controller: its genes, for a program that implements it (docs/controllers.md).
  if (robot && robot->controller() != ControllerKind::Sine) {
    const bool cpg = robot->controller() == ControllerKind::Cpg;
    xml << "    <text name=\"adam.controller\" data=\"" << (cpg ? "cpg" : "neural") << "\"/>\n";
    for (const SimJoint& j : model.joints) {
      if (j.kind != JointKind::Powered || j.module < 0) continue;
      const HingeParams& p = (*robot)[static_cast<std::size_t>(j.module)].params;
      xml << "    <numeric name=\"adam." << (cpg ? "cpg." : "neuron.") << xml_escape(j.name) << "\" data=\"";
      if (cpg) {
        xml << Num{p.cpg_coupling} << ' ' << Num{p.cpg_phase_bias_deg * M_PI / 180} << ' ' << Num{p.cpg_feedback};
      } else {
        xml << Num{p.neuron_tau_s} << ' ' << Num{p.neuron_bias};
        for (double w : p.neuron_weights) xml << ' ' << Num{w};
      }
      xml << "\"/>\n";
    }
  }
  xml << "  </custom>\n";
  if (terrain && !terrain->flat()) {
    // MuJoCo's hfield: size = (x radius, y radius, elevation of data 1, base depth); the geom
    // sits at z = -depth so that data in [0, 1] spans [-depth, 0].
    xml << "  <asset>\n    <hfield name=\"terrain\" nrow=\"" << terrain->samples << "\" ncol=\"" << terrain->samples
        << "\" size=\"" << Num{terrain->half_extent_m} << ' ' << Num{terrain->half_extent_m} << ' '
        << Num{terrain->depth_m} << ' ' << Num{model.cube_size_m} << "\"/>\n  </asset>\n"
        << "  <worldbody>\n"
        << "    <geom name=\"floor\" type=\"hfield\" hfield=\"terrain\" pos=\"0 0 " << Num{-terrain->depth_m} << "\"/>\n"
        << "    <geom name=\"floor_below\" type=\"plane\" size=\"0 0 1\" pos=\"0 0 "
        << Num{-(terrain->depth_m + model.cube_size_m)} << "\"/>\n";
  } else {
    xml << "  <worldbody>\n"
        << "    <geom name=\"floor\" type=\"plane\" size=\"0 0 1\"/>\n";
  }
  std::ostringstream act;
  // Iterative depth-first writing of the nested bodies.
  struct Item {
    int body, parent, via;
    bool close;
  };
  std::vector<Item> stack = {{model.head_body, -1, -1, false}};
  int depth = 1;
  while (!stack.empty()) {
    const Item it = stack.back();
    stack.pop_back();
    if (it.close) {
      --depth;
      xml << std::string(2 * depth + 2, ' ') << "</body>\n";
      continue;
    }
    const SimBody& b = model.bodies[it.body];
    const Pose rel = it.parent < 0 ? b.frame : model.bodies[it.parent].frame.inverse() * b.frame;
    const std::string pad(2 * depth + 2, ' ');
    xml << pad << "<body name=\"" << xml_escape(b.name) << "\" pos=\"" << v3(rel.position) << "\" quat=\""
        << quat(rel.rotation) << "\">\n";
    const Pose inv = b.frame.inverse();
    if (it.parent < 0) {
      xml << pad << "  <freejoint name=\"root\"/>\n";
    } else {
      const SimJoint& j = model.joints[it.via];
      // q turns body2 (cube 1) by -q about the axis relative to body1 (cube 0): the child's
      // axis is -axis when the child is body2, +axis when it is body1, and qpos = q.
      const Eigen::Vector3d axis = inv.rotation * j.axis * (j.body2 == it.body ? -1.0 : 1.0);
      xml << pad << "  <joint name=\"" << xml_escape(j.name) << "\" type=\"hinge\" pos=\"" << v3(inv.apply(j.anchor))
          << "\" axis=\"" << v3(axis) << "\"";
      if (j.kind == JointKind::Powered) {
        xml << " limited=\"true\" range=\"" << Num{-j.lo_rad} << ' ' << Num{j.hi_rad} << "\"";
        if (j.max_torque_nm > 0) {
          act << "    <velocity name=\"" << xml_escape(j.name) << "\" joint=\"" << xml_escape(j.name) << "\" kv=\""
              << Num{ms.servo_kv} << "\"";
          if (std::isfinite(j.max_torque_nm))
            act << " forcelimited=\"true\" forcerange=\"" << Num{-j.max_torque_nm} << ' ' << Num{j.max_torque_nm} << "\"";
          if (std::isfinite(j.max_speed_rps))
            act << " ctrllimited=\"true\" ctrlrange=\"" << Num{-j.max_speed_rps} << ' ' << Num{j.max_speed_rps} << "\"";
          act << "/>\n";
        }
      } else {
        xml << " stiffness=\"" << Num{j.spring} << "\" damping=\"" << Num{j.damping} << "\"";
      }
      xml << "/>\n";
    }
    for (std::size_t k = 0; k < b.cubes.size(); ++k) {
      const Pose& local = b.cube_local[k];
      xml << pad << "  <geom name=\"" << xml_escape(model.cube_names[static_cast<std::size_t>(b.cubes[k])])
          << "\" type=\"box\" size=\"" << Num{h} << ' ' << Num{h} << ' ' << Num{h} << "\" mass=\""
          << Num{model.cube_mass_kg} << "\" pos=\"" << v3(local.position) << "\" quat=\"" << quat(local.rotation)
          << "\"/>\n";
    }
    stack.push_back({it.body, it.parent, it.via, true});
    ++depth;
    // Children in reverse so that they are written in joint order.
    for (auto e = edges[it.body].rbegin(); e != edges[it.body].rend(); ++e) {
      const SimJoint& j = model.joints[*e];
      const int other = j.body1 == it.body ? j.body2 : j.body1;
      if (other != it.parent) stack.push_back({other, it.body, *e, false});
    }
  }
  xml << "  </worldbody>\n  <actuator>\n" << act.str() << "  </actuator>\n</mujoco>\n";
  return xml.str();
}

std::string controller_json(const RobotSpec& robot, const SimulationOptions& options) {
  if (robot.controller() == ControllerKind::Sine) return {};
  const bool cpg = robot.controller() == ControllerKind::Cpg;
  nlohmann::json hinges = nlohmann::json::array();
  for (std::size_t i = 0; i < robot.size(); ++i) {
    const Module& m = robot[i];
    if (!m.params.powered) continue;
    // The nearest powered ancestor: the hinge this one's oscillator couples to, a neuron's
    // neighbour (docs/controllers.md); none for a root.
    int a = m.parent;
    while (a >= 0 && !robot[static_cast<std::size_t>(a)].params.powered) a = robot[static_cast<std::size_t>(a)].parent;
    const HingeParams& p = m.params;
    nlohmann::json h = {{"joint", m.name},
                        {"ancestor", a >= 0 ? nlohmann::json(robot[static_cast<std::size_t>(a)].name) : nlohmann::json(nullptr)},
                        {"sine", {{"amplitude_deg", p.amplitude_deg}, {"frequency_hz", p.frequency_hz}, {"phase_deg", p.phase_deg}}},
                        {"lo_stop_deg", p.lo_stop_deg},
                        {"hi_stop_deg", p.hi_stop_deg}};
    if (cpg)
      h["cpg"] = {{"coupling_per_s", p.cpg_coupling}, {"phase_bias_deg", p.cpg_phase_bias_deg}, {"feedback_rad_s", p.cpg_feedback}};
    else
      h["neuron"] = {{"tau_s", p.neuron_tau_s}, {"bias", p.neuron_bias},
                     {"weights", std::vector<double>(p.neuron_weights.begin(), p.neuron_weights.end())}};
    hinges.push_back(h);
  }
  const nlohmann::json j = {{"format", "adam-controller"},
                            {"version", 1},
                            {"controller", cpg ? "cpg" : "neural"},
                            {"control_hz", options.control_hz},
                            {"docs", "docs/controllers.md (the equations, the sensors and their order)"},
                            {"hinges", hinges}};
  return j.dump(2) + "\n";
}

}  // namespace adam
