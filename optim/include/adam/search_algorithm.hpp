// The search algorithms of `adam evolve` behind one interface (pagmo's vocabulary: an
// algorithm turns a population into the next), so that one run loop (evolution_run.hpp)
// drives them all: checkpoints, the evaluation farm, the log, progress and Ctrl-C.
//
//   ga          the seed's tree GA (tree_ga.hpp)
//   random      random sampling: each generation draws `population_size` new random valid
//               robots; the population keeps the best population_size robots seen. The
//               baseline every method must beat at equal evaluations.
//   map-elites  MAP-Elites (Mouret and Clune 2015) over the morphology archive
//               (archive.hpp): each generation makes `population_size` children, each from
//               an elite drawn from the archive (uniformly; by curiosity: elites whose
//               children entered the archive are drawn more often; or by fitness rank),
//               crossed with a second
//               elite with probability `crossover_rate`, then mutated until it differs;
//               the population is the generation's children.
//   afpo        age-fitness Pareto optimisation (Schmidt and Lipson 2011; age_fitness.cpp):
//               survivors by Pareto fronts on fitness and age (generations since the
//               lineage's random ancestor), one new random robot per generation.
// A new algorithm is a new file with a class deriving from SearchAlgorithm and a line in
// make_search_algorithm (search_algorithm.cpp).
//
// Budget: `max_evaluations` (> 0) is never exceeded. An algorithm evaluates at most what is
// left; a GA generation cut short by the budget keeps the individuals it could not
// evaluate as they were before the generation.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "adam/population.hpp"

namespace adam {

class RobotProblem;       // tree_ga.hpp
class MorphologyArchive;  // archive.hpp
struct GaSettings;        // tree_ga.hpp

/// One evaluation as the run's evaluations.csv records it.
struct EvaluationRecord {
  std::int64_t evaluation = 0;  ///< from 1
  std::int64_t generation = 0;
  bool valid = false;
  double fitness = 0.0;
  double distance_m = 0.0;
  int modules = 0;
  std::int64_t cell = -1;       ///< the robot's archive cell (-1 without an archive)
};

/// What every algorithm is given besides the population.
struct SearchContext {
  const RobotProblem& problem;
  const MorphologyArchive* archive = nullptr;  ///< where evaluated robots are placed; null: nowhere
  std::int64_t max_evaluations = 0;  ///< the run's budget; 0: none
  std::vector<EvaluationRecord>* records = nullptr;  ///< when set, every evaluation is appended
};

/// Settings of the algorithms beyond the GA's (part of a run's settings).
struct SearchSettings {
  std::string algorithm = "ga";  ///< a name of search_algorithm_names()
  double crossover_rate = 0.5;   ///< map-elites: chance a child is a crossover of two elites
  /// map-elites: how parents are drawn from the archive: "uniform" (every elite alike),
  /// "curiosity" (in proportion to the elite's curiosity, Elite::curiosity, shifted so the
  /// least curious elite weighs 1) or "rank" (in proportion to the square of the elite's
  /// rank by training fitness: the least fit 1, the fittest N^2).
  std::string selection = "uniform";
  /// map-elites: 0, or K improvement emitters (after Fontaine et al. 2020): the generation's
  /// children are split among K emitters, each breeding from its own parent; an emitter whose
  /// children entered the archive moves to the fittest of them, the others restart from an
  /// elite drawn by `selection`.
  int emitters = 0;

  /// Empty when usable, otherwise "field: expected X, got Y".
  std::string check() const;
};

/// The interface.
class SearchAlgorithm {
 public:
  virtual ~SearchAlgorithm() = default;
  /// Generation 0, evaluated, every evaluated robot placed in the archive.
  virtual Population initial_population(const SearchContext& ctx, std::uint64_t seed) const = 0;
  /// One generation: the next population, its new robots evaluated and archived.
  virtual Population evolve(Population pop, const SearchContext& ctx) const = 0;
};

/// ga, random, map-elites.
const std::vector<std::string>& search_algorithm_names();
/// map-elites' parent selections, the values of SearchSettings::selection.
const std::vector<std::string>& selection_names();
/// The algorithm called `search.algorithm`. Throws std::invalid_argument for an unknown name
/// (listing the names) or unusable settings.
std::unique_ptr<SearchAlgorithm> make_search_algorithm(const SearchSettings& search, const GaSettings& ga);

}  // namespace adam
