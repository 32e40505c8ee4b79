// One trial of the protocol (docs/simulation.md, "Trials"), as simulate_trial() runs it and
// adam::Episode lets an outside policy drive it: written once here (simulation.cpp) so that
// both start a trial, give it its target and score it alike.
#pragma once

#include <Eigen/Core>

#include "adam/placement.hpp"
#include "adam/robot_spec.hpp"
#include "adam/simulation.hpp"

namespace adam::detail {

/// Where trial `setup` of an evaluation starts and what it is asked to do.
struct Trial {
  Placement placement;                                 ///< the robot at rest, unmoved (the start moves it)
  SimulationOptions options;                           ///< the trial's own: its QuickStep seed and friction
  TrialStart start;                                    ///< its yaw and drop
  bool has_target = false;                             ///< options.target_distance_m > 0
  Eigen::Vector2d target = Eigen::Vector2d::Zero();    ///< in the trial's frame, from the head's start (m)
  Eigen::Vector2d world_target = Eigen::Vector2d::Zero();  ///< the same, turned into the world with the robot
};

/// `robot` placed at rest with the options' cube size, as every trial starts before its perturbation.
Placement rest_placement(const RobotSpec& robot, const SimulationOptions& options);

/// Trial `setup` of the evaluation `options` of `robot`. Throws what place() throws.
Trial make_trial(const RobotSpec& robot, const SimulationOptions& options, const TrialSetup& setup);

/// Gives `sim` (built for `trial`) the trial's target and holds its hinges for settle_s;
/// false when settling turned the trial invalid.
bool begin_trial(Simulation& sim, const Trial& trial);

/// A trial's rollout result `r` in the trial's own frame (turned back by its yaw, so that
/// directional fitness functions mean the same in every trial), with its target and fitness:
/// the head's planar distance from its start, or the progress towards the target;
/// invalid_fitness() when invalid.
SimResult trial_result(SimResult r, const Trial& trial);

}  // namespace adam::detail
