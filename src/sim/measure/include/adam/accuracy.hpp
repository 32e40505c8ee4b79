// Accuracy against cost of the simulation settings (`adam bench accuracy`), after Erez, Tassa
// and Todorov (2015), "Simulation tools for model-based robotics: comparison of Bullet,
// Havok, MuJoCo, ODE and PhysX": for each robot and each engine configuration (step function
// or integrator, iterations, step size), its error against a converged reference of the same
// engine, against its cost in wall time per simulated second.
//
// The two engines differ in their contact model (ODE: hard LCP contacts softened by ERP/CFM;
// MuJoCo: soft convex contacts), so they do not converge to the same motion: each
// configuration is compared with its own engine's reference, ODE's exact solver at dt
// 0.00125 s and MuJoCo's implicit integrator at dt 0.000625 s.
//
// Protocol: the K held-out trials of the default options (held_out(default_simulation_options(), K)),
// each the usual 1 s settle and a short measured window. Error of a configuration: the mean
// over trials of |head_end(config) - head_end(reference)| / cube edge (trajectory error);
// fitness error: |median fitness(config) - median fitness(reference)| / max(median
// fitness(reference), 0.1). Cost: steps / wall time over the trials (the settle's steps and
// the build counted, as the wall time includes them), and wall_s_per_sim_s = 1 / (steps_per_s dt).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "adam/robot_spec.hpp"
#include "adam/simulation.hpp"

namespace adam::bench {

/// One engine configuration of the study.
struct AccuracyConfig {
  Engine engine = Engine::Ode;
  std::string config;  ///< "quick it10", "quick it40", "exact", "implicit", "euler", "rk4", "implicit x4"
  double dt_s = 0.01;
  Stepper stepper = Stepper::Exact;            ///< ODE
  int quick_iterations = 10;                   ///< ODE QuickStep
  MujocoIntegrator integrator = MujocoIntegrator::Implicit;  ///< MuJoCo
  int substeps = 1;        ///< MuJoCo steps per control step dt ("implicit x4": --engine mujoco's default)
  bool reference = false;  ///< the engine's converged reference
};

/// The configurations, ODE's then MuJoCo's, each engine's reference last.
std::vector<AccuracyConfig> accuracy_configs();

/// The options of one configuration: the held-out trials of the defaults, `time_s` measured.
SimulationOptions accuracy_options(const AccuracyConfig& config, double time_s, int trials);

/// True for Adam's default configuration (default_simulation_options(): ODE exact, dt 0.01).
bool is_default_config(const AccuracyConfig& config);

/// One robot under one configuration. error, fitness_error: NaN when !valid (a trial of the
/// configuration or of its reference was invalid); 0 for the reference itself.
struct AccuracyRow {
  std::string robot;
  int modules = 0;
  std::string engine;  ///< "ode", "mujoco"
  std::string config;
  double dt_s = 0;
  bool reference = false;
  bool is_default = false;
  bool valid = false;
  int invalid_trials = 0;
  std::string reason;           ///< the first invalid trial's reason (its own or its reference's)
  double error = 0;             ///< trajectory error (cube edges)
  double fitness_error = 0;     ///< relative error of the median fitness
  double median_fitness_m = 0;  ///< median fitness of the configuration's trials (m)
  std::int64_t steps = 0;       ///< steps taken over the trials (settle included)
  double wall_s = 0;            ///< wall time over the trials (s): SimResult::wall_time_s
  double steps_per_s = 0;       ///< steps / wall_s
  double wall_s_per_sim_s = 0;  ///< wall_s / (steps dt)
  double cpu_s = 0;             ///< thread CPU time over the trials (s), for a loaded machine
  double cpu_s_per_sim_s = 0;   ///< cpu_s / (steps dt)
};

/// Per robot: where Adam's default lies among both engines' configurations (references excluded).
struct AccuracySummary {
  std::string robot;
  int modules = 0;
  bool default_valid = false;
  double default_error = 0;
  double default_wall_s_per_sim_s = 0;
  /// No other valid configuration has error <= and cost <= the default's, one of them strictly.
  bool default_on_front = false;
  /// Robots of >= 20 modules only.
  bool speedup_applicable = false;
  /// A MuJoCo configuration (valid, error <= the default's) exists; the cheapest is named.
  bool mujoco_match = false;
  std::string mujoco_match_config;
  double mujoco_match_dt_s = 0;
  /// Its wall time per simulated second over the default's (> 1: the default is faster).
  double speedup_vs_mujoco = 0;
};

struct AccuracyReport {
  double time_s = 0;
  int trials = 0;
  int threads = 1;
  std::vector<AccuracyRow> rows;
  std::vector<AccuracySummary> summaries;
  std::vector<std::string> notes;  ///< e.g. a robot skipped
};

/// The study's robots: worm5, worm20, quadruped and data/evolved.adam (looked up in the
/// working folder, then in the source tree; when absent it is skipped with a note).
std::vector<std::pair<std::string, RobotSpec>> accuracy_robots(std::vector<std::string>* notes);

/// Runs every configuration on every robot, its trials spread over `threads` threads (each
/// trial a job of its own, so everything but the timings is deterministic and independent of
/// `threads`). `progress` gets one line per robot. Throws std::invalid_argument for time_s
/// <= 0 (or not finite), trials outside 1..1000 or threads < 1.
AccuracyReport run_accuracy(const std::vector<std::pair<std::string, RobotSpec>>& robots, double time_s = 0.5,
                            int trials = 4, const std::function<void(const std::string&)>& progress = {},
                            int threads = 1);

/// The per-robot summaries of `rows` (run_accuracy fills them; exposed for tests).
std::vector<AccuracySummary> summarize_accuracy(const std::vector<AccuracyRow>& rows);

/// One JSON array of row objects (robot, modules, engine, config, dt, error, fitness_error,
/// steps_per_s, wall_s_per_sim_s, valid, ... and the robot's default_on_front and
/// speedup_vs_mujoco_at_equal_accuracy); errors of invalid rows are null.
std::string accuracy_json(const AccuracyReport& report);
/// The text table and one summary line per robot.
std::string accuracy_text(const AccuracyReport& report);
/// One log-log panel per robot: x = wall_s_per_sim_s, y = error.
std::string accuracy_svg(const AccuracyReport& report);
/// Writes accuracy_svg atomically (temporary file in the same folder + rename). Throws
/// std::runtime_error when the file cannot be written.
void write_accuracy_svg(const AccuracyReport& report, const std::string& path);

}  // namespace adam::bench
