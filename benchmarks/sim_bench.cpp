// Simulation throughput (Google Benchmark): Adam, raw ODE and MuJoCo on the same robots,
// one step per iteration. Counters: steps/s and the real-time factor (steps/s * dt).
// `adam bench sim` prints the same comparison as one table.
#include <benchmark/benchmark.h>

#include <memory>

#include "sim_measure.hpp"

namespace {

using adam::bench::benchmark_robots;

template <class World>
void run(benchmark::State& state, const adam::RobotSpec& robot) {
  const adam::SimulationOptions opt = adam::default_simulation_options();
  constexpr int kStepsPerWorld = 1000;  // 10 s of simulated time, then a fresh world
  auto world = std::make_unique<World>(robot, opt);
  int steps = 0;
  for (auto _ : state) {
    if (steps == kStepsPerWorld) {
      state.PauseTiming();
      world = std::make_unique<World>(robot, opt);
      steps = 0;
      state.ResumeTiming();
    }
    world->step();
    ++steps;
  }
  state.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["rtf"] = benchmark::Counter(static_cast<double>(state.iterations()) * opt.dt_s, benchmark::Counter::kIsRate);
}

struct AdamWorld {
  AdamWorld(const adam::RobotSpec& r, const adam::SimulationOptions& o) : sim(r, adam::place(r), o) {}
  void step() { sim.step(); }
  adam::Simulation sim;
};

const int kRegistered = [] {
  for (const auto& [name, robot] : benchmark_robots()) {
    benchmark::RegisterBenchmark(("adam/" + name).c_str(), run<AdamWorld>, robot);
    benchmark::RegisterBenchmark(("raw_ode/" + name).c_str(), run<adam::bench::RawOdeWorld>, robot);
    benchmark::RegisterBenchmark(("mujoco/" + name).c_str(), run<adam::bench::MujocoWorld>, robot);
  }
  return 0;
}();

}  // namespace

BENCHMARK_MAIN();
