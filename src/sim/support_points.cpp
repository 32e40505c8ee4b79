#include "detail/support_points.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstddef>

namespace adam::detail {

std::vector<int> support_points(const std::vector<Eigen::Vector3d>& points, const std::vector<double>& depth_m,
                                const Eigen::Vector3d& normal, double tolerance_m) {
  const int n = static_cast<int>(points.size());
  std::vector<int> keep;
  if (n <= kSupportPoints) {
    for (int i = 0; i < n; ++i) keep.push_back(i);
    return keep;
  }
  // Coordinates in the plane normal to `normal`.
  const Eigen::Vector3d nz = normal.normalized();
  const Eigen::Vector3d ux = nz.unitOrthogonal(), uy = nz.cross(ux);
  std::vector<Eigen::Vector2d> q(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) q[static_cast<std::size_t>(i)] = {points[static_cast<std::size_t>(i)].dot(ux), points[static_cast<std::size_t>(i)].dot(uy)};
  const auto at = [&q](int i) -> const Eigen::Vector2d& { return q[static_cast<std::size_t>(i)]; };
  const auto cross = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); };

  // The deepest point; among points as deep within the tolerance, the farthest from the
  // set's centroid (the first of equals), so that a body lying flat starts from a corner of
  // its support rather than from a point inside it.
  double deepest = depth_m[0];
  for (int i = 1; i < n; ++i) deepest = std::max(deepest, depth_m[static_cast<std::size_t>(i)]);
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  for (const Eigen::Vector2d& x : q) centroid += x;
  centroid /= n;
  int i0 = -1;
  double far = -1;
  for (int i = 0; i < n; ++i)
    if (depth_m[static_cast<std::size_t>(i)] >= deepest - tolerance_m)
      if (const double d2 = (at(i) - centroid).squaredNorm(); d2 > far) far = d2, i0 = i;
  keep.push_back(i0);
  // The farthest from it.
  int i1 = -1;
  double best = tolerance_m * tolerance_m;
  for (int i = 0; i < n; ++i)
    if (const double d2 = (at(i) - at(i0)).squaredNorm(); d2 > best) best = d2, i1 = i;
  if (i1 < 0) return keep;
  keep.push_back(i1);
  // The largest triangle with the two (area as twice the area; its height must exceed the tolerance).
  const Eigen::Vector2d e = at(i1) - at(i0);
  const double len = e.norm();
  int i2 = -1;
  best = tolerance_m * len;
  for (int i = 0; i < n; ++i)
    if (const double a = std::fabs(cross(e, at(i) - at(i0))); a > best) best = a, i2 = i;
  if (i2 >= 0) {
    keep.push_back(i2);
    // The point farthest outside the triangle (counter-clockwise edges: outside is a negative cross).
    const double orient = cross(e, at(i2) - at(i0)) > 0 ? 1.0 : -1.0;
    const int tri[3] = {i0, i1, i2};
    int i3 = -1;
    best = 0;
    for (int i = 0; i < n; ++i) {
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector2d& a = at(tri[k]);
        const Eigen::Vector2d& b = at(tri[(k + 1) % 3]);
        const double edge = (b - a).norm();
        const double out = -orient * cross(b - a, at(i) - a);  // twice the area outside edge ab
        if (out > tolerance_m * edge && out > best) best = out, i3 = i;
      }
    }
    if (i3 >= 0) keep.push_back(i3);
  }
  std::sort(keep.begin(), keep.end());
  return keep;
}

}  // namespace adam::detail
