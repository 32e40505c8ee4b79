// Fitness functions: what an evaluation's SimResult is worth to the GA (larger is better).
//
// Extension point: a fitness function is a row of the table in optim/fitness.cpp (name,
// unit, one-line description, score). Add a row and `adam evolve --fitness NAME` offers it;
// nothing else changes. A score must be finite for every valid SimResult; the GA ranks
// invalid results (and non-finite scores) below every valid one and logs them as 0.
#pragma once

#include <string>
#include <vector>

#include "adam/fidelity.hpp"
#include "adam/simulation.hpp"

namespace adam {

/// One fitness function.
struct FitnessFunction {
  const char* name;         ///< as given to --fitness
  const char* unit;         ///< unit of the score, for logs
  const char* description;  ///< one line for --help and docs
  double (*score)(const SimResult& result);  ///< called only for valid results
};

/// All fitness functions; the first is the default ("distance", seed chapter 6).
const std::vector<FitnessFunction>& fitness_functions();

/// The function called `name`. Throws std::invalid_argument listing the known names.
const FitnessFunction& find_fitness(const std::string& name);

/// What adam fidelity scores a trial by, for the fitness function f.
FidelityScore fidelity_score(const FitnessFunction& f);

/// Positive motor work (J) below which "efficiency" scores 0: a robot that does no work
/// does not walk (before settling, such robots won by toppling for free).
inline constexpr double kEfficiencyMinWorkJ = 1.0;

/// The score of an evaluation: f of each trial, combined by the evaluation's statistic (or
/// f of the result itself when it has no trials). 0 for an invalid result.
double score(const FitnessFunction& f, const SimResult& r);

}  // namespace adam
