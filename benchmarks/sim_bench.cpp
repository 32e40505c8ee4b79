// Simulation throughput (Google Benchmark): Adam, raw ODE and MuJoCo on the same robots,
// one step per iteration. Counters: steps/s and the real-time factor (steps/s * dt).
// `adam bench sim` prints the same comparison as one table.
#include <benchmark/benchmark.h>

#include <memory>

#include "adam/controller.hpp"
#include "adam/sim_measure.hpp"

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

/// The robot with a closed-loop controller (docs/controllers.md): every neuron weight and
/// coupling non-zero, so no input is skipped. Goal of issue 17: the controller costs at most
/// 10 % of a step on the quadruped; compare controller/quadruped_{cpg,neural} with _sine.
adam::RobotSpec with_controller(adam::RobotSpec r, adam::ControllerKind kind) {
  r.set_controller(kind);
  for (std::size_t i = 0; i < r.size(); ++i) {
    adam::HingeParams& p = r.params(i);
    p.cpg_coupling = 1;
    p.cpg_phase_bias_deg = 90;
    p.cpg_feedback = 0.5;
    p.neuron_tau_s = 0.1;
    p.neuron_bias = 0.1;
    for (std::size_t k = 0; k < p.neuron_weights.size(); ++k) p.neuron_weights[k] = 0.1 * static_cast<double>(k % 5) - 0.2;
    p.neuron_weights[adam::kInOscillator] = 2;
  }
  return r;
}

/// The CPG with no coupling and no feedback drives each hinge along the sine's own path (to
/// 1e-9 rad, tests/sim/controller_test.cpp), so the gait, its contacts and the solver's work
/// are the sine's: set against controller/ROBOT_sine, the difference is what a closed-loop
/// controller adds to a whole step, its sensing (ODE getters, contact flags, the IMU) included.
adam::RobotSpec uncoupled_cpg(adam::RobotSpec r) {
  r.set_controller(adam::ControllerKind::Cpg);
  for (std::size_t i = 0; i < r.size(); ++i) {
    adam::HingeParams& p = r.params(i);
    p.cpg_coupling = 0;
    p.cpg_phase_bias_deg = 0;
    p.cpg_feedback = 0;
  }
  return r;
}

/// The controller's own work per physics step, without the world: a control update every
/// second step (50 Hz at dt 0.01 s, fed the sensors of a resting robot) and every powered
/// hinge's target at every step. Set against adam/ROBOT's step time, this is the share of a
/// step the controller costs apart from the sensing (a few ODE getters per hinge).
void controller_only(benchmark::State& state, const adam::RobotSpec& robot) {
  const adam::SimulationOptions opt = adam::default_simulation_options();
  const adam::SimModel model = adam::compile(robot, adam::place(robot), opt);
  auto c = adam::Controller::make(robot, model);
  adam::Sensors s = adam::Sensors::for_model(model);
  std::int64_t k = 0;
  double sum = 0;
  for (auto _ : state) {
    const double t = 0.01 * static_cast<double>(k);
    if (k % 2 == 0) {
      s.t_s = t;
      c->step(s);
    }
    for (int j : c->powered()) sum += c->target_rad(j, t);
    ++k;
  }
  benchmark::DoNotOptimize(sum);
}

const int kRegistered = [] {
  for (const auto& [name, robot] : benchmark_robots()) {
    benchmark::RegisterBenchmark(("adam/" + name).c_str(), run<AdamWorld>, robot);
    benchmark::RegisterBenchmark(("raw_ode/" + name).c_str(), run<adam::bench::RawOdeWorld>, robot);
    benchmark::RegisterBenchmark(("mujoco/" + name).c_str(), run<adam::bench::MujocoWorld>, robot);
    if (name == "quadruped" || name == "worm10") {
      benchmark::RegisterBenchmark(("controller/" + name + "_sine").c_str(), run<AdamWorld>, robot);
      benchmark::RegisterBenchmark(("controller/" + name + "_cpg").c_str(), run<AdamWorld>,
                                   with_controller(robot, adam::ControllerKind::Cpg));
      benchmark::RegisterBenchmark(("controller/" + name + "_neural").c_str(), run<AdamWorld>,
                                   with_controller(robot, adam::ControllerKind::Neural));
      benchmark::RegisterBenchmark(("controller/" + name + "_cpg_uncoupled").c_str(), run<AdamWorld>,
                                   uncoupled_cpg(robot));
      benchmark::RegisterBenchmark(("controller_only/" + name + "_cpg").c_str(), controller_only,
                                   with_controller(robot, adam::ControllerKind::Cpg));
      benchmark::RegisterBenchmark(("controller_only/" + name + "_neural").c_str(), controller_only,
                                   with_controller(robot, adam::ControllerKind::Neural));
    }
  }
  return 0;
}();

}  // namespace

BENCHMARK_MAIN();
