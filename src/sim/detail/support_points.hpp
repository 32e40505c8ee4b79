// Fewer ground contacts: the few points of a body's contact set that span its support
// (docs/simulation.md, "Ground contacts"). ODE gives up to 4 contacts per cube that meets the
// ground, so a rigid body of k cubes lying flat carries 4k contacts, most of them inside the
// support polygon or at corners two cubes share; each adds 3 rows to the Dantzig LCP, whose
// cost is cubic in the rows. Persistent contact manifolds (Bullet's sortCachedPoints) keep
// at most 4 points per pair: the deepest, then those that span the largest area. The same
// rule here, in the plane of the contact normal.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace adam::detail {

/// At most 4 points per body meet the ground after the reduction.
inline constexpr int kSupportPoints = 4;

/// Indices (into `points`, ascending) of at most kSupportPoints points that span the contact
/// set: the deepest (of points as deep within `tolerance_m`, the farthest from the set's
/// centroid; the first of equals), the point farthest from it in the plane normal to
/// `normal`, the point that makes the largest triangle with the two, and the point farthest
/// outside that triangle. Points that add no length or area (coincident or collinear within
/// `tolerance_m`, times the span) are left out. `points` and `depth_m` have the same size;
/// with kSupportPoints or fewer points all are kept.
std::vector<int> support_points(const std::vector<Eigen::Vector3d>& points, const std::vector<double>& depth_m,
                                const Eigen::Vector3d& normal, double tolerance_m);

}  // namespace adam::detail
