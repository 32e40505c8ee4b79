// One trial's rollout above any engine (detail/engine.hpp; docs/simulation.md, "Engines and
// the rollout"): settling, the control law and closed-loop controllers, sensor and motor
// noise, the sanity and energy guards, the energy audit (motors and ground), recording and
// the trial's result. Written once; adam::Simulation, the one trial class, builds the
// options' engine and hands it to a Rollout.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "adam/controller.hpp"
#include "adam/sim_model.hpp"
#include "adam/simulation.hpp"
#include "adam/terrain.hpp"
#include "detail/engine.hpp"

namespace adam::detail {

class Rollout {
 public:
  /// Builds the engine with `make_engine(model, touch)` (touch: a controller reads which
  /// cubes touch) for the compiled `model` at the trial's start; `head_start` is the head's
  /// origin there (m, world). `terrain` is the trial's ground (recorded with the poses).
  /// `external`: an outside policy sets the powered hinges' targets (ExternalController,
  /// adam::Episode) in place of the robot's own controller, and senses like any controller.
  using EngineMaker = std::function<std::unique_ptr<PhysicsEngine>(const SimModel& model, bool touch)>;
  Rollout(const RobotSpec& robot, SimModel model, const SimulationOptions& options, const Terrain& terrain,
          const EngineMaker& make_engine, const Eigen::Vector3d& head_start, bool external = false);

  /// One control step dt (the engine's substeps). False (and nothing done) once invalid.
  bool step();
  /// Steps until `time_s` of measured time (or the trial turns invalid); returns result().
  SimResult run(double time_s);
  /// Holds the powered hinges at their initial angles for `seconds`, then starts the measured
  /// time from the settled pose. False when the trial turned invalid.
  bool settle(double seconds);
  SimResult result() const;

  bool valid() const { return m_valid; }
  const std::string& reason() const { return m_reason; }
  /// Ends the trial, invalid, with `reason` (no-op when already invalid).
  void invalidate(const std::string& reason);
  double time() const { return static_cast<double>(m_steps) * m_opt.dt_s; }
  std::int64_t steps() const { return m_steps; }
  double energy_j() const { return m_energy; }
  /// Wall time of building, settling and running (s); builders add theirs.
  void add_wall_time(double s) { m_wall_s += s; }

  /// Hinge q of module i (rad; 0 rigid) and a powered hinge's current target (rad; 0 others).
  double hinge_angle_rad(std::size_t module) const;
  double hinge_target_rad(std::size_t module) const;
  Pose cube_pose(std::size_t module, int k) const;
  const Sensors* sensors() const { return m_controller ? &m_sensors : nullptr; }
  /// The sensors read now, with the options' noise: an outside policy reads them before it
  /// acts. A control step's own reading is then this one (one reading, one noise draw, per
  /// control step). Throws std::logic_error for the open-loop sine, which has no sensors.
  const Sensors& sense_now();
  /// The outside policy's controller (built with `external`), else nullptr.
  ExternalController* external() { return m_external; }
  void set_target(const Eigen::Vector2d& world_xy);
  const Trajectory& trajectory() const { return m_traj; }

  PhysicsEngine& engine() { return *m_engine; }
  const PhysicsEngine& engine() const { return *m_engine; }
  const SimModel& model() const { return m_model; }

 private:
  void control();
  void sense();
  void after_substep(double t_end);
  void fail(const std::string& what, double t_end);
  void record();

  SimModel m_model;
  SimulationOptions m_opt;
  std::unique_ptr<PhysicsEngine> m_engine;
  bool m_flat = true;                    // the ground is the plane (airborne share measured)
  double m_sink_z = -1.0;                // a body's centre below this sank through the ground
  std::vector<int> m_powered;            // SimModel joints with a motor

  std::int64_t m_steps = 0;
  bool m_holding = false;                // settling: powered hinges hold their initial angles
  bool m_valid = true;
  std::string m_reason;
  double m_wall_s = 0;
  std::array<double, 3> m_head_start{};

  // Motors and the audit of the measured time.
  double m_energy = 0, m_motor_work = 0, m_motor_net_work = 0, m_ground_work = 0;
  double m_energy_start = 0, m_max_excess = 0, m_guard_slack_j = 0;
  double m_max_penetration = 0, m_max_speed2 = 0;
  std::int64_t m_airborne_steps = 0;             // engine steps (substeps) airborne
  std::vector<BodyState> m_bodies;                 // [bodies] scratch
  std::vector<Eigen::Vector3d> m_prev_velocity;    // [bodies] after the last step

  // Closed loop (docs/controllers.md); nullptr for the open-loop sine.
  std::unique_ptr<Controller> m_controller;
  ExternalController* m_external = nullptr;  // m_controller when driven from outside
  Sensors m_sensors;
  std::int64_t m_sensed_step = -1;       // m_steps of the last reading (-1: none in the measured time)
  std::int64_t m_control_period = 1;
  Imu m_imu;
  std::unique_ptr<Noise> m_noise;

  Trajectory m_traj;
  double m_next_record_s = 0;
};

}  // namespace adam::detail
