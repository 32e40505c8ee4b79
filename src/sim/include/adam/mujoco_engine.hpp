// The second engine, MuJoCo 2.2 (docs/simulation.md, "The MuJoCo engine"): a trial runs in it
// when its options say `engine = Engine::Mujoco` (adam::Simulation). Built from the same
// compiled model as the ODE world (adam::compile) through its MJCF (adam::mjcf). MuJoCo does
// the physics behind the engine interface (src/sim/detail/engine.hpp); the controller,
// settling, guards, audit and result are the one rollout's (detail/rollout.hpp). This header
// holds what is MuJoCo's own: what it compiled, and its per-thread model cache.
//
// Deterministic: MuJoCo's step uses no random numbers and no threads; the same robot and
// options give bit-identical results.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "adam/placement.hpp"
#include "adam/robot_spec.hpp"
#include "adam/sim_model.hpp"
#include "adam/simulation.hpp"

namespace adam {

/// What MuJoCo compiled of a robot, at its placement before any step (for the tests that ODE
/// and MuJoCo agree on the robot).
struct MujocoBodyInfo {
  std::string name;
  double mass_kg = 0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();        ///< world (m)
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();    ///< about the centre of mass, world axes
};
struct MujocoJointInfo {
  std::string name;
  Eigen::Vector3d anchor = Eigen::Vector3d::Zero();  ///< world (m)
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();    ///< world, oriented so that qpos = q
  double lo_rad = 0, hi_rad = 0;                     ///< range (powered hinges)
};
struct MujocoModelInfo {
  std::vector<MujocoBodyInfo> bodies;   ///< without the world body
  std::vector<MujocoJointInfo> joints;  ///< hinge joints, without the free joint
};
/// Compiles `robot` at `placement` in MuJoCo as a trial with `options` does. Throws
/// std::invalid_argument for unusable options or hinges, std::runtime_error when MuJoCo
/// rejects the model.
MujocoModelInfo mujoco_model_info(const RobotSpec& robot, const Placement& placement,
                                  const SimulationOptions& options = default_simulation_options());

/// Forgets this thread's compiled MuJoCo model, so that the next trial compiles its own (for
/// the test that a trial compiled once equals a trial compiled anew).
void clear_mujoco_model_cache();

}  // namespace adam
