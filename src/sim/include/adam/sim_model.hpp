// The compiled robot: what every engine and every exporter builds a robot from
// (docs/simulation.md, "One compiled model"; MuJoCo's model/data split).
//
// compile() turns a RobotSpec and its Placement into plain data, once: the rigid groups of
// cubes as bodies (frame, mass, inertia, one box per cube), the hinges that join them (axis,
// anchor, stops, actuator, spring), and the body pairs that may collide. The ODE world
// (ode_engine.cpp), the MuJoCo world (mujoco_engine.cpp), the MJCF and URDF writers
// (export.cpp) and the raw-ODE benchmark anchor read this model and nothing else of the
// robot, so that they cannot disagree about what the robot is.
//
// Frames and signs (docs/script.md, "The hinge module and its faces"): a body's origin is its
// centre of mass, its axes those of its first cube. A joint's body1 carries cube 0 of its
// module, body2 cube 1; the hinge angle q (positive lifts the front of cube 1) turns body2
// relative to body1 by -q about `axis` (the module frame's y axis, world coordinates, at the
// placed pose). q is measured from the placed (initial) angle, so q = 0 at the placed pose.
#pragma once

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "adam/placement.hpp"
#include "adam/robot_spec.hpp"
#include "adam/simulation.hpp"

namespace adam {

/// One rigid group of cubes.
struct SimBody {
  std::string name;                 ///< the module whose cube 0 it holds (first such), else "<module>.cube1"
  Pose frame;                       ///< world pose at the placed configuration: centre of mass, axes of the first cube
  double mass_kg = 0;
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  ///< about the centre of mass, in the body axes (kg m^2)
  std::vector<int> cubes;           ///< cube indices 2 * module + k, increasing
  std::vector<Pose> cube_local;     ///< [cubes] pose of each cube in the body frame
};

enum class JointKind : std::uint8_t {
  Powered,  ///< a servo: velocity motor with torque and speed limits, stops at [-lo, hi]
  Elastic,  ///< a spring and damper about q = 0, no stops
};

/// One hinge joint (a powered or elastic module).
struct SimJoint {
  int module = -1;
  std::string name;                 ///< the module's expanded name
  JointKind kind = JointKind::Powered;
  int body1 = -1, body2 = -1;       ///< bodies of the module's cube 0 and cube 1
  Eigen::Vector3d anchor = Eigen::Vector3d::Zero();  ///< point on the axis (the module origin), world (m)
  Eigen::Vector3d axis = Eigen::Vector3d::UnitY();   ///< unit axis, world
  // Powered.
  double lo_rad = 0, hi_rad = 0;    ///< allowed deviation from the initial angle: q in [-lo, hi]
  double max_torque_nm = 0;         ///< min(script Fmax, the servo's stall torque)
  double max_speed_rps = 0;         ///< the servo's no-load speed (infinity: no limit)
  double amplitude_rad = 0, omega_rps = 0, phase_rad = 0;  ///< target q(t) = clamp(A sin(w t + phi), -lo, hi)
  // Elastic.
  double spring = 0, damping = 0;   ///< torque -k q - c dq/dt (N m/rad, N m s/rad)

  /// The oscillator's target at time t, clamped to the stops (rad).
  double target_rad(double t_s) const;
};

struct SimModel {
  double cube_size_m = 1.0;
  double cube_mass_kg = 1.0;
  double total_mass_kg = 0;
  std::vector<SimBody> bodies;
  std::vector<SimJoint> joints;     ///< in module order
  std::vector<int> cube_body;       ///< [2 * modules] body of each cube
  std::vector<int> module_joint;    ///< [modules] index into joints, -1 for a rigid hinge
  std::vector<std::pair<int, int>> unjointed_pairs;  ///< body pairs (a < b) not joined by a hinge: the ones that may collide
  int head_body = 0;                ///< body of the head's cube 0
  Eigen::Vector3d head_local = Eigen::Vector3d::Zero();  ///< the head module's origin in that body's frame
  std::vector<std::string> cube_names;  ///< [2 * modules] "<module>.cube0", "<module>.cube1"

  std::size_t module_count() const { return cube_body.size() / 2; }
};

/// Compiles a placed robot with the options' cube mass, servo limits and control law.
/// Throws std::invalid_argument (expected X, got Y) when the options or a hinge's parameters
/// are unusable or the placement does not match the robot.
SimModel compile(const RobotSpec& robot, const Placement& placement, const SimulationOptions& options);

/// Checks one module's hinge parameters; empty when usable, else "module M: field: expected X, got Y".
std::string check_hinge(const Module& module);

}  // namespace adam
