#include "adam/geometry_json.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace adam {
namespace {

double clean(double v) { return std::abs(v) < 1e-12 ? 0.0 : v; }

nlohmann::json vec3(const Eigen::Vector3d& v) { return {clean(v.x()), clean(v.y()), clean(v.z())}; }

nlohmann::json rows(const Eigen::Matrix3d& r) {
  nlohmann::json out = nlohmann::json::array();
  for (int i = 0; i < 3; ++i) out.push_back({clean(r(i, 0)), clean(r(i, 1)), clean(r(i, 2))});
  return out;
}

const std::string& name_of(const RobotSpec& robot, int i) {
  if (i < 0 || static_cast<std::size_t>(i) >= robot.size())
    throw std::invalid_argument("geometry_json: expected a module index below " + std::to_string(robot.size()) +
                                ", got " + std::to_string(i));
  return robot[i].name;
}

}  // namespace

GeometryCheck check_geometry(const RobotSpec& robot, const GeometryOptions& options) {
  GeometryCheck out;
  out.placement = place(robot, options.placement);
  ValidationOptions v = options.validation;
  v.stop_at_first = false;
  out.validation = validate(out.placement, v);
  out.descriptors = compute_descriptors(robot, out.placement, options.descriptors);
  return out;
}

nlohmann::json descriptors_json(const Descriptors& d) {
  nlohmann::json footprint = nlohmann::json::array();
  for (const auto& p : d.footprint) footprint.push_back({clean(p.x()), clean(p.y())});
  return {
      {"modules", d.modules},
      {"limbs", d.limbs},
      {"tree_depth", d.tree_depth},
      {"mass_kg", d.total_mass_kg},
      {"hull_volume_m3", clean(d.hull_volume_m3)},
      {"hull_area_m2", clean(d.hull_area_m2)},
      {"footprint", footprint},
      {"footprint_area_m2", clean(d.footprint_area_m2)},
      {"center_of_mass_m", vec3(d.center_of_mass)},
      {"center_of_mass", vec3(d.center_of_mass)},  // alias of center_of_mass_m (docs/cli.md)
      {"com_inside_footprint", d.com_inside_footprint},
      {"stability_margin_m", clean(d.stability_margin_m)},
      {"bbox_min_m", vec3(d.bbox_min)},
      {"bbox_max_m", vec3(d.bbox_max)},
      {"extents_m", vec3(d.extents())},
      // The names before the unit suffix, kept as aliases for scripts written against them.
      {"bbox_min", vec3(d.bbox_min)},
      {"bbox_max", vec3(d.bbox_max)},
      {"extents", vec3(d.extents())},
  };
}

nlohmann::json geometry_json(const RobotSpec& robot, const GeometryCheck& check) {
  if (check.placement.module_count() != robot.size())
    throw std::invalid_argument("geometry_json: expected a placement of " + std::to_string(robot.size()) +
                                " modules, got " + std::to_string(check.placement.module_count()));
  nlohmann::json cubes = nlohmann::json::array();
  for (std::size_t i = 0; i < robot.size(); ++i)
    for (int k = 0; k < 2; ++k) {
      const Pose& p = check.placement.cube(i, k);
      // "center" is the older key; "center_m" names the unit (docs/cli.md): both are written.
      cubes.push_back({{"module", robot[i].name},
                       {"cube", k},
                       {"center_m", vec3(p.position)},
                       {"center", vec3(p.position)},
                       {"rotation", rows(p.rotation)}});
    }
  nlohmann::json pairs = nlohmann::json::array();
  for (const auto& [a, b] : check.validation.intersections) pairs.push_back(nlohmann::json::array({name_of(robot, a), name_of(robot, b)}));
  return {
      {"valid", check.validation.valid},
      {"modules", robot.size()},
      {"cube_size_m", check.placement.cube_size_m},
      {"cubes", cubes},
      {"intersections", pairs},
      {"descriptors", descriptors_json(check.descriptors)},
  };
}

nlohmann::json sweep_json(const RobotSpec& robot, const SweepReport& sweep) {
  nlohmann::json hinges = nlohmann::json::array();
  for (const HingeSweep& h : sweep.hinges) {
    nlohmann::json collisions = nlohmann::json::array();
    for (const SweepCollision& c : h.collisions)
      collisions.push_back({{"angle_deg", clean(c.angle_deg)},
                            {"modules", nlohmann::json::array({name_of(robot, c.module_a), name_of(robot, c.module_b)})},
                            {"depth_m", c.depth_m}});
    nlohmann::json angles = nlohmann::json::array();
    for (double a : h.angles_deg) angles.push_back(clean(a));
    hinges.push_back({{"module", name_of(robot, h.module)},
                      {"lo_deg", clean(h.lo_deg)},
                      {"hi_deg", clean(h.hi_deg)},
                      {"angles_deg", angles},
                      {"collisions", collisions}});
  }
  return {{"collision_free", sweep.collision_free}, {"hinges", hinges}};
}

}  // namespace adam
