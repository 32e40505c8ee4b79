// Rank-proportional roulette for parents and for deletion (seed 4.5).
//
// Individuals are sorted best first: valid evaluations before invalid ones, then by fitness
// (larger is better), ties by index, so the order is a pure function of the population.
// Rank r(i) = 1 for the fittest ... N for the worst. With S = sum of the ranks = N(N+1)/2:
//   parent:   p_s(i) = (N + 1 - r(i)) / S      (the fittest is the likeliest parent)
//   deletion: p_r(i) = r(i) / S                (the worst is the likeliest to go)
// Draws use integer arithmetic on Rng (a uniform integer in [0, S)), so they are exact and
// portable.
#pragma once

#include <vector>

#include "adam/rng.hpp"

namespace adam {

/// Indices of the individuals, fittest first. `valid` and `fitness` have one entry each per
/// individual; throws std::invalid_argument when their sizes differ.
std::vector<int> rank_order(const std::vector<double>& fitness, const std::vector<char>& valid);

/// p_s for rank r (1 = fittest) of n. Throws std::invalid_argument unless 1 <= r <= n.
double parent_probability(int rank, int n);
/// p_r for rank r (1 = fittest) of n. Throws std::invalid_argument unless 1 <= r <= n.
double deletion_probability(int rank, int n);

/// Draws a rank (1..n) with probability p_s. Throws std::invalid_argument for n < 1.
int draw_parent_rank(int n, Rng& rng);
/// Draws a rank (1..n) with probability p_r. Throws std::invalid_argument for n < 1.
int draw_deletion_rank(int n, Rng& rng);

}  // namespace adam
