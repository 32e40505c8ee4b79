// The FCL gate against the simulation it protects (issue 3's goal): placing and validating
// a 30-module robot must cost under 1 % of simulating it for 20 s. Both are measured in the
// same run, interleaved, so that the machine's load cancels in the ratio.
//
//   build/benchmarks/adam_gate_bench [--repeats R]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "adam/placement.hpp"
#include "adam/simulation.hpp"
#include "adam/validation.hpp"
#include "detail/random_robot.hpp"

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  int repeats = 5;
  for (int i = 1; i < argc; ++i)
    if (std::strcmp(argv[i], "--repeats") == 0 && i + 1 < argc) repeats = std::max(1, std::atoi(argv[++i]));
  using adam::detail::RandomShape;
  struct Case {
    const char* name;
    adam::RobotSpec robot;
  };
  std::vector<Case> cases;
  cases.push_back({"worm30", adam::detail::random_valid_robot(30, 11, RandomShape::Worm)});
  cases.push_back({"branched30", adam::detail::random_valid_robot(30, 12, RandomShape::Branched)});
  // Powered hinges everywhere, so that the simulation does real work.
  for (auto& c : cases)
    for (std::size_t i = 0; i < c.robot.size(); ++i) {
      adam::HingeParams& p = c.robot.params(i);
      p.powered = true;
      p.amplitude_deg = 30;
      p.phase_deg = 30.0 * static_cast<double>(i % 12);
    }
  adam::SimulationOptions sim = adam::default_simulation_options();
  sim.time_s = 20;
  std::printf("%-11s %7s %14s %14s %10s\n", "robot", "modules", "gate_us", "simulate_ms", "gate/sim");
  for (const Case& c : cases) {
    std::vector<double> gate, run;
    for (int r = 0; r < repeats; ++r) {
      const int inner = 200;
      auto t0 = std::chrono::steady_clock::now();
      bool valid = true;
      for (int k = 0; k < inner; ++k) valid &= adam::validate(adam::place(c.robot)).valid;
      gate.push_back(seconds_since(t0) / inner);
      if (!valid) {
        std::fprintf(stderr, "%s: the robot is not valid\n", c.name);
        return 1;
      }
      t0 = std::chrono::steady_clock::now();
      const adam::SimResult s = adam::simulate(c.robot, sim);
      run.push_back(seconds_since(t0));
      if (!s.valid) std::fprintf(stderr, "%s: simulation invalid (%s)\n", c.name, s.reason.c_str());
    }
    std::sort(gate.begin(), gate.end());
    std::sort(run.begin(), run.end());
    const double g = gate[gate.size() / 2], s = run[run.size() / 2];
    std::printf("%-11s %7zu %14.1f %14.1f %9.3f%%\n", c.name, c.robot.size(), g * 1e6, s * 1e3, 100.0 * g / s);
  }
  return 0;
}
