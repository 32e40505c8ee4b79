// A trial driven from outside, one control period at a time (docs/controllers.md, "Driven
// from outside"): the closed loop of the Python module's Gymnasium-style adam.Env.
//
// reset() starts trial k of the protocol exactly as simulate_trial() does (placement, yaw,
// drop, QuickStep seed, friction, terrain, target; then settling with the hinges held), and
// step() applies a policy's targets for one control period (control_period_steps()) through
// the same rollout, servo law, guards and noise as every controller. So a full episode's
// result() is what simulate_trial() gives when the policy plays the robot's own targets
// (bit for bit with the open-loop sine at one step per control period: tested).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "adam/robot_spec.hpp"
#include "adam/simulation.hpp"

namespace adam {

struct SimModel;

/// The sensors of docs/controllers.md ("Sensors") as one flat vector, in the order of
/// Episode::observation_names(): for each joint (SimModel::joints) its angle then its rate,
/// each cube's touch (0/1, 2 * module + k), roll, pitch, yaw rate, acceleration x y z,
/// bearing, distance, and the measured time t (s). The options' sensor noise is on them.
using Observation = std::vector<double>;

/// What a step reports beside its observation (Gymnasium's info).
struct StepInfo {
  bool valid = true;    ///< no guard has tripped
  std::string reason;   ///< why the trial turned invalid; empty while valid
  double time_s = 0;    ///< measured time reached (s)
  double fitness = 0;   ///< the trial's fitness so far, as simulate_trial() scores it (invalid_fitness() once invalid)
};

struct StepResult {
  Observation observation;
  double reward = 0;        ///< the fitness gained by this step; 0 on the step that terminates
  bool terminated = false;  ///< the trial turned invalid (the sanity or energy guard tripped)
  bool truncated = false;   ///< the measured time reached options.time_s
  StepInfo info;
};

class Episode {
 public:
  /// `robot` expanded; the policy takes the place of its CONTROLLER (sine, cpg or neural
  /// alike). Throws std::invalid_argument when check_options(options) refuses the options or
  /// the robot cannot be compiled (a hinge's parameters), naming the value.
  Episode(const RobotSpec& robot, const SimulationOptions& options);
  ~Episode();
  Episode(Episode&&) noexcept;
  Episode& operator=(Episode&&) noexcept;
  Episode(const Episode&) = delete;
  Episode& operator=(const Episode&) = delete;

  /// Starts trial `trial` (>= 0, else std::invalid_argument) of the options with their
  /// trial_seed replaced by `trial_seed`, settles it and returns the first observation, at
  /// measured time 0. A trial that settling already made invalid ends at its first step
  /// (terminated). Throws std::runtime_error when MuJoCo rejects the model.
  Observation reset(std::uint64_t trial_seed, int trial);
  /// Holds `action`'s targets for one control period (or what is left of options.time_s),
  /// then senses: one target per powered joint, in SimModel::joints order (rad from the
  /// initial angle, as Sensors::angle_rad), clamped to [action_low(), action_high()], the
  /// options' motor noise on top. Throws std::invalid_argument for a wrong count or a
  /// non-finite target (no step taken), std::logic_error before reset() and after the trial
  /// ended (terminated or truncated). In MuJoCo the fitness before the last step is of the
  /// start of the last substep, as its sensors read the head (bringing MuJoCo's poses up to
  /// date between steps would change its next steps); rewards still sum to the final fitness.
  StepResult step(const std::vector<double>& action);
  /// The trial's result so far, in its frame and with its fitness as simulate_trial() gives
  /// it (after a full episode: that shape). Throws std::logic_error before reset().
  SimResult result() const;

  /// The powered joints, in SimModel::joints order, and each one's stops (rad).
  int action_size() const;
  const std::vector<double>& action_low() const;
  const std::vector<double>& action_high() const;
  /// Observation entries, their bounds (+-infinity where unbounded) and names
  /// ("H1.angle", "H1.rate", ..., "H1.cube0.touch", ..., "roll", ..., "t").
  int observation_size() const;
  const std::vector<double>& observation_low() const;
  const std::vector<double>& observation_high() const;
  const std::vector<std::string>& observation_names() const;

  /// The robot as compiled at rest (joints' names and stops, the open-loop targets).
  const SimModel& model() const;
  const SimulationOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> m;
};

}  // namespace adam
