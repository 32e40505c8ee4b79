// Closed-loop controllers (docs/controllers.md): how a robot whose script says
// CONTROLLER(cpg) or CONTROLLER(neural) sets its powered hinges' targets.
//
// Engine-independent: an engine fills Sensors at the control rate and calls step(); between
// two control steps it asks target_rad(joint, t) at every physics step. The open-loop sine
// (the default) never builds a Controller: its engines keep evaluating SimJoint::target_rad,
// so its results are bit for bit what they were before controllers existed.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

#include "adam/robot_spec.hpp"
#include "adam/sim_model.hpp"

namespace adam {

/// What a robot senses at one control step (docs/controllers.md, "Sensors"). Angles and
/// rates are indexed like SimModel::joints, touch like the cubes (2 * module + k).
struct Sensors {
  double t_s = 0;                           ///< time since the measured run started
  std::vector<double> angle_rad;            ///< [joints] hinge angle q from the initial angle
  std::vector<double> rate_rps;             ///< [joints] dq/dt
  std::vector<std::uint8_t> touch;          ///< [cubes] 1: the cube touches the ground or another body
  double roll_rad = 0, pitch_rad = 0;       ///< the head's roll (about its x axis) and pitch (about y)
  double yaw_rate_rps = 0;                  ///< the head's angular velocity about world z
  Eigen::Vector3d accel_mps2 = Eigen::Vector3d::Zero();  ///< the head's linear acceleration, head axes
  double bearing_rad = 0;                   ///< direction of the target from the head's heading, (-pi, pi]
  double distance_m = 0;                    ///< ground distance of the head to the target (0: no target)

  /// Sized for `model`, every value zero.
  static Sensors for_model(const SimModel& model);
};

/// The head's IMU, the same in every engine: mounted on the head body at its first reading
/// (the start of the measured run), level and facing the head's heading then.
class Imu {
 public:
  /// Fills roll, pitch, yaw rate and acceleration of `s` from the head body's rotation and
  /// angular velocity and the head point's position and velocity (world), `period_s` after
  /// the last reading; `first` mounts it (and reads no acceleration). With a target, also
  /// its bearing from the IMU's heading and its ground distance from the head point.
  void read(Sensors& s, const Eigen::Matrix3d& rotation, const Eigen::Vector3d& angular_velocity,
            const Eigen::Vector3d& position, const Eigen::Vector3d& velocity, double period_s, bool first);
  /// The target (world x, y) the bearing and distance sensor reads.
  void set_target(const Eigen::Vector2d& world_xy) {
    m_target = world_xy;
    m_has_target = true;
  }

 private:
  Eigen::Matrix3d m_mount = Eigen::Matrix3d::Identity();  ///< head body axes -> IMU axes
  Eigen::Vector3d m_velocity = Eigen::Vector3d::Zero();   ///< at the last reading
  Eigen::Vector2d m_target = Eigen::Vector2d::Zero();
  bool m_has_target = false;
};

/// Seeded sensor and motor noise of one run (docs/controllers.md, "Noise"), the same in
/// every engine: one SplitMix64 stream from the run's rng_seed (a trial's own), drawn at
/// each control step in a fixed order (sensors, then motors).
class Noise {
 public:
  /// Noise of options.sensor_noise and options.motor_noise_deg for `joints` SimModel joints.
  Noise(const SimulationOptions& options, std::size_t joints);
  /// Whether `options` ask for any noise (an engine builds a Noise only then).
  static bool wanted(const SimulationOptions& options);
  /// Adds sensor noise to a reading: s times each sensor's scale (touch is left exact).
  void perturb(Sensors& s, double cube_size_m);
  /// Draws every joint's motor noise for the next control period.
  void draw_motors();
  /// Joint j's motor noise (rad) of this control period.
  double motor_rad(std::size_t joint) const { return m_motor_rad[joint]; }

