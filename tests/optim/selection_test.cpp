#include "adam/selection.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace adam {
namespace {

TEST(Selection, ProbabilitiesFollowTheSeedsFormulas) {
  const int n = 10;
  const double s = n * (n + 1) / 2.0;
  double ps = 0, pr = 0;
  for (int r = 1; r <= n; ++r) {
    EXPECT_DOUBLE_EQ(parent_probability(r, n), (n + 1 - r) / s);
    EXPECT_DOUBLE_EQ(deletion_probability(r, n), r / s);
    ps += parent_probability(r, n);
    pr += deletion_probability(r, n);
  }
  EXPECT_NEAR(ps, 1.0, 1e-12);
  EXPECT_NEAR(pr, 1.0, 1e-12);
  EXPECT_THROW(parent_probability(0, n), std::invalid_argument);
  EXPECT_THROW(deletion_probability(n + 1, n), std::invalid_argument);
}

/// Chi-square of observed rank counts against the formula.
double chi_square(const std::vector<int>& count, int n, int draws, bool parent) {
  double chi2 = 0;
  for (int r = 1; r <= n; ++r) {
    const double e = draws * (parent ? parent_probability(r, n) : deletion_probability(r, n));
    const double d = count[static_cast<std::size_t>(r)] - e;
    chi2 += d * d / e;
  }
  return chi2;
}

TEST(Selection, RouletteDrawsMatchTheFormulasStatistically) {
  const int n = 10, draws = 200000;
  Rng rng(2004);
  std::vector<int> parent(n + 1, 0), deletion(n + 1, 0);
  for (int i = 0; i < draws; ++i) {
    ++parent[static_cast<std::size_t>(draw_parent_rank(n, rng))];
    ++deletion[static_cast<std::size_t>(draw_deletion_rank(n, rng))];
  }
  EXPECT_EQ(parent[0], 0);
  EXPECT_EQ(deletion[0], 0);
  // 9 degrees of freedom: p = 0.001 at 27.88.
  EXPECT_LT(chi_square(parent, n, draws, true), 27.88);
  EXPECT_LT(chi_square(deletion, n, draws, false), 27.88);
  // The fittest is the likeliest parent (10/55) and the least likely victim (1/55).
  EXPECT_NEAR(parent[1] / double(draws), 10.0 / 55, 0.005);
  EXPECT_NEAR(deletion[1] / double(draws), 1.0 / 55, 0.002);
  EXPECT_NEAR(deletion[10] / double(draws), 10.0 / 55, 0.005);
}

TEST(Selection, RankOrderPutsValidFitFirstAndBreaksTiesByIndex) {
  const std::vector<double> f = {1.0, 5.0, 3.0, 5.0, 9.0};
  const std::vector<char> v = {1, 1, 1, 1, 0};
  EXPECT_EQ(rank_order(f, v), (std::vector<int>{1, 3, 2, 0, 4}));
  EXPECT_THROW(rank_order(f, {1, 1}), std::invalid_argument);
}

}  // namespace
}  // namespace adam
