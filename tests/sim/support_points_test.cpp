// The reduction of a body's ground contacts to the points that span its support
// (src/sim/detail/support_points.hpp).
#include "../../src/sim/detail/support_points.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace adam::detail {
namespace {

const Eigen::Vector3d kUp = Eigen::Vector3d::UnitZ();

TEST(SupportPoints, KeepsEverySetOfFourOrFewer) {
  const std::vector<Eigen::Vector3d> p = {{0, 0, 0}, {0, 0, 0}, {1, 0, 0}};
  EXPECT_EQ(support_points(p, {0, 0, 0}, kUp, 1e-6), (std::vector<int>{0, 1, 2}));
}

TEST(SupportPoints, TwoCubesLyingFlatKeepTheCornersOfTheirRectangle) {
  // Two unit cubes side by side along x, each giving its 4 bottom corners: 8 points, two
  // pairs of them coincident, spanning the rectangle [-1, 1] x [-0.5, 0.5].
  std::vector<Eigen::Vector3d> p;
  for (double cx : {-0.5, 0.5})
    for (double dx : {-0.5, 0.5})
      for (double dy : {-0.5, 0.5}) p.emplace_back(cx + dx, dy, 0);
  std::vector<double> depth(p.size(), 1e-4);
  depth[5] = 2e-4;  // (0.5 + -0.5, 0.5): a shared corner, the deepest
  const std::vector<int> keep = support_points(p, depth, kUp, 1e-6);
  ASSERT_EQ(keep.size(), 4u);
  EXPECT_NE(std::find(keep.begin(), keep.end(), 5), keep.end());  // the deepest point
  // The other three are corners of the rectangle (|x| = 1), none on the same corner.
  int corners = 0;
  for (int i : keep)
    if (std::abs(std::abs(p[static_cast<std::size_t>(i)].x()) - 1) < 1e-12) ++corners;
  EXPECT_EQ(corners, 3);
}

TEST(SupportPoints, FourCornersOfALongBodySpanItsWholeArea) {
  // A 1 x 3 body of cubes along x: 12 corners; the 4 kept must be the rectangle's corners.
  std::vector<Eigen::Vector3d> p;
  for (int c = 0; c < 3; ++c)
    for (double dx : {0.0, 1.0})
      for (double dy : {0.0, 1.0}) p.emplace_back(c + dx, dy, 0);
  const std::vector<int> keep = support_points(p, std::vector<double>(p.size(), 1e-4), kUp, 1e-6);
  ASSERT_EQ(keep.size(), 4u);
  for (int i : keep) {
    const Eigen::Vector3d& q = p[static_cast<std::size_t>(i)];
    EXPECT_TRUE(q.x() == 0 || q.x() == 3) << q.transpose();
  }
}

TEST(SupportPoints, AnEdgeKeepsTwoPointsAndCoincidentPointsOne) {
  std::vector<Eigen::Vector3d> line, same;
  for (int i = 0; i < 6; ++i) line.emplace_back(0.5 * i, 0, 0), same.emplace_back(1, 2, 0);
  const std::vector<double> depth(6, 1e-4);
  EXPECT_EQ(support_points(line, depth, kUp, 1e-6), (std::vector<int>{0, 5}));
  EXPECT_EQ(support_points(same, depth, kUp, 1e-6), (std::vector<int>{0}));
}

}  // namespace
}  // namespace adam::detail
