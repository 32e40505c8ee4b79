#include "suite.hpp"
#include "adam/terrain.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/algorithms/de.hpp>
#include <pagmo/algorithms/pso.hpp>
#include <pagmo/algorithms/sade.hpp>
#include <pagmo/algorithms/xnes.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <set>
#include <sstream>
#include <stdexcept>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "adam/evolution_run.hpp"
#include "adam/fidelity.hpp"
#include "adam/parallel.hpp"
#include "adam/progress_line.hpp"
#include "adam/refine.hpp"
#include "adam/script.hpp"
#include "adam/splitmix.hpp"
#include "adam/viewer.hpp"
#include "suite_ga.hpp"
#include "suite_stats.hpp"
#include "adam/xml_escape.hpp"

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

}  // namespace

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

std::uint64_t run_trial_seed(std::uint64_t trial_seed, std::uint64_t run_seed) { return trial_seed + run_seed - 1; }

RunRecord run_one(const Task& task, const std::string& method, std::uint64_t seed, int budget,
                  const SimulationOptions& simulation, const std::atomic<bool>* stop) {
  auto stopped = [stop] { return stop && stop->load(); };
  if (budget < 1) throw std::invalid_argument("run_one: expected a budget >= 1, got " + std::to_string(budget));
  const auto t0 = std::chrono::steady_clock::now();
  const RobotSpec robot = load_robot(task.script);
  const ParameterMap map(robot, parse_tuned_params(task.params));
  RefineOptions o = base_options(task, seed, simulation);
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

// ---- results file ------------------------------------------------------------------------

namespace {

std::string record_line(const RunRecord& r) {
  std::ostringstream o;
  o.precision(17);
  o << r.task << "," << r.method << "," << r.seed << "," << r.start_fitness << "," << r.wall_s << "," << r.status
    << ",";
  for (std::size_t i = 0; i < r.best.size(); ++i) o << (i ? ";" : "") << r.best[i];
  o << ",";
  for (std::size_t i = 0; i < r.heldout.size(); ++i) o << (i ? ";" : "") << r.heldout[i].first << "=" << r.heldout[i].second;
  return o.str();
}

constexpr const char* kRunsHeader = "task,method,seed,start_fitness,wall_s,status,best_per_evaluation,heldout";

/// Writes a finished run's final robot to OUT/robots/TASK_METHOD_SEED.adam, before its line
/// goes to runs.csv (a run in runs.csv always has its robot), with a comment saying what it is.
void save_robot(const std::string& out_dir, const RunRecord& r) {
  if (r.robot.empty()) return;
  std::filesystem::create_directories(out_dir + "/robots");
  std::ostringstream text;
  text.precision(6);
  text << "// adam bench suite: task " << r.task << ", method " << r.method << ", seed " << r.seed
       << "; best-so-far robot after " << r.best.size() << " evaluations, training score " << r.best.back() << " m";
  if (!r.heldout.empty()) text << ", held-out score " << r.heldout.back().second << " m";
  text << "\n" << r.robot;
  write_file_atomically(out_dir + "/robots/" + r.task + "_" + r.method + "_" + std::to_string(r.seed) + ".adam",
                        text.str());
}

std::string key(const std::string& task, const std::string& method, std::uint64_t seed) {
  return task + "|" + method + "|" + std::to_string(seed);
}

/// An exclusive lock on a file of the results folder, held while alive; the file goes with it
/// (removed while still held).
class FolderLock {
 public:
  FolderLock(std::string path, const std::string& busy) : path_(std::move(path)) {
    fd_ = ::open(path_.c_str(), O_CREAT | O_RDWR, 0644);
    if (fd_ < 0 || ::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      if (fd_ >= 0) ::close(fd_);
      throw std::runtime_error(busy);
    }
  }
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  ~FolderLock() {
    ::unlink(path_.c_str());
    ::close(fd_);
  }

 private:
  std::string path_;
  int fd_ = -1;
};

/// Opens a results file to append lines to: a new or empty file gets `header`, and a file whose
/// last line was cut by a kill gets its newline first, so the next line does not join it.
std::ofstream open_lines(const std::string& path, const char* header) {
  bool fresh = true, ends_with_newline = true;
  {
    std::ifstream in(path, std::ios::binary | std::ios::ate);
    if (in && in.tellg() > 0) {
      fresh = false;
      in.seekg(-1, std::ios::end);
      ends_with_newline = in.get() == '\n';
    }
  }
  std::ofstream out(path, std::ios::app);
  if (!out) throw std::runtime_error("cannot write " + path);
  if (fresh) out << header << "\n";
  if (!ends_with_newline) out << "\n";
  out << std::flush;
  return out;
}

/// The suite's progress line (adam/progress_line.hpp): drawn over on a terminal, a line per
/// update in a log file of a run with --progress under nohup.
ProgressLine& progress_line() {
  static ProgressLine line;
  return line;
}

/// Runs job(0) .. job(count - 1) on `workers` threads (<= 0: one per core; parallel_for),
/// each index once; no job starts once `stop` is set or a job returned no result (interrupted).
/// Each result goes to record(result) under one lock; then, when `show` is set, the progress
/// line progress(result, finished so far) is printed with the ETA. The first exception, its
/// message prefixed with name(i), is thrown after every thread has ended.
template <typename Result>
void run_parallel(std::size_t count, int workers, const std::atomic<bool>* stop, bool show,
                  const std::function<std::optional<Result>(std::size_t)>& job,
                  const std::function<void(const Result&)>& record,
                  const std::function<std::string(const Result&, int)>& progress,
                  const std::function<std::string(std::size_t)>& name) {
  std::mutex mu;
  int finished = 0;
  std::string first_error;
  const auto t0 = std::chrono::steady_clock::now();
  // Ends taking jobs at Ctrl-C (stop) or once a job says it was interrupted (nullopt).
  std::atomic<bool> halt{false};
  parallel_for(count, workers, [&](std::size_t i) {
    if (stop && stop->load()) {
      halt = true;
      return;
    }
    try {
      const std::optional<Result> r = job(i);
      if (!r) {
        halt = true;
        return;
      }
      std::lock_guard<std::mutex> lock(mu);
      record(*r);
      const int n = ++finished;
      if (show) {
        const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        char eta[64];
        std::snprintf(eta, sizeof eta, "  ETA %.0f s", el / n * static_cast<double>(count - static_cast<std::size_t>(n)));
        progress_line().update(progress(*r, n) + eta);
      }
    } catch (const std::exception& e) {
      std::lock_guard<std::mutex> lock(mu);
      if (first_error.empty()) first_error = name(i) + ": " + e.what();
    }
  }, &halt);
  progress_line().end();
  if (!first_error.empty()) throw std::runtime_error(first_error);
}

/// Throws unless settings_path (a suite's settings.json) records opt.simulation.
void check_settings(const std::string& settings_path, const SuiteOptions& opt) {
  std::ifstream in(settings_path);
  std::stringstream text;
  text << in.rdbuf();
  std::string diff;
  try {
    diff = settings_difference(text.str(), opt.simulation);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(settings_path + ": " + e.what());
  }
  if (!diff.empty())
    throw std::invalid_argument(opt.out_dir + " holds runs made with other simulation options (" + diff +
                                "); continue it with its recorded options (" + settings_path +
                                ") or give another --out");
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  if (v.empty()) return NAN;
  const double pos = q * static_cast<double>(v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(std::floor(pos));
  const double frac = pos - static_cast<double>(i);
  return i + 1 < v.size() ? v[i] * (1 - frac) + v[i + 1] * frac : v[i];
}

std::string fmt(double v, int digits = 3) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

}  // namespace

std::vector<RunRecord> read_runs(const std::string& path) {
  std::vector<RunRecord> out;
  std::ifstream in(path);
  std::string line;
  bool first = true;
  while (std::getline(in, line)) {
    if (first && !line.empty() && line != kRunsHeader)
      throw std::invalid_argument(path + ":1: not a runs.csv with held-out scores (header '" + line.substr(0, 80) +
                                  "', expected '" + kRunsHeader +
                                  "'): a suite from before held-out scores were kept scores its runs by their luckiest "
                                  "training evaluation; give another --out");
    first = false;
    if (line.empty() || line.rfind("task,", 0) == 0) continue;
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    if (f.size() != 8) continue;  // a line cut by a kill: ignored, the run is redone
    RunRecord r;
    r.task = f[0];
    r.method = f[1];
    r.seed = std::stoull(f[2]);
    r.start_fitness = std::stod(f[3]);
    r.wall_s = std::stod(f[4]);
    r.status = f[5];
    std::stringstream bs(f[6]);
    for (std::string x; std::getline(bs, x, ';');) r.best.push_back(std::stod(x));
    std::stringstream hs(f[7]);
    for (std::string x; std::getline(hs, x, ';');) {
      const std::size_t eq = x.find('=');
      if (eq == std::string::npos) continue;
      r.heldout.emplace_back(std::stoi(x.substr(0, eq)), std::stod(x.substr(eq + 1)));
    }
    if (!r.best.empty() && !r.heldout.empty()) out.push_back(std::move(r));
  }
  return out;
}

int run_suite(const SuiteOptions& opt) {
  namespace fs = std::filesystem;
  fs::create_directories(opt.out_dir);
  // One suite per folder at a time: a second one would run the same jobs twice.
  const FolderLock lock(opt.out_dir + "/.lock", "another adam bench suite is running on " + opt.out_dir);
  const std::string runs_path = opt.out_dir + "/runs.csv";
  // The physics of the runs already here must be the physics of the runs to come: one table
  // of runs made with two settings would compare nothing.
  const std::string settings_path = opt.out_dir + "/settings.json";
  if (fs::exists(settings_path)) {
    check_settings(settings_path, opt);
  } else {
    if (!read_runs(runs_path).empty())
      std::fprintf(stderr,
                   "adam bench suite: warning: %s has runs but no settings.json (a suite from before the simulation "
                   "options were recorded): its runs cannot be checked against these options; they are recorded now\n",
                   opt.out_dir.c_str());
    write_file_atomically(settings_path, settings_json(opt.simulation));
  }
  std::set<std::string> done;
  const std::vector<RunRecord> before = read_runs(runs_path);  // throws for a file from before held-out scores
  for (const RunRecord& r : before)
    if (static_cast<int>(r.best.size()) >= opt.budget) done.insert(key(r.task, r.method, r.seed));
  struct Job {
    const Task* task;
    std::string method;
    std::uint64_t seed;
  };
  std::vector<Job> jobs;
  for (const Task& t : opt.tasks) {
    if (!fs::exists(t.script)) throw std::invalid_argument("task " + t.name + ": no script " + t.script);
    for (const std::string& m : opt.methods)
      for (int s = 1; s <= opt.seeds; ++s)  // every seed: its trials differ, deterministic methods too
        if (!done.count(key(t.name, m, static_cast<std::uint64_t>(s)))) jobs.push_back({&t, m, static_cast<std::uint64_t>(s)});
  }
  std::ofstream out = open_lines(runs_path, kRunsHeader);
  int finished = 0;
  auto save = [&](const RunRecord& r) {
    save_robot(opt.out_dir, r);
    out << record_line(r) << "\n" << std::flush;
    ++finished;
  };
  if (opt.runner) {
    // Elsewhere (MPI ranks): the same jobs, the same records, appended as they arrive.
    std::vector<SuiteJob> remote;
    for (const Job& j : jobs) remote.push_back({*j.task, j.method, j.seed, opt.budget, opt.simulation});
    opt.runner(remote, [&](std::size_t, const RunRecord& r) {
      if (r.status == kInterrupted) return;  // a run cancelled by the stop: not a result
      save(r);
      if (opt.progress) {
        char line[256];
        std::snprintf(line, sizeof line, "suite: %d/%zu runs  last %s/%s/%llu best %.3f", finished, jobs.size(),
                      r.task.c_str(), r.method.c_str(), static_cast<unsigned long long>(r.seed), r.best.back());
        progress_line().update(line);
      }
    });
    progress_line().end();
  } else {
    run_parallel<RunRecord>(
        jobs.size(), opt.workers, opt.stop, opt.progress,
        [&](std::size_t i) -> std::optional<RunRecord> {
          RunRecord r = run_one(*jobs[i].task, jobs[i].method, jobs[i].seed, opt.budget, opt.simulation, opt.stop);
          if (r.status == kInterrupted) return std::nullopt;
          return r;
        },
        save,
        [&](const RunRecord& r, int n) {
          char line[256];
          std::snprintf(line, sizeof line, "suite: %d/%zu runs  last %s/%s/%llu best %.3f", n, jobs.size(), r.task.c_str(),
                        r.method.c_str(), static_cast<unsigned long long>(r.seed), r.best.back());
          return std::string(line);
        },
        [&](std::size_t i) { return jobs[i].task->name + "/" + jobs[i].method; });
  }
  out.close();
  write_report(opt);
  return finished;
}

namespace {

constexpr const char* kFidelityHeader =
    "task,method,seed,trustworthy,score,heldout,dt2,dt4,other_engine,min_retention,reasons";

std::string fidelity_number(double v) {
  if (std::isnan(v)) return "";
  std::ostringstream o;
  o.precision(17);
  o << v;
  return o.str();
}

double fidelity_field(const std::string& f) { return f.empty() ? NAN : std::stod(f); }

/// The fidelity.csv line of one check (the reasons last, commas in them made semicolons).
FidelityRecord fidelity_record(const RunRecord& run, const FidelityReport& rep) {
  FidelityRecord f;
  f.task = run.task;
  f.method = run.method;
  f.seed = run.seed;
  f.trustworthy = rep.trustworthy;
  f.score = rep.score;
  for (const FidelityVariant& v : rep.variants) {
    if (v.name == "default") f.heldout = v.median;
    else if (v.name == "dt/2") f.dt2 = v.median;
    else if (v.name == "dt/4") f.dt4 = v.median;
    else if (!v.in_verdict) f.other_engine = v.median;
    if (v.in_verdict && !(v.retention >= f.min_retention)) f.min_retention = v.retention;
  }
  for (const std::string& r : rep.reasons) f.reasons += (f.reasons.empty() ? "" : "; ") + r;
  std::replace(f.reasons.begin(), f.reasons.end(), ',', ';');
  std::replace(f.reasons.begin(), f.reasons.end(), '\n', ' ');
  return f;
}

std::string fidelity_line(const FidelityRecord& f) {
  return f.task + "," + f.method + "," + std::to_string(f.seed) + "," + (f.trustworthy ? "1" : "0") + "," +
         fidelity_number(f.score) + "," + fidelity_number(f.heldout) + "," + fidelity_number(f.dt2) + "," +
         fidelity_number(f.dt4) + "," + fidelity_number(f.other_engine) + "," + fidelity_number(f.min_retention) + "," +
         f.reasons;
}

}  // namespace

std::vector<FidelityRecord> read_fidelity(const std::string& path) {
  std::vector<FidelityRecord> out;
  std::ifstream in(path);
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (number == 1 && line != kFidelityHeader)
      throw std::invalid_argument(path + ":1: not a fidelity.csv (header '" + line.substr(0, 80) + "', expected '" +
                                  kFidelityHeader + "')");
    if (number == 1 || line.empty()) continue;
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string x; f.size() < 10 && std::getline(ss, x, ',');) f.push_back(x);
    std::string reasons;
    if (f.size() == 10 && !std::getline(ss, reasons)) reasons.clear();
    if (f.size() != 10 || (f[3] != "0" && f[3] != "1")) continue;  // a line cut by a kill: checked again
    try {
      FidelityRecord r;
      r.task = f[0];
      r.method = f[1];
      r.seed = std::stoull(f[2]);
      r.trustworthy = f[3] == "1";
      r.score = std::stod(f[4]);
      r.heldout = std::stod(f[5]);
      r.dt2 = fidelity_field(f[6]);
      r.dt4 = fidelity_field(f[7]);
      r.other_engine = fidelity_field(f[8]);
      r.min_retention = fidelity_field(f[9]);
      r.reasons = reasons;
      out.push_back(std::move(r));
    } catch (const std::exception&) {  // a number cut short: checked again
    }
  }
  return out;
}

