// The boundary between the rollout and the physics (docs/simulation.md, "Engines and the
// rollout"). An engine does physics only: it is built from the compiled model (SimModel) at a
// trial's start, takes motor speed commands, steps, and reports state, contacts and the
// work of forces on the robot's bodies. Everything an evaluation decides (settling, the
// control law, controllers, noise, sensors, the sanity and energy guards, the energy audit,
// recording, fitness) is the rollout's (detail/rollout.hpp), written once above both engines,
// as MuJoCo's mj_step sits below every user's loop.
//
// Indices: bodies as in SimModel::bodies, joints as in SimModel::joints, cubes 2 * module + k.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "adam/placement.hpp"

namespace adam::detail {

/// One body as the sanity guard reads it after a step (world frame).
struct BodyState {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();          ///< centre of mass (m)
  std::array<double, 4> quaternion{};                          ///< orientation w x y z (only tested for finiteness)
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();          ///< of the centre of mass (m/s)
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();  ///< (rad/s)
};

/// A point fixed to a body (the head's origin, where the IMU sits), world frame.
struct PointState {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();      ///< the body's axes
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();  ///< the body's (rad/s)
  Eigen::Vector3d position = Eigen::Vector3d::Zero();          ///< the point (m)
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();          ///< the point (m/s)
};

class PhysicsEngine {
 public:
  virtual ~PhysicsEngine() = default;

  /// Physics steps per control step dt (MuJoCo's substeps; 1 for ODE) and their length (s).
  virtual int substeps() const = 0;
  virtual double substep_s() const = 0;

  /// The commanded speed of powered joint `joint` for the steps until the next command (rad/s).
  virtual void set_motor_speed(int joint, double speed_rps) = 0;
  /// One physics step. Empty when it went well, else what went wrong ("MuJoCo: too many
  /// contacts"); the rollout adds the time and ends the trial.
  virtual std::string substep() = 0;
  /// Brings body poses up to date for reading (after steps; MuJoCo's kinematics).
  virtual void refresh_poses() = 0;
  /// Brings every derived quantity, energy included, up to date (MuJoCo's forward pass).
  virtual void refresh() = 0;

  // State.
  virtual int body_count() const = 0;
  virtual double joint_angle(int joint) const = 0;  ///< q relative to the initial angle (rad, unwrapped)
  virtual double joint_rate(int joint) const = 0;   ///< dq/dt (rad/s)
  virtual Pose body_pose(int body) const = 0;       ///< frame of the body (as of the last refresh_poses)
  virtual Eigen::Vector3d body_velocity(int body) const = 0;  ///< of its centre of mass (m/s)
  virtual Eigen::Vector3d head_position() const = 0;          ///< the head module's origin (m)
  virtual PointState head_state() const = 0;                  ///< the head's IMU point
  /// Every body after the last step, as the guard reads it ([body_count()]).
  virtual void body_states(std::vector<BodyState>& out) = 0;
  /// Kinetic + potential energy of the robot and its springs (J). energy_lags_step(): the
  /// engine's energy is that of the state before its last step (MuJoCo's forward pass).
  virtual double mechanical_energy() const = 0;
  virtual bool energy_lags_step() const = 0;
  /// The motors' power is exact (false for MuJoCo's RK4: the energy guard is off then).
  virtual bool motor_power_exact() const = 0;
  /// Power of powered joint `joint`'s motor into the robot over the last step (W).
  virtual double motor_power(int joint) const = 0;

  // Contacts of the last step.
  virtual int contact_count() const = 0;         ///< every contact point
  virtual int ground_contact_count() const = 0;  ///< with the ground (plane, floor or terrain)
  virtual double ground_depth() const = 0;       ///< deepest ground contact (m; 0 without)
  /// Power of each ground contact's force (and torque) on its body over the last step, at the
  /// step's mean velocity (W); filled only when built with the audit.
  virtual const std::vector<double>& ground_powers() const = 0;
  /// Lowest point of any cube (m), for the airborne share.
  virtual double lowest_point_z() const = 0;
  /// Cubes in contact in the last step ([2 * modules], 1: touching); only when built with touch.
  virtual void touching(std::vector<std::uint8_t>& cubes) const = 0;

  /// FNV-1a over the bits of the engine's state (ODE: bodies; MuJoCo: qpos, qvel).
  virtual std::uint64_t state_hash() const = 0;
  /// The engine's warnings since it was built (ODE's messages, MuJoCo's warnings).
  virtual int warnings() const = 0;
};

/// FNV-1a over bytes.
inline void hash_bytes(std::uint64_t& h, const void* data, std::size_t n) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= 1099511628211ull;
  }
}

}  // namespace adam::detail

namespace adam {
struct SimModel;
struct SimulationOptions;
struct Terrain;
}  // namespace adam

namespace adam::detail {

/// ODE's world for `model` (compiled at the trial's placement) with the trial's options and
/// terrain; `head_world` is the head module's origin there. `touch`: report touching cubes.
/// Throws std::invalid_argument for unusable options.
std::unique_ptr<PhysicsEngine> make_ode_engine(const SimModel& model, const SimulationOptions& options,
                                               const Terrain& terrain, const Eigen::Vector3d& head_world, bool touch);
/// MuJoCo's model of `model` (compiled at the robot's unmoved placement with the
/// evaluation's options: once per robot and thread, the MJCF is the key) with the trial's
/// friction, terrain and options, its free joint turned by `yaw_rad` about the vertical
/// through the origin and lifted by `lift_m`. Throws std::runtime_error when MuJoCo rejects
/// the model.
std::unique_ptr<PhysicsEngine> make_mujoco_engine(const SimModel& model, const SimulationOptions& evaluation,
                                                  const SimulationOptions& trial, const Terrain& terrain,
                                                  double yaw_rad, double lift_m);

}  // namespace adam::detail
