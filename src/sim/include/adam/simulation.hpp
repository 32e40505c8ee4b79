// ODE simulation of a placed robot (docs/simulation.md; seed chapters 3.1, 5.2, 6).
//
// A Simulation is one evaluation: it owns its ODE world, space and contact group (RAII) and
// is built from a const robot and its placement, which it never changes. ODE does the physics
// behind the engine interface (src/sim/detail/engine.hpp, ode_engine.cpp); control, guards,
// audit and result are the one rollout's (detail/rollout.hpp), shared with MuJoCo. Cubes joined
// rigidly (attachments, rigid hinges) are merged by union-find into one ODE body with one box
// geom per cube; every powered or elastic hinge becomes a dHingeJoint at the module's hinge
// axis, oriented so that the ODE hinge angle equals the hinge angle q of docs/script.md (positive q
// lifts the front of cube 1), measured from the initial angle.
//
// Determinism: the same robot and options give bit-identical results, in any thread and
// next to any number of other simulations running in other threads. QuickStep's constraint
// reordering draws from a generator that Adam gives to each Simulation (see
// detail/ode_rng.hpp and docs/simulation.md); nothing else in a step depends on global state.
//
// A numerical blow-up (NaN, a body faster or accelerating harder than the sanity bounds)
// never throws: the run stops, valid() turns false and invalid_reason() says why.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "adam/placement.hpp"
#include "adam/robot_spec.hpp"

