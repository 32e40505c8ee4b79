// The URDF writer (docs/export.md): one link per rigid group, one joint per powered or
// elastic hinge, rooted at the head's body and walked as mjcf() walks it.
//
// URDF turns a joint about an axis through its child link's origin, so a child link's frame
// is the rotation of its body's frame with its origin at the anchor of the hinge that joins
// it to its parent; the root link's frame is its body frame (origin at the centre of mass).
// The body's inertia (about the centre of mass, in the body axes) therefore applies to the
// link as it is, at the centre of mass's offset from the link origin.
#include <Eigen/Geometry>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "adam/export.hpp"
#include "adam/xml_escape.hpp"

namespace adam {
namespace {

/// What a URDF reader wants for a velocity or effort limit that Adam does not have (an
/// infinite --max-speed or --max-torque): URDF limits are finite numbers.
constexpr double kNoLimit = 1e6;


/// A number with 17 significant digits: what is read back is the double that was written
/// (-0 as 0).
std::string num(double v) {
  if (v == 0) v = 0;
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

std::string v3(const Eigen::Vector3d& v) { return num(v.x()) + ' ' + num(v.y()) + ' ' + num(v.z()); }

/// URDF's roll, pitch, yaw of a rotation: r = Rz(yaw) Ry(pitch) Rx(roll) (fixed axes x, y, z).
/// Yaw comes from the first column; roll and pitch from r with the yaw taken off, which is
/// Ry(pitch) Rx(roll) up to round-off whatever yaw was chosen, so the angles reproduce r to
/// round-off even at pitch = +-pi/2 (cubes turned by quarter turns meet that often). There
/// the first column is (0, 0, -+1) and only yaw - roll or yaw + roll is defined: yaw is 0.
Eigen::Vector3d rpy(const Eigen::Matrix3d& r) {
  const double yaw = std::hypot(r(0, 0), r(1, 0)) < 1e-14 ? 0.0 : std::atan2(r(1, 0), r(0, 0));
  const Eigen::Matrix3d rest = Eigen::AngleAxisd(-yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * r;
  const double pitch = std::atan2(-rest(2, 0), rest(0, 0));
  const double roll = std::atan2(-rest(1, 2), rest(1, 1));
  return {roll, pitch, yaw};
}

std::string origin(const Pose& p) {
  return "<origin xyz=\"" + v3(p.position) + "\" rpy=\"" + v3(rpy(p.rotation)) + "\"/>";
}

}  // namespace

std::string urdf(const SimModel& model, const std::string& robot_name) {
  const std::size_t nb = model.bodies.size();
  if (nb == 0) throw std::invalid_argument("urdf: expected a model with at least one body, got 0");
  if (model.head_body < 0 || static_cast<std::size_t>(model.head_body) >= nb)
    throw std::invalid_argument("urdf: expected the head's body below " + std::to_string(nb) + ", got " +
                                std::to_string(model.head_body));
  // The bodies form a tree over the hinges (mjcf() nests them the same way).
  std::vector<std::vector<int>> edges(nb);  // joint indices at each body
  for (std::size_t j = 0; j < model.joints.size(); ++j) {
    edges[model.joints[j].body1].push_back(static_cast<int>(j));
    edges[model.joints[j].body2].push_back(static_cast<int>(j));
  }
  const double s = model.cube_size_m;
  const std::string box = "<box size=\"" + num(s) + ' ' + num(s) + ' ' + num(s) + "\"/>";

  std::ostringstream xml;
  xml << "<?xml version=\"1.0\"?>\n"
      << "<robot name=\"" << xml_escape(robot_name) << "\">\n"
      << "  <!-- Written by adam (docs/export.md) from the robot placed at its initial angles, resting on\n"
      << "       the ground (z = 0 is the floor, which URDF does not hold). Every joint's position q is\n"
      << "       the hinge angle measured from the initial angle: q = 0 is the pose written here.\n"
      << "       Powered hinges are revolute joints with the servo's limits; each one's oscillator\n"
      << "       (target q(t) = clamp(A sin(w t + phi), lower, upper)) is a comment on it. Elastic hinges\n"
      << "       are continuous joints with their damper; URDF has no spring: its constant is a comment.\n"
      << "       Limits Adam does not have (an infinite servo speed or torque) are written as "
      << num(kNoLimit) << ". -->\n";

  struct Item {
    int body, parent, via;  // via: the joint to the parent, -1 for the root
  };
  std::vector<Item> stack = {{model.head_body, -1, -1}};
  std::vector<char> seen(nb, 0);
  std::vector<Pose> link(nb);  // each link's frame, world
  std::size_t written = 0;
  while (!stack.empty()) {
    const Item it = stack.back();
    stack.pop_back();
    if (seen[it.body]) throw std::invalid_argument("urdf: expected the hinges to join the bodies as a tree, got a loop");
    seen[it.body] = 1;
    ++written;
    const SimBody& b = model.bodies[it.body];
    const SimJoint* j = it.via < 0 ? nullptr : &model.joints[it.via];
    link[it.body] = Pose{b.frame.rotation, j ? j->anchor : b.frame.position};
    const Pose& frame = link[it.body];
    // The body frame in the link frame: same axes, the centre of mass at this offset.
    const Eigen::Vector3d com = frame.rotation.transpose() * (b.frame.position - frame.position);

    xml << "  <link name=\"" << xml_escape(b.name) << "\">\n"
        << "    <inertial>\n"
        << "      <origin xyz=\"" << v3(com) << "\" rpy=\"0 0 0\"/>\n"
        << "      <mass value=\"" << num(b.mass_kg) << "\"/>\n"
        << "      <inertia ixx=\"" << num(b.inertia(0, 0)) << "\" ixy=\"" << num(b.inertia(0, 1)) << "\" ixz=\""
        << num(b.inertia(0, 2)) << "\" iyy=\"" << num(b.inertia(1, 1)) << "\" iyz=\"" << num(b.inertia(1, 2))
        << "\" izz=\"" << num(b.inertia(2, 2)) << "\"/>\n"
        << "    </inertial>\n";
    for (std::size_t k = 0; k < b.cubes.size(); ++k) {
      const Pose cube{b.cube_local[k].rotation, b.cube_local[k].position + com};
      const std::string name = xml_escape(model.cube_names[static_cast<std::size_t>(b.cubes[k])]);
      for (const char* element : {"visual", "collision"})
        xml << "    <" << element << " name=\"" << name << "\">\n"
            << "      " << origin(cube) << "\n"
            << "      <geometry>" << box << "</geometry>\n"
            << "    </" << element << ">\n";
    }
    xml << "  </link>\n";

    if (j) {
      const Pose& parent = link[it.parent];
      // q turns body2 (cube 1) by -q about the axis relative to body1 (cube 0): the child's
      // axis is -axis when the child is body2, +axis when it is body1, and the joint's
      // position is q (as in mjcf()).
      const Eigen::Vector3d axis = frame.rotation.transpose() * j->axis * (j->body2 == it.body ? -1.0 : 1.0);
      const bool powered = j->kind == JointKind::Powered;
      xml << "  <joint name=\"" << xml_escape(j->name) << "\" type=\"" << (powered ? "revolute" : "continuous")
          << "\">\n";
      if (powered)
        xml << "    <!-- oscillator: amplitude " << num(j->amplitude_rad) << " rad, omega " << num(j->omega_rps)
            << " rad/s, phase " << num(j->phase_rad) << " rad -->\n";
      else
        xml << "    <!-- spring " << num(j->spring) << " N m/rad about q = 0 (not expressible in URDF) -->\n";
      xml << "    <parent link=\"" << xml_escape(model.bodies[it.parent].name) << "\"/>\n"
          << "    <child link=\"" << xml_escape(b.name) << "\"/>\n"
          << "    " << origin(parent.inverse() * frame) << "\n"
          << "    <axis xyz=\"" << v3(axis) << "\"/>\n";
      if (powered) {
        const double effort = std::isfinite(j->max_torque_nm) ? j->max_torque_nm : kNoLimit;
        const double velocity = std::isfinite(j->max_speed_rps) ? j->max_speed_rps : kNoLimit;
        xml << "    <limit lower=\"" << num(-j->lo_rad) << "\" upper=\"" << num(j->hi_rad) << "\" effort=\""
            << num(effort) << "\" velocity=\"" << num(velocity) << "\"/>\n";
      } else {
        xml << "    <dynamics damping=\"" << num(j->damping) << "\" friction=\"0\"/>\n";
      }
      xml << "  </joint>\n";
    }

    // Children in reverse so that they are written in joint order.
    for (auto e = edges[it.body].rbegin(); e != edges[it.body].rend(); ++e) {
      const SimJoint& c = model.joints[*e];
      const int other = c.body1 == it.body ? c.body2 : c.body1;
      if (*e != it.via) stack.push_back({other, it.body, *e});
    }
  }
  if (written != nb)
    throw std::invalid_argument("urdf: expected the hinges to join all " + std::to_string(nb) + " bodies, got " +
                                std::to_string(written));
  xml << "</robot>\n";
  return xml.str();
}

}  // namespace adam
