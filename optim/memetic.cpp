#include "adam/memetic.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "adam/continuous_algorithm.hpp"
#include "adam/parallel.hpp"
#include "adam/refine.hpp"
#include "adam/rng.hpp"
#include "adam/script.hpp"
#include "adam/selection.hpp"

namespace adam {
namespace {

/// NLopt's seed for one refinement: the run's seed, the generation and the rank mixed, so
/// that refinements differ from each other but not between runs, threads or resumes.
std::uint64_t refine_seed(std::uint64_t run_seed, std::int64_t generation, int rank) {
  Rng mix(run_seed ^ (static_cast<std::uint64_t>(generation) * 0x9E3779B97F4A7C15ull) ^
          (static_cast<std::uint64_t>(rank) << 48));
  return mix.next();
}

struct Job {
  int index = 0;  ///< into pop.individuals
  std::optional<ParameterMap> map;  ///< empty: nothing to tune
  MemeticRow row;
  RefineResult result;
  bool ran = false;
};

void run_job(Job& job, const Individual& ind, const MemeticSettings& s, const SimulationOptions& simulation,
             const FitnessFunction& fitness, std::uint64_t seed, const std::atomic<bool>* stop) {
  RefineOptions o;
  o.algorithm = s.algorithm;
  o.max_evals = s.evals;
  o.seed = seed;
  o.simulation = simulation;
  o.stop = stop;
  const FitnessFunction* f = &fitness;
  o.objective = [f](const SimResult& r) { return score(*f, r); };
  job.result = refine(ind.robot, *job.map, o);
  job.ran = true;
  job.row.evaluations = job.result.evaluations;
  job.row.status = job.result.status;
}

}  // namespace

std::string MemeticSettings::check() const {
  if (!enabled()) return {};
  const auto& algos = continuous_algorithm_names();
  if (std::find(algos.begin(), algos.end(), algorithm) == algos.end()) {
    std::string all;
    for (const auto& a : algos) all += (all.empty() ? "" : ", ") + a;
    return "refine: expected one of " + all + ", got '" + algorithm + "'";
  }
  if (evals < 1) return "refine-evals: expected >= 1, got " + std::to_string(evals);
  if (every < 1) return "refine-every: expected >= 1, got " + std::to_string(every);
  if (top < 1) return "refine-top: expected >= 1, got " + std::to_string(top);
  try {
    if (parse_tuned_params(params).empty()) return "refine-params: expected at least one parameter";
  } catch (const std::invalid_argument& e) {
    return std::string("refine-params: ") + e.what();
  }
  return {};
}

MemeticStep refine_population(Population& pop, const MemeticSettings& s, const SimulationOptions& simulation,
                              const FitnessFunction& fitness, int threads, const std::atomic<bool>* stop) {
  if (const std::string e = s.check(); !e.empty()) throw std::invalid_argument(e);
  MemeticStep step;
  if (!s.enabled()) return step;
  const std::vector<TunedParam> params = parse_tuned_params(s.params);

  const std::vector<int> order = rank_order(pop);
  std::vector<Job> jobs;
  auto refined_before = [&pop](const RobotSpec& robot) {
    return std::find(pop.refined.begin(), pop.refined.end(), robot_key(robot)) != pop.refined.end();
  };
  for (int r = 0; r < static_cast<int>(order.size()) && static_cast<int>(jobs.size()) < s.top; ++r) {
    const Individual& ind = pop.individuals[static_cast<std::size_t>(order[static_cast<std::size_t>(r)])];
    if (!ind.evaluated || !ind.valid) break;  // fittest first: the rest are invalid too
    if (refined_before(ind.robot)) continue;
    bool twin = false;  // the same robot twice in the population: refine it once
    for (const Job& j : jobs) twin = twin || pop.individuals[static_cast<std::size_t>(j.index)].robot == ind.robot;
    if (twin) continue;
    Job job;
    job.index = order[static_cast<std::size_t>(r)];
    job.row.generation = pop.generation;
    job.row.rank = r + 1;
    jobs.push_back(std::move(job));
  }

  // Robots with nothing to tune are skipped here, before any thread starts.
  std::vector<Job*> runnable;
  for (Job& job : jobs) {
    const Individual& ind = pop.individuals[static_cast<std::size_t>(job.index)];
    job.row.before = job.row.after = ind.fitness;
    try {
      job.map.emplace(ind.robot, params);
      runnable.push_back(&job);
    } catch (const std::invalid_argument& e) {
      job.row.status = std::string("skipped: ") + e.what();
    }
  }

  // An exception of one job (it had none to catch on its own thread before) reaches the
  // caller after every thread ended.
  parallel_for(runnable.size(), threads, [&](std::size_t i) {
    Job& job = *runnable[i];
    run_job(job, pop.individuals[static_cast<std::size_t>(job.index)], s, simulation, fitness,
            refine_seed(pop.seed, pop.generation, job.row.rank), stop);
  });

  for (Job& job : jobs) {
    if (job.ran && job.result.status == "FORCED_STOP") step.interrupted = true;
    Individual& ind = pop.individuals[static_cast<std::size_t>(job.index)];
    if (job.ran) pop.refined.push_back(robot_key(ind.robot));
    pop.evaluations += job.row.evaluations;
    pop.evaluated_last += job.row.evaluations;
    const std::optional<SimResult>& best = job.result.best_result;
    if (job.ran && best && best->valid && job.result.best_fitness > ind.fitness) {
      ind.robot = job.result.best_robot;
      ind.fitness = job.result.best_fitness;
      ind.distance_m = best->valid ? best->fitness : 0.0;
      ind.energy_j = best->energy_j;
      ind.head_end = best->head_end;
      ind.state_hash = best->state_hash;
      ind.born = pop.generation;
      job.row.after = ind.fitness;
      job.row.improved = true;
      pop.refined.push_back(robot_key(ind.robot));
      if (pop.best_generation < 0 || ind.fitness > pop.best.fitness) {
        pop.best = ind;
        pop.best_generation = pop.generation;
      }
    }
    step.rows.push_back(job.row);
  }
  return step;
}

std::uint64_t robot_key(const RobotSpec& robot) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (const unsigned char c : write_robot(robot)) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  return h;
}

const char* memetic_csv_header() { return "generation,rank,before,after,evaluations,improved,status"; }

std::string memetic_csv_row(const MemeticRow& r) {
  std::string status = r.status;
  std::replace(status.begin(), status.end(), ',', ';');
  std::replace(status.begin(), status.end(), '\n', ' ');
  std::ostringstream o;
  o << r.generation << ',' << r.rank << ',' << format_number(r.before) << ',' << format_number(r.after) << ','
    << r.evaluations << ',' << (r.improved ? 1 : 0) << ',' << status << '\n';
  return o.str();
}

}  // namespace adam
