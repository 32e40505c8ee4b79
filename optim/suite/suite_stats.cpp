// The conventions of each function are scipy 1.10.1's / statsmodels' / numpy 1.24's (see
// suite_stats.hpp); the comments here say where the code mirrors a line of those.
#include "adam/suite_stats.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "adam/splitmix.hpp"

namespace adam::suite::stats {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool has_nan(const std::vector<double>& v) {
  return std::any_of(v.begin(), v.end(), [](double a) { return std::isnan(a); });
}

void check_samples(const std::vector<double>& x, const std::vector<double>& y, const char* who) {
  if (x.empty() || y.empty())
    throw std::invalid_argument(std::string(who) + ": expected two non-empty samples, got sizes " +
                                std::to_string(x.size()) + " and " + std::to_string(y.size()));
}

/// The ranks of the pooled sample x ++ y, as scipy's rankdata(method='average') gives them.
struct PooledRanks {
  double r1 = 0;         ///< sum of the ranks of x (half-integers, exact)
  double tie_term = 0;   ///< sum over groups of equal values of t^3 - t (scipy's _tie_term)
  bool any_tie = false;  ///< some value occurs twice (scipy's _tie_check)
};

PooledRanks pooled_ranks(const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t n = x.size() + y.size();
  std::vector<std::pair<double, bool>> xy;  // value, belongs to x
  xy.reserve(n);
  for (double a : x) xy.emplace_back(a, true);
  for (double b : y) xy.emplace_back(b, false);
  std::sort(xy.begin(), xy.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  PooledRanks out;
  for (std::size_t i = 0; i < n;) {
    std::size_t j = i + 1;
    while (j < n && xy[j].first == xy[i].first) ++j;
    // Positions i..j-1 (0-based) share the average of ranks i+1..j.
    const double rank = 0.5 * static_cast<double>(i + 1 + j);
    const double t = static_cast<double>(j - i);
    for (std::size_t k = i; k < j; ++k)
      if (xy[k].second) out.r1 += rank;
    out.tie_term += t * t * t - t;
    out.any_tie = out.any_tie || j - i > 1;
    i = j;
  }
  return out;
}

double u1_of(const std::vector<double>& x, const PooledRanks& r) {
  const double n1 = static_cast<double>(x.size());
  return r.r1 - n1 * (n1 + 1) / 2;  // scipy: U1 = R1 - n1*(n1+1)/2
}

/// P(U <= k) under the null for samples of sizes m and n (no ties): the counts of U are the
/// coefficients of the Gaussian binomial [m+n choose m]_q = prod_{i=1..m} (1 - q^(n+i)) /
/// (1 - q^i), built factor by factor so that every intermediate is itself a Gaussian
/// binomial [n+i choose i]_q (non-negative counts, exact in doubles below 2^53). This is the
/// distribution scipy's _MWU recursion (Di Bucchianico's Theorem 2.5) counts, in O(m^2 n)
/// with m the smaller size.
double null_cdf(std::size_t m, std::size_t n, std::size_t k) {
  if (m > n) std::swap(m, n);
  std::vector<double> c(m * n + 1, 0.0);
  c[0] = 1;
  std::size_t degree = 0;
  for (std::size_t i = 1; i <= m; ++i) {
    const std::size_t up = n + i;
    degree += n;  // [n+i choose i]_q has degree i n
    for (std::size_t d = degree; d >= up; --d) c[d] -= c[d - up];
    for (std::size_t d = i; d <= degree; ++d) c[d] += c[d - i];
  }
  const double total = std::accumulate(c.begin(), c.end(), 0.0);  // binom(m+n, m)
  double below = 0;
  for (std::size_t d = 0; d <= std::min(k, m * n); ++d) below += c[d];
  return below / total;
}

/// numpy 1.24's _lerp: a + (b - a) t, evaluated from b when t >= 0.5.
double lerp(double a, double b, double t) {
  const double diff = b - a;
  return t >= 0.5 ? b - diff * (1 - t) : a + diff * t;
}

/// np.quantile(sorted, q) with the default method='linear', for a sorted, non-empty vector.
double quantile_sorted(const std::vector<double>& s, double q) {
  const double virtual_index = static_cast<double>(s.size() - 1) * q;
  const double below = std::floor(virtual_index);
  const std::size_t i = std::min(static_cast<std::size_t>(below), s.size() - 1);
  const std::size_t next = std::min(i + 1, s.size() - 1);
  return lerp(s[i], s[next], virtual_index - below);
}

/// The median of a non-empty vector without NaN, partially reordering it.
double median_in_place(std::vector<double>& v) {
  const std::size_t h = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + h, v.end());
  if (v.size() % 2 == 1) return v[h];
  const double upper = v[h];
  const double lower = *std::max_element(v.begin(), v.begin() + h);
  return (lower + upper) / 2;  // np.mean of the two middle values
}

/// (a * b) >> 64 without a 128-bit type, from 32-bit halves.
std::uint64_t mul_high(std::uint64_t a, std::uint64_t b) {
  const std::uint64_t a_lo = a & 0xffffffffULL, a_hi = a >> 32, b_lo = b & 0xffffffffULL, b_hi = b >> 32;
  const std::uint64_t lo_lo = a_lo * b_lo, hi_lo = a_hi * b_lo, lo_hi = a_lo * b_hi, hi_hi = a_hi * b_hi;
  const std::uint64_t middle = (lo_lo >> 32) + (hi_lo & 0xffffffffULL) + lo_hi;  // cannot overflow
  return hi_hi + (hi_lo >> 32) + (middle >> 32);
}

/// An index in [0, n) from Adam's SplitMix64 (adam/splitmix.hpp): the high word of the
/// 128-bit product r * n (bias below n / 2^64).
std::size_t draw_index(SplitMix64& rng, std::size_t n) { return static_cast<std::size_t>(mul_high(rng.next(), n)); }

}  // namespace

