// Fixed-work driver for instruction counts: steps one simulator on one benchmark robot a
// given number of times, so that `valgrind --tool=callgrind` (load-independent, unlike the
// clocks of `adam bench sim`) counts the same work for Adam, raw ODE and MuJoCo:
//
//   valgrind --tool=callgrind --toggle-collect=adam_profile_steps_adam
//       build/benchmarks/adam_sim_profile adam worm5 1000
//
// Instructions per step = the collected Ir / steps. Prints the final head-cube position so
// that runs can be compared. A fourth argument sets QuickStep's iterations (Adam, raw ODE).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "adam/script.hpp"
#include "adam/sim_measure.hpp"

namespace {

template <class World>
Eigen::Vector3d run(World& world, int steps) {
  for (int k = 0; k < steps; ++k) world.step();
  return world.head_cube();
}

struct AdamWorld {
  AdamWorld(const adam::RobotSpec& r, const adam::SimulationOptions& o) : sim(r, adam::place(r), o) {}
  void step() {
    if (!sim.step()) {
      std::fprintf(stderr, "run turned invalid: %s\n", sim.invalid_reason().c_str());
      std::exit(1);
    }
  }
  Eigen::Vector3d head_cube() const { return sim.cube_pose(0, 0).position; }
  adam::Simulation sim;
};

}  // namespace

// Not inlined and with a C name, so that callgrind's --toggle-collect can select it.
extern "C" __attribute__((noinline)) void adam_profile_steps_adam(AdamWorld* w, int n, Eigen::Vector3d* out) {
  *out = run(*w, n);
}
extern "C" __attribute__((noinline)) void adam_profile_steps_raw(adam::bench::RawOdeWorld* w, int n,
                                                                 Eigen::Vector3d* out) {
  *out = run(*w, n);
}
extern "C" __attribute__((noinline)) void adam_profile_steps_mujoco(adam::bench::MujocoWorld* w, int n,
                                                                    Eigen::Vector3d* out) {
  *out = run(*w, n);
}

int main(int argc, char** argv) {
  if (argc < 4 || argc > 5) {
    std::fprintf(stderr, "usage: %s adam|raw|mujoco ROBOT STEPS [ITERATIONS]   (ROBOT: worm2..worm50, quadruped)\n",
                 argv[0]);
    return 2;
  }
  const std::string sim = argv[1], name = argv[2];
  const int steps = std::atoi(argv[3]);
  adam::SimulationOptions opt = adam::default_simulation_options();
  if (argc == 5) opt.quick_iterations = std::atoi(argv[4]);  // Adam and raw ODE only
  for (const auto& [n, robot] : adam::bench::benchmark_robots()) {
    if (n != name) continue;
    Eigen::Vector3d head;
    if (sim == "adam") {
      AdamWorld w(robot, opt);
      adam_profile_steps_adam(&w, steps, &head);
    } else if (sim == "raw") {
      adam::bench::RawOdeWorld w(robot, opt);
      adam_profile_steps_raw(&w, steps, &head);
    } else if (sim == "mujoco") {
      adam::bench::MujocoWorld w(robot, opt);
      adam_profile_steps_mujoco(&w, steps, &head);
    } else {
      std::fprintf(stderr, "unknown simulator %s\n", sim.c_str());
      return 2;
    }
    std::printf("%s %s %d steps: head cube %.17g %.17g %.17g\n", sim.c_str(), name.c_str(), steps, head.x(), head.y(),
                head.z());
    return 0;
  }
  std::fprintf(stderr, "unknown robot %s\n", name.c_str());
  return 2;
}
