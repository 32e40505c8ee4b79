#include "adam/suite_ga.hpp"

#include <algorithm>

#include "adam/tree_ga.hpp"
#include "adam/validation.hpp"

namespace adam::suite {

// Settings of the restricted GA in the suite: a population of 20 and a mutation rate of
// 0.1 per value. The seed's default rate (0.01) is meant for whole robots with dozens of
// values; with three to seven values it would leave most robots unchanged.
constexpr int kPopulation = 20;
constexpr double kMutationRate = 0.1;

std::string run_restricted_ga(const RobotSpec& robot, const std::string& params, std::uint64_t seed,
                              const SimulationOptions& simulation, const GaRecord& record,
                              const std::atomic<bool>* stop) {
  GaSettings s;
  s.population_size = kPopulation;
  s.operators.mask = GeneMask::parameters_only(params);
  s.operators.mutation_rate = kMutationRate;
  s.seed_robot = robot;
  const TreeGA ga(s);
  const FitnessFunction& fitness = find_fitness("distance");
  bool more = true;  // false once record() has the budget: the rest of a generation is not simulated
  long simulated = 0;
  PlacementOptions popt;
  popt.cube_size_m = simulation.cube_size_m;
  ValidationOptions vopt;
  vopt.stop_at_first = true;
  const RobotProblem problem(
      [popt, vopt](const RobotSpec& r) { return validate(r, popt, vopt).valid; },
      [&](const std::vector<RobotSpec>& robots) {
        std::vector<SimResult> out;
        out.reserve(robots.size());
        for (const RobotSpec& r : robots) {
          if (!more || (stop && stop->load())) {  // budget spent or interrupted: not simulated
            SimResult none;
            none.valid = false;
            none.reason = "not simulated";
            out.push_back(none);
            continue;
          }
          out.push_back(simulate(r, simulation));
          ++simulated;
          more = record(out.back().valid ? score(fitness, out.back()) : -1.0, r);
        }
        return out;
      },
      fitness);
  Population pop = ga.initial_population(problem, seed);
  // A generation whose every child the gate refuses simulates nothing: 100 in a row stall.
  for (int idle = 0; more; ) {
    if (stop && stop->load()) return "INTERRUPTED";
    const long before = simulated;
    pop = ga.evolve(std::move(pop), problem);
    idle = simulated == before ? idle + 1 : 0;
    if (idle >= 100) return "STALLED";
  }
  return "BUDGET";
}

}  // namespace adam::suite
