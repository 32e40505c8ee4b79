// Placement against docs/script.md, "The hinge module and its faces": expected poses are written
// out by hand from the face table, not recomputed with the code under test.
#include "adam/placement.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>

#include "adam/robot_spec.hpp"

#include "test_robots.hpp"

namespace adam {
namespace {

using V = Eigen::Vector3d;
constexpr double kPi = 3.14159265358979323846;

using test::mod;

PlacementOptions floating(double s = 1.0) {
  PlacementOptions o;
  o.cube_size_m = s;
  o.rest_on_ground = false;
  return o;
}

void expect_near(const V& got, const V& want, double tol = 1e-12) {
  EXPECT_LT((got - want).norm(), tol) << "got (" << got.transpose() << "), want (" << want.transpose() << ")";
}

void expect_near(const Eigen::Matrix3d& got, const Eigen::Matrix3d& want, double tol = 1e-12) {
  EXPECT_LT((got - want).norm(), tol) << "got\n" << got << "\nwant\n" << want;
}

TEST(Placement, SingleModuleCubesAtMinusAndPlusHalf) {
  const double s = 0.25;
  const Placement p = place(RobotSpec::from_modules({mod("Ha")}), floating(s));
  expect_near(p.cube(0, 0).position, V(-s / 2, 0, 0));
  expect_near(p.cube(0, 1).position, V(s / 2, 0, 0));
  expect_near(p.hinge_axis(0), V(0, 1, 0));
  expect_near(p.hinge_anchor(0), V(0, 0, 0));
}

TEST(Placement, DefaultChainPutsHbTwoEdgesForward) {
  // `Ha Hb`: AT P9, WITH P0, N. Hb's origin at (2s, 0, 0), same rotation as Ha.
  const double s = 0.5;
  const Placement p = place(RobotSpec::from_modules({mod("Ha"), mod("Hb", 0)}), floating(s));
  expect_near(p.module_frames[1].position, V(2 * s, 0, 0));
  expect_near(p.module_frames[1].rotation, Eigen::Matrix3d::Identity());
  expect_near(p.cube(1, 0).position, V(1.5 * s, 0, 0));
  expect_near(p.cube(1, 1).position, V(2.5 * s, 0, 0));
}

TEST(Placement, RestsLowestCornerOnGround) {
  const double s = 0.5;
  const Placement p = place(RobotSpec::from_modules({mod("Ha"), mod("Hb", 0, 7)}), PlacementOptions{s, true});
  // Hb hangs below cube 1 of Ha: its lowest corner is 2s below Ha's bottom face.
  double lowest = 1e9;
  for (std::size_t i = 0; i < p.module_count(); ++i)
    for (int k = 0; k < 2; ++k)
      for (const V& c : p.corners(i, k)) lowest = std::min(lowest, c.z());
  EXPECT_NEAR(lowest, 0.0, 1e-15);
  EXPECT_NEAR(p.ground_offset_m, 2.5 * s, 1e-15);
  expect_near(p.cube(0, 0).position, V(-s / 2, 0, 2.5 * s));
  expect_near(p.cube(1, 1).position, V(s / 2, 0, 0.5 * s));
}

/// Hand-written face table of docs/script.md: centre (in Ha's frame at angle 0, s = 1), outward
/// normal and reference direction of each face of a single module.
struct FaceCase {
  Face face;
  V centre, normal, up;
};
const FaceCase kFaces[] = {
    {0, V(-1, 0, 0), V(-1, 0, 0), V(0, 0, 1)},     {1, V(-0.5, 0, 0.5), V(0, 0, 1), V(1, 0, 0)},
    {2, V(-0.5, -0.5, 0), V(0, -1, 0), V(0, 0, 1)}, {3, V(-0.5, 0, -0.5), V(0, 0, -1), V(1, 0, 0)},
    {4, V(-0.5, 0.5, 0), V(0, 1, 0), V(0, 0, 1)},   {5, V(0.5, 0, 0.5), V(0, 0, 1), V(1, 0, 0)},
    {6, V(0.5, -0.5, 0), V(0, -1, 0), V(0, 0, 1)},  {7, V(0.5, 0, -0.5), V(0, 0, -1), V(1, 0, 0)},
    {8, V(0.5, 0.5, 0), V(0, 1, 0), V(0, 0, 1)},    {9, V(1, 0, 0), V(1, 0, 0), V(0, 0, 1)},
};

TEST(Placement, EachOfTheTenPositions) {
  for (const FaceCase& fc : kFaces) {
    SCOPED_TRACE("AT P" + std::to_string(fc.face));
    // Ha's own WITH face is irrelevant for the head, so every face of Ha is free.
    const Placement p = place(RobotSpec::from_modules({mod("Ha"), mod("Hb", 0, fc.face)}), floating());
    // Hb is attached WITH P0 (its back face, normal -x, up +z): Hb's x axis is the parent
    // face's outward normal, its z axis the parent face's reference direction (N).
    expect_near(p.module_frames[1].rotation.col(0), fc.normal);
    expect_near(p.module_frames[1].rotation.col(2), fc.up);
    expect_near(p.cube(1, 0).position, fc.centre + 0.5 * fc.normal);
    expect_near(p.cube(1, 1).position, fc.centre + 1.5 * fc.normal);
    // The faces touch: Hb's back face centre is Ha's face centre.
    expect_near(p.module_frames[1].apply(V(-1, 0, 0)), fc.centre);
  }
}

TEST(Placement, EachWithPositionTouchesTheParentFace) {
  // Hb attached WITH each of its faces AT Ha's P9 (centre (1, 0, 0), normal +x, up +z):
  // the WITH face's centre lands on (1, 0, 0), its normal turns to -x, its up stays +z.
  for (const FaceCase& fc : kFaces) {
    SCOPED_TRACE("WITH P" + std::to_string(fc.face));
    const Placement p = place(RobotSpec::from_modules({mod("Ha"), mod("Hb", 0, 9, fc.face)}), floating());
    const Pose& f = p.module_frames[1];
    expect_near(f.apply(fc.centre), V(1, 0, 0));
    expect_near(f.rotation * fc.normal, V(-1, 0, 0));
    expect_near(f.rotation * fc.up, V(0, 0, 1));
  }
}

TEST(Placement, FourOrientationsAreDistinctQuarterTurnsAboutTheFaceNormal) {
  // AT P9 the parent face's normal is +x and its up is +z; orientation k turns Hb's up
  // (its z axis, WITH P0) by k·90° about +x: N +z, E -y, S -z, W +y.
  const V expected_up[4] = {V(0, 0, 1), V(0, -1, 0), V(0, 0, -1), V(0, 1, 0)};
  Eigen::Matrix3d rotations[4];
  for (int k = 0; k < 4; ++k) {
    const Placement p =
        place(RobotSpec::from_modules({mod("Ha"), mod("Hb", 0, 9, 0, static_cast<Orientation>(k))}), floating());
    rotations[k] = p.module_frames[1].rotation;
    expect_near(rotations[k].col(0), V(1, 0, 0));
    expect_near(rotations[k].col(2), expected_up[k]);
    expect_near(p.module_frames[1].position, V(2, 0, 0));
  }
  for (int a = 0; a < 4; ++a)
    for (int b = a + 1; b < 4; ++b) EXPECT_GT((rotations[a] - rotations[b]).norm(), 1.0) << a << " vs " << b;
}

TEST(Placement, FourQuarterTurnsReturnToTheStart) {
  // A chain of E attachments: each turns one more quarter about the chain axis; the
  // fifth module (four quarter turns) has the head's rotation again, the others differ.
  {
    std::vector<Module> ms{mod("Ha")};
    for (int i = 1; i <= 4; ++i) ms.push_back(mod("H" + std::to_string(i), i - 1, 9, 0, Orientation::E));
    const Placement p = place(RobotSpec::from_modules(ms), floating());
    expect_near(p.module_frames[4].rotation, p.module_frames[0].rotation);
    for (int i = 1; i < 4; ++i) EXPECT_GT((p.module_frames[i].rotation - p.module_frames[0].rotation).norm(), 1.0);
    for (int i = 0; i <= 4; ++i) expect_near(p.module_frames[i].position, V(2.0 * i, 0, 0));
  }
  // The same at a side face: four E turns of a limb about P5's normal (+z).
  std::vector<Module> ms{mod("Ha"), mod("Hb", 0, 5, 0, Orientation::N)};
  const Placement n = place(RobotSpec::from_modules(ms), floating());
  Eigen::Matrix3d r = n.module_frames[1].rotation;
  const Eigen::Matrix3d quarter = Eigen::AngleAxisd(kPi / 2, V(0, 0, 1)).toRotationMatrix();
  for (int k = 1; k <= 4; ++k) {
    ms[1].orient = static_cast<Orientation>(k % 4);
    const Placement p = place(RobotSpec::from_modules(ms), floating());
    r = quarter * r;
    expect_near(p.module_frames[1].rotation, r);
  }
  expect_near(r, n.module_frames[1].rotation);
}

TEST(Placement, PositiveAngleLiftsTheFrontOfCubeOne) {
  const Placement p = place(RobotSpec::from_modules({mod("Ha", -1, 9, 0, Orientation::N, 30)}), floating());
  const double c = std::cos(kPi / 6), s = std::sin(kPi / 6);
  expect_near(p.cube(0, 0).position, V(-0.5, 0, 0));
  expect_near(p.cube(0, 1).position, V(0.5 * c, 0, 0.5 * s));
  expect_near(p.cube(0, 1).rotation.col(0), V(c, 0, s));
}

TEST(Placement, InitialAngleMovesOnlyTheSecondCubesSide) {
  // Ha carries a limb on every face of both cubes except P0 (P1-P4 on cube 0, P5-P9 on
  // cube 1). Turning Ha's hinge by 40° leaves cube 0 and its limbs in place and turns
  // cube 1 and its limbs rigidly about Ha's hinge axis (the y axis through the origin).
  std::vector<Module> ms{mod("Ha")};
  for (Face f = 1; f <= 9; ++f) ms.push_back(mod("H" + std::to_string(f), 0, f, 0, Orientation::N, 10.0 * f));
  const RobotSpec flat = RobotSpec::from_modules(ms);
  ms[0].params.init_angle_deg = 40;
  const RobotSpec bent = RobotSpec::from_modules(ms);
  const Placement p0 = place(flat, floating()), p1 = place(bent, floating());
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(-40 * kPi / 180, V(0, 1, 0)).toRotationMatrix();
  expect_near(p1.cube(0, 0).position, p0.cube(0, 0).position);
  expect_near(p1.cube(0, 1).position, turn * p0.cube(0, 1).position);
  for (std::size_t i = 1; i < flat.size(); ++i) {
    const bool on_cube1 = cube_of_face(flat[i].at) == 1;
    SCOPED_TRACE(flat[i].name);
    for (int k = 0; k < 2; ++k) {
      const Pose& a = p0.cube(i, k);
      const Pose& b = p1.cube(i, k);
      expect_near(b.position, on_cube1 ? V(turn * a.position) : a.position);
      expect_near(b.rotation, on_cube1 ? Eigen::Matrix3d(turn * a.rotation) : a.rotation);
    }
  }
}

TEST(Placement, QuarterTurnAnglesAreExact) {
  const Placement p = place(RobotSpec::from_modules({mod("Ha", -1, 9, 0, Orientation::N, 90), mod("Hb", 0)}), floating());
  EXPECT_EQ(p.cube(0, 1).position, V(0, 0, 0.5));
  EXPECT_EQ(p.module_frames[1].position, V(0, 0, 2));
}

TEST(Placement, HeadOrientationTurnsAboutXThenYThenZ) {
  RobotSpec r = RobotSpec::from_modules({mod("Ha"), mod("Hb", 0)}, {90, 0, 90});
  const Placement p = place(r, floating());
  // Rx(90) keeps x on x; Rz(90) then turns x to y: the chain runs along +y.
  expect_near(p.module_frames[1].position, V(0, 2, 0));
  // Ha's y axis: Rx(90) sends it to +z, Rz(90) keeps it. The hinge axis is vertical.
  expect_near(p.hinge_axis(0), V(0, 0, 1));
  r.set_head_orientation_deg({0, 90, 0});
  // Ry(90) turns +x to -z.
  expect_near(place(r, floating()).module_frames[1].position, V(0, 0, -2));
}

TEST(Placement, RejectsBadArguments) {
  const RobotSpec r = RobotSpec::from_modules({mod("Ha")});
  EXPECT_THROW(place(r, PlacementOptions{0.0, true}), std::invalid_argument);
  EXPECT_THROW(place(r, PlacementOptions{}, std::vector<double>{0.0, 0.0}), std::invalid_argument);
  EXPECT_THROW(face_axes(10), std::invalid_argument);
}

}  // namespace
}  // namespace adam
