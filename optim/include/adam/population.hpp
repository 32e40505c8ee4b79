// The GA's population: plain data that holds everything a run needs to continue.
//
// Besides the individuals it keeps the run's seed, the state of the one random engine,
// the counters (generations, evaluations, the name counter) and the invalid-robot counts,
// so that a checkpoint (population_to_json) restores a run that continues bit-identically.
// Robots are stored as canonical script text (write_robot), whose numbers round-trip
// exactly; fitness values as JSON numbers, which nlohmann writes as the shortest text that
// reads back as the same double.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "adam/rng.hpp"
#include "adam/robot_spec.hpp"

namespace adam {

/// One robot of the population and its last evaluation.
struct Individual {
  RobotSpec robot;
  bool evaluated = false;          ///< the evaluation below belongs to the current robot
  bool valid = false;              ///< the simulation ran to the end without blowing up
  double fitness = 0.0;            ///< score of the run's fitness function; 0 when invalid
  double distance_m = 0.0;         ///< planar head distance
  double energy_j = 0.0;           ///< motor energy
  std::array<double, 3> head_end{};  ///< head position at the end (m)
  std::uint64_t state_hash = 0;    ///< SimResult::state_hash of the evaluation
  std::int64_t born = 0;           ///< generation in which this genotype was created or last changed
  /// Generation in which the oldest ancestor of this robot was drawn at random: age-fitness
  /// Pareto optimisation's age is the generation minus this (0 for the other algorithms'
  /// initial robots and their descendants).
  std::int64_t lineage = 0;

  friend bool operator==(const Individual&, const Individual&) = default;
};

/// One cell of the quality-diversity archive (archive.hpp) and the best robot found in it.
struct Elite {
  std::int64_t cell = 0;            ///< in [0, MorphologyArchive::total_cells())
  std::vector<double> features;     ///< the archive's morphology features of the robot
  Individual individual;            ///< valid and evaluated
  std::int64_t evaluation = 0;      ///< the run's evaluation that found it, from 1
  bool held_out_scored = false;     ///< held_out below is set (after the run)
  double held_out = 0.0;            ///< median score on the held-out trials
  /// map-elites --selection curiosity (Cully and Demiris 2018): +1 for each child of this
  /// elite that entered the archive, -0.5 for each that did not; 0 for a new elite.
  double curiosity = 0.0;

  friend bool operator==(const Elite&, const Elite&) = default;
};

/// Invalid robots by cause.
struct InvalidCounts {
  std::int64_t intersection = 0;  ///< rejected by the geometry gate (self-intersection)
  std::int64_t too_large = 0;     ///< more modules than the run allows (crossover)
  std::int64_t simulation = 0;    ///< the simulation turned invalid (NaN, sanity bounds)

  std::int64_t total() const { return intersection + too_large + simulation; }
  InvalidCounts& operator+=(const InvalidCounts& o) {
    intersection += o.intersection;
    too_large += o.too_large;
    simulation += o.simulation;
    return *this;
  }
  friend bool operator==(const InvalidCounts&, const InvalidCounts&) = default;
};

/// The population and the run's state.
struct Population {
  std::vector<Individual> individuals;
  std::uint64_t seed = 0;             ///< the run's --seed
  Rng::State rng_state{};             ///< the engine after the last completed generation
  std::int64_t generation = 0;        ///< completed generations; 0 = the initial population
  std::int64_t evaluations = 0;       ///< simulations run so far
  std::uint64_t name_counter = 0;     ///< next "H<n>" tried for a new module
  InvalidCounts invalid_total;        ///< since the start of the run
  InvalidCounts invalid_last;         ///< during the last generation
  std::int64_t evaluated_last = 0;    ///< simulations in the last generation
  Individual best;                    ///< best individual ever seen (valid, evaluated)
  std::int64_t best_generation = -1;  ///< generation that found it; -1 before any
  /// Robots memetic refinement has refined (memetic.hpp), by robot_key(): a robot that has
  /// not changed since is not refined again.
  std::vector<std::uint64_t> refined;
  /// The quality-diversity archive, sorted by cell: every algorithm's evaluated robots pass
  /// through it (archive.hpp).
  std::vector<Elite> archive;
  /// map-elites --emitters K: the cell each emitter breeds from next generation (-1: it
  /// restarts from an elite drawn from the archive).
  std::vector<std::int64_t> emitters;

  friend bool operator==(const Population&, const Population&) = default;
};

/// Figures of one generation, for the log.
struct GenerationStats {
  std::int64_t generation = 0;
  std::int64_t evaluations = 0;
  double best = 0.0, mean = 0.0, median = 0.0, worst = 0.0;  ///< over all individuals (invalid = 0)
  InvalidCounts invalid;         ///< during this generation
  double diversity = 0.0;        ///< distinct structures / population size, (0, 1]
  double mean_modules = 0.0;
  int valid = 0;                 ///< individuals with a valid evaluation
  double qd_score = 0.0;         ///< of the archive (archive.hpp), training scores
  double coverage = 0.0;         ///< filled cells / cells of the archive
};

/// Statistics of the population as it stands.
GenerationStats statistics(const Population& pop);

/// Indices of the individuals, fittest first (selection.hpp's order).
std::vector<int> rank_order(const Population& pop);

/// JSON text of the whole population (the checkpoint's payload).
std::string population_to_json(const Population& pop);
/// Reads population_to_json's text. Throws std::invalid_argument on malformed input.
Population population_from_json(const std::string& text);

}  // namespace adam
