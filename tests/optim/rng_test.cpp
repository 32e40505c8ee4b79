#include "adam/rng.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace adam {
namespace {

TEST(Rng, MatchesTheReferenceXoshiro256StarStar) {
  Rng r;
  r.set_state({1, 2, 3, 4});  // the reference implementation's outputs for this state
  EXPECT_EQ(r.next(), 11520u);
  EXPECT_EQ(r.next(), 0u);
  EXPECT_EQ(r.next(), 1509978240u);
  EXPECT_EQ(r.next(), 1215971899390074240u);
}

TEST(Rng, StateRoundTripContinuesTheSameStream) {
  Rng a(42);
  for (int i = 0; i < 10; ++i) a.next();
  Rng b;
  b.set_state(a.state());
  for (int i = 0; i < 100; ++i) ASSERT_EQ(a.next(), b.next());
  EXPECT_THROW(b.set_state({0, 0, 0, 0}), std::invalid_argument);
}

TEST(Rng, MappingsStayInRangeAndAreUniform) {
  Rng r(7);
  constexpr int kBins = 7, kDraws = 70000;
  std::vector<int> count(kBins, 0);
  for (int i = 0; i < kDraws; ++i) {
    const int k = r.below(kBins);
    ASSERT_GE(k, 0);
    ASSERT_LT(k, kBins);
    ++count[static_cast<std::size_t>(k)];
    const double u = r.uniform(-2.0, 3.0);
    ASSERT_GE(u, -2.0);
    ASSERT_LT(u, 3.0);
  }
  double chi2 = 0;
  const double e = kDraws / static_cast<double>(kBins);
  for (int c : count) chi2 += (c - e) * (c - e) / e;
  EXPECT_LT(chi2, 22.46);  // chi-square, 6 degrees of freedom, p = 0.001
  EXPECT_THROW(r.below(0), std::invalid_argument);
}

}  // namespace
}  // namespace adam