 private:
  double gauss();
  std::uint64_t m_state;
  double m_sensor, m_motor_sd_rad;
  std::vector<double> m_motor_rad;
};

/// Physics steps per control step: control_hz as a time, so a finer dt keeps the timing.
std::int64_t control_period_steps(const SimulationOptions& options);

/// The index of each neuron input (its weight's place in `neuron(tau, bias, w0, ...)`).
enum NeuronInput : int {
  kInAngle = 0,     ///< q / (pi/2)
  kInRate,          ///< dq/dt / (2 pi)
  kInTouch,         ///< share of the module's two cubes in touch: 0, 0.5, 1
  kInRoll,          ///< roll / (pi/2)
  kInPitch,         ///< pitch / (pi/2)
  kInYawRate,       ///< yaw rate / (2 pi)
  kInAccel,         ///< tanh(forward acceleration / g)
  kInBearingSin,    ///< sin(bearing)
  kInBearingCos,    ///< cos(bearing)
  kInDistance,      ///< tanh(distance / (10 cubes))
  kInOscillator,    ///< sin(2 pi f t + phase) of the module's powered() frequency and phase
  kInParent,        ///< output of the nearest powered ancestor's neuron (0 for none)
  kInChildren,      ///< mean output of the neurons whose nearest powered ancestor this is (0 for none)
  kInSelf,          ///< this neuron's own output (recurrence)
};
static_assert(kInSelf + 1 == kNeuronInputs, "one weight per input");

class Controller {
 public:
  /// The controller the robot names, for its compiled model; nullptr for the open-loop sine.
  static std::unique_ptr<Controller> make(const RobotSpec& robot, const SimModel& model);
  virtual ~Controller() = default;

  /// Advances the controller to `s.t_s` (the first call starts it there) from the sensors.
  virtual void step(const Sensors& s) = 0;
  /// Target angle of powered joint `joint` at time t >= the last step's (rad, within the stops).
  virtual double target_rad(int joint, double t_s) const = 0;

  /// The powered joints' indices in SimModel::joints, and for each the index (into that list)
  /// of its nearest powered ancestor's joint, -1 for none: the edges of the CPG and the
  /// neighbours of a neuron.
  const std::vector<int>& powered() const { return m_powered; }
  const std::vector<int>& powered_parent() const { return m_parent; }

 protected:
  Controller(const RobotSpec& robot, const SimModel& model);
  /// Clamps a target of powered joint k (index into powered()) to its stops.
  double clamp_to_stops(std::size_t k, double q) const;
  /// The index into powered() of SimModel joint `joint`; throws std::out_of_range if not powered.
  std::size_t slot(int joint) const;

  std::vector<int> m_powered, m_parent;
  std::vector<HingeParams> m_params;  ///< [powered] the module's parameters
  std::vector<int> m_module;          ///< [powered] the module of each joint
  std::vector<double> m_lo, m_hi;     ///< [powered] stops (rad): targets stay in [-lo, hi]
  std::vector<int> m_slot;            ///< [joints] index into powered(), -1 for an elastic joint
};

/// The targets of a policy outside the simulation (adam::Episode, the Python module's
/// adam.Env): step() computes nothing, target_rad() is the last set_targets() value, clamped
/// to the stops as every controller's targets are. Before the first set_targets() every
/// target is 0 (the initial angle).
class ExternalController final : public Controller {
 public:
  ExternalController(const RobotSpec& robot, const SimModel& model);

  void step(const Sensors&) override {}
  double target_rad(int joint, double) const override { return m_target[slot(joint)]; }

  /// One target per powered joint, in powered() order (rad, from the initial angle). Throws
  /// std::invalid_argument for a wrong count or a non-finite target (the targets are kept).
  void set_targets(const std::vector<double>& targets);
  /// The stops the targets are clamped to: powered joint k's target stays in [low()[k], high()[k]].
  std::vector<double> low() const;
  const std::vector<double>& high() const { return m_hi; }

 private:
  std::vector<double> m_target;  ///< [powered] clamped
};

}  // namespace adam