int run_fidelity(const SuiteOptions& opt) {
  namespace fs = std::filesystem;
  const std::string settings_path = opt.out_dir + "/settings.json";
  if (!fs::exists(settings_path))
    throw std::invalid_argument(opt.out_dir + ": no settings.json, so no suite to check (run adam bench suite first)");
  const FolderLock lock(opt.out_dir + "/.fidelity.lock", "another fidelity check is running on " + opt.out_dir);
  // The checks re-run each robot on its run's trials: the same physics as its runs.
  check_settings(settings_path, opt);
  const std::string path = opt.out_dir + "/fidelity.csv";
  std::set<std::string> done;
  for (const FidelityRecord& f : read_fidelity(path)) done.insert(key(f.task, f.method, f.seed));
  const std::vector<RunRecord> runs = read_runs(opt.out_dir + "/runs.csv");
  struct Job {
    const Task* task;
    const RunRecord* run;
    std::string robot;
  };
  std::map<std::string, const Task*> tasks;
  for (const Task& t : opt.tasks) tasks[t.name] = &t;
  const std::set<std::string> methods(opt.methods.begin(), opt.methods.end());
  std::vector<Job> jobs;
  std::set<std::string> queued;
  int missing = 0;
  for (const RunRecord& r : runs) {
    const auto t = tasks.find(r.task);
    if (t == tasks.end() || !methods.count(r.method) || r.seed < 1 || r.seed > static_cast<std::uint64_t>(opt.seeds) ||
        static_cast<int>(r.best.size()) < opt.budget)
      continue;
    const std::string k = key(r.task, r.method, r.seed);
    if (done.count(k) || !queued.insert(k).second) continue;  // the first line of a run counts, as in the table
    const std::string robot = opt.out_dir + "/robots/" + r.task + "_" + r.method + "_" + std::to_string(r.seed) + ".adam";
    if (!fs::exists(robot)) {
      ++missing;
      continue;
    }
    jobs.push_back({t->second, &r, robot});
  }
  if (missing > 0)
    std::fprintf(stderr, "adam bench suite: warning: %d run%s in %s/runs.csv ha%s no robot in robots/ (a suite from before "
                         "robots were kept): not checked\n",
                 missing, missing == 1 ? "" : "s", opt.out_dir.c_str(), missing == 1 ? "s" : "ve");
  std::ofstream out = open_lines(path, kFidelityHeader);
  int finished = 0;
  run_parallel<FidelityRecord>(
      jobs.size(), opt.workers, opt.stop, opt.progress,
      [&](std::size_t i) -> std::optional<FidelityRecord> {
        const RobotSpec robot = load_robot(jobs[i].robot);
        const RefineOptions o = base_options(*jobs[i].task, jobs[i].run->seed, opt.simulation);
        return fidelity_record(*jobs[i].run, check_fidelity(robot, o.simulation, kHeldOutTrials, 1));
      },
      [&](const FidelityRecord& f) {
        out << fidelity_line(f) << "\n" << std::flush;
        ++finished;
      },
      [&](const FidelityRecord& f, int n) {
        char line[256];
        std::snprintf(line, sizeof line, "fidelity: %d/%zu robots  last %s/%s/%llu %s", n, jobs.size(), f.task.c_str(),
                      f.method.c_str(), static_cast<unsigned long long>(f.seed),
                      f.trustworthy ? "trustworthy" : "NOT trustworthy");
        return std::string(line);
      },
      [&](std::size_t i) { return jobs[i].robot; });
  out.close();
  write_report(opt);
  return finished;
}

