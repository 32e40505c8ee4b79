// The geometry part of `adam check`: place, validate and describe a robot, and the JSON
// object of `adam check --json` (docs/geometry.md).
//
// geometry_json() gives
//   { "valid": bool, "modules": n, "cube_size_m": s,
//     "cubes": [ {"module": name, "cube": 0|1, "center_m": [x, y, z], "center": (the same),
//                 "rotation": [[r00, r01, r02], [r10, r11, r12], [r20, r21, r22]]}, ... ],
//     "intersections": [ [nameA, nameB], ... ],
//     "descriptors": { ... see descriptors_json() } }
// Cubes are listed module by module in canonical preorder, cube 0 then cube 1, in world
// coordinates after placement (metres). Values within 1e-12 of zero are written as 0 so
// that exact poses print cleanly (cos 90° is 6e-17 in floating point).
#pragma once

#include <nlohmann/json.hpp>

#include "adam/descriptors.hpp"
#include "adam/placement.hpp"
#include "adam/robot_spec.hpp"
#include "adam/validation.hpp"

namespace adam {

/// Options of the whole geometry check.
struct GeometryOptions {
  PlacementOptions placement;
  ValidationOptions validation;
  DescriptorOptions descriptors;
};

/// Everything `adam check` knows about a robot's geometry.
struct GeometryCheck {
  Placement placement;          ///< at the initial angles, resting on z = 0
  ValidationReport validation;  ///< with the broadphase, every intersecting pair listed
  Descriptors descriptors;
};

/// Places the robot at its initial angles, validates it and computes its descriptors.
/// Never throws for an invalid robot (see throw_if_invalid); throws std::invalid_argument
/// for invalid options.
GeometryCheck check_geometry(const RobotSpec& robot, const GeometryOptions& options = {});

/// The `adam check --json` object (layout above). `check` must come from `robot`.
nlohmann::json geometry_json(const RobotSpec& robot, const GeometryCheck& check);

/// The descriptors as JSON: modules, limbs, tree_depth, mass_kg, hull_volume_m3,
/// hull_area_m2, footprint ([[x, y], ...] counter-clockwise), footprint_area_m2,
/// center_of_mass_m [x, y, z], com_inside_footprint, stability_margin_m, bbox_min_m,
/// bbox_max_m, extents_m (all [x, y, z], metres), and the same vectors under their old names
/// without the unit (center_of_mass, bbox_min, bbox_max, extents) as aliases.
nlohmann::json descriptors_json(const Descriptors& d);

/// A sweep report as JSON: { "collision_free": bool, "hinges": [ { "module": name,
/// "lo_deg", "hi_deg", "angles_deg": [...], "collisions": [ {"angle_deg", "modules":
/// [nameA, nameB], "depth_m"} ] } ] }.
nlohmann::json sweep_json(const RobotSpec& robot, const SweepReport& sweep);

}  // namespace adam
