// The suite's statistics against the references a reviewer recomputes them with: scipy
// 1.10.1 and numpy 1.24.2 (Debian bookworm's python3-scipy, python3-numpy). Each expected
// number was computed by the Python line in the comment above it (after
// `from scipy.stats import mannwhitneyu` / `import numpy as np`) and pasted with 17 digits;
// the tolerance is 1e-9, far inside the 1e-6 the reviewer asks for.
#include "adam/suite_stats.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace adam::suite::stats {
namespace {

constexpr double kTol = 1e-9;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
using Sample = std::vector<double>;

struct Case {
  const char* name;
  Sample x, y;
  double u1, p, a12;  // scipy's statistic, pvalue, and statistic / (n1 n2)
  const char* method;
};

// Each row: mannwhitneyu(x, y, alternative='two-sided') with these x, y.
const std::vector<Case>& cases() {
  static const std::vector<Case> c = {
      // mannwhitneyu([1.2, 3.4, 0.5, 2.2, 5.1], [2.9, 4.4, 6.0, 3.1, 7.5, 4.9], alternative='two-sided')
      {"n5_6_no_ties", {1.2, 3.4, 0.5, 2.2, 5.1}, {2.9, 4.4, 6.0, 3.1, 7.5, 4.9}, 6.0, 0.12554112554112554, 0.2,
       "exact"},
      // mannwhitneyu([0.81, 1.93, 0.42, 2.75, 1.18, 3.06, 0.07, 2.21],
      //              [1.65, 3.52, 2.98, 4.10, 2.47, 3.87, 1.36, 4.63], alternative='two-sided')
      {"n8_8_no_ties",
       {0.81, 1.93, 0.42, 2.75, 1.18, 3.06, 0.07, 2.21},
       {1.65, 3.52, 2.98, 4.10, 2.47, 3.87, 1.36, 4.63},
       11.0,
       0.028127428127428127,
       0.171875,
       "exact"},
      // mannwhitneyu([3, 5, 5, 6, 7, 7, 7, 8, 9, 10, 10, 11, 12, 12, 14],
      //              [1, 2, 2, 4, 5, 5, 6, 6, 7, 8, 8, 9, 9, 10, 11], alternative='two-sided')
      {"n15_15_ties",
       {3, 5, 5, 6, 7, 7, 7, 8, 9, 10, 10, 11, 12, 12, 14},
       {1, 2, 2, 4, 5, 5, 6, 6, 7, 8, 8, 9, 9, 10, 11},
       154.0,
       0.08763140632333345,
       0.6844444444444444,
       "asymptotic"},
      // mannwhitneyu([0.53, 1.12, 2.87, 3.31, 0.95, 4.02, 2.14, 1.78, 3.96, 2.56, 4.71, 0.28, 3.63, 1.49, 2.33],
      //              [1.04, 0.17, 2.01, 0.66, 1.57, 0.39, 2.69, 1.31, 0.84, 3.15, 1.86, 0.12, 2.45, 0.71, 1.93],
      //              alternative='two-sided')
      {"n15_15_no_ties",
       {0.53, 1.12, 2.87, 3.31, 0.95, 4.02, 2.14, 1.78, 3.96, 2.56, 4.71, 0.28, 3.63, 1.49, 2.33},
       {1.04, 0.17, 2.01, 0.66, 1.57, 0.39, 2.69, 1.31, 0.84, 3.15, 1.86, 0.12, 2.45, 0.71, 1.93},
       161.0,
       0.04648668639528603,
       0.7155555555555555,
       "asymptotic"},
      // A sample of 3 would be exact, but the tie (4.0 three times) makes it asymptotic:
      // mannwhitneyu([2.0, 4.0, 4.0], [1.0, 3.0, 4.0, 5.0, 6.0, 7.0], alternative='two-sided')
      {"n3_ties", {2.0, 4.0, 4.0}, {1.0, 3.0, 4.0, 5.0, 6.0, 7.0}, 6.0, 0.5114817794495524, 0.3333333333333333,
       "asymptotic"},
      // x entirely above y: p = 2 / binom(9, 4).
      // mannwhitneyu([10.0, 11.0, 12.0, 13.0], [1.0, 2.0, 3.0, 4.0, 5.0], alternative='two-sided')
      {"x_above_y", {10.0, 11.0, 12.0, 13.0}, {1.0, 2.0, 3.0, 4.0, 5.0}, 20.0, 0.015873015873015872, 1.0, "exact"},
      // Identical samples are all ties: U = n1 n2 / 2, z < 0, 2 sf(z) > 1, clipped.
      // mannwhitneyu([1.0, 2.0, 3.0, 4.0], [1.0, 2.0, 3.0, 4.0], alternative='two-sided')
      {"identical", {1.0, 2.0, 3.0, 4.0}, {1.0, 2.0, 3.0, 4.0}, 8.0, 1.0, 0.5, "asymptotic"},
      // All values equal: sigma = 0, z = -inf, p = 2 clipped to 1 (not NaN).
      // mannwhitneyu([3.0, 3.0, 3.0], [3.0, 3.0], alternative='two-sided')
      {"all_equal", {3.0, 3.0, 3.0}, {3.0, 3.0}, 3.0, 1.0, 0.5, "asymptotic"},
      // Exact with U = n1 n2 / 2: 2 P(U' >= 2) = 2 * 4/6 > 1, clipped.
      // mannwhitneyu([1.0, 4.0], [2.0, 3.0], alternative='two-sided')
      {"exact_clipped", {1.0, 4.0}, {2.0, 3.0}, 2.0, 1.0, 0.5, "exact"},
  };
  return c;
}

TEST(SuiteStats, MannWhitneyMatchesScipy) {
  for (const Case& c : cases()) {
    const MannWhitney r = mann_whitney_u(c.x, c.y);
    EXPECT_NEAR(r.u1, c.u1, kTol) << c.name;
    EXPECT_NEAR(r.p, c.p, kTol) << c.name;
    EXPECT_EQ(r.method, c.method) << c.name;
  }
}

TEST(SuiteStats, A12IsU1OverPairs) {
  for (const Case& c : cases()) EXPECT_NEAR(a12(c.x, c.y), c.a12, kTol) << c.name;
}

TEST(SuiteStats, SwappingTheSamples) {
  for (const Case& c : cases()) {
    const MannWhitney xy = mann_whitney_u(c.x, c.y), yx = mann_whitney_u(c.y, c.x);
    EXPECT_EQ(xy.p, yx.p) << c.name;  // the same U = max(U1, U2), the same counts or sigma
    EXPECT_EQ(xy.method, yx.method) << c.name;
    const double n1n2 = static_cast<double>(c.x.size() * c.y.size());
    EXPECT_EQ(yx.u1, n1n2 - xy.u1) << c.name;
    EXPECT_DOUBLE_EQ(a12(c.x, c.y), 1 - a12(c.y, c.x)) << c.name;  // equal up to rounding of the division
  }
}

TEST(SuiteStats, MannWhitneyEdgeInputs) {
  EXPECT_THROW(mann_whitney_u({}, {1.0}), std::invalid_argument);
  EXPECT_THROW(mann_whitney_u({1.0}, {}), std::invalid_argument);
  EXPECT_THROW(a12({}, {1.0}), std::invalid_argument);
  // mannwhitneyu([1.0, 2.0, np.nan], [3.0, 4.0], alternative='two-sided') -> (nan, nan)
  const MannWhitney nan = mann_whitney_u({1.0, 2.0, kNaN}, {3.0, 4.0});
  EXPECT_TRUE(std::isnan(nan.u1));
  EXPECT_TRUE(std::isnan(nan.p));
  EXPECT_EQ(nan.method, "");
  EXPECT_TRUE(std::isnan(a12({kNaN}, {1.0})));
  // One value each, different: exact, U = 1 of 1, p = 2 * 1/2.
  // mannwhitneyu([2.0], [1.0], alternative='two-sided') -> (1.0, 1.0)
  const MannWhitney one = mann_whitney_u({2.0}, {1.0});
  EXPECT_EQ(one.u1, 1.0);
  EXPECT_NEAR(one.p, 1.0, kTol);
  EXPECT_EQ(one.method, "exact");
}

TEST(SuiteStats, MannWhitneyExactWithOneLargeSample) {
  // Exact because one sample has <= 8 values, however large the other.
  // mannwhitneyu([0.5, 1.5, 2.5], [float(i) for i in range(3, 43)], alternative='two-sided')
  // -> (0.0, 0.00016206142127866461) = 2 / binom(43, 3)
  Sample y;
  for (int i = 3; i < 43; ++i) y.push_back(i);
  const MannWhitney r = mann_whitney_u({0.5, 1.5, 2.5}, y);
  EXPECT_EQ(r.method, "exact");
  EXPECT_EQ(r.u1, 0.0);
  EXPECT_NEAR(r.p, 0.00016206142127866461, kTol);
}

// Expected values by hand from statsmodels' definition (multipletests(method='holm'):
// sort ascending, scale the j-th (0-based) by m - j, cumulative maximum, cap at 1), as
// statsmodels is not a dependency of the project. Checked once against Debian's
// python3-statsmodels 0.13.5:
//   multipletests([0.35, 0.01, 0.5, 0.01, 0.02, 0.4], method='holm')[1] -> [1, 0.06, 1, 0.06, 0.08, 1]
//   multipletests([0.01, 0.04, 0.03, 0.005, 0.2], method='holm')[1] -> [0.04, 0.09, 0.09, 0.025, 0.2]
// (the second is the NaN case below without its NaN; statsmodels has no NaN rule).
TEST(SuiteStats, HolmByHand) {
  // Without NaN: sorted 0.01 0.01 0.02 0.35 0.4 0.5 scaled by 6..1 is
  // 0.06 0.05 0.08 1.05 0.8 0.5, cumulative max 0.06 0.06 0.08 1.05 1.05 1.05, capped.
  const std::vector<double> a = holm({0.35, 0.01, 0.5, 0.01, 0.02, 0.4});
  const std::vector<double> a_expected = {1.0, 0.06, 1.0, 0.06, 0.08, 1.0};
  ASSERT_EQ(a.size(), a_expected.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], a_expected[i], kTol) << i;