namespace adam {

/// The ODE step function.
enum class Stepper : std::uint8_t {
  Quick,  ///< dWorldQuickStep: iterative (projected Gauss-Seidel), O(constraints) per iteration
  Exact,  ///< dWorldStep: Dantzig LCP, O(constraints^3); uses no random generator
};

/// The physics engine of an evaluation (docs/simulation.md, "The MuJoCo engine").
enum class Engine : std::uint8_t {
  Ode,     ///< ODE 0.16, Adam's own (the default)
  Mujoco,  ///< MuJoCo 2.2, built from the same compiled model (adam/sim_model.hpp)
};

/// MuJoCo's integrator (engine mujoco only).
enum class MujocoIntegrator : std::uint8_t {
  Implicit,  ///< implicit in velocity: stable with the stiff servo (the default)
  Euler,     ///< semi-implicit Euler
  Rk4,       ///< 4th-order Runge-Kutta
};

/// "ode", "mujoco"; "implicit", "euler", "rk4". The parsers throw std::invalid_argument.
const char* to_string(Engine e);
Engine parse_engine(const std::string& name);
const char* to_string(MujocoIntegrator i);
MujocoIntegrator parse_mujoco_integrator(const std::string& name);

/// How the trials of one evaluation are scored (docs/simulation.md, "Trials").
enum class TrialStatistic : std::uint8_t {
  Mean,    ///< mean over trials
  Median,  ///< median over trials
  Min,     ///< the worst trial (RoboGen's choice)
};

/// The ground of every trial (docs/simulation.md, "Terrains"; adam/terrain.hpp).
enum class TerrainKind : std::uint8_t {
  Flat,   ///< the plane z = 0 (the default)
  Rough,  ///< smooth random bumps, one cube across, down to terrain_height_m below z = 0
  Steps,  ///< square terraces two cubes across at 0, -H/2 or -H
};

/// "mean", "median", "min"; parse_trial_statistic throws std::invalid_argument for others.
const char* to_string(TrialStatistic s);
TrialStatistic parse_trial_statistic(const std::string& name);

/// Everything that sets up one evaluation, by concern: each part is a small struct with its
/// defaults, and SimulationOptions is all of them (so `options.dt_s` reads as before, and a
/// function that needs one concern can take just that part). Every field has one entry in
/// the option table (adam/option_table.hpp): its settings.json key, range, message, flag
/// and help come from there. Get the documented defaults from default_simulation_options()
/// (the same values as a value-initialised struct).
struct Sensors;  // adam/controller.hpp

/// Step and solver: how each engine integrates (docs/simulation.md, "Convergence study").
struct SolverOptions {
  double dt_s = 0.01;               ///< step size (s); docs/simulation.md, "Convergence study"
  Stepper stepper = Stepper::Exact;  ///< the exact LCP (was QuickStep: its champions did not survive the exact solver)
  Engine engine = Engine::Ode;      ///< which engine runs the evaluation (ODE's settings above apply to ODE only)
  MujocoIntegrator mujoco_integrator = MujocoIntegrator::Implicit;  ///< MuJoCo's integrator (engine mujoco)
  int mujoco_substeps = 4;          ///< MuJoCo steps per control step dt (engine mujoco; docs/simulation.md, "The MuJoCo engine")
  /// ODE's exact solver: each body's contacts with the flat ground reduced to at most 4 points
  /// that span its support (the deepest, then the largest area), same friction (the default
  /// since issue 28: half the cost for robots that lie on the ground, fidelity kept, and the
  /// exact solver's energy leak gone); false: every contact ODE gives, up to max_contacts per
  /// cube (the old physics). QuickStep (and so --legacy-physics) always keeps every contact.
  /// Not for terrains' heightfields or contacts between bodies (docs/simulation.md, "Ground
  /// contacts"). A settings.json without it (a run made before) resumes with every contact,
  /// the physics it was made with.
  bool reduce_ground_contacts = true;
  int quick_iterations = 10;        ///< QuickStep SOR iterations per step (docs/simulation.md: convergence)
  double quick_sor_w = 1.3;         ///< QuickStep over-relaxation
  std::uint64_t rng_seed = 0;       ///< seed of QuickStep's constraint-reordering generator
  double world_erp = 0.2;           ///< joint error reduction
  double world_cfm = 1e-9;          ///< joint constraint force mixing
};

/// The world the robot is made of and stands in.
struct WorldOptions {
  double gravity_mps2 = 9.81;       ///< along -z
  double cube_size_m = 1.0;         ///< edge s of every cube, used by simulate() to place the robot
  double cube_mass_kg = 1.0;        ///< mass m of every cube
};

/// Contacts with the plane and between the robot's bodies.
struct ContactOptions {
  double friction = 1.0;            ///< Coulomb friction coefficient mu (pyramid approximation)
  double contact_erp = 0.2;         ///< contact softness: error reduction per step
  double contact_cfm = 1e-5;        ///< contact softness: constraint force mixing
  int max_contacts = 4;             ///< contact points per colliding geom pair, 1..16 (ODE)
  double contact_max_correcting_vel = 1e30;  ///< fastest velocity (m/s) at which contacts push penetration out (>= 1e30: no cap, ODE's default)
  double contact_surface_layer = 0.0;        ///< penetration (m) contacts leave uncorrected
};

/// The actuator (docs/simulation.md, "Actuator") and control (seed chapter 5.2): motor
/// velocity = motor_gain_per_s * (target - actual), the servo every powered hinge is. The
/// torque a hinge applies is at most min(Fmax of its script, max_motor_torque_nm); its
/// commanded speed at most max_motor_speed_rad_s. Infinity turns a limit off (the old behaviour).
struct ActuatorOptions {
  double motor_gain_per_s = 10.0;   ///< alpha (1/s)
  /// How often a closed-loop controller (CONTROLLER(cpg|neural), docs/controllers.md) senses
  /// and updates (Hz); the open-loop sine is evaluated at every step regardless.
  double control_hz = 50.0;
  double max_motor_torque_nm = 200.0;  ///< stall torque of the module's servo (N m)
  double max_motor_speed_rad_s = 1.6;    ///< no-load speed of the module's servo (rad/s)
};

/// The guards: exceeding a bound makes the run invalid.
struct GuardOptions {
  double max_speed_mps = 100.0;         ///< linear speed of any body's centre of mass
  double max_angular_speed_rad_s = 500.0; ///< angular speed of any body (rad/s)
  double max_accel_mps2 = 1.0e5;        ///< |change of linear velocity| / dt of any body (m/s^2)
  // Energy guard (docs/simulation.md, "Energy guard"): a robot's mechanical energy (kinetic,
  // potential, its springs') can grow only by what its motors put in; the ground, friction,
  // dampers and self-contacts only take. A trial is invalid once the energy gained beyond
  // the motors' net work exceeds max_energy_gain times the motors' positive work so far plus
  // energy_gain_slack times the robot's weight times the cube edge (M g s). Infinity: off.
  double max_energy_gain = 0.1;
  double energy_gain_slack = 0.05;
};

/// The protocol of simulate() (not of a bare Simulation): settle, then K perturbed trials
/// of time_s, scored by a statistic; the noise every trial's sensors and motors get.
struct ProtocolOptions {
  double time_s = 10.0;             ///< simulated duration of run() (s)
  double settle_s = 1.0;            ///< motors hold the initial angles this long before the measured time
  int trials = 4;                   ///< K: trials per evaluation
  std::uint64_t trial_seed = 1;     ///< seed of the trials' perturbations (QuickStep seed, yaw, drop)
  TrialStatistic statistic = TrialStatistic::Min;   ///< how the K trial fitnesses become one (docs/simulation.md: the worst, chosen by measurement)
  double trial_yaw_deg = 180.0;     ///< start yaw drawn uniformly in [-this, this] (degrees)
  double trial_drop_m = 0.02;       ///< start height above resting drawn uniformly in [0, this] (m, times cube size)
  double trial_friction = 1.0;      ///< friction of each trial: mu times a factor drawn log-uniformly in [1/this, this] (1: off)
  /// Sensor noise (docs/controllers.md, "Noise"): every reading a closed-loop controller
  /// senses gets Gaussian noise of this many times the sensor's scale (0: none).
  double sensor_noise = 0.0;
  /// Motor noise: Gaussian noise of this standard deviation (degrees) on every powered
  /// hinge's target, drawn anew at each control step, for every controller (0: none).
  double motor_noise_deg = 0.0;
};

/// The task: where the robot is asked to go, and over what ground.
struct TaskOptions {
  /// Directed task (docs/simulation.md, "Targets"): each trial has a target this far from the
  /// head's start (m, times cube size) and its fitness is the progress towards it; 0: no target.
  double target_distance_m = 0.0;
  double target_bearing_deg = 180.0;  ///< the target's bearing from the script's +x axis, drawn uniformly in [-this, this] per trial
  /// Terrain (docs/simulation.md, "Terrains"): each trial draws its own from its seed; the
  /// height H (m, times cube size) is how far below z = 0 the terrain reaches.
  TerrainKind terrain = TerrainKind::Flat;
  double terrain_height_m = 0.0;
};

/// What a run measures and keeps beside its score (never recorded in settings.json).
struct RecordingOptions {
  double record_rate_hz = 0.0;      ///< body poses this many times per simulated second (0: off)
  bool audit = false;               ///< energy audit: work of the ground on the robot (costs a contact feedback per ground contact)
};

struct SimulationOptions : SolverOptions,
                           WorldOptions,
                           ContactOptions,
                           ActuatorOptions,
                           GuardOptions,
                           ProtocolOptions,
                           TaskOptions,
                           RecordingOptions {};

/// The most contact points per colliding geom pair (max_contacts) and trials per evaluation
/// (trials) check_options() admits.
inline constexpr int kMaxContactsPerPair = 16;
inline constexpr int kMaxTrials = 1000;
/// The largest step the convergence study covers (docs/simulation.md): a larger dt gets a
/// warning on the command line and fails `adam fidelity`.
inline constexpr double kMaxStudiedDt = 0.01;

/// The defaults above, in one place (Box2D's b2DefaultWorldDef pattern).
SimulationOptions default_simulation_options();

/// The old physics (before the fidelity protocol): QuickStep at dt 0.01, no actuator limits,
/// no contact correction cap, no settling, one unperturbed trial, every ground contact. Scripts and runs made
/// before keep their meaning with it.
void apply_legacy_physics(SimulationOptions& options);
/// Checks options by the ranges of the option table (adam/option_table.hpp) and the rules
/// between fields; returns an empty string when usable, otherwise "field: expected X, got Y".
std::string check_options(const SimulationOptions& options);

/// Outcome of one evaluation. Plain data, so a worker process can send it back.
struct SimResult {
  bool valid = false;
  std::string reason;                    ///< why the run is invalid; empty when valid
  double fitness = 0.0;                  ///< a trial's: planar distance of the head from its start, or with a target the progress towards it (m); invalid_fitness() when invalid
  std::array<double, 3> head_start{};    ///< head module origin at t = 0 (m)
  std::array<double, 3> head_end{};      ///< head module origin at the end (m)
  double time_s = 0.0;                   ///< simulated time reached
  std::int64_t steps = 0;                ///< steps taken
  double energy_j = 0.0;                 ///< motor energy: integral of |tau * omega| dt (J)
  double wall_time_s = 0.0;              ///< wall-clock time of building and of run() (steps taken with step() are not timed)
  std::uint64_t state_hash = 0;          ///< FNV-1a over the bits of every body's final state
  int bodies = 0;                        ///< ODE bodies
  int joints = 0;                        ///< ODE hinge joints
  int engine_warnings = 0;               ///< the engine's warnings during the run (ODE's messages, e.g. LCP trouble; MuJoCo's warnings), counted not printed

