// The raw-ODE anchor of `adam bench sim` is a deterministic run: two worlds built one after
// the other step the same way (QuickStep's reordering seeded per world, as Adam seeds each
// Simulation), so the best-of-N timing compares N repeats of one run, not N different runs.
#include "adam/sim_measure.hpp"

#include <gtest/gtest.h>

#include <string>

#include "adam/simulation.hpp"

namespace adam::bench {
namespace {

TEST(RawOdeAnchor, ConsecutiveWorldsAreTheSameRun) {
  SimulationOptions o = default_simulation_options();
  o.stepper = Stepper::Quick;
  for (const auto& [name, robot] : benchmark_robots()) {
    if (name != "worm20" && name != "quadruped") continue;
    Eigen::Vector3d end[2];
    for (int k = 0; k < 2; ++k) {
      RawOdeWorld w(robot, o);
      for (int s = 0; s < 300; ++s) w.step();
      end[k] = w.head_cube();
    }
    EXPECT_EQ(end[0], end[1]) << name << ": the second world did not repeat the first";
  }
}

}  // namespace
}  // namespace adam::bench
