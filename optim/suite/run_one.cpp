// The suite's cells: its tasks and methods, and one (task, method, seed) run with its
// anytime curve and held-out scores (run_one()). pagmo2's algorithms are the peers.
#include "adam/suite.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/algorithms/de.hpp>
#include <pagmo/algorithms/pso.hpp>
#include <pagmo/algorithms/sade.hpp>
#include <pagmo/algorithms/xnes.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <stdexcept>

#include "adam/evolution_run.hpp"
#include "adam/fidelity.hpp"
#include "adam/refine.hpp"
#include "adam/script.hpp"
#include "adam/splitmix.hpp"
#include "adam/suite_ga.hpp"
#include "adam/terrain.hpp"
#include "detail/records.hpp"

namespace adam::suite {
namespace {

/// The best-so-far curve of a run, stopping at the budget, with a copy of the best-so-far
/// robot at each held-out budget.
struct Curve {
  int budget;
  std::vector<int> checkpoints;  ///< heldout_budgets(budget)
  std::vector<double> best;
  RobotSpec best_robot;
  int best_id = -1;  ///< counts improvements: equal ids, the same robot
  struct Snapshot {
    RobotSpec robot;
    int id;
  };
  std::vector<Snapshot> snapshots;  ///< [checkpoint]
  bool full() const { return static_cast<int>(best.size()) >= budget; }
  /// Records a score; `robot()` makes the candidate's robot, called only when it improves.
  template <class MakeRobot>
  void add(double f, MakeRobot&& robot) {
    if (full()) return;
    if (best.empty() || f > best.back()) {
      best_robot = robot();
      ++best_id;
    }
    best.push_back(best.empty() ? f : std::max(best.back(), f));
    snap();
  }
  /// A run that stopped early keeps its best up to the budget.
  void pad() {
    while (!full()) best.push_back(best.back());
    snap();
  }
  void snap() {
    while (snapshots.size() < checkpoints.size() &&
           checkpoints[snapshots.size()] <= static_cast<int>(best.size()))
      snapshots.push_back({best_robot, best_id});
  }
};

/// Thrown inside pagmo's loop to end an interrupted run, and to cut a peer at its budget
/// (its generations would overshoot it: the evaluations past the budget are never run).
struct Stopped {};
struct BudgetSpent {};

/// pagmo user-defined problem: minimise minus the fitness; every evaluation is recorded.
struct PagmoProblem {
  const std::atomic<bool>* stop = nullptr;
  const RobotSpec* robot = nullptr;
  const ParameterMap* map = nullptr;
  const RefineOptions* options = nullptr;
  Curve* curve = nullptr;
  pagmo::vector_double fitness(const pagmo::vector_double& x) const {
    if (stop && stop->load()) throw Stopped{};
    if (curve->full()) throw BudgetSpent{};
    const RefineEval e = evaluate_candidate(*robot, *map, x, *options);
    curve->add(e.fitness, [&] { return map->decode(*robot, x); });
    return {-e.fitness};
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const { return {map->lower(), map->upper()}; }
};

/// pagmo2's algorithm of a peer method, with the settings docs/suite.md gives; `gens` is more
/// than the budget needs (the budget cuts the run).
pagmo::algorithm pagmo_algorithm(const std::string& method, unsigned gens, unsigned seed) {
  if (method == "pagmo_cmaes")  // pagmo's defaults, sigma0 0.5, force_bounds
    return pagmo::algorithm(pagmo::cmaes(gens, -1, -1, -1, -1, 0.5, 1e-6, 1e-6, false, true, seed));
  if (method == "pagmo_xnes")  // pagmo's defaults (learning rates from the dimension), sigma0 0.5, force_bounds
    return pagmo::algorithm(pagmo::xnes(gens, -1, -1, -1, 0.5, 1e-6, 1e-6, false, true, seed));
  if (method == "pagmo_sade")  // jDE adaptation (variant_adptv 1) of DE/rand/1/exp (variant 2)
    return pagmo::algorithm(pagmo::sade(gens, 2, 1, 1e-6, 1e-6, false, seed));
  if (method == "pagmo_de")  // F 0.8, CR 0.9, DE/rand/1/exp
    return pagmo::algorithm(pagmo::de(gens, 0.8, 0.9, 2, 1e-6, 1e-6, seed));
  if (method == "pagmo_pso")  // canonical constriction PSO (variant 5), lbest ring of 4 neighbours
    return pagmo::algorithm(pagmo::pso(gens, 0.7298, 2.05, 2.05, 0.5, 5, 2, 4, false, seed));
  throw std::invalid_argument("unknown pagmo method " + method);
}

/// Individuals of a peer's population: CMA-ES and xNES 4 + floor(3 ln n) (their default
/// lambda), DE, SADE and PSO 10 (SADE needs 7 at least; more would leave few generations).
unsigned pagmo_population(const std::string& method, std::size_t dimension) {
  if (method == "pagmo_cmaes" || method == "pagmo_xnes")
    return 4u + static_cast<unsigned>(std::floor(3.0 * std::log(static_cast<double>(dimension))));
  return 10u;
}

/// A point drawn uniformly in the map's bounds.
std::vector<double> uniform_point(const ParameterMap& map, SplitMix64& rng) {
  const std::vector<double> lo = map.lower(), hi = map.upper();
  std::vector<double> x(map.dimension());
  for (std::size_t k = 0; k < x.size(); ++k) x[k] = rng.uniform(lo[k], hi[k]);
  return x;
}

}  // namespace

namespace detail {

RefineOptions base_options(const Task& task, std::uint64_t seed, const SimulationOptions& simulation) {
  RefineOptions o;
  o.seed = seed;
  o.simulation = simulation;
  o.simulation.time_s = task.time_s;
  if (task.target_distance_m > 0) o.simulation.target_distance_m = task.target_distance_m;
  if (!task.terrain.empty()) parse_terrain(task.terrain, o.simulation.terrain, o.simulation.terrain_height_m);
  // Every seed of the suite draws its own trials (deterministic methods too).
  o.simulation.trial_seed = run_trial_seed(simulation.trial_seed, seed);
  return o;
}

}  // namespace detail

std::vector<Task> default_tasks(const std::string& data_dir, double time_s) {
  std::vector<Task> t = {
      {"quad_phase", data_dir + "/quadruped.adam", "phase", time_s, 0, ""},
      {"quad_phase_amp", data_dir + "/quadruped.adam", "phase,amplitude", time_s, 0, ""},
      {"worm_phase", data_dir + "/worm.adam", "phase", time_s, 0, ""},
      {"evolved_phase", data_dir + "/evolved.adam", "phase", time_s, 0, ""},
      {"champion_phase", data_dir + "/champion.adam", "phase", time_s, 0, ""},
      {"quad_full", data_dir + "/quadruped.adam", "phase,amplitude,frequency", time_s, 0, ""},
  };
  return t;
}

std::vector<Task> closed_loop_tasks(const std::string& data_dir, double time_s) {
  struct Controller {
    const char* name;
    const char* script;
    const char* params;
  };
  // The sine tunes its oscillators, the CPG its couplings (with their phase biases) and touch
  // feedback on top of the same oscillators, the CTRNN its biases and weights.
  const Controller controllers[] = {{"sine", "snake.adam", "phase,amplitude"},
                                    {"cpg", "cpg_snake.adam", "couplings,feedback"},
                                    {"neural", "neural_snake.adam", "weights"}};
  std::vector<Task> t;
  for (const char* env : {"directed", "rough", "flat"})
    for (const Controller& c : controllers) {
      Task task{std::string(env) + "_" + c.name, data_dir + "/" + c.script, c.params, time_s, 0, ""};
      if (std::string(env) == "directed") task.target_distance_m = 20;
      if (std::string(env) == "rough") task.terrain = "rough:0.6";
      t.push_back(task);
    }
  return t;
}

std::vector<std::string> default_methods() {
  std::vector<std::string> m = refine_algorithms();
  m.push_back("ga");
  m.push_back("random");
  for (const char* p : {"pagmo_cmaes", "pagmo_xnes", "pagmo_sade", "pagmo_de", "pagmo_pso"}) m.push_back(p);
  return m;
}

std::vector<int> heldout_budgets(int budget) {
  std::vector<int> out;
  for (long decade = 1; decade <= budget; decade *= 10)
    for (long step : {1, 2, 5})
      if (decade * step <= budget) out.push_back(static_cast<int>(decade * step));
  if (out.empty() || out.back() != budget) out.push_back(budget);
  return out;
}

std::vector<int> report_budgets(int budget) {
  std::vector<int> out;
  for (int b : {50, 100, 200, 500})
    if (b <= budget) out.push_back(b);
  if (out.empty() || out.back() != budget) out.push_back(budget);
  return out;
}

std::uint64_t run_trial_seed(std::uint64_t trial_seed, std::uint64_t run_seed) { return trial_seed + run_seed - 1; }

RunRecord run_one(const Task& task, const std::string& method, std::uint64_t seed, int budget,
                  const SimulationOptions& simulation, const std::atomic<bool>* stop) {
  auto stopped = [stop] { return stop && stop->load(); };
  if (budget < 1) throw std::invalid_argument("run_one: expected a budget >= 1, got " + std::to_string(budget));
  const auto t0 = std::chrono::steady_clock::now();
  const RobotSpec robot = load_robot(task.script);
  const ParameterMap map(robot, parse_tuned_params(task.params));
  RefineOptions o = detail::base_options(task, seed, simulation);
  RunRecord rec;
  rec.task = task.name;
  rec.method = method;
  rec.seed = seed;
  Curve curve{budget, heldout_budgets(budget), {}, robot, -1, {}};
  auto decoded = [&](const std::vector<double>& x) { return [&map, &robot, &x] { return map.decode(robot, x); }; };
  if (stopped()) {  // stopped before it began (a cancelled MPI job): nothing evaluated
    rec.status = kInterrupted;
    return rec;
  }
  rec.start_fitness = evaluate_candidate(robot, map, map.encode(robot), o).fitness;

  if (method == "random") {
    SplitMix64 rng(seed * 0x2545F4914F6CDD1Dull + 1);
    curve.add(rec.start_fitness, [&] { return robot; });  // the start point is the first sample, as for every method
    while (!curve.full() && !stopped()) {
      const std::vector<double> x = uniform_point(map, rng);
      curve.add(evaluate_candidate(robot, map, x, o).fitness, decoded(x));
    }
    rec.status = "BUDGET";
  } else if (method.rfind("pagmo_", 0) == 0) {
    // The whole of pagmo's part is inside the try: pushing the first individuals evaluates them.
    try {
      PagmoProblem udp{stop, &robot, &map, &o, &curve};
      pagmo::problem prob(udp);
      const unsigned size = pagmo_population(method, map.dimension());
      // The start point is the first individual, the others are uniform in the bounds.
      pagmo::population pop(prob, 0u, static_cast<unsigned>(seed));
      pop.push_back(map.encode(robot));
      SplitMix64 rng(seed * 0x9E3779B97F4A7C15ull + 7);
      for (unsigned i = 1; i < size; ++i) pop.push_back(uniform_point(map, rng));
      pagmo::algorithm algo = pagmo_algorithm(method, static_cast<unsigned>(budget), static_cast<unsigned>(seed));
      algo.evolve(pop);
      rec.status = curve.full() ? "BUDGET" : "CONVERGED";
    } catch (const Stopped&) {
      rec.status = kInterrupted;
    } catch (const BudgetSpent&) {
      rec.status = "BUDGET";
    }
  } else if (method == "ga") {
    rec.status = run_restricted_ga(
        robot, task.params, seed, o.simulation,
        [&](double f, const RobotSpec& r) {
          curve.add(f, [&r] { return r; });
          return !curve.full();
        },
        stop);
  } else {
    o.algorithm = method;
    o.max_evals = budget;
    o.stop = stop;
    const RefineResult r = refine(robot, map, o);
    for (const RefineEval& e : r.trace) curve.add(e.fitness, decoded(e.x));
    rec.status = r.status;
  }
  if (stopped() && !curve.full()) rec.status = kInterrupted;  // cut short: not a result
  if (curve.best.empty()) curve.add(rec.start_fitness, [&] { return robot; });
  curve.pad();
  rec.best = std::move(curve.best);
  rec.robot = write_robot(curve.best_robot);
  // Held-out scores of the best-so-far robot at each held-out budget: trials no training
  // evaluation of this seed saw (the same for every method of the seed), their median.
  if (rec.status != kInterrupted) {
    RefineOptions h = o;
    h.simulation = held_out_median(o.simulation);
    int scored_id = -2;
    double score = 0;
    for (std::size_t i = 0; i < curve.snapshots.size(); ++i) {
      if (stopped()) {
        rec.status = kInterrupted;
        break;
      }
      const Curve::Snapshot& snap = curve.snapshots[i];
      if (snap.id != scored_id) {
        score = evaluate_robot(snap.robot, map.moves_geometry(), h).fitness;
        scored_id = snap.id;
      }
      rec.heldout.emplace_back(curve.checkpoints[i], score);
    }
  }
  rec.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return rec;
}

}  // namespace adam::suite