  // Energy audit of the measured time (after settling).
  double motor_work_j = 0.0;             ///< positive work of the motors: integral of max(0, tau * omega) dt (J)
  double ground_work_j = 0.0;            ///< net work of the ground's contact forces on the robot (J; only with options.audit)
  double unexplained_work_j = 0.0;       ///< change of kinetic + potential energy minus the motors' and the ground's net work (J; audit)
  double max_penetration_m = 0.0;        ///< deepest contact with the ground (m)
  double airborne_fraction = 0.0;        ///< share of steps with every cube clear of the ground (by 1 % of an edge; audit only, flat ground only: 0 on a terrain)
  double max_body_speed_mps = 0.0;       ///< fastest centre of mass seen (m/s)
  double max_excess_energy_j = 0.0;      ///< most energy the robot had beyond what its motors gave it since the start (J; >= 0)
  bool has_target = false;               ///< the trial had a target (options.target_distance_m > 0)
  std::array<double, 2> target{};        ///< the target's ground position, in the frame of head_start and head_end (m)

  // Trials (simulate() with options.trials >= 1): the fields above aggregate them (fitness
  // by the statistic, energies and audit figures as means, maxima as maxima, steps and wall
  // time summed, head_start/head_end of trial 0); each trial's own result is here.
  TrialStatistic statistic = TrialStatistic::Mean;
  std::vector<SimResult> trials;
};

/// Body poses sampled during a run (for a viewer). Body b holds cubes body_cubes[b].
struct Trajectory {
  double cube_size_m = 1.0;
  std::vector<std::vector<int>> body_cubes;      ///< [bodies] cube indices 2*module + k
  std::vector<std::array<double, 7>> cube_local; ///< [2*modules] cube pose in its body: x y z qw qx qy qz
  std::vector<double> times_s;                   ///< [frames]
  std::vector<std::vector<std::array<double, 7>>> frames;  ///< [frames][bodies] x y z qw qx qy qz
  // The run's ground (when recording) and target, in the world frame, for a viewer.
  int terrain_samples = 0;                       ///< per side of the terrain's grid; 0: flat ground at z = 0
  double terrain_spacing_m = 0;                  ///< between samples; the grid is centred on the origin
  std::vector<double> terrain_z;                 ///< [iy * samples + ix] heights (adam/terrain.hpp)
  bool has_target = false;
  std::array<double, 2> target_xy{};             ///< the target's ground position (world)
};

/// Writes a trajectory as JSON: {"cube_size", "bodies": [{"cubes": [...], "local": [...]}],
/// "frames": [{"t", "poses": [[x,y,z,qw,qx,qy,qz], ...]}]}. Throws std::runtime_error when the
/// file cannot be written.
void write_trajectory_json(const Trajectory& trajectory, const std::string& path);

/// Where a trial of an evaluation starts: the robot's placement turned by `yaw_rad` about the
/// vertical through the world origin and lifted by `lift_m` (trial_setup()).
struct TrialStart {
  double yaw_rad = 0;
  double lift_m = 0;
};

struct SimModel;
class Episode;
namespace detail {
class Rollout;
}

/// One trial of one robot in the engine its options name (ODE or MuJoCo): the engine does
/// the physics, one rollout above it (src/sim/detail/rollout.hpp) the control, guards, audit
/// and result, so that everything here means the same in both engines.
class Simulation {
 public:
  /// Builds the world. `placement` must come from place(robot, ...); its cube size is used and
  /// it may be moved as a whole (e.g. lifted to drop the robot). Throws std::invalid_argument when the
  /// options or hinge parameters are unusable (expected X, got Y) or the placement does not
  /// match the robot, std::runtime_error when MuJoCo rejects the model.
  Simulation(const RobotSpec& robot, const Placement& placement,
             const SimulationOptions& options = default_simulation_options());
  /// One trial of an evaluation (simulate_trial()): the robot at `placement` moved to `start`,
  /// with the trial's options `trial` (its seed and friction; the rest as the evaluation's
  /// `evaluation`). ODE builds its world at the moved placement; MuJoCo compiles the unmoved
  /// robot once per robot and thread (the MJCF of `evaluation` is the key) and each trial
  /// copies it and sets its start: no XML is parsed, nothing allocated or locked per trial.
  Simulation(const RobotSpec& robot, const Placement& placement, const SimulationOptions& evaluation,
             const SimulationOptions& trial, const TrialStart& start);
  ~Simulation();
  Simulation(Simulation&&) noexcept;
  Simulation& operator=(Simulation&&) noexcept;
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  /// Advances one step of dt_s. Returns false (and does nothing) once the run is invalid.
  /// Not timed (wall_time_s counts building and run()), so that a step reads no clock.
  bool step();
  /// Steps until `time_s` of simulated time has passed (or the run turns invalid); returns result().
  SimResult run(double time_s);
  /// Steps until options.time_s.
  SimResult run();
  /// Holds every powered hinge at its initial angle for `seconds`, then starts the measured
  /// time from the settled pose: time, steps, energy, audit figures and the head's start are
  /// reset, the oscillators start at phase t = 0. Returns false when the run turned invalid.
  bool settle(double seconds);
  /// The outcome so far.
  SimResult result() const;

