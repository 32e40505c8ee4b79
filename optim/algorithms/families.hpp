// The families of continuous_algorithm.hpp's methods, one file each in optim/algorithms/;
// only make_continuous_algorithm() (continuous_algorithm.cpp) builds them.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "adam/continuous_algorithm.hpp"
#include "adam/splitmix.hpp"

namespace adam::algorithms {

/// nlopt_algorithm.cpp: `name` is one of refine_algorithms().
std::unique_ptr<ContinuousAlgorithm> make_nlopt(const std::string& name);
/// random_algorithm.cpp: the start point, then uniform samples in the bounds.
std::unique_ptr<ContinuousAlgorithm> make_random(const std::string& name);
/// restricted_ga.cpp: the tree GA with the structure frozen.
std::unique_ptr<ContinuousAlgorithm> make_restricted_ga(const std::string& name);
/// pagmo_algorithms.cpp: `name` is one of pagmo_names().
std::unique_ptr<ContinuousAlgorithm> make_pagmo(const std::string& name);
const std::vector<std::string>& pagmo_names();

/// A point drawn uniformly in the problem's bounds, one draw per coordinate in order.
std::vector<double> uniform_point(const ContinuousProblem& problem, SplitMix64& rng);

}  // namespace adam::algorithms
