// Exact placement of every cube of a robot (docs/script.md, "The hinge module and its faces").
//
// A module's frame has its origin at the centre of the face its two cubes share: x from
// cube 0 to cube 1, z up, y left; the hinge axis is the frame's y axis. Cube 0 is fixed in
// the module frame; cube 1 turns by the hinge angle q (a rotation of -q about +y, so a
// positive q lifts the front of cube 1). A child is placed so that its WITH face sits on
// the parent's AT face, normals opposed, reference directions related by the orientation
// (k quarter turns about the parent face's outward normal). Placement is iterative over
// the canonical preorder, so deep robots never recurse.
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "adam/robot_spec.hpp"

namespace adam {

/// Options of the placement.
struct PlacementOptions {
  double cube_size_m = 1.0;     ///< edge s of every cube (m), > 0
  bool rest_on_ground = true;   ///< translate along z so that the lowest corner has z = 0
};

/// A rigid transform: world = rotation * local + position.
struct Pose {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d position = Eigen::Vector3d::Zero();

  Eigen::Vector3d apply(const Eigen::Vector3d& local) const { return rotation * local + position; }
  Pose operator*(const Pose& rhs) const { return {rotation * rhs.rotation, rotation * rhs.position + position}; }
  Pose inverse() const { return {rotation.transpose(), -(rotation.transpose() * position)}; }
};

/// Outward normal n and reference direction u of a face, in the frame of its cube.
struct FaceAxes {
  Eigen::Vector3d normal;
  Eigen::Vector3d up;
};
/// The face table of docs/script.md. Throws std::invalid_argument for f outside 0..9.
FaceAxes face_axes(Face f);

/// Pose of cube k (0 or 1) in its module's frame at hinge angle q (rad), cube edge s (m).
Pose cube_in_module(int k, double hinge_angle_rad, double s);
/// Frame of face f in its module's frame: origin at the face centre, columns (n, u, n x u).
Pose face_in_module(Face f, double hinge_angle_rad, double s);
/// Rotation of the head for ORIENTATION(rx, ry, rz): about world x, then y, then z (degrees).
Eigen::Matrix3d head_rotation(const std::array<double, 3>& rxyz_deg);

/// Placed robot: one module frame and two cube poses per module, in world coordinates.
struct Placement {
  double cube_size_m = 1.0;
  double ground_offset_m = 0.0;     ///< z translation applied to rest the robot on the ground
  std::vector<Pose> module_frames;  ///< [modules] frame of each module (hinge axis = column 1)
  std::vector<Pose> cubes;          ///< [2*modules] centre and rotation of cube k of module i at 2*i+k
  std::vector<double> hinge_angles_rad;  ///< [modules] angle each hinge was placed at

  std::size_t module_count() const { return module_frames.size(); }
  const Pose& cube(std::size_t module, int k) const { return cubes[2 * module + k]; }
  /// Unit hinge axis of module i in world coordinates.
  Eigen::Vector3d hinge_axis(std::size_t i) const { return module_frames[i].rotation.col(1); }
  /// Point on the hinge axis of module i (the module origin) in world coordinates.
  Eigen::Vector3d hinge_anchor(std::size_t i) const { return module_frames[i].position; }
  /// The 8 corners of cube k of module i in world coordinates.
  std::array<Eigen::Vector3d, 8> corners(std::size_t module, int k) const;
};

/// Places the robot at its initial angles (params.init_angle_deg).
Placement place(const RobotSpec& robot, const PlacementOptions& options = {});
/// Places the robot with explicit hinge angles (rad), one per module in preorder.
/// Throws std::invalid_argument when the sizes differ or the cube size is not positive.
Placement place(const RobotSpec& robot, const PlacementOptions& options,
                const std::vector<double>& hinge_angles_rad);

}  // namespace adam
