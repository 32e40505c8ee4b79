// Robots shared by the test programs (tests/core, tests/geometry, tests/sim): hand-built modules
// and chains, and the example robots of data/ (the program defines ADAM_DATA_DIR).
#pragma once

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "adam/robot_spec.hpp"
#include "adam/script.hpp"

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

/// A chain of n modules; with `whip`, the last one's hinge whips 120 degrees at 2 Hz with an
/// unlimited servo (fmax 1000, stops at 150 degrees).
inline RobotSpec chain(int n, bool whip) {
  std::vector<Module> ms;
  for (int i = 0; i < n; ++i) ms.push_back(mod("H" + std::to_string(i), i - 1));
  if (whip) {
    HingeParams& p = ms.back().params;
    p.powered = true;
    p.lo_stop_deg = p.hi_stop_deg = 150;
    p.fmax = 1000;
    p.amplitude_deg = 120;
    p.frequency_hz = 2;
  }
  return RobotSpec::from_modules(ms);
}

/// The paths of data/*.adam, sorted (none when there is no data/ folder).
inline std::vector<std::string> data_files() {
  std::vector<std::string> out;
  if (!std::filesystem::is_directory(ADAM_DATA_DIR)) return out;
  for (const auto& e : std::filesystem::directory_iterator(ADAM_DATA_DIR))
    if (e.path().extension() == ".adam") out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

/// The example robot data/NAME (e.g. "worm.adam").
inline RobotSpec data_robot(const std::string& name) { return load_robot(std::string(ADAM_DATA_DIR) + "/" + name); }

}  // namespace adam::test
