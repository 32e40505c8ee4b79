// The second engine: one evaluation of a placed robot in MuJoCo 2.2 (docs/simulation.md,
// "The MuJoCo engine"). Built from the same compiled model as the ODE world (adam::compile)
// through its MJCF (adam::mjcf). MuJoCo does the physics behind the engine interface
// (src/sim/detail/engine.hpp); the controller, settling, guards, audit and result are the one
// rollout's (detail/rollout.hpp), the same code as adam::Simulation's.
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

class MujocoSimulation {
 public:
  /// Builds the MuJoCo model. Throws std::invalid_argument for unusable options or hinges and
  /// std::runtime_error when MuJoCo rejects the model.
  MujocoSimulation(const RobotSpec& robot, const Placement& placement,
                   const SimulationOptions& options = default_simulation_options());
  /// One trial of an evaluation: the robot at `placement` with the evaluation's `options`,
  /// turned by `yaw_rad` about the vertical through the world origin and lifted by `lift_m`,
  /// with the trial's friction and terrain seed from `trial` (the rest of `trial` as
  /// `options`). MuJoCo's model is compiled once per robot and thread (the last one is kept;
  /// the MJCF is the key) and each trial copies it and resets one mjData: no XML is parsed
  /// and nothing is allocated or locked per trial. Throws as the constructor above.
  MujocoSimulation(const RobotSpec& robot, const Placement& placement, const SimulationOptions& options,
                   const SimulationOptions& trial, double yaw_rad, double lift_m);
  ~MujocoSimulation();
  MujocoSimulation(MujocoSimulation&&) noexcept;
  MujocoSimulation& operator=(MujocoSimulation&&) noexcept;

  bool step();
  SimResult run(double time_s);
  bool settle(double seconds);
  SimResult result() const;
  bool valid() const;
  const std::string& invalid_reason() const;
  const Trajectory& trajectory() const;
  Eigen::Vector3d head_position() const;
  /// Hinge angle q of module i relative to its initial angle (rad); 0 for rigid hinges.
  double hinge_angle_rad(std::size_t module) const;
  /// World pose of cube k of module i (after run() or settle()).
  Pose cube_pose(std::size_t module, int k) const;
  /// A closed-loop controller's last sensed values (nullptr for the open-loop sine).
  const Sensors* sensors() const;
  /// A target on the ground (world x, y) for the bearing and distance sensor.
  void set_target(const Eigen::Vector2d& world_xy);

  /// What MuJoCo compiled (for the tests that ODE and MuJoCo agree on the robot).
  struct BodyInfo {
    std::string name;
    double mass_kg = 0;
    Eigen::Vector3d com = Eigen::Vector3d::Zero();        ///< world (m)
    Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();    ///< about the centre of mass, world axes
  };
  struct JointInfo {
    std::string name;
    Eigen::Vector3d anchor = Eigen::Vector3d::Zero();  ///< world (m)
    Eigen::Vector3d axis = Eigen::Vector3d::Zero();    ///< world, oriented so that qpos = q
    double lo_rad = 0, hi_rad = 0;                     ///< range (powered hinges)
  };
  std::vector<BodyInfo> bodies() const;   ///< without the world body
  std::vector<JointInfo> joints() const;  ///< hinge joints, without the free joint
  const SimModel& model() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> m;
};

/// Forgets this thread's compiled MuJoCo model, so that the next trial compiles its own (for
/// the test that a trial compiled once equals a trial compiled anew).
void clear_mujoco_model_cache();

}  // namespace adam
