#include "adam/placement.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace adam {
namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

/// Exact quarter-turn cosines and sines, so orientations introduce no round-off.
constexpr int kQuarterCos[4] = {1, 0, -1, 0};
constexpr int kQuarterSin[4] = {0, 1, 0, -1};

/// Rotation of -q about +y: positive q lifts +x towards +z. Exact at multiples of 90°
/// (std::cos(pi/2) is 6e-17), so that robots folded by quarter turns stay on the exact lattice.
Eigen::Matrix3d hinge_rotation(double q) {
  double c = std::cos(q), s = std::sin(q);
  const double turns = q / (kDegToRad * 90.0);
  if (std::fabs(turns - std::round(turns)) < 1e-12) {
    const int k = ((static_cast<int>(std::llround(turns)) % 4) + 4) % 4;
    c = kQuarterCos[k];
    s = kQuarterSin[k];
  }
  Eigen::Matrix3d r;
  r << c, 0, -s,
       0, 1, 0,
       s, 0, c;
  return r;
}

Eigen::Matrix3d axis_rotation(int axis, double deg) {
  // Exact for multiples of 90° so that ORIENTATION(0, 90, 0) stays an exact permutation.
  double c, s;
  const double turns = deg / 90.0;
  if (std::fabs(turns - std::round(turns)) < 1e-12) {
    const int k = ((static_cast<int>(std::llround(turns)) % 4) + 4) % 4;
    c = kQuarterCos[k];
    s = kQuarterSin[k];
  } else {
    c = std::cos(deg * kDegToRad);
    s = std::sin(deg * kDegToRad);
  }
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  const int a = (axis + 1) % 3, b = (axis + 2) % 3;
  r(a, a) = c;
  r(a, b) = -s;
  r(b, a) = s;
  r(b, b) = c;
  return r;
}

}  // namespace

FaceAxes face_axes(Face f) {
  using V = Eigen::Vector3d;
  switch (f) {
    case 0: return {V(-1, 0, 0), V(0, 0, 1)};
    case 1: return {V(0, 0, 1), V(1, 0, 0)};
    case 2: return {V(0, -1, 0), V(0, 0, 1)};
    case 3: return {V(0, 0, -1), V(1, 0, 0)};
    case 4: return {V(0, 1, 0), V(0, 0, 1)};
    case 5: return {V(0, 0, 1), V(1, 0, 0)};
    case 6: return {V(0, -1, 0), V(0, 0, 1)};
    case 7: return {V(0, 0, -1), V(1, 0, 0)};
    case 8: return {V(0, 1, 0), V(0, 0, 1)};
    case 9: return {V(1, 0, 0), V(0, 0, 1)};
    default: throw std::invalid_argument("face_axes: expected a face 0..9, got " + std::to_string(f));
  }
}

Pose cube_in_module(int k, double q, double s) {
  Pose p;
  if (k == 0) {
    p.position = Eigen::Vector3d(-s / 2, 0, 0);
  } else {
    p.rotation = hinge_rotation(q);
    p.position = p.rotation * Eigen::Vector3d(s / 2, 0, 0);
  }
  return p;
}

Pose face_in_module(Face f, double q, double s) {
  const FaceAxes ax = face_axes(f);
  Pose local;
  local.rotation.col(0) = ax.normal;
  local.rotation.col(1) = ax.up;
  local.rotation.col(2) = ax.normal.cross(ax.up);
  local.position = ax.normal * (s / 2);
  return cube_in_module(cube_of_face(f), q, s) * local;
}

Eigen::Matrix3d head_rotation(const std::array<double, 3>& r) {
  return axis_rotation(2, r[2]) * axis_rotation(1, r[1]) * axis_rotation(0, r[0]);
}

std::array<Eigen::Vector3d, 8> Placement::corners(std::size_t module, int k) const {
  const Pose& c = cube(module, k);
  const double h = cube_size_m / 2;
  std::array<Eigen::Vector3d, 8> out;
  for (int i = 0; i < 8; ++i)
    out[i] = c.apply(Eigen::Vector3d((i & 1) ? h : -h, (i & 2) ? h : -h, (i & 4) ? h : -h));
  return out;
}

Placement place(const RobotSpec& robot, const PlacementOptions& options) {
  std::vector<double> angles(robot.size());
  for (std::size_t i = 0; i < robot.size(); ++i) angles[i] = robot[i].params.init_angle_deg * kDegToRad;
  return place(robot, options, angles);
}

Placement place(const RobotSpec& robot, const PlacementOptions& options, const std::vector<double>& angles) {
  const double s = options.cube_size_m;
  if (!(s > 0) || !std::isfinite(s))
    throw std::invalid_argument("place: expected a positive cube size, got " + std::to_string(s));
  if (angles.size() != robot.size())
    throw std::invalid_argument("place: expected " + std::to_string(robot.size()) + " hinge angles, got " +
                                std::to_string(angles.size()));
  const std::size_t n = robot.size();
  Placement out;
  out.cube_size_m = s;
  out.hinge_angles_rad = angles;
  out.module_frames.resize(n);
  out.cubes.resize(2 * n);
  if (n == 0) return out;

  out.module_frames[0].rotation = head_rotation(robot.head_orientation_deg());
  for (std::size_t i = 1; i < n; ++i) {
    const Module& m = robot[i];
    const Pose& parent = out.module_frames[m.parent];
    const Pose parent_face = parent * face_in_module(m.at, angles[m.parent], s);
    const Eigen::Vector3d np = parent_face.rotation.col(0);
    const Eigen::Vector3d up = parent_face.rotation.col(1);
    const Eigen::Vector3d vp = parent_face.rotation.col(2);
    const int k = static_cast<int>(m.orient);
    Pose child_face;
    child_face.position = parent_face.position;
    // Re-orthonormalised at every attachment (exact on the quarter-turn lattice): without it
    // the round-off of each frame feeds the next one's cross product and grows ~1.6x per level.
    child_face.rotation.col(0) = (-np).normalized();
    const Eigen::Vector3d u = kQuarterCos[k] * up + kQuarterSin[k] * vp;
    child_face.rotation.col(1) = (u - u.dot(child_face.rotation.col(0)) * child_face.rotation.col(0)).normalized();
    child_face.rotation.col(2) = child_face.rotation.col(0).cross(child_face.rotation.col(1));
    out.module_frames[i] = child_face * face_in_module(m.with, angles[i], s).inverse();
  }
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < 2; ++k) out.cubes[2 * i + k] = out.module_frames[i] * cube_in_module(k, angles[i], s);

  if (options.rest_on_ground) {
    double lowest = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < n; ++i)
      for (int k = 0; k < 2; ++k)
        for (const auto& c : out.corners(i, k)) lowest = std::min(lowest, c.z());
    out.ground_offset_m = -lowest;
    for (auto& p : out.module_frames) p.position.z() -= lowest;
    for (auto& p : out.cubes) p.position.z() -= lowest;
  }
  return out;
}

}  // namespace adam