namespace {

constexpr const char* kTrialSeedRule = "run seed k uses trial seed trial_seed + k - 1";
constexpr const char* kHeldOutRule =
    "median of 8 held-out trials (held_out() of the run's trial seed) of the best-so-far solution at 1, 2, 5, 10, "
    "20, 50, ... evaluations and at the budget";

/// The command-line option of a recorded field, for messages.
std::string option_of(const std::string& key) {
  const char* flag = simulation_option_flag(key);
  return flag ? flag : key + " (--legacy-physics)";
}

}  // namespace

std::string settings_json(const SimulationOptions& simulation) {
  nlohmann::json j;
  j["simulation"] = nlohmann::json::parse(simulation_options_to_json(simulation));
  j["trial_seeds"] = kTrialSeedRule;
  j["heldout"] = kHeldOutRule;
  return j.dump(2) + "\n";
}

std::string settings_difference(const std::string& recorded, const SimulationOptions& simulation) {
  nlohmann::json was;
  try {
    was = nlohmann::json::parse(recorded);
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(std::string("expected the JSON of a suite's settings: ") + e.what());
  }
  if (!was.is_object() || !was.contains("simulation") || !was["simulation"].is_object())
    throw std::invalid_argument("expected an object with \"simulation\"");
  const nlohmann::json now = nlohmann::json::parse(settings_json(simulation));
  std::string diff;
  auto add = [&diff](const std::string& what) { diff += (diff.empty() ? "" : ", ") + what; };
  if (was.value("heldout", std::string()) != now["heldout"].get<std::string>())
    add("held-out scores: recorded '" + was.value("heldout", std::string("(none: a suite from before them)")) +
        "', now '" + now["heldout"].get<std::string>() + "'");
  if (was.value("trial_seeds", std::string()) != now["trial_seeds"].get<std::string>())
    add("trial seeds: recorded '" + was.value("trial_seeds", std::string("(none)")) + "', now '" +
        now["trial_seeds"].get<std::string>() + "'");
  nlohmann::json a = was["simulation"];
  const nlohmann::json& b = now["simulation"];
  // Suites recorded before the keys named their unit call the speeds *_rps (they were rad/s).
  for (const char* old : {"max_motor_speed_rps", "max_angular_speed_rps"})
    if (a.is_object() && a.contains(old)) {
      const std::string key = std::string(old, std::strlen(old) - 3) + "rad_s";
      if (!a.contains(key)) a[key] = a[old];
      a.erase(old);
    }
  // An option newer than the recorded suite, at its default, is the physics the suite ran
  // with (an option is added with a default that keeps every old result).
  const nlohmann::json defaults = nlohmann::json::parse(settings_json(default_simulation_options()))["simulation"];
  for (auto it = b.begin(); it != b.end(); ++it) {
    if (!a.contains(it.key()) && defaults.contains(it.key()) && defaults[it.key()] == it.value()) continue;
    const std::string recorded_value = a.contains(it.key()) ? a[it.key()].dump() : "(none)";
    if (!a.contains(it.key()) || a[it.key()] != it.value())
      add(option_of(it.key()) + ": recorded " + recorded_value + ", given " + it.value().dump());
  }
  for (auto it = a.begin(); it != a.end(); ++it)
    if (!b.contains(it.key())) add(it.key() + ": recorded " + it.value().dump() + ", unknown now");
  return diff;
}

