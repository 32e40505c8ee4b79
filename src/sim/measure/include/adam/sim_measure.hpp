// Simulation throughput: Adam's Simulation against two anchors on the same robots.
//
//   raw ODE  the same bodies, geoms and hinge joints, built from the same compiled model
//            (adam::compile) and stepped with bare ODE calls (no guard, no energy, no angle
//            unwrapping, no feedback): Adam's overhead is raw_ode_steps_per_s / adam_steps_per_s.
//   MuJoCo   the compiled model as adam::mjcf writes it (the file `adam export --format mjcf`
//            writes and `--engine mujoco` runs), stepped with bare mj_step calls and the same
//            control law, at the same step size.
// Used by benchmarks/sim_bench.cpp (Google Benchmark) and by `adam bench sim`.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "adam/robot_spec.hpp"
#include "adam/simulation.hpp"

namespace adam::bench {

/// A worm of n powered modules with a travelling wave (60 degrees between neighbours).
RobotSpec worm(int modules);
/// The seed's quadruped (data/quadruped.adam, embedded so the command needs no data files).
RobotSpec quadruped();
/// The benchmark robots: worm2, worm5, worm10, worm20, worm50, quadruped.
std::vector<std::pair<std::string, RobotSpec>> benchmark_robots();

/// The same robot stepped with bare ODE calls.
class RawOdeWorld {
 public:
  RawOdeWorld(const RobotSpec& robot, const SimulationOptions& options);
  ~RawOdeWorld();
  RawOdeWorld(const RawOdeWorld&) = delete;
  RawOdeWorld& operator=(const RawOdeWorld&) = delete;
  void step();
  int body_count() const;
  /// Centre of cube 0 (the head module's first cube), world frame (m).
  Eigen::Vector3d head_cube() const;
  /// Contact joints created by the last step.
  int contacts() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> m;
};

/// The same robot in MuJoCo. Throws std::runtime_error when MuJoCo rejects the model.
class MujocoWorld {
 public:
  MujocoWorld(const RobotSpec& robot, const SimulationOptions& options);
  ~MujocoWorld();
  MujocoWorld(const MujocoWorld&) = delete;
  MujocoWorld& operator=(const MujocoWorld&) = delete;
  void step();
  int body_count() const;  ///< bodies without the world body
  /// Centre of cube 0 (the head module's first cube), world frame (m).
  Eigen::Vector3d head_cube() const;
  /// Contacts (mjData::ncon) of the last step.
  int contacts() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> m;
};

/// One row of `adam bench sim`. Rates are steps per second of the measuring thread's CPU
/// time (CLOCK_THREAD_CPUTIME_ID), best of the repeats; rtf = rate * dt. Displacements are the
/// horizontal distance travelled by the centre of cube 0 during one measured run.
struct SimBenchRow {
  std::string robot;
  int modules = 0;
  int bodies = 0;
  int joints = 0;
  double dt_s = 0;
  int steps = 0;
  double adam_steps_per_s = 0;
  double raw_ode_steps_per_s = 0;
  double mujoco_steps_per_s = 0;
  double adam_displacement_m = 0;
  double raw_ode_displacement_m = 0;
  double mujoco_displacement_m = 0;
  double adam_contacts_per_step = 0;    ///< mean contact joints per step
  double raw_ode_contacts_per_step = 0; ///< the same for the raw-ODE anchor
  double mujoco_contacts_per_step = 0;  ///< mean mjData::ncon per step
  double overhead_ratio() const { return raw_ode_steps_per_s / adam_steps_per_s; }
  double adam_over_mujoco() const { return adam_steps_per_s / mujoco_steps_per_s; }
};

/// Measures every benchmark robot: `steps` steps per run, best of `repeats` runs each. The
/// three simulators are run in turn (Adam, raw ODE, MuJoCo, then again, the order rotated
/// each repeat), so that a change of machine load hits all three alike.
std::vector<SimBenchRow> run_sim_bench(int steps = 1000, int repeats = 3);

/// The rows as `adam bench sim --json` prints them: a JSON array of objects, indented by 2
/// (no newline at the end).
std::string sim_bench_json(const std::vector<SimBenchRow>& rows);
/// The rows as `adam bench sim` prints them: a table and a line saying what the columns are,
/// measured with `steps` steps per run, best of `repeats`.
std::string sim_bench_text(const std::vector<SimBenchRow>& rows, int steps, int repeats);

}  // namespace adam::bench
