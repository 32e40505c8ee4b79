#include "adam/morphology.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace adam {
namespace {

/// True when some cube centre of `centres` lies within `tol` of p.
bool has_centre(const std::vector<Eigen::Vector3d>& centres, const Eigen::Vector3d& p, double tol) {
  return std::any_of(centres.begin(), centres.end(), [&](const Eigen::Vector3d& c) { return (c - p).norm() <= tol; });
}

}  // namespace

const std::vector<MorphologyFeatureInfo>& morphology_feature_table() {
  static const std::vector<MorphologyFeatureInfo> kTable = {
      {"modules", 1, 21, 20, "hinge modules (20 unit bins: 1 .. 19, then 20 and more)"},
      {"limbs", 0, 10, 10, "modules attached at a face other than P9 (unit bins: 0 .. 8, then 9 and more)"},
      {"depth", 0, 10, 10, "tree depth, attachments from the head (unit bins: 0 .. 8, then 9 and more)"},
      {"powered", 0, 1, 5, "share of powered hinges"},
      {"jointed", 0, 1, 5, "share of jointed hinges (powered or elastic)"},
      {"proportion", 0, 1, 5, "short side / long side of the ground-plane bounding box"},
      {"coverage", 0, 1, 5, "cube volume / bounding-box volume"},
      {"height", 0, 1, 5, "vertical extent / largest extent of the bounding box"},
      {"symmetry", 0, 1, 5, "share of cubes mirrored in the head's x-z or y-z plane"},
  };
  return kTable;
}

std::size_t morphology_feature_index(const std::string& name) {
  const auto& t = morphology_feature_table();
  std::string names;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (name == t[i].name) return i;
    names += (i ? ", " : "") + std::string(t[i].name);
  }
  throw std::invalid_argument("morphology feature: expected one of " + names + ", got '" + name + "'");
}

std::vector<double> morphology_features(const RobotSpec& robot, const Placement& placement) {
  const std::size_t n = robot.size();
  if (placement.module_count() != n)
    throw std::invalid_argument("morphology_features: expected a placement of " + std::to_string(n) + " modules, got " +
                                std::to_string(placement.module_count()));
  std::vector<double> f(morphology_feature_table().size(), 0.0);
  if (n == 0) return f;
  int limbs = 0, powered = 0, jointed = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (robot[i].parent >= 0 && robot[i].at != kDefaultAtFace) ++limbs;
    powered += robot[i].params.powered ? 1 : 0;
    jointed += robot[i].params.is_jointed() ? 1 : 0;
  }
  const double s = placement.cube_size_m;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (const Pose& c : placement.cubes)
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d corner = c.apply(0.5 * s * Eigen::Vector3d(k & 1 ? 1 : -1, k & 2 ? 1 : -1, k & 4 ? 1 : -1));
      lo = lo.cwiseMin(corner);
      hi = hi.cwiseMax(corner);
    }
  const Eigen::Vector3d e = hi - lo;
  const double long_side = std::max(e.x(), e.y()), short_side = std::min(e.x(), e.y());
  const double cubes_volume = static_cast<double>(placement.cubes.size()) * s * s * s;

  // Cube centres in the head's module frame, mirrored in its x-z plane (y -> -y) and in its
  // y-z plane (x -> -x); a tolerance far above rounding, far below a cube edge.
  const Pose head_inv = placement.module_frames[0].inverse();
  std::vector<Eigen::Vector3d> centres;
  centres.reserve(placement.cubes.size());
  for (const Pose& c : placement.cubes) centres.push_back(head_inv.apply(c.position));
  const double tol = 1e-4 * s;
  int mirrored_y = 0, mirrored_x = 0;
  for (const Eigen::Vector3d& c : centres) {
    mirrored_y += has_centre(centres, {c.x(), -c.y(), c.z()}, tol) ? 1 : 0;
    mirrored_x += has_centre(centres, {-c.x(), c.y(), c.z()}, tol) ? 1 : 0;
  }

  f[0] = static_cast<double>(n);
  f[1] = limbs;
  f[2] = robot.tree_depth();
  f[3] = static_cast<double>(powered) / static_cast<double>(n);
  f[4] = static_cast<double>(jointed) / static_cast<double>(n);
  f[5] = long_side > 0 ? short_side / long_side : 0.0;
  f[6] = e.prod() > 0 ? std::min(1.0, cubes_volume / e.prod()) : 0.0;
  f[7] = e.maxCoeff() > 0 ? e.z() / e.maxCoeff() : 0.0;
  f[8] = static_cast<double>(std::max(mirrored_x, mirrored_y)) / static_cast<double>(centres.size());
  return f;
}

}  // namespace adam
