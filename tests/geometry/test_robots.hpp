// Helpers shared by the geometry tests.
#pragma once

#include <string>

#include "adam/robot_spec.hpp"

namespace adam::test {

/// A module for RobotSpec::from_modules: attached AT `at` of `parent` WITH `with`.
inline Module mod(const std::string& name, int parent = -1, Face at = kDefaultAtFace, Face with = kDefaultWithFace,
                  Orientation orient = Orientation::N, double init_deg = 0.0) {
  Module m;
  m.name = name;
  m.parent = parent;
  m.at = at;
  m.with = with;
  m.orient = orient;
  m.params.init_angle_deg = init_deg;
  return m;
}

}  // namespace adam::test
