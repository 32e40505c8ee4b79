// Statistics of the refinement suite's comparisons: is one method's sample of best scores
// different from another's (Mann-Whitney U), by how much (Vargha-Delaney A12), corrected
// for the many pairs compared (Holm), and how sure is a median (percentile bootstrap).
//
// A reviewer recomputes these numbers with scipy 1.10 / numpy 1.24 (Debian bookworm), so
// each function follows one reference implementation's conventions exactly and names it;
// suite_stats_test.cpp pins values computed by those references. All functions are
// deterministic and keep no state (the bootstrap's generator is seeded per call).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace adam::suite::stats {

/// The result of a two-sided Mann-Whitney U test.
struct MannWhitney {
  double u1 = 0;       ///< U statistic of the first sample x: #(x > y) + 0.5 #(x = y), in [0, n1 n2]
  double p = 1;        ///< two-sided p-value in [0, 1]
  std::string method;  ///< "exact" or "asymptotic" (scipy's choice, see mann_whitney_u()); "" for NaN input
};

/// Two-sided Mann-Whitney U test of x against y, as scipy 1.10.1's
/// `scipy.stats.mannwhitneyu(x, y, alternative='two-sided')` computes it (method='auto',
/// use_continuity=True), so that a reviewer's scipy gives the same u1 and p:
/// - method "exact" when min(n1, n2) <= 8 and the pooled sample has no ties, else
///   "asymptotic";
/// - with U = max(U1, U2) (U2 = n1 n2 - U1), exact p = 2 P(U' >= U) under the null counts
///   (no tie correction: there are no ties), asymptotic p = 2 sf(z) with
///   z = (U - n1 n2 / 2 - 0.5) / sigma and sigma the tie-corrected standard deviation;
/// - p is clipped to [0, 1] (the exact p exceeds 1 when U = n1 n2 / 2).
/// All values equal (sigma = 0) gives z = -inf and p = 1, as scipy does. A NaN in x or y
/// gives u1 = p = NaN and method "" (scipy's nan_policy='propagate'). The p-value is
/// symmetric: mann_whitney_u(x, y).p == mann_whitney_u(y, x).p exactly. Infinities are
/// ordinary values. Throws std::invalid_argument when x or y is empty.
MannWhitney mann_whitney_u(const std::vector<double>& x, const std::vector<double>& y);

/// Vargha-Delaney A12 effect size of x over y: P(X > Y) + 0.5 P(X = Y) over all pairs, i.e.
/// mann_whitney_u(x, y).u1 / (n1 n2), in [0, 1]; 0.5 is no effect, and a12(x, y) equals
/// 1 - a12(y, x) up to rounding. NaN input gives NaN. Throws std::invalid_argument when x
/// or y is empty.
double a12(const std::vector<double>& x, const std::vector<double>& y);

/// Holm's step-down adjusted p-values, in the order of `p`, as statsmodels'
/// `multipletests(p, method='holm')[1]` gives them: with the m p-values sorted ascending,
/// the j-th (0-based) is scaled by m - j, a cumulative maximum keeps them monotone, and the
/// result is capped at 1. Tied p-values get the same adjusted value whatever their order.
/// NaN entries (a comparison not made) stay NaN and do not count in m; statsmodels has no
/// such rule (NaN there spoils the sort), so compare only NaN-free vectors with it. Empty
/// input gives an empty result. Throws std::invalid_argument for a value outside [0, 1].
std::vector<double> holm(const std::vector<double>& p);

/// A closed interval [lo, hi].
struct Interval {
  double lo = 0, hi = 0;
};

/// Percentile bootstrap confidence interval of the median of `v` at confidence `level`:
/// `resamples` samples of v.size() values drawn from v with replacement, the median() of
/// each, and the (1 - level)/2 and (1 + level)/2 quantiles of those medians with numpy's
/// default (linear) interpolation. Deterministic for a seed: the draws come from splitmix64
/// started at `seed` (state += 0x9e3779b97f4a7c15, then the usual two xor-shift-multiply
/// rounds), one 64-bit output r per drawn value, index (r * n) >> 64 (128-bit product),
/// resample by resample; a reviewer can replay it in a few lines of Python. One value gives
/// {v[0], v[0]}. Throws std::invalid_argument when v is empty or holds NaN, resamples < 1,
/// or level is not in (0, 1).
Interval bootstrap_median_ci(const std::vector<double>& v, std::uint64_t seed, int resamples = 2000,
                             double level = 0.95);

/// Median as numpy's `np.median` computes it: the middle value, or the mean of the two
/// middle values of an even count; NaN when v holds a NaN. Throws std::invalid_argument when
/// v is empty (numpy warns and returns NaN; here that is API misuse).
double median(std::vector<double> v);

}  // namespace adam::suite::stats