  // A NaN stays NaN and leaves m = 5: sorted 0.005 0.01 0.03 0.04 0.2 scaled by 5..1 is
  // 0.025 0.04 0.09 0.08 0.2, cumulative max 0.025 0.04 0.09 0.09 0.2.
  const std::vector<double> b = holm({0.01, kNaN, 0.04, 0.03, 0.005, 0.2});
  const std::vector<double> b_expected = {0.04, kNaN, 0.09, 0.09, 0.025, 0.2};
  ASSERT_EQ(b.size(), b_expected.size());
  EXPECT_TRUE(std::isnan(b[1]));
  for (std::size_t i = 0; i < b.size(); ++i) {
    if (i == 1) continue;
    EXPECT_NEAR(b[i], b_expected[i], kTol) << i;
  }

  EXPECT_TRUE(holm({}).empty());
  EXPECT_THROW(holm({0.5, 1.5}), std::invalid_argument);
  EXPECT_THROW(holm({-0.1}), std::invalid_argument);
}

TEST(SuiteStats, MedianAsNumpy) {
  EXPECT_NEAR(median({3.1, 0.4, 2.7, 1.9, 5.2, 4.4, 2.2}), 2.7, kTol);  // np.median(...) -> 2.7
  // np.median([3.1, 0.4, 2.7, 1.9, 5.2, 4.4, 2.2, 6.0]) -> 2.9000000000000004
  EXPECT_NEAR(median({3.1, 0.4, 2.7, 1.9, 5.2, 4.4, 2.2, 6.0}), 2.9000000000000004, kTol);
  EXPECT_EQ(median({7.0}), 7.0);
  EXPECT_TRUE(std::isnan(median({1.0, kNaN, 2.0})));  // np.median([1.0, np.nan, 2.0]) -> nan
  EXPECT_THROW(median({}), std::invalid_argument);
}

