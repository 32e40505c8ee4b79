// Fixed-work driver for instruction counts: steps one simulator on one benchmark robot a
// given number of times, so that `valgrind --tool=callgrind` (load-independent, unlike the
// clocks of `adam bench sim`) counts the same work for Adam, raw ODE and MuJoCo:
//
//   valgrind --tool=callgrind --toggle-collect=adam_profile_steps_adam
//       build/benchmarks/adam_sim_profile adam worm5 1000
//
// Instructions per step = the collected Ir / steps. Prints the final head-cube position so
// that runs can be compared. A fourth argument K runs Adam with the sampled energy estimator
// (src/sim/detail/energy_sampling.hpp), a fifth sets QuickStep's iterations (Adam, raw ODE).
//
//   adam_sim_profile energy K FILE...
//
// simulates each robot file for 10 s exactly and with torque samples every K steps and prints
// both energies, the relative error and whether the state hashes agree.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "adam/script.hpp"
#include "sim_measure.hpp"
#include "../src/sim/detail/energy_sampling.hpp"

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

int energy_errors(int k, int argc, char** argv) {
  const adam::SimulationOptions opt = adam::default_simulation_options();
  for (int i = 0; i < argc; ++i) {
    adam::RobotSpec robot;
    try {
      robot = adam::load_robot(argv[i]);
    } catch (const std::exception&) {
      continue;
    }
    const adam::SimResult exact = adam::simulate(robot, opt);
    adam::SimResult est;
    {
      adam::detail::EnergySampling scope(k);
      est = adam::simulate(robot, opt);
    }
    if (!exact.valid) continue;
    std::printf("%s %.17g %.17g %.3e %s\n", argv[i], exact.energy_j, est.energy_j,
                exact.energy_j > 0 ? (est.energy_j - exact.energy_j) / exact.energy_j : 0.0,
                exact.state_hash == est.state_hash && exact.fitness == est.fitness ? "same-dynamics" : "DIFFERENT");
  }
  return 0;
}

int main(int argc, char** argv) {
  if (argc >= 3 && std::string(argv[1]) == "energy") return energy_errors(std::atoi(argv[2]), argc - 3, argv + 3);
  if (argc < 4 || argc > 6) {
    std::fprintf(stderr, "usage: %s adam|raw|mujoco ROBOT STEPS [K [ITERATIONS]]   (ROBOT: worm2..worm50, quadruped)\n",
                 argv[0]);
    return 2;
  }
  const std::string sim = argv[1], name = argv[2];
  const int steps = std::atoi(argv[3]);
  adam::detail::EnergySampling sampling(argc >= 5 ? std::atoi(argv[4]) : 1);
  adam::SimulationOptions opt = adam::default_simulation_options();
  if (argc == 6) opt.quick_iterations = std::atoi(argv[5]);  // Adam and raw ODE only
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
