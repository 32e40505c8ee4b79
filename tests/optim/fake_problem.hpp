// A cheap deterministic stand-in for the simulation, shared by the GA and search tests:
// the head "travels" a distance that grows with the number of powered hinges and their
// amplitudes.
#pragma once

#include <vector>

#include "adam/robot_spec.hpp"
#include "adam/simulation.hpp"

namespace adam::test {

inline SimResult fake_result(const RobotSpec& r) {
  SimResult s;
  s.valid = true;
  double d = 0;
  for (const Module& m : r.modules())
    if (m.params.powered) d += 1.0 + m.params.amplitude_deg / 180.0;
  s.head_end = {d, 0.5 * d, 0};
  s.energy_j = d;
  return s;
}

inline std::vector<SimResult> fake_batch(const std::vector<RobotSpec>& robots) {
  std::vector<SimResult> out;
  for (const RobotSpec& r : robots) out.push_back(fake_result(r));
  return out;
}

}  // namespace adam::test
