// The tree GA with the structure frozen and only the problem's parameters evolving (`adam
// evolve --evolve ...`), as a continuous algorithm: the suite's "ga".
#include "adam/fitness.hpp"
#include "adam/protocol.hpp"
#include "adam/tree_ga.hpp"
#include "adam/validation.hpp"
#include "algorithms/families.hpp"

namespace adam::algorithms {
namespace {

// Settings of the restricted GA: a population of 20 and a mutation rate of 0.1 per value.
// The seed's default rate (0.01) is meant for whole robots with dozens of values; with three
// to seven values it would leave most robots unchanged.
constexpr int kPopulation = 20;
constexpr double kMutationRate = 0.1;
/// A generation whose every child the gate refuses simulates nothing: this many in a row stall.
constexpr int kIdleGenerationsToStall = 100;

/// The protocol's fitness of the problem's simulation: progress towards the target when the
/// task has one, else the planar distance (default_fitness), as every other method scores
/// it. Until 2026-12-21 the GA scored planar distance on directed tasks too.
const FitnessFunction& ga_fitness(const ContinuousProblem& problem) {
  return find_fitness(default_fitness(problem.options().simulation));
}

/// The GA's score of a simulated robot: the problem's objective, else ga_fitness(); an
/// invalid robot scores the penalty.
RefineEval ga_eval(const ContinuousProblem& problem, const RobotSpec& robot, const SimResult& sim) {
  const RefineOptions& o = problem.options();
  RefineEval e;
  e.valid = sim.valid;
  if (!sim.valid) e.reason = sim.reason.empty() ? "simulation failed" : sim.reason;
  e.fitness = !sim.valid ? o.penalty : o.objective ? o.objective(sim) : score(ga_fitness(problem), sim);
  // The map's coordinates of the robot (the GA also moves the reference phase: x says less).
  e.x = problem.map().encode(robot);
  return e;
}

class RestrictedGa final : public ContinuousAlgorithm {
 public:
  std::string name() const override { return "ga"; }

 protected:
  std::string search(const ContinuousProblem& problem, Evaluator& evaluator, std::uint64_t seed) const override {
    const SimulationOptions& simulation = problem.options().simulation;
    GaSettings s;
    s.population_size = kPopulation;
    // The map's parameters, groups already expanded by parse_tuned_params (kGeneGroups).
    s.operators.mask = GeneMask::parameters_only(problem.map().params());
    s.operators.mutation_rate = kMutationRate;
    s.seed_robot = problem.start();
    const TreeGA ga(s);
    long simulated = 0;
    PlacementOptions popt;
    popt.cube_size_m = simulation.cube_size_m;
    ValidationOptions vopt;
    vopt.stop_at_first = true;
    const RobotProblem robots(
        [popt, vopt](const RobotSpec& r) { return validate(r, popt, vopt).valid; },
        [&](const std::vector<RobotSpec>& batch) {
          std::vector<SimResult> out;
          out.reserve(batch.size());
          for (const RobotSpec& r : batch) {
            if (evaluator.done()) {  // budget spent or interrupted: not simulated
              SimResult none;
              none.valid = false;
              none.reason = "not simulated";
              out.push_back(none);
              continue;
            }
            out.push_back(simulate_trials(r, simulation, problem.options().trial_threads));
            ++simulated;
            evaluator.record(ga_eval(problem, r, out.back()), r, out.back());
          }
          return out;
        },
        ga_fitness(problem));
    Population pop = ga.initial_population(robots, seed);
    for (int idle = 0; !evaluator.spent();) {
      if (evaluator.stopped()) return "FORCED_STOP";
      const long before = simulated;
      pop = ga.evolve(std::move(pop), robots);
      idle = simulated == before ? idle + 1 : 0;
      if (idle >= kIdleGenerationsToStall) return "STALLED";
    }
    return "BUDGET";
  }
};

}  // namespace

std::unique_ptr<ContinuousAlgorithm> make_restricted_ga(const std::string&) { return std::make_unique<RestrictedGa>(); }

}  // namespace adam::algorithms