MannWhitney mann_whitney_u(const std::vector<double>& x, const std::vector<double>& y) {
  check_samples(x, y, "mann_whitney_u");
  if (has_nan(x) || has_nan(y)) return {kNaN, kNaN, ""};
  const std::size_t n1 = x.size(), n2 = y.size();
  const PooledRanks ranks = pooled_ranks(x, y);
  MannWhitney out;
  out.u1 = u1_of(x, ranks);
  const double mn = static_cast<double>(n1) * static_cast<double>(n2);
  const double u = std::max(out.u1, mn - out.u1);  // two-sided: the larger of U1, U2
  // scipy's _mwu_choose_method: both samples > 8, or any tie, is asymptotic.
  out.method = (n1 > 8 && n2 > 8) || ranks.any_tie ? "asymptotic" : "exact";
  double p;
  if (out.method == "exact") {
    // scipy's _MWU.sf(U) = cdf(m n - U), which includes the mass at U; U is an integer here.
    p = 2 * null_cdf(n1, n2, static_cast<std::size_t>(mn - u));
  } else {
    const double n = static_cast<double>(n1 + n2);
    const double sigma = std::sqrt(mn / 12 * ((n + 1) - ranks.tie_term / (n * (n - 1))));
    const double z = (u - mn / 2 - 0.5) / sigma;  // sigma 0 (all equal): z = -inf, p = 2 before the clip
    p = 2 * (0.5 * std::erfc(z / std::sqrt(2.0)));  // 2 norm.sf(z)
  }
  out.p = std::clamp(p, 0.0, 1.0);  // scipy: np.clip(p, 0, 1)
  return out;
}

double a12(const std::vector<double>& x, const std::vector<double>& y) {
  check_samples(x, y, "a12");
  if (has_nan(x) || has_nan(y)) return kNaN;
  const double mn = static_cast<double>(x.size()) * static_cast<double>(y.size());
  return u1_of(x, pooled_ranks(x, y)) / mn;
}

std::vector<double> holm(const std::vector<double>& p) {
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (std::isnan(p[i])) continue;
    if (p[i] < 0 || p[i] > 1)
      throw std::invalid_argument("holm: expected p-values in [0, 1], got " + std::to_string(p[i]) + " at index " +
                                  std::to_string(i));
    order.push_back(i);
  }
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return p[a] < p[b]; });
  std::vector<double> out(p.size(), kNaN);
  const std::size_t m = order.size();
  double running = 0;
  for (std::size_t j = 0; j < m; ++j) {
    running = std::max(running, static_cast<double>(m - j) * p[order[j]]);  // np.maximum.accumulate
    out[order[j]] = std::min(running, 1.0);                                 // then capped at 1
  }
  return out;
}

Interval bootstrap_median_ci(const std::vector<double>& v, std::uint64_t seed, int resamples, double level) {
  if (v.empty()) throw std::invalid_argument("bootstrap_median_ci: expected a non-empty sample, got 0 values");
  if (has_nan(v)) throw std::invalid_argument("bootstrap_median_ci: expected no NaN in the sample, got one");
  if (resamples < 1)
    throw std::invalid_argument("bootstrap_median_ci: expected resamples >= 1, got " + std::to_string(resamples));
  if (!(level > 0 && level < 1))
    throw std::invalid_argument("bootstrap_median_ci: expected level in (0, 1), got " + std::to_string(level));
  if (v.size() == 1) return {v[0], v[0]};
  SplitMix64 rng(seed);
  const std::size_t n = v.size();
  std::vector<double> medians(static_cast<std::size_t>(resamples));
  std::vector<double> draw(n);
  for (double& m : medians) {
    for (double& d : draw) d = v[draw_index(rng, n)];
    m = median_in_place(draw);
  }
  std::sort(medians.begin(), medians.end());
  const double alpha = (1 - level) / 2;
  return {quantile_sorted(medians, alpha), quantile_sorted(medians, 1 - alpha)};
}

double median(std::vector<double> v) {
  if (v.empty()) throw std::invalid_argument("median: expected a non-empty sample, got 0 values");
  if (has_nan(v)) return kNaN;
  return median_in_place(v);
}

}  // namespace adam::suite::stats
