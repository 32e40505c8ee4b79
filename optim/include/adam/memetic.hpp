// Memetic evolution: refinement of the best robots inside a GA run.
//
// Every `every` generations the `top` fittest individuals have the continuous parameters in
// `params` of their powered hinges refined by refine() (refine.hpp: NLopt's methods or any
// other of continuous_algorithm_names()) with a budget of `evals`
// simulations each; a refined robot that scores strictly better replaces its individual
// (Lamarckian write-back: the GA breeds from the refined genotype). A robot that was refined
// before and has not changed since is passed over for the next fittest one (NLopt's
// deterministic methods would only repeat themselves). Refinements of one
// generation run in parallel threads; each is seeded from the run's seed, the generation and
// the rank, so a run stays bit-identical for any number of threads and across resumes.
// Every simulation a refinement runs is counted in the run's evaluations.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "adam/fitness.hpp"
#include "adam/population.hpp"
#include "adam/simulation.hpp"

namespace adam {

/// --refine ALGO --refine-evals N --refine-every G --refine-top K --refine-params LIST.
struct MemeticSettings {
  std::string algorithm;         ///< a name of continuous_algorithm_names() (refine() runs it); empty: no refinement
  int evals = 50;                ///< simulations per refined robot, its start point included
  int every = 10;                ///< refine after generations G, 2G, 3G, ...
  int top = 1;                   ///< how many of the fittest individuals are refined
  std::string params = "phase";  ///< parse_tuned_params() list

  bool enabled() const { return !algorithm.empty(); }
  /// Empty when usable, otherwise "refine-...: expected X, got Y".
  std::string check() const;
};

/// What happened to one refined individual.
struct MemeticRow {
  std::int64_t generation = 0;
  int rank = 0;                  ///< 1 = the fittest
  double before = 0.0;           ///< fitness before refinement
  double after = 0.0;            ///< fitness after (== before when nothing better was found)
  int evaluations = 0;           ///< simulations spent
  bool improved = false;         ///< the refined robot was written back
  std::string status;            ///< NLopt's stop reason, or why the robot was skipped
};

/// Outcome of refine_population().
struct MemeticStep {
  std::vector<MemeticRow> rows;
  bool interrupted = false;      ///< `stop` was set during a refinement: discard `pop`
};

/// Refines the `settings.top` fittest valid individuals of `pop` that were not refined before
/// in place (see the file comment) and updates its counters and best individual. Robots without anything to tune
/// (no powered hinge, or only the reference phase) are skipped with a status saying so.
/// `threads` <= 0: one per hardware thread. When `stop` is set during a refinement the
/// result says interrupted and `pop` is partly refined: the caller must not record it.
MemeticStep refine_population(Population& pop, const MemeticSettings& settings, const SimulationOptions& simulation,
                              const FitnessFunction& fitness, int threads, const std::atomic<bool>* stop = nullptr);

/// FNV-1a of the robot's canonical script text (write_robot): Population::refined's key.
std::uint64_t robot_key(const RobotSpec& robot);

/// The CSV header of refine.csv and one row of it.
const char* memetic_csv_header();
std::string memetic_csv_row(const MemeticRow& row);

}  // namespace adam
