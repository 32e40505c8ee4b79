// The suite's cells: its tasks and methods, and one (task, method, seed) run with its
// anytime curve and held-out scores (run_one()). The methods, pagmo2's peers among them, are
// continuous_algorithm.hpp's (optim/algorithms/).
#include "adam/suite.hpp"

#include <algorithm>
#include <chrono>
#include <memory>
#include <stdexcept>

#include "adam/continuous_algorithm.hpp"
#include "adam/evolution_run.hpp"
#include "adam/fidelity.hpp"
#include "adam/refine.hpp"
#include "adam/script.hpp"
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

std::vector<std::string> default_methods() { return continuous_algorithm_names(); }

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
  const std::unique_ptr<ContinuousAlgorithm> algorithm = make_continuous_algorithm(method);
  if (stopped()) {  // stopped before it began (a cancelled MPI job): nothing evaluated
    rec.status = kInterrupted;
    return rec;
  }
  rec.start_fitness = evaluate_candidate(robot, map, map.encode(robot), o).fitness;
  const ContinuousProblem problem(robot, map, o);
  rec.status = algorithm->run(problem, budget, seed, stop,
                              [&curve](const RefineEval& e, const RobotSpec& r, const std::optional<SimResult>&) {
                                curve.add(e.fitness, [&r] { return r; });
                              });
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
