// Morphology descriptors of a placed robot (CGAL), for `adam check` and the GA.
//
// All are computed from the cube corners of a Placement (world coordinates, metres):
// - convex hull (3-D) of every cube corner: volume and surface area;
// - footprint: the 2-D convex hull, in the ground plane, of the corners whose height is
//   within `ground_tolerance_rel · s` of the lowest corner (z = 0 after placement), and
//   its area. It has fewer than three vertices (area 0) when the robot rests on an edge
//   or a corner;
// - centre of mass, each cube a point mass at its centre; its ground projection is inside
//   the footprint when it lies strictly inside the footprint polygon. The static stability
//   margin is the signed distance from that projection to the footprint's boundary:
//   positive inside, 0 on the boundary, negative outside (a footprint of one or two points
//   gives minus the distance to that point or segment);
// - axis-aligned bounding box of all corners;
// - limbs: modules attached AT a face other than the default chain face P9. A chain
//   `Ha Hb` continues the body; `Ha P5(Hb)` starts a limb. Since `Ha P9(Hb)` is the same
//   robot as `Ha Hb` (docs/script.md), a limb written at P9 counts as a chain. The head is no
//   limb. tree_depth is the largest number of attachments from the head to a module.
// CGAL (exact predicates, inexact constructions) lives in descriptors.cpp only.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "adam/placement.hpp"
#include "adam/robot_spec.hpp"

namespace adam {

/// Options of the descriptors.
struct DescriptorOptions {
  double cube_mass_kg = 1.0;          ///< mass m of each cube (kg), > 0
  double ground_tolerance_rel = 1e-6; ///< corners this close to the lowest one (in units of s) touch the ground
};

/// Morphology descriptors of one placed robot.
struct Descriptors {
  int modules = 0;
  int limbs = 0;                   ///< modules attached at a face other than P9
  int tree_depth = 0;              ///< 0 for a single module
  double total_mass_kg = 0.0;

  double hull_volume_m3 = 0.0;     ///< volume of the convex hull of all cube corners
  double hull_area_m2 = 0.0;       ///< surface area of that hull

  std::vector<Eigen::Vector2d> footprint;  ///< [vertices] footprint hull (x, y), counter-clockwise
  double footprint_area_m2 = 0.0;

  Eigen::Vector3d center_of_mass = Eigen::Vector3d::Zero();  ///< (m), world
  bool com_inside_footprint = false;  ///< ground projection strictly inside the footprint
  double stability_margin_m = 0.0;    ///< signed distance to the footprint boundary, > 0 inside

  Eigen::Vector3d bbox_min = Eigen::Vector3d::Zero();  ///< (m), world axis-aligned box of all corners
  Eigen::Vector3d bbox_max = Eigen::Vector3d::Zero();
  Eigen::Vector3d extents() const { return bbox_max - bbox_min; }  ///< (m) size along x, y, z
};

/// Computes the descriptors. Throws std::invalid_argument when the placement and robot
/// differ in size, or for a non-positive mass or a negative tolerance. An empty robot
/// gives all zeros.
Descriptors compute_descriptors(const RobotSpec& robot, const Placement& placement,
                                const DescriptorOptions& options = {});

}  // namespace adam