  bool valid() const;
  const std::string& invalid_reason() const;
  double time_s() const;
  std::int64_t steps() const;
  /// Motor energy used so far (J).
  double energy_j() const;

  /// The robot as the engine runs it (adam/sim_model.hpp).
  const SimModel& model() const;
  /// Number of bodies (groups of rigidly joined cubes) and hinge joints.
  int body_count() const;
  int joint_count() const;
  /// Contact joints (points) the last step created.
  int contact_count() const;
  /// Body that carries cube k of module i.
  int body_of_cube(std::size_t module, int k) const;

  /// Origin of the head module's frame in world coordinates (m).
  Eigen::Vector3d head_position() const;
  /// World pose of cube k of module i.
  Pose cube_pose(std::size_t module, int k) const;
  /// Linear velocity of a body's centre of mass (m/s).
  Eigen::Vector3d body_velocity(int body) const;

  /// Hinge angle of module i relative to its initial angle (rad, unwrapped), as of the last step.
  /// 0 for rigid hinges.
  double hinge_angle_rad(std::size_t module) const;
  /// Target angle of a powered hinge at the current time, relative to the initial angle,
  /// clamped to the stops (rad). 0 for other hinges.
  double hinge_target_rad(std::size_t module) const;  // the controller's target when there is one

  /// What a closed-loop controller sensed at its last control step (adam/controller.hpp);
  /// nullptr for the open-loop sine, which senses nothing.
  const Sensors* sensors() const;
  /// Gives the run a target on the ground (world x, y in m): the controller's bearing and
  /// distance sensor reads it. Without one both read 0.
  void set_target(const Eigen::Vector2d& world_xy);

