// Morphology features of a placed robot: the axes of the quality-diversity archive.
//
// Cheap (no CGAL): structure counts from the tree, shape ratios from the cube corners of a
// Placement. Miras et al. (2018) measure robot bodies by size, limbs, length of limbs,
// proportion, coverage, joints and symmetry; Adam's features follow that set in its own
// terms (docs/quality-diversity.md says how each one was chosen and measured):
//   modules      hinge modules
//   limbs        modules attached AT a face other than the chain face P9 (as `adam check`
//                counts them: `Ha P9(Hb)` is the chain `Ha Hb`)
//   depth        largest number of attachments from the head to a module
//   powered      share of the modules whose hinge is powered, [0, 1]
//   jointed      share of the modules whose hinge is a joint (powered or elastic), [0, 1]
//   proportion   short side / long side of the robot's ground-plane bounding box, (0, 1]
//   coverage     volume of the cubes / volume of the bounding box, (0, 1]
//   height       vertical extent / largest extent of the bounding box, (0, 1]
//   symmetry     share of the cubes whose mirror image in the head's x-z plane or in its
//                y-z plane is also a cube centre (the larger of the two), [0, 1]
#pragma once

#include <string>
#include <vector>

#include "adam/placement.hpp"
#include "adam/robot_spec.hpp"

namespace adam {

/// One morphology feature: its name, the range the archive bins (values outside are
/// clamped to it) and the bins a grid gives it by default.
struct MorphologyFeatureInfo {
  const char* name;
  double lo, hi;      ///< binned range; integer features use unit bins [lo + k, lo + k + 1)
  int default_bins;
  const char* description;
};

/// modules, limbs, depth, powered, jointed, proportion, coverage, height, symmetry.
const std::vector<MorphologyFeatureInfo>& morphology_feature_table();
/// Index of the feature called `name` in the table. Throws std::invalid_argument listing
/// the names.
std::size_t morphology_feature_index(const std::string& name);

/// Every feature of the table, in its order, for one robot placed by `placement` (which
/// must be the robot's). Throws std::invalid_argument when their sizes differ. An empty
/// robot gives zeros.
std::vector<double> morphology_features(const RobotSpec& robot, const Placement& placement);

}  // namespace adam