namespace {

/// FNV-1a of a text: a portable seed for each bootstrap.
std::uint64_t fnv1a(const std::string& text) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : text) h = (h ^ c) * 0x100000001b3ull;
  return h;
}

/// A p-value or effect size for table.md: 7 significant digits (a recomputation agrees to
/// 1e-6), "-" when the comparison was not made.
std::string fmt_stat(double v) {
  if (std::isnan(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.7g", v);
  return buf;
}

/// Full precision for stats.csv; empty when not made.
std::string csv_number(double v) {
  if (std::isnan(v)) return "";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

const char* const kColors[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2",
                               "#7f7f7f", "#bcbd22", "#17becf", "#000000", "#aec7e8", "#ffbb78", "#98df8a",
                               "#c5b0d5", "#c49c94", "#f7b6d2"};
constexpr std::size_t kColorCount = sizeof kColors / sizeof kColors[0];

/// The held-out score of a run at `budget` (NaN when it has none there).
double heldout_at(const RunRecord& r, int budget) {
  for (const auto& [b, v] : r.heldout)
    if (b == budget) return v;
  return NAN;
}

/// The family a method is drawn with: 17 lines on one chart cannot be told apart.
std::string method_family(const std::string& m) {
  if (m.rfind("LN_", 0) == 0) return "NLopt local";
  if (m.rfind("GN_", 0) == 0 || m.rfind("G_", 0) == 0) return "NLopt global";
  if (m.rfind("pagmo_", 0) == 0) return "pagmo2";
  return "GA and random search";
}

/// One panel of a figure: the series of one method family, and the peer's series drawn with
/// them for reference when the peer is of another family.
struct Panel {
  std::string name;
  std::vector<ChartSeries> series;
  std::optional<ChartSeries> reference;
};

/// Splits `series` (named by method, in the suite's method order) into one panel per family.
std::vector<Panel> family_panels(const std::vector<ChartSeries>& series) {
  std::vector<Panel> panels;
  const ChartSeries* peer = nullptr;
  for (const ChartSeries& s : series)
    if (s.name == kPeer) peer = &s;
  for (const char* family : {"NLopt global", "NLopt local", "pagmo2", "GA and random search"}) {
    Panel p;
    p.name = family;
    for (const ChartSeries& s : series)
      if (method_family(s.name) == family) p.series.push_back(s);
    if (p.series.empty()) continue;
    if (peer && method_family(kPeer) != family) {
      p.reference = *peer;
      p.reference->name = std::string(kPeer) + " (peer)";
    }
    panels.push_back(std::move(p));
  }
  return panels;
}

/// Line charts as SVG text: the panels two to a row on one shared y range (fixed to
/// [y_lo, y_hi] when both are finite), each series' band (lo, hi) filled under its line, the
/// reference dashed in black; x logarithmic when `log_x`. NaN points leave gaps.
std::string svg_figure(const std::string& title, const std::string& axes, const std::vector<double>& x,
                       const std::vector<Panel>& panels, bool log_x, double y_lo = NAN, double y_hi = NAN) {
  const int PW = 540, PH = 360, L = 56, R = 160, T = 30, B = 30, HEAD = 46;
  const int cols = panels.size() > 1 ? 2 : 1;
  const int rows = std::max<int>(1, static_cast<int>((panels.size() + 1) / 2));
  const int W = cols * PW, H = HEAD + rows * PH;
  double ymin = 1e300, ymax = -1e300;
  for (const Panel& p : panels) {
    std::vector<const ChartSeries*> all;
    for (const ChartSeries& s : p.series) all.push_back(&s);
    if (p.reference) all.push_back(&*p.reference);
    for (const ChartSeries* s : all)
      for (const std::vector<double>* v : {&s->y, &s->lo, &s->hi})
        for (double y : *v)
          if (std::isfinite(y)) ymin = std::min(ymin, y), ymax = std::max(ymax, y);
  }
  if (ymin > ymax) ymin = 0, ymax = 1;
  if (ymax <= ymin) ymax = ymin + 1;
  // Ticks at a round step (1, 2 or 5 times a power of ten), the range widened to them.
  double step = std::pow(10.0, std::floor(std::log10((ymax - ymin) / 5)));
  for (double f : {1.0, 2.0, 5.0, 10.0})
    if ((ymax - ymin) / (f * step) <= 6) {
      step *= f;
      break;
    }
  ymin = std::floor(ymin / step + 1e-9) * step;
  ymax = std::ceil(ymax / step - 1e-9) * step;
  if (std::isfinite(y_lo) && std::isfinite(y_hi)) ymin = y_lo, ymax = y_hi, step = (y_hi - y_lo) / 5;
  const double x0 = x.empty() ? 1 : x.front(), x1 = x.empty() ? 2 : std::max(x.back(), x0 + 1);
  std::ostringstream svg;
  svg << "<svg xmlns='http://www.w3.org/2000/svg' width='" << W << "' height='" << H
      << "' font-family='sans-serif' font-size='12'>\n<rect width='100%' height='100%' fill='white'/>\n"
      << "<text x='" << L << "' y='18' font-size='15'>" << xml_escape(title) << "</text>\n<text x='" << L
      << "' y='36' fill='#444'>" << xml_escape(axes) << (log_x ? " (log scale)" : "") << "</text>\n";
  for (std::size_t k = 0; k < panels.size(); ++k) {
    const Panel& p = panels[k];
    const int ox = static_cast<int>(k % 2) * PW, oy = HEAD + static_cast<int>(k / 2) * PH;
    auto X = [&](double e) {
      const double f = log_x ? std::log10(e / x0) / std::log10(x1 / x0) : (e - x0) / (x1 - x0);
      return ox + L + (PW - L - R) * f;
    };
    auto Y = [&](double y) { return oy + PH - B - (PH - T - B) * (y - ymin) / (ymax - ymin); };
    svg << "<text x='" << ox + L << "' y='" << oy + T - 8 << "' font-weight='bold'>" << xml_escape(p.name)
        << "</text>\n<rect x='" << ox + L << "' y='" << oy + T << "' width='" << PW - L - R << "' height='"
        << PH - T - B << "' fill='none' stroke='#444'/>\n";
    for (double e = 1; e <= x1 * 1.0001; e *= 10)
      for (double step : {1.0, 2.0, 5.0}) {
        const double t = e * step;
        if (t < x0 || t > x1 * 1.0001) continue;
        svg << "<line x1='" << X(t) << "' x2='" << X(t) << "' y1='" << oy + T << "' y2='" << oy + PH - B
            << "' stroke='#ddd'/><text x='" << X(t) - 8 << "' y='" << oy + PH - B + 16 << "'>" << t << "</text>\n";
      }
    for (int j = 0; ymin + step * j <= ymax + step * 1e-6; ++j) {
      const double y = ymin + step * j;
      svg << "<line x1='" << ox + L << "' x2='" << ox + PW - R << "' y1='" << Y(y) << "' y2='" << Y(y)
          << "' stroke='#eee'/><text x='" << ox + 8 << "' y='" << Y(y) + 4 << "'>" << fmt(y, 2) << "</text>\n";
    }
    auto draw = [&](const ChartSeries& s, const char* col, const char* dash, int slot) {
      if (s.lo.size() == x.size() && s.hi.size() == x.size()) {
        svg << "<polygon fill='" << col << "' fill-opacity='0.12' stroke='none' points='";
        for (std::size_t i = 0; i < x.size(); ++i)
          if (std::isfinite(s.hi[i])) svg << X(x[i]) << "," << Y(s.hi[i]) << " ";
        for (std::size_t i = x.size(); i-- > 0;)
          if (std::isfinite(s.lo[i])) svg << X(x[i]) << "," << Y(s.lo[i]) << " ";
        svg << "'/>\n";
      }
      svg << "<polyline fill='none' stroke='" << col << "' stroke-width='1.6'" << dash << " points='";
      for (std::size_t i = 0; i < x.size() && i < s.y.size(); ++i)
        if (std::isfinite(s.y[i])) svg << X(x[i]) << "," << Y(s.y[i]) << " ";
      svg << "'/>\n<text x='" << ox + PW - R + 8 << "' y='" << oy + T + 12 + 16 * slot << "' fill='" << col << "'>"
          << xml_escape(s.name) << "</text>\n";
    };
    if (p.reference) draw(*p.reference, "#000000", " stroke-dasharray='5,3'", static_cast<int>(p.series.size()));
    for (std::size_t c = 0; c < p.series.size(); ++c) draw(p.series[c], kColors[c % kColorCount], "", static_cast<int>(c));
  }
  svg << "</svg>\n";
  return svg.str();
}

/// The report page's charts of one figure: one per panel, the reference last among its series.
void add_panel_charts(ReportPage& page, const Chart& base, const std::vector<Panel>& panels) {
  for (const Panel& p : panels) {
    Chart c = base;
    c.title = base.title + " (" + p.name + ")";
    c.series = p.series;
    if (p.reference) c.series.push_back(*p.reference);
    page.charts.push_back(std::move(c));
  }
}

/// One (task, method, budget) of the table.
struct StatRow {
  std::string task, method;
  int budget = 0;
  std::vector<double> heldout, training;  ///< in seed order
  double median = NAN, train_median = NAN;
  stats::Interval ci{NAN, NAN};
  double p_peer = NAN, a12_peer = NAN, p_peer_holm = NAN;
  double p_best = NAN, a12_best = NAN, p_best_holm = NAN;
};

}  // namespace

namespace {

/// The report's tasks and methods: the command's, then every other known one with runs in
/// runs.csv, so that `--fidelity --tasks worm_phase` on a folder of six tasks rewrites all
/// six tables, not only worm_phase's.
SuiteOptions report_scope(const SuiteOptions& command, const std::vector<RunRecord>& runs) {
  std::set<std::string> tasks_run, methods_run;
  for (const RunRecord& r : runs) tasks_run.insert(r.task), methods_run.insert(r.method);
  SuiteOptions opt = command;
  for (const Task& t : command.known_tasks) {
    const bool named = std::any_of(opt.tasks.begin(), opt.tasks.end(), [&](const Task& x) { return x.name == t.name; });
    if (!named && tasks_run.count(t.name)) opt.tasks.push_back(t);
  }
  for (const std::string& m : command.known_methods)
    if (std::find(opt.methods.begin(), opt.methods.end(), m) == opt.methods.end() && methods_run.count(m))
      opt.methods.push_back(m);
  return opt;
}

}  // namespace

void write_report(const SuiteOptions& command) {
  const std::vector<RunRecord> runs = read_runs(command.out_dir + "/runs.csv");
  const SuiteOptions opt = report_scope(command, runs);
  // task -> method -> seed -> run; the first line of a (task, method, seed) counts (a run
  // appended twice, by two suites on one folder, counts once).
  std::map<std::string, std::map<std::string, std::map<std::uint64_t, const RunRecord*>>> by;
  for (const RunRecord& r : runs)
    if (static_cast<int>(r.best.size()) >= opt.budget) by[r.task][r.method].emplace(r.seed, &r);
  // Only a complete task (every method, every seed) is tabled: statistics over part of its
  // runs (an interrupted suite) would compare unequal samples and change Holm's family for the
  // tasks that are complete. An incomplete one is named with its count instead.
  std::vector<std::string> incomplete;
  for (const Task& t : opt.tasks) {
    auto it = by.find(t.name);
    // Its methods: the command's, and the others that have runs of this task.
    std::size_t have = 0, methods = 0;
    for (const std::string& m : opt.methods) {
      const bool named = std::find(command.methods.begin(), command.methods.end(), m) != command.methods.end();
      const std::map<std::uint64_t, const RunRecord*>* seeds_run = nullptr;
      if (it != by.end())
        if (auto mt = it->second.find(m); mt != it->second.end()) seeds_run = &mt->second;
      if (!named && !seeds_run) continue;  // a method of other tasks only
      ++methods;
      for (int seed = 1; seeds_run && seed <= opt.seeds; ++seed)
        have += seeds_run->count(static_cast<std::uint64_t>(seed));
    }
    const std::size_t want = methods * static_cast<std::size_t>(opt.seeds);
    if (have < want) {
      incomplete.push_back(t.name + " (" + std::to_string(have) + " of " + std::to_string(want) + " runs)");
      if (it != by.end()) by.erase(it);
    }
  }
  std::size_t run_count = 0;
  for (const auto& [task, methods] : by)
    for (const auto& [method, seeds] : methods) run_count += seeds.size();
  const std::vector<int> checkpoints = heldout_budgets(opt.budget);
  std::vector<int> budgets;  // the report budgets that are held-out budgets
  for (int b : opt.report_budgets)
    if (std::find(checkpoints.begin(), checkpoints.end(), b) != checkpoints.end()) budgets.push_back(b);

  // ---- statistics ----
  std::vector<StatRow> rows;
  for (const Task& t : opt.tasks) {
    auto it = by.find(t.name);
    if (it == by.end()) continue;
    for (int b : budgets) {
      const std::size_t first = rows.size();
      for (const std::string& m : opt.methods) {
        auto mt = it->second.find(m);
        if (mt == it->second.end()) continue;
        StatRow row;
        row.task = t.name;
        row.method = m;
        row.budget = b;
        for (const auto& [seed, r] : mt->second) {
          const double h = heldout_at(*r, b);
          if (std::isnan(h)) continue;
          row.heldout.push_back(h);
          row.training.push_back(r->best[b - 1]);
        }
        if (row.heldout.empty()) continue;
        row.median = stats::median(row.heldout);
        row.train_median = stats::median(row.training);
        row.ci = stats::bootstrap_median_ci(row.heldout, fnv1a(t.name + "|" + m + "|" + std::to_string(b)));
        rows.push_back(std::move(row));
      }
      // Against the peer and against the best median of this task and budget.
      const StatRow* peer = nullptr;
      const StatRow* best = nullptr;
      for (std::size_t i = first; i < rows.size(); ++i) {
        if (rows[i].method == kPeer) peer = &rows[i];
        if (!best || rows[i].median > best->median) best = &rows[i];
      }
      for (std::size_t i = first; i < rows.size(); ++i) {
        StatRow& row = rows[i];
        if (peer && &row != peer) {
          row.p_peer = stats::mann_whitney_u(row.heldout, peer->heldout).p;
          row.a12_peer = stats::a12(row.heldout, peer->heldout);
        }
        if (best && &row != best) {
          row.p_best = stats::mann_whitney_u(row.heldout, best->heldout).p;
          row.a12_best = stats::a12(row.heldout, best->heldout);
        }
      }
    }
  }
  // Holm over the whole table: one family of every test against the peer, one of every test
  // against the best method.
  {
    std::vector<double> pp, pb;
    for (const StatRow& r : rows) pp.push_back(r.p_peer), pb.push_back(r.p_best);
    pp = stats::holm(pp);
    pb = stats::holm(pb);
    for (std::size_t i = 0; i < rows.size(); ++i) rows[i].p_peer_holm = pp[i], rows[i].p_best_holm = pb[i];
  }
  {
    std::ostringstream csv;
    csv << "task,method,budget,n,median,ci_lo,ci_hi,p_vs_peer,p_holm,a12_vs_peer,p_vs_best,p_best_holm,a12_vs_best,"
           "training_median\n";
    for (const StatRow& r : rows)
      csv << r.task << "," << r.method << "," << r.budget << "," << r.heldout.size() << "," << csv_number(r.median) << ","
          << csv_number(r.ci.lo) << "," << csv_number(r.ci.hi) << "," << csv_number(r.p_peer) << ","
          << csv_number(r.p_peer_holm) << "," << csv_number(r.a12_peer) << "," << csv_number(r.p_best) << ","
          << csv_number(r.p_best_holm) << "," << csv_number(r.a12_best) << "," << csv_number(r.train_median) << "\n";
    write_file_atomically(opt.out_dir + "/stats.csv", csv.str());
  }

  // ---- Controllers compared (docs/suite.md, "Closed-loop tasks") ----
  // For every closed-loop task ENV_cpg or ENV_neural whose ENV_sine is in the table: each
  // method's held-out scores against the same method's on the sine, at each budget. Its own
  // Holm family; controllers.csv has the numbers.
  struct ControllerRow {
    std::string env, controller;
    const StatRow* row = nullptr;
    const StatRow* sine = nullptr;
    double p = NAN, p_holm = NAN, a12 = NAN, ratio = NAN;
  };
  std::vector<ControllerRow> controllers;
  for (const StatRow& r : rows) {
    const std::size_t cut = r.task.rfind('_');
    if (cut == std::string::npos) continue;
    const std::string env = r.task.substr(0, cut), controller = r.task.substr(cut + 1);
    if (controller != "cpg" && controller != "neural") continue;
    const StatRow* sine = nullptr;
    for (const StatRow& q : rows)
      if (q.task == env + "_sine" && q.method == r.method && q.budget == r.budget) sine = &q;
    if (!sine || sine->heldout.empty() || r.heldout.empty()) continue;
    ControllerRow c;
    c.env = env;
    c.controller = controller;
    c.row = &r;
    c.sine = sine;
    c.p = stats::mann_whitney_u(r.heldout, sine->heldout).p;
    c.a12 = stats::a12(r.heldout, sine->heldout);
    c.ratio = sine->median > 0 ? r.median / sine->median : NAN;  // a ratio to a score <= 0 means nothing
    controllers.push_back(c);
  }
  {
    std::vector<double> p;
    for (const ControllerRow& c : controllers) p.push_back(c.p);
    p = stats::holm(p);
    for (std::size_t i = 0; i < controllers.size(); ++i) controllers[i].p_holm = p[i];
  }
  if (!controllers.empty()) {
    std::ostringstream csv;
    csv << "environment,method,budget,controller,n,median,sine_n,sine_median,ratio,p_vs_sine,p_holm,a12_vs_sine\n";
    for (const ControllerRow& c : controllers)
      csv << c.env << "," << c.row->method << "," << c.row->budget << "," << c.controller << "," << c.row->heldout.size()
          << "," << csv_number(c.row->median) << "," << c.sine->heldout.size() << "," << csv_number(c.sine->median) << ","
          << csv_number(c.ratio) << "," << csv_number(c.p) << "," << csv_number(c.p_holm) << "," << csv_number(c.a12)
          << "\n";
    write_file_atomically(opt.out_dir + "/controllers.csv", csv.str());
  }

  // ---- table.md ----
  std::ostringstream md;
  const int trials = opt.simulation.trials;
  md << "# Refinement suite: held-out scores (m)\n\n"
     << "A run's score at a budget is the held-out score of its best-so-far solution: the median head\n"
     << "distance over " << kHeldOutTrials << " trials that no training evaluation of that seed saw (the same trials for\n"
     << "every method of the seed; every seed draws its own training and held-out trials, so\n"
     << "deterministic methods get a distribution too). Training (the best score seen, the worst of\n"
     << trials << " trials per evaluation) is beside it. An evaluation is " << trials
     << " simulations; budgets count evaluations.\n\n"
     << "Cells: median [bootstrap 95 % interval of the median, 2000 resamples]. Tests: two-sided\n"
     << "Mann-Whitney U of each method's held-out scores against pagmo2 CMA-ES (the peer) and\n"
     << "against the method with the best median (scipy.stats.mannwhitneyu(x, y,\n"
     << "alternative='two-sided'): exact when a sample has at most 8 values and there are no ties,\n"
     << "else normal with tie and continuity corrections); Holm's correction over the whole table,\n"
     << "one family for the tests against the peer and one for those against the best. A12 =\n"
     << "P(method > other) + P(=)/2 (Vargha-Delaney). Marks: + better than the peer, - worse,\n"
     << "Holm p < 0.05; none: no significant difference. stats.csv has every number, runs.csv every\n"
     << "run's held-out scores (column heldout) to recompute them. Produced by `adam bench suite`.\n";
  if (!incomplete.empty()) {
    md << "\nNot tabled until complete (the same command continues them):";
    for (std::size_t i = 0; i < incomplete.size(); ++i) md << (i ? ", " : " ") << incomplete[i];
    md << ".\n";
  }
  for (const Task& t : opt.tasks) {
    bool any = false;
    for (const StatRow& r : rows) any = any || r.task == t.name;
    if (!any) continue;
    md << "\n## " << t.name << " (" << t.params << ", " << fmt(t.time_s, 0) << " s simulated)\n";
    for (int b : budgets) {
      md << "\n### " << b << " evaluations (" << static_cast<long>(b) * trials << " simulations)\n\n"
         << "| method | n | held-out median [95 % CI] | training median | vs peer | p | Holm p | A12 | p vs best | Holm p | A12 |\n"
         << "|---|---|---|---|---|---|---|---|---|---|---|\n";
      const StatRow* best_nlopt = nullptr;
      const StatRow* peer = nullptr;
      for (const StatRow& r : rows) {
        if (r.task != t.name || r.budget != b) continue;
        const bool significant = !std::isnan(r.p_peer_holm) && r.p_peer_holm < 0.05;
        const std::string mark = r.method == kPeer ? "peer" : significant ? (r.a12_peer > 0.5 ? "+" : "-") : "";
        md << "| " << r.method << " | " << r.heldout.size() << " | " << fmt(r.median) << " [" << fmt(r.ci.lo, 2) << ", "
           << fmt(r.ci.hi, 2) << "] | " << fmt(r.train_median) << " | " << mark << " | " << fmt_stat(r.p_peer) << " | "
           << fmt_stat(r.p_peer_holm) << " | " << fmt_stat(r.a12_peer) << " | " << fmt_stat(r.p_best) << " | "
           << fmt_stat(r.p_best_holm) << " | " << fmt_stat(r.a12_best) << " |\n";
        if (r.method == kPeer) peer = &r;
        if (method_family(r.method).rfind("NLopt", 0) == 0)
          if (!best_nlopt || r.median > best_nlopt->median) best_nlopt = &r;
      }
      if (best_nlopt && peer) {
        const bool significant = best_nlopt->p_peer_holm < 0.05;
        md << "\nBest NLopt method: " << best_nlopt->method << ", held-out median " << fmt(best_nlopt->median)
           << " m against CMA-ES " << fmt(peer->median) << " m (A12 " << fmt_stat(best_nlopt->a12_peer)
           << ", Holm p " << fmt_stat(best_nlopt->p_peer_holm) << "): "
           << (significant ? (best_nlopt->a12_peer > 0.5 ? "it beats the peer." : "the peer beats it.")
                           : "no significant difference.")
           << "\n";
      }
    }
    md << "\n![held-out score, fixed budget](" << t.name << "_fixed_budget.svg)\n![training score](" << t.name
       << ".svg)\n";
  }
  if (!controllers.empty()) {
    md << "\n## Controllers compared\n\n"
       << "Each closed-loop controller's held-out scores against the open-loop sine's, the same method and\n"
       << "budget (so at equal simulations) in the same environment: two-sided Mann-Whitney U, Holm over\n"
       << "this table (its own family), A12 = P(controller > sine) + P(=)/2, ratio = median over the sine's\n"
       << "median (- when the sine's is not positive). controllers.csv has every number.\n\n"
       << "| environment | method | budget | controller | n | held-out median | sine median | ratio | p | Holm p | A12 |\n"
       << "|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const ControllerRow& c : controllers)
      md << "| " << c.env << " | " << c.row->method << " | " << c.row->budget << " | " << c.controller << " | "
         << c.row->heldout.size() << " | " << fmt(c.row->median) << " | " << fmt(c.sine->median) << " | "
         << (std::isnan(c.ratio) ? std::string("-") : fmt(c.ratio)) << " | " << fmt_stat(c.p) << " | "
         << fmt_stat(c.p_holm) << " | " << fmt_stat(c.a12) << " |\n";
  }
  // ---- Fidelity of the final robots (run_fidelity(), fidelity.csv) ----
  {
    std::map<std::string, std::map<std::string, std::vector<FidelityRecord>>> checked;  // task -> method
    std::set<std::string> seen;
    for (FidelityRecord& f : read_fidelity(opt.out_dir + "/fidelity.csv")) {
      auto t = by.find(f.task);
      if (t == by.end()) continue;
      auto m = t->second.find(f.method);
      if (m == t->second.end() || !m->second.count(f.seed) || !seen.insert(key(f.task, f.method, f.seed)).second) continue;
      checked[f.task][f.method].push_back(std::move(f));
    }
    bool any = false;
    for (const Task& t : opt.tasks) any = any || checked.count(t.name);
    if (any) {
      auto median_of = [](const std::vector<FidelityRecord>& v, double FidelityRecord::*field, bool trusted_only) {
        std::vector<double> x;
        for (const FidelityRecord& f : v)
          if (!std::isnan(f.*field) && (!trusted_only || f.trustworthy)) x.push_back(f.*field);
        return x.empty() ? std::string("-") : fmt(stats::median(x));
      };
      std::ostringstream fm;
      fm << "# Fidelity of the final robots\n\n"
         << "`adam bench suite --fidelity`: each run's robot at the budget, checked by `adam fidelity` on the\n"
         << "run's own trials (its training trials, then the " << kHeldOutTrials
         << " held-out ones at dt, dt/2 and dt/4, and in the other\n"
         << "engine, which is reported and not part of the verdict). Medians over the checked runs of each\n"
         << "method; fidelity.csv has every run's figures and the reasons of every failed check. The\n"
         << "held-out scores and their tests are in table.md.\n\n"
         << "| task | method | checked | trustworthy | held-out median | of the trustworthy | dt/4 median | other engine median |\n"
         << "|---|---|---|---|---|---|---|---|\n";
      for (const Task& t : opt.tasks) {
        auto ct = checked.find(t.name);
        if (ct == checked.end()) continue;
        for (const std::string& m : opt.methods) {
          auto cm = ct->second.find(m);
          if (cm == ct->second.end()) continue;
          const std::vector<FidelityRecord>& v = cm->second;
          const auto trusted = std::count_if(v.begin(), v.end(), [](const FidelityRecord& f) { return f.trustworthy; });
          fm << "| " << t.name << " | " << m << " | " << v.size() << " | " << trusted << " | "
             << median_of(v, &FidelityRecord::heldout, false) << " | " << median_of(v, &FidelityRecord::heldout, true)
             << " | " << median_of(v, &FidelityRecord::dt4, false) << " | "
             << median_of(v, &FidelityRecord::other_engine, false) << " |\n";
        }
      }
      write_file_atomically(opt.out_dir + "/fidelity.md", fm.str());
      // A line, not a table: table.md's tables are the statistics (suite_recompute.py reads them).
      md << "\nFidelity of each run's final robot (adam bench suite --fidelity): fidelity.md.\n";
    }
  }
  md << "\n![fixed-target ECDF over tasks](ecdf.svg)\n";
  write_file_atomically(opt.out_dir + "/table.md", md.str());

  // ---- plots ----
  ReportPage page;
  page.title = "Adam refinement suite";
  page.subtitle = "held-out scores of the best-so-far solutions against evaluations; table.md has the tests";
  page.facts = {{"tasks", std::to_string(opt.tasks.size())},
                {"methods", std::to_string(opt.methods.size())},
                {"seeds", std::to_string(opt.seeds)},
                {"budget", std::to_string(opt.budget)},
                {"runs", std::to_string(run_count)}};
  std::vector<double> cx(checkpoints.begin(), checkpoints.end());
  // Fixed-target ECDF: per task, 10 targets evenly between the median held-out score at the
  // first evaluation and the best held-out score any run reached at the budget; a (run,
  // target) pair is reached at the first held-out budget whose score (or an earlier one's)
  // is at least the target.
  std::map<std::string, std::vector<double>> reached;  // method -> [checkpoint] pairs reached
  std::map<std::string, double> pairs;                 // method -> pairs
  ReportPage training_page;  // the training charts, drawn after the held-out ones
  for (const Task& t : opt.tasks) {
    auto it = by.find(t.name);
    if (it == by.end()) continue;
    std::vector<ChartSeries> fixed;
    std::vector<double> firsts;
    double top = -1e300;
    for (const std::string& m : opt.methods) {
      auto mt = it->second.find(m);
      if (mt == it->second.end()) continue;
      ChartSeries s;
      s.name = m;
      for (int c : checkpoints) {
        std::vector<double> v;
        for (const auto& [seed, r] : mt->second)
          if (!std::isnan(heldout_at(*r, c))) v.push_back(heldout_at(*r, c));
        s.y.push_back(v.empty() ? NAN : quantile(v, 0.5));
        s.lo.push_back(v.empty() ? NAN : quantile(v, 0.25));
        s.hi.push_back(v.empty() ? NAN : quantile(v, 0.75));
      }
      for (const auto& [seed, r] : mt->second) {
        if (!std::isnan(heldout_at(*r, checkpoints.front()))) firsts.push_back(heldout_at(*r, checkpoints.front()));
        if (!std::isnan(heldout_at(*r, opt.budget))) top = std::max(top, heldout_at(*r, opt.budget));
      }
      fixed.push_back(std::move(s));
    }
    if (fixed.empty()) continue;
    const std::string fixed_title = t.name + ": held-out score, fixed budget";
    const std::vector<Panel> fixed_panels = family_panels(fixed);
    write_file_atomically(opt.out_dir + "/" + t.name + "_fixed_budget.svg",
                          svg_figure(fixed_title + " (median and interquartile band)",
                                     "y: held-out score (m); x: evaluations", cx, fixed_panels, true));
    Chart chart;
    chart.title = fixed_title;
    chart.x_label = "evaluations";
    chart.y_label = "held-out score (m), median and IQR";
    chart.x = cx;
    chart.x_log = true;
    add_panel_charts(page, chart, fixed_panels);
    // Targets and pairs reached.
    if (!firsts.empty() && top > quantile(firsts, 0.5)) {
      const double lo = quantile(firsts, 0.5);
      for (const std::string& m : opt.methods) {
        auto mt = it->second.find(m);
        if (mt == it->second.end()) continue;
        std::vector<double>& count = reached[m];
        count.resize(checkpoints.size(), 0.0);
        for (const auto& [seed, r] : mt->second)
          for (int j = 1; j <= 10; ++j) {
            const double target = lo + (top - lo) * j / 10.0;
            pairs[m] += 1;
            bool hit = false;
            for (std::size_t c = 0; c < checkpoints.size(); ++c) {
              hit = hit || heldout_at(*r, checkpoints[c]) >= target;
              if (hit) count[c] += 1;
            }
          }
      }
    }
    // Training curves (the best score seen: the luckiest evaluation), at about 60 log-spaced
    // evaluation counts.
    std::vector<int> at;
    for (int k = 0; k <= 60; ++k) {
      const int e = static_cast<int>(std::lround(std::pow(static_cast<double>(opt.budget), k / 60.0)));
      if (at.empty() || e > at.back()) at.push_back(e);
    }
    Chart train;
    train.title = t.name + ": training score (best seen)";
    train.x_label = "evaluations";
    train.y_label = "median best training score (m)";
    train.x_log = true;
    for (int e : at) train.x.push_back(e);
    for (const std::string& m : opt.methods) {
      auto mt = it->second.find(m);
      if (mt == it->second.end()) continue;
      ChartSeries s;
      s.name = m;
      for (int e : at) {
        std::vector<double> v;
        for (const auto& [seed, r] : mt->second) v.push_back(r->best[e - 1]);
        s.y.push_back(quantile(v, 0.5));
      }
      train.series.push_back(std::move(s));
    }
    const std::vector<Panel> train_panels = family_panels(train.series);
    write_file_atomically(opt.out_dir + "/" + t.name + ".svg",
                          svg_figure(t.name + ": median best training score (m), the luckiest evaluation",
                                     "y: training score (m); x: evaluations", train.x, train_panels, true));
    train.series.clear();
    add_panel_charts(training_page, train, train_panels);
  }
  {
    Chart ecdf;
    ecdf.title = "ECDF over tasks: share of (run, target) pairs reached";
    ecdf.x_label = "evaluations";
    ecdf.y_label = "share of (run, target) pairs";
    ecdf.x = cx;
    ecdf.x_log = true;
    ecdf.y_min = 0;
    ecdf.y_max = 1;
    for (const std::string& m : opt.methods) {
      auto rt = reached.find(m);
      if (rt == reached.end() || pairs[m] <= 0) continue;
      ChartSeries s;
      s.name = m;
      for (double c : rt->second) s.y.push_back(c / pairs[m]);
      ecdf.series.push_back(std::move(s));
    }
    const std::vector<Panel> ecdf_panels = family_panels(ecdf.series);
    write_file_atomically(opt.out_dir + "/ecdf.svg",
                          svg_figure("Fixed-target ECDF over tasks (10 targets per task, held-out scores)",
                                     "y: share of (run, target) pairs reached; x: evaluations", cx, ecdf_panels, true,
                                     0.0, 1.0));
    ecdf.series.clear();
    add_panel_charts(page, ecdf, ecdf_panels);
  }
  for (Chart& c : training_page.charts) page.charts.push_back(std::move(c));
  write_report_html(opt.out_dir + "/report.html", page);
}

}  // namespace adam::suite