  /// FNV-1a hash over the bits of each body's position, quaternion, linear and angular velocity.
  std::uint64_t state_hash() const;

  /// Recorded poses (empty unless options.record_rate_hz > 0).
  const Trajectory& trajectory() const;

  /// Makes the run invalid with `reason` (used by the guard; public for tests of callers).
  void invalidate(const std::string& reason);

 private:
  friend class Episode;  // drives a trial from outside (adam/episode.hpp)
  /// Both public constructors and Episode's: ODE moves the placement to `start` when one is
  /// given (a trial's start, applied even when it is the identity); MuJoCo starts its free
  /// joint there. `external`: an outside policy sets the targets (detail::Rollout).
  Simulation(const RobotSpec& robot, const Placement& placement, const SimulationOptions& evaluation,
             const SimulationOptions& trial, const TrialStart* start, bool external);
  detail::Rollout& rollout();
  struct Impl;
  std::unique_ptr<Impl> m;
};

/// Perturbation of one trial, derived from (trial_seed, k) alone.
struct TrialSetup {
  std::uint64_t rng_seed = 0;  ///< QuickStep's reordering seed
  double yaw_deg = 0.0;        ///< start rotation about the vertical through the head's origin
  double drop_m = 0.0;         ///< start height above resting on the ground
  double friction_scale = 1.0; ///< the trial's friction over options.friction
  double target_bearing_deg = 0.0;  ///< the target's bearing from the script's +x axis (with a target)
};
TrialSetup trial_setup(const SimulationOptions& options, int k);

/// The fitness of an invalid trial or evaluation: 0 without a target (no valid distance is
/// lower); with one, progress can be negative, so it is the least any valid trial can score,
/// -(speed bound x time) with the sanity guard's max_speed_mps (100 m/s when unbounded):
/// an invalid run is never better than walking away (docs/simulation.md, "Targets").
double invalid_fitness(const SimulationOptions& options);

/// Progress of a trial towards its target: the head's ground distance from the target at
/// the start minus at the end (m; negative when it went away). 0 without a target.
double target_progress(const SimResult& r);

/// One trial: places `robot`, applies the perturbation, settles for options.settle_s and
/// simulates options.time_s. Never throws for a bad robot or options (invalid result).
/// With `trajectory` and options.record_rate_hz > 0, the trial's recorded poses (from the
/// settled pose on, in the world frame) are copied there.
SimResult simulate_trial(const RobotSpec& robot, const SimulationOptions& options, const TrialSetup& setup,
                         Trajectory* trajectory = nullptr);

/// The evaluation protocol: options.trials trials (trial_setup(options, k), k = 0..K-1),
/// aggregated as SimResult documents. fitness is the statistic of the trials' distances;
/// the evaluation is invalid when any trial is. Never throws for a bad robot or options.
SimResult simulate(const RobotSpec& robot, const SimulationOptions& options = default_simulation_options());
/// simulate() with trial 0 recorded at `rate_hz` frames per simulated second into
/// `trajectory` (recording reads poses; the recorded trial is not simulated a second time):
/// `adam simulate --record` and adam.simulate(record=True).
SimResult simulate_recorded(const RobotSpec& robot, const SimulationOptions& options, double rate_hz,
                            Trajectory& trajectory);

/// The evaluation of `trials` as SimResult documents it: the statistic of their fitness
/// (0 when any is invalid, with "trial k: reason"), energies and audit figures as means,
/// maxima as maxima, steps and wall time summed, head positions of trial 0.
SimResult aggregate_trials(std::vector<SimResult> trials, TrialStatistic statistic);

/// Held-out trials per held-out figure (evolve's log, optimize's summary, adam fidelity, the
/// suite's scores).
inline constexpr int kHeldOutTrials = 8;

/// `options` with the trial seed of held-out trials: seeds no training evaluation with the
/// same trial_seed uses (docs/simulation.md, "Held-out trials").
SimulationOptions held_out(SimulationOptions options, int trials = kHeldOutTrials);
/// held_out() scored by the median of the trials: the held-out figure Adam reports beside a
/// training score (a typical trial, where training takes the worst).
SimulationOptions held_out_median(SimulationOptions options, int trials = kHeldOutTrials);

/// The statistic of values (empty: 0).
double apply_statistic(TrialStatistic s, std::vector<double> values);

}  // namespace adam