TEST(SuiteStats, BootstrapIsDeterministicAndContainsTheMedian) {
  const Sample v = {3.1, 0.4, 2.7, 1.9, 5.2, 4.4, 2.2, 6.0, 1.1, 3.8};
  const Interval a = bootstrap_median_ci(v, 42), b = bootstrap_median_ci(v, 42);
  EXPECT_EQ(a.lo, b.lo);
  EXPECT_EQ(a.hi, b.hi);
  EXPECT_LE(a.lo, median(v));
  EXPECT_GE(a.hi, median(v));
  EXPECT_LT(a.lo, a.hi);
  const Interval c = bootstrap_median_ci(v, 43);  // another seed, the same data: still an interval round the median
  EXPECT_LE(c.lo, median(v));
  EXPECT_GE(c.hi, median(v));
  const Interval one = bootstrap_median_ci({2.5}, 1);
  EXPECT_EQ(one.lo, 2.5);
  EXPECT_EQ(one.hi, 2.5);
  EXPECT_THROW(bootstrap_median_ci({}, 1), std::invalid_argument);
  EXPECT_THROW(bootstrap_median_ci({1.0, kNaN}, 1), std::invalid_argument);
  EXPECT_THROW(bootstrap_median_ci(v, 1, 0), std::invalid_argument);
  EXPECT_THROW(bootstrap_median_ci(v, 1, 100, 1.0), std::invalid_argument);
}

// The documented generator and index rule, replayed in Python with numpy's median and
// quantile:
//   M = 2**64 - 1
//   def boot(v, seed, R=2000, level=0.95):
//       s = seed; meds = []
//       for _ in range(R):
//           d = []
//           for _ in range(len(v)):
//               s = (s + 0x9e3779b97f4a7c15) & M; z = s
//               z = ((z ^ (z >> 30)) * 0xbf58476d1ce4e5b9) & M
//               z = ((z ^ (z >> 27)) * 0x94d049bb133111eb) & M
//               d.append(v[((z ^ (z >> 31)) * len(v)) >> 64])
//           meds.append(np.median(d))
//       a = (1 - level) / 2
//       return np.quantile(meds, [a, 1 - a])
TEST(SuiteStats, BootstrapReplaysInPython) {
  // boot([3.1, 0.4, 2.7, 1.9, 5.2, 4.4, 2.2], 42) -> [1.9, 4.4]
  const Interval a = bootstrap_median_ci({3.1, 0.4, 2.7, 1.9, 5.2, 4.4, 2.2}, 42);
  EXPECT_NEAR(a.lo, 1.9, kTol);
  EXPECT_NEAR(a.hi, 4.4, kTol);
  // boot([3.1, 0.4, 2.7, 1.9, 5.2, 4.4, 2.2, 6.0], 7, 500, 0.9) -> [2.05, 4.800000000000001]
  const Interval b = bootstrap_median_ci({3.1, 0.4, 2.7, 1.9, 5.2, 4.4, 2.2, 6.0}, 7, 500, 0.9);
  EXPECT_NEAR(b.lo, 2.05, kTol);
  EXPECT_NEAR(b.hi, 4.800000000000001, kTol);
}

}  // namespace
}  // namespace adam::suite::stats
