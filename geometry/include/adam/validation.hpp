// Self-intersection validation of a placed robot (docs/geometry.md "Validity", seed chapter 4.1).
//
// Every pair of cubes is tested except the two cubes of one module. A pair intersects when
// its penetration depth exceeds `tolerance_rel · s`; touching faces (depth 0) are valid.
//
// How a pair is decided:
//  1. Broadphase: an FCL DynamicAABBTreeCollisionManager over the world AABBs of all cubes
//     passes on only the pairs whose AABBs overlap or touch (2 to 6.3 per cube in the
//     benchmark's robots of 300 modules, against 299 per cube for all pairs), so the cost
//     grows about as n log n instead of n².
//  2. Narrowphase: fcl::collide() on the two boxes (FCL's exact box-box test). FCL reports
//     exactly touching boxes as colliding, and it pads its edge-edge axes, so its answer is
//     "touching or overlapping", never a missed overlap.
//  3. Depth: for the pairs FCL reports, our own separating-axis computation
//     (geometry/detail/box_overlap.hpp) gives the exact penetration depth, the smallest
//     projection overlap over the 15 box-box axes. FCL's contact depths are not used: its
//     box-box routine (from ODE) biases edge-edge axes by 5 % and reports per-point depths
//     of clipped contact sets, which is fine for simulation but not for a sharp threshold.
//  The depth is compared to the tolerance; deeper pairs are intersections.
// validate_all_pairs() runs steps 2-3 on every pair (the reference and the benchmark's
// baseline); both paths give identical reports.
//
// Model / data: a Validator keeps the FCL shape, one collision object per cube and the
// broadphase tree, and reuses them for every placement of a robot of the same size (the
// hinge sweep validates many placements of one robot). A Validator is not shared between
// threads; the free functions build their own, so any number of threads may validate
// different robots at once. (FCL writes a shape's cached AABB whenever a collision object
// is built on it, so even the box shape is per Validator, never global.)
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "adam/placement.hpp"
#include "adam/robot_spec.hpp"

namespace adam {

/// Options of the validation.
struct ValidationOptions {
  double tolerance_rel = 1e-6;  ///< overlap depth, in units of the cube edge s, above which cubes intersect; >= 0
  bool stop_at_first = false;   ///< stop at the first intersecting pair (the GA's yes/no gate)
};

/// One intersecting pair of cubes.
struct CubeIntersection {
  int module_a = 0;      ///< module index, module_a < module_b
  int cube_a = 0;        ///< 0 or 1
  int module_b = 0;
  int cube_b = 0;
  double depth_m = 0.0;  ///< penetration depth (m), > tolerance
};

/// Result of one validation.
struct ValidationReport {
  bool valid = true;
  /// Intersecting modules as index pairs (i < j), sorted, each pair once.
  std::vector<std::pair<int, int>> intersections;
  /// Intersecting cubes, sorted by (module_a, cube_a, module_b, cube_b).
  std::vector<CubeIntersection> cube_intersections;
  std::size_t tested_pairs = 0;   ///< cube pairs given to FCL's narrowphase (same-module pairs excluded)
  std::size_t contact_pairs = 0;  ///< of those, pairs FCL reported as touching or overlapping
};

/// Which pairs reach the narrowphase.
enum class PairSearch {
  Broadphase,  ///< FCL DynamicAABBTreeCollisionManager: pairs with overlapping AABBs
  AllPairs,    ///< every pair: the plain reference loop
};

/// Reusable FCL state for validating placements: built at the first call, kept while the
/// cube count and size stay the same. Not thread safe: one Validator per thread.
class Validator {
 public:
  explicit Validator(PairSearch search = PairSearch::Broadphase);
  ~Validator();
  Validator(Validator&&) noexcept;
  Validator& operator=(Validator&&) noexcept;
  Validator(const Validator&) = delete;
  Validator& operator=(const Validator&) = delete;

  /// Validates one placement. Throws std::invalid_argument for a negative tolerance or a
  /// placement whose cube list is not two per module.
  ValidationReport validate(const Placement& placement, const ValidationOptions& options = {});

  PairSearch search() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> m_impl;
};

/// Validates a placement with the broadphase (thread safe: builds its own Validator).
ValidationReport validate(const Placement& placement, const ValidationOptions& options = {});
/// Validates a placement by testing every pair of cubes (the reference path).
ValidationReport validate_all_pairs(const Placement& placement, const ValidationOptions& options = {});
/// Places the robot at its initial angles and validates it.
ValidationReport validate(const RobotSpec& robot, const PlacementOptions& placement_options = {},
                          const ValidationOptions& options = {});

/// Human message naming the intersecting modules, e.g. "modules 'Hb' and 'Hd' intersect
/// (depth 0.5 m)"; empty for a valid report. Module indices refer to `robot`.
std::string validation_message(const RobotSpec& robot, const ValidationReport& report);
/// Throws adam::ValidationError when the report is invalid. The error's location is the
/// source location of the later module of the first pair (the one whose attachment made
/// the robot unbuildable), or of the earlier one when only that is known.
/// Throws std::invalid_argument when the report names modules `robot` does not have.
void throw_if_invalid(const RobotSpec& robot, const ValidationReport& report);

// ---------------------------------------------------------------------------------------
// Hinge sweep: which motions of the jointed hinges would make the robot collide.

/// Options of the hinge sweep.
struct SweepOptions {
  int samples = 13;                 ///< angles tested per hinge, evenly spaced, ends included; >= 2
  double angle_limit_deg = 180.0;   ///< absolute hinge angles are clamped to [-limit, limit], (0, 180]
  /// Powered hinges: sweep only init ± min(amplitude, stop), the motion the controller
  /// commands, instead of the whole stop range.
  bool powered_amplitude_only = false;
  ValidationOptions validation;     ///< stop_at_first is ignored (every colliding pair is listed)
};

/// One colliding pair at one tested angle of one hinge.
struct SweepCollision {
  double angle_deg = 0.0;  ///< absolute hinge angle tested
  int module_a = 0;        ///< colliding modules, module_a < module_b
  int module_b = 0;
  double depth_m = 0.0;    ///< deepest cube overlap of the pair (m)
};

/// The sweep of one hinge; the other hinges stay at their initial angles.
struct HingeSweep {
  int module = 0;                         ///< index of the swept hinge
  double lo_deg = 0.0;                    ///< swept range of the absolute angle (deg)
  double hi_deg = 0.0;
  std::vector<double> angles_deg;         ///< [samples] angles tested, increasing
  std::vector<SweepCollision> collisions; ///< sorted by angle, then pair; empty: free motion
};

/// Result of a sweep over every powered or elastic hinge of a robot.
struct SweepReport {
  bool collision_free = true;       ///< no tested angle of any hinge collides
  std::vector<HingeSweep> hinges;   ///< one per jointed hinge, in module order
};

/// Sweeps each powered or elastic hinge across its stop range, init - lo_stop to
/// init + hi_stop (degrees; elastic hinges use the same stop fields), clamped to
/// [-angle_limit, angle_limit], and validates the robot at each sampled angle. Throws
/// std::invalid_argument for samples < 2 or a limit outside (0, 180].
SweepReport sweep_hinges(const RobotSpec& robot, const PlacementOptions& placement_options = {},
                         const SweepOptions& options = {});

}  // namespace adam
