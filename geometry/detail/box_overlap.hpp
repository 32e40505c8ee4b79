// Penetration depth of two oriented boxes by the separating axis theorem.
//
// For two convex polyhedra the minimum translation that separates them lies along one of
// the face normals of either, or along a cross product of one edge of each (the face
// normals of their Minkowski difference). For two boxes that is 3 + 3 + 9 = 15 axes, and
// the smallest projection overlap over them is the exact penetration depth. Axes from
// nearly parallel edges (|a x b| < kParallelEps) are skipped: the face axes already bound
// those directions, and dividing by a tiny length would only amplify round-off. Skipping
// can only overestimate the depth, by at most kParallelEps times the box size, which is
// far below the 1e-6·s validity tolerance.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>

namespace adam::detail {

/// Cross products of edge directions shorter than this are treated as parallel edges.
inline constexpr double kParallelEps = 1e-7;

/// Penetration depth (m) of box A (half extents `half_a`, rotation `rot_a`, centre `pos_a`)
/// and box B: the smallest overlap of their projections over the 15 separating axes.
/// Positive when they overlap, 0 when they touch, negative when they are separated (then
/// its magnitude is a lower bound of their distance).
inline double box_penetration_depth(const Eigen::Vector3d& half_a, const Eigen::Matrix3d& rot_a,
                                    const Eigen::Vector3d& pos_a, const Eigen::Vector3d& half_b,
                                    const Eigen::Matrix3d& rot_b, const Eigen::Vector3d& pos_b) {
  const Eigen::Matrix3d r = rot_a.transpose() * rot_b;    // B's axes in A's frame (columns)
  const Eigen::Matrix3d abs_r = r.cwiseAbs();
  const Eigen::Vector3d t = rot_a.transpose() * (pos_b - pos_a);  // B's centre in A's frame
  double depth = std::numeric_limits<double>::infinity();

  for (int i = 0; i < 3; ++i)  // face normals of A
    depth = std::min(depth, half_a[i] + abs_r.row(i).dot(half_b) - std::abs(t[i]));
  for (int j = 0; j < 3; ++j)  // face normals of B
    depth = std::min(depth, half_b[j] + abs_r.col(j).dot(half_a) - std::abs(r.col(j).dot(t)));
  for (int i = 0; i < 3; ++i) {  // edge of A x edge of B
    const int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
    for (int j = 0; j < 3; ++j) {
      const int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      const double len = std::hypot(r(i1, j), r(i2, j));  // |a_i x b_j|
      if (len < kParallelEps) continue;
      const double ra = half_a[i1] * abs_r(i2, j) + half_a[i2] * abs_r(i1, j);
      const double rb = half_b[j1] * abs_r(i, j2) + half_b[j2] * abs_r(i, j1);
      const double dist = std::abs(t[i2] * r(i1, j) - t[i1] * r(i2, j));
      depth = std::min(depth, (ra + rb - dist) / len);
    }
  }
  return depth;
}

}  // namespace adam::detail
