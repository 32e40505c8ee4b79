// Evolution throughput (issue 5): evaluations per second at 1 and 2 workers on a fixed
// population, and the share of an evolution's wall time spent outside the simulation.
//
//   adam_evolve_bench [--pop N] [--time T] [--repeats R] [--generations G] [--seed S]
//
// Part 1 builds N valid random robots (the GA's initialisation, FCL-gated) once and times
// evaluate_many on them with 1 and 2 workers, R times each (the best of R is reported, as
// the machine is shared). It checks that both worker counts give bit-identical results.
// Part 2 runs a real evolution (population N, G generations, 2 workers, output folder in
// /tmp) and reports the time inside the evaluator against the run's wall time.
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "adam/evaluation.hpp"
#include "adam/evolution_run.hpp"
#include "adam/genetic_operators.hpp"
#include "adam/validation.hpp"

namespace {

double seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// CPU time of the whole process (all threads), seconds.
double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

}  // namespace

int main(int argc, char** argv) {
  int pop = 40, repeats = 3, generations = 5;
  double time_s = 10.0;
  std::uint64_t seed = 1;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--pop") pop = std::atoi(argv[i + 1]);
    else if (a == "--time") time_s = std::atof(argv[i + 1]);
    else if (a == "--repeats") repeats = std::atoi(argv[i + 1]);
    else if (a == "--generations") generations = std::atoi(argv[i + 1]);
    else if (a == "--seed") seed = std::strtoull(argv[i + 1], nullptr, 10);
    else {
      std::cerr << "usage: adam_evolve_bench [--pop N] [--time T] [--repeats R] [--generations G] [--seed S]\n";
      return 2;
    }
  }
  using namespace adam;

  // Part 1: a fixed population.
  const std::vector<RobotSpec> robots = valid_random_robots(pop, seed);
  std::size_t modules = 0;
  for (const RobotSpec& r : robots) modules += r.size();
  SimulationOptions sim = default_simulation_options();
  sim.time_s = time_s;
  std::vector<SimResult> reference;
  double best_time[3] = {0, 1e300, 1e300};
  double cpu_per_wall[3] = {0, 0, 0};  // of the best repetition: ~w when w cores were free
  bool identical = true;
  for (int rep = 0; rep < repeats; ++rep) {
    for (int w : {1, 2}) {
      const auto t0 = std::chrono::steady_clock::now();
      const double c0 = cpu_seconds();
      const std::vector<SimResult> res = evaluate_many(robots, sim, w);
      const double wall = seconds(t0);
      if (wall < best_time[w]) {
        best_time[w] = wall;
        cpu_per_wall[w] = (cpu_seconds() - c0) / wall;
      }
      if (reference.empty()) reference = res;
      for (std::size_t i = 0; i < res.size(); ++i) identical &= res[i].state_hash == reference[i].state_hash;
    }
  }
  const double e1 = pop / best_time[1], e2 = pop / best_time[2];
  // Load balance: the slowest single robot bounds the 2-worker time from below.
  double sum = 0, slowest = 0;
  for (const SimResult& r : reference) sum += r.wall_time_s, slowest = std::max(slowest, r.wall_time_s);
  const double balance_bound = sum / std::max(sum / 2, slowest);
  std::printf("fixed population: %d robots, %.2f modules on average, %.1f s simulated each, best of %d\n", pop,
              static_cast<double>(modules) / pop, time_s, repeats);
  std::printf("  1 worker : %8.2f evaluations/s (%.3f s, %.2f CPU-s per s)\n", e1, best_time[1], cpu_per_wall[1]);
  std::printf("  2 workers: %8.2f evaluations/s (%.3f s, %.2f CPU-s per s)  speed-up %.2fx (goal >= 1.8x)\n", e2,
              best_time[2], cpu_per_wall[2], e2 / e1);
  std::printf("  load-balance bound on the speed-up (slowest robot %.3f s of %.3f s): %.2fx\n", slowest, sum,
              balance_bound);
  if (cpu_per_wall[2] < 1.8)
    std::printf("  note: 2 workers got only %.2f CPU-s per s: the machine is busy, the speed-up is not meaningful\n",
                cpu_per_wall[2]);
  std::printf("  results identical at 1 and 2 workers: %s\n", identical ? "yes" : "NO");

  // Part 2: overhead of the GA and its bookkeeping in a real run.
  RunSettings s;
  s.ga.population_size = pop;
  s.simulation.time_s = time_s;
  s.generations = generations;
  s.seed = seed;
  s.threads = 2;
  RunControl c;
  c.out_dir = (std::filesystem::temp_directory_path() / "adam_evolve_bench").string();
  c.force = true;
  const RunResult r = run_evolution(s, c);
  const double outside = r.wall_s - r.sim_wall_s;
  std::printf("evolution: population %d, %d generations, %lld evaluations, 2 workers, output to %s\n", pop,
              generations, static_cast<long long>(r.population.evaluations), c.out_dir.c_str());
  std::printf("  wall %.3f s, in the evaluator %.3f s, outside %.4f s = %.2f%% (goal < 2%%)\n", r.wall_s, r.sim_wall_s,
              outside, 100.0 * outside / r.wall_s);
  return identical ? 0 : 1;
}
