// Is a robot's fitness physics or integrator luck? (docs/simulation.md, "Fidelity".)
//
// The robot is scored by the evaluation protocol (the training score, as evolve would score
// it), then re-simulated on held-out trials, trials whose seeds no training evaluation uses,
// at the default step, at dt/2 and dt/4, with the exact solver and with 4x the QuickStep
// iterations. Each variant's held-out median over the training score is its retention.
// A last row runs the held-out trials in the other engine (MuJoCo for ODE and back): how much
// of the score survives a different contact and actuator model; it is reported with its own
// threshold and is not part of the verdict (docs/simulation.md, "The MuJoCo engine").
// An energy audit (positive motor work, the ground's net work, penetration, time in the
// air) tells whether the robot moves by its motors or by the simulator's leaks.
#pragma once

#include <string>
#include <vector>

#include "adam/robot_spec.hpp"
#include "adam/simulation.hpp"

namespace adam {

/// Thresholds of the verdict.
struct FidelityCriteria {
  double min_retention = 0.8;        ///< held-out median / training score, every variant
  double retention_slack_cubes = 0.1;  ///< a median within this many cube edges of the score also passes
  double max_ground_work_share = 0.05; ///< ground's net work over the motors' positive work (worst trial)
  double ground_work_floor_j = 1.0;  ///< ground work below this (J, per trial) passes whatever the share
  double max_unexplained_share = 0.05; ///< energy gained from nowhere (kinetic + potential change beyond the motors' and the ground's work) over the motors' positive work, worst trial
  double max_penetration_cubes = 0.1;  ///< deepest ground contact, in cube edges (one impact step at ~10 m/s)
  double max_dt_s = kMaxStudiedDt;   ///< the largest step the convergence study covers
  double min_engine_retention = 0.6; ///< held-out median in the other engine / training score (reported, not part of the verdict)
  bool other_engine = true;          ///< add the other engine's row
};

/// One variant of the physics, on held-out trials.
struct FidelityVariant {
  std::string name;                  ///< "default", "dt/2", "dt/4", "exact", "4x iterations"
  SimulationOptions options;
  SimResult result;                  ///< aggregated over the held-out trials
  double median = 0, q1 = 0, q3 = 0, min = 0;  ///< of the trials' scores (FidelityReport::score_unit)
  std::vector<double> trial_scores;  ///< each held-out trial's score (invalid: its fitness)
  double retention = 0;              ///< retention(median, training score)
  bool passes = false;
  bool in_verdict = true;            ///< false for the other engine's row: reported beside the verdict
};

/// The share of the training score a held-out median keeps, for a score of either sign:
/// 1 + (median - score) / |score|, which is median / score for a positive score. A negative
/// score (a directed robot that loses ground in its worst training trial) is judged by how
/// far the median falls below it, not failed outright: -0.9 m held out against -0.75 m is
/// 0.8. For a score of 0: 1 when the median is not below it, else 0.
double retention(double held_out_median, double score);

/// What a trial scores in the check: by default its fitness (the planar distance, or the
/// progress towards its target), or one of the GA's fitness functions (optim/include/adam/fitness.hpp),
/// which adam_sim does not link: the caller passes it in.
struct FidelityScore {
  double (*trial)(const SimResult&) = nullptr;  ///< a valid trial's score; nullptr: SimResult::fitness
  std::string name;                             ///< the fitness function's name (empty: distance or progress)
  std::string unit = "m";                       ///< its unit
};

/// `key` with the unit of a score appended as every JSON key that has a unit is written
/// (docs/cli.md, "Keys and units"): "score" and "m" give "score_m", "m/J" gives
/// "score_m_per_j"; no unit gives `key` itself.
std::string key_with_unit(const std::string& key, const std::string& unit);

struct FidelityReport {
  SimResult training;                ///< the protocol's own evaluation (training trial seed)
  double score = 0;                  ///< its score (score_unit): the statistic of its trials' scores
  std::string fitness;               ///< the fitness function scored ("distance" or "progress" by default)
  std::string score_unit = "m";      ///< the unit of score and of every variant's figures
  std::vector<FidelityVariant> variants;
  // Audit, over the default variant's held-out trials.
  double motor_work_j = 0;           ///< mean positive motor work per trial
  double ground_work_j = 0;          ///< mean net ground work per trial
  double worst_ground_share = 0;     ///< max over trials of ground work / motor work (0 when both tiny)
  double unexplained_work_j = 0;     ///< mean energy not accounted for by motors and ground (J; negative: lost in joints and self-contacts)
  double worst_unexplained_share = 0;  ///< max over trials of positive unexplained energy / motor work
  double max_penetration_m = 0;
  double airborne_fraction = 0;
  double max_body_speed_mps = 0;
  double max_excess_energy_j = 0;  ///< most energy beyond the motors' net work in a trial (J)
  bool ground_audited = true;      ///< the criteria on the ground's work and the unexplained energy were applied: ODE only (MuJoCo's figures are measured but not yet validated through impacts)
  bool trustworthy = false;
  std::vector<std::string> reasons;  ///< why not (empty when trustworthy)
};

/// Runs the fidelity check: `options` is the protocol (its trial_seed the training one),
/// `held_out_trials` the trials per variant, `threads` workers (<= 0: one per core).
/// `score` says what a trial scores (its fitness by default); the slack of a retention in
/// cube edges applies only to scores in metres.
FidelityReport check_fidelity(const RobotSpec& robot, const SimulationOptions& options, int held_out_trials = kHeldOutTrials,
                              int threads = 0, const FidelityCriteria& criteria = {}, const FidelityScore& score = {});

/// The report as one JSON object: fitness, score_unit, score_m, variants (name, dt_s, stepper,
/// iterations, valid, median_m, q1_m, q3_m, min_m, retention, passes, trials_m), audit (motor_work_j,
/// ground_work_j, worst_ground_share, unexplained_work_j, worst_unexplained_share,
/// max_penetration_m, airborne_fraction, max_body_speed_mps), trustworthy, reasons. The
/// score's keys carry its unit (key_with_unit): score_m_per_j, median_m_per_j, ... for m/J.
std::string fidelity_json(const FidelityReport& report, int indent = 2);

/// Quantile q in [0, 1] of values (linear interpolation; empty: 0).
double quantile(std::vector<double> values, double q);

}  // namespace adam
