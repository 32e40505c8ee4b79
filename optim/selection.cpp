#include "adam/selection.hpp"

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <stdexcept>
#include <string>

namespace adam {
namespace {

void check_rank(int rank, int n) {
  if (n < 1 || rank < 1 || rank > n)
    throw std::invalid_argument("selection: expected 1 <= rank <= n, got rank " + std::to_string(rank) + " of " +
                                std::to_string(n));
}

std::uint64_t rank_sum(int n) {
  if (n < 1) throw std::invalid_argument("selection: expected a population of at least 1, got " + std::to_string(n));
  const auto un = static_cast<std::uint64_t>(n);
  return un * (un + 1) / 2;
}

/// Rank whose cumulative weight bracket contains u, weights w(r) given by `weight`.
template <class Weight>
int walk(int n, std::uint64_t u, Weight weight) {
  for (int r = 1; r <= n; ++r) {
    const std::uint64_t w = weight(r);
    if (u < w) return r;
    u -= w;
  }
  return n;  // unreachable: u < S
}

}  // namespace

std::vector<int> rank_order(const std::vector<double>& fitness, const std::vector<char>& valid) {
  if (fitness.size() != valid.size())
    throw std::invalid_argument("rank_order: expected as many validity flags as fitness values, got " +
                                std::to_string(valid.size()) + " and " + std::to_string(fitness.size()));
  std::vector<int> order(fitness.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    const auto ua = static_cast<std::size_t>(a), ub = static_cast<std::size_t>(b);
    if (valid[ua] != valid[ub]) return valid[ua] > valid[ub];
    return fitness[ua] > fitness[ub];
  });
  return order;
}

double parent_probability(int rank, int n) {
  check_rank(rank, n);
  return static_cast<double>(n + 1 - rank) / static_cast<double>(rank_sum(n));
}

double deletion_probability(int rank, int n) {
  check_rank(rank, n);
  return static_cast<double>(rank) / static_cast<double>(rank_sum(n));
}

int draw_parent_rank(int n, Rng& rng) {
  const std::uint64_t u = rng.below_u64(rank_sum(n));
  return walk(n, u, [n](int r) { return static_cast<std::uint64_t>(n + 1 - r); });
}

int draw_deletion_rank(int n, Rng& rng) {
  const std::uint64_t u = rng.below_u64(rank_sum(n));
  return walk(n, u, [](int r) { return static_cast<std::uint64_t>(r); });
}

}  // namespace adam
