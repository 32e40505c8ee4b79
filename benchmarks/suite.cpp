#include "suite.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "adam/evolution_run.hpp"
#include "adam/refine.hpp"
#include "adam/script.hpp"
#include "adam/viewer.hpp"
#include "suite_ga.hpp"

namespace adam::suite {
namespace {

/// splitmix64: a small, portable generator for random search.
struct SplitMix {
  std::uint64_t s;
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
};

/// Records every score into a best-so-far curve, stopping at the budget.
struct Curve {
  int budget;
  std::vector<double> best;
  bool full() const { return static_cast<int>(best.size()) >= budget; }
  void add(double f) {
    if (full()) return;
    best.push_back(best.empty() ? f : std::max(best.back(), f));
  }
};

/// pagmo user-defined problem: minimise minus the fitness; every evaluation is recorded.
/// Thrown inside pagmo's loop to end an interrupted run.
struct Stopped {};

struct PagmoProblem {
  const std::atomic<bool>* stop = nullptr;
  const RobotSpec* robot = nullptr;
  const ParameterMap* map = nullptr;
  const RefineOptions* options = nullptr;
  Curve* curve = nullptr;
  pagmo::vector_double fitness(const pagmo::vector_double& x) const {
    if (stop && stop->load()) throw Stopped{};
    const RefineEval e = evaluate_candidate(*robot, *map, x, *options);
    curve->add(e.fitness);
    return {-e.fitness};
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const { return {map->lower(), map->upper()}; }
};

RefineOptions base_options(const Task& task, std::uint64_t seed, const SimulationOptions& simulation) {
  RefineOptions o;
  o.seed = seed;
  o.simulation = simulation;
  o.simulation.time_s = task.time_s;
  // Every seed of the suite draws its own trials (deterministic methods too).
  o.simulation.trial_seed = run_trial_seed(simulation.trial_seed, seed);
  return o;
}

}  // namespace

std::vector<Task> default_tasks(const std::string& data_dir, double time_s) {
  std::vector<Task> t = {
      {"quad_phase", data_dir + "/quadruped.adam", "phase", time_s},
      {"quad_phase_amp", data_dir + "/quadruped.adam", "phase,amplitude", time_s},
      {"worm_phase", data_dir + "/worm.adam", "phase", time_s},
      {"evolved_phase", data_dir + "/evolved.adam", "phase", time_s},
  };
  return t;
}

std::vector<std::string> default_methods() {
  std::vector<std::string> m = refine_algorithms();
  m.push_back("ga");
  m.push_back("random");
  m.push_back("pagmo_cmaes");
  return m;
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
  Curve curve{budget, {}};
  if (stopped()) {  // stopped before it began (a cancelled MPI job): nothing evaluated
    rec.status = kInterrupted;
    return rec;
  }
  rec.start_fitness = evaluate_candidate(robot, map, map.encode(robot), o).fitness;

  if (method == "random") {
    SplitMix rng{seed * 0x2545F4914F6CDD1Dull + 1};
    const auto lo = map.lower(), hi = map.upper();
    curve.add(rec.start_fitness);  // the start point is the first sample, as for every method
    while (!curve.full() && !stopped()) {
      std::vector<double> x(map.dimension());
      for (std::size_t k = 0; k < x.size(); ++k) x[k] = lo[k] + rng.uniform() * (hi[k] - lo[k]);
      curve.add(evaluate_candidate(robot, map, x, o).fitness);
    }
    rec.status = "BUDGET";
  } else if (method == "pagmo_cmaes") {
    // The whole of pagmo's part is inside the try: pushing the first individuals evaluates them.
    try {
      PagmoProblem udp{stop, &robot, &map, &o, &curve};
      pagmo::problem prob(udp);
      const auto n = static_cast<double>(map.dimension());
      const unsigned lambda = 4u + static_cast<unsigned>(std::floor(3.0 * std::log(n)));
      const unsigned gens =
          static_cast<unsigned>(std::max(1, (budget - static_cast<int>(lambda)) / static_cast<int>(lambda) + 1));
      // Defaults of pagmo's cmaes, with force_bounds so candidates stay in the box; the start
      // point is the first individual (the others are uniform in the bounds).
      pagmo::population pop(prob, 0u, static_cast<unsigned>(seed));
      pop.push_back(map.encode(robot));
      SplitMix rng{seed * 0x9E3779B97F4A7C15ull + 7};
      const auto lo = map.lower(), hi = map.upper();
      for (unsigned i = 1; i < lambda; ++i) {
        pagmo::vector_double x(map.dimension());
        for (std::size_t k = 0; k < x.size(); ++k) x[k] = lo[k] + rng.uniform() * (hi[k] - lo[k]);
        pop.push_back(x);
      }
      pagmo::algorithm algo(pagmo::cmaes(gens, -1, -1, -1, -1, 0.5, 1e-6, 1e-6, false, true, static_cast<unsigned>(seed)));
      algo.evolve(pop);
      rec.status = curve.full() ? "BUDGET" : "CONVERGED";
    } catch (const Stopped&) {
      rec.status = kInterrupted;
    }
  } else if (method == "ga") {
    rec.status = run_restricted_ga(robot, task.params, seed, budget, o.simulation, curve.best, stop);
    if (curve.best.size() > static_cast<std::size_t>(budget)) curve.best.resize(budget);
  } else {
    o.algorithm = method;
    o.max_evals = budget;
    o.stop = stop;
    const RefineResult r = refine(robot, map, o);
    for (const RefineEval& e : r.trace) curve.add(e.fitness);
    rec.status = r.status;
  }
  if (stopped() && !curve.full()) rec.status = kInterrupted;  // cut short: not a result
  if (curve.best.empty()) curve.add(rec.start_fitness);
  while (!curve.full()) curve.best.push_back(curve.best.back());  // stopped early: keeps its best
  rec.best = std::move(curve.best);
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
  return o.str();
}

std::string key(const std::string& task, const std::string& method, std::uint64_t seed) {
  return task + "|" + method + "|" + std::to_string(seed);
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

bool is_deterministic(const std::string& method) { return method.rfind("LN_", 0) == 0; }

std::vector<RunRecord> read_runs(const std::string& path) {
  std::vector<RunRecord> out;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line.rfind("task,", 0) == 0) continue;
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    if (f.size() != 7) continue;  // a line cut by a kill: ignored, the run is redone
    RunRecord r;
    r.task = f[0];
    r.method = f[1];
    r.seed = std::stoull(f[2]);
    r.start_fitness = std::stod(f[3]);
    r.wall_s = std::stod(f[4]);
    r.status = f[5];
    std::stringstream bs(f[6]);
    for (std::string x; std::getline(bs, x, ';');) r.best.push_back(std::stod(x));
    if (!r.best.empty()) out.push_back(std::move(r));
  }
  return out;
}

int run_suite(const SuiteOptions& opt) {
  namespace fs = std::filesystem;
  fs::create_directories(opt.out_dir);
  // One suite per folder at a time: a second one would run the same jobs twice.
  const std::string lock_path = opt.out_dir + "/.lock";
  const int lock_fd = ::open(lock_path.c_str(), O_CREAT | O_RDWR, 0644);
  if (lock_fd < 0 || ::flock(lock_fd, LOCK_EX | LOCK_NB) != 0)
    throw std::runtime_error("another adam bench suite is running on " + opt.out_dir);
  struct Unlock {  // the lock file goes with the lock (removed while still held)
    int fd;
    std::string path;
    ~Unlock() {
      ::unlink(path.c_str());
      ::close(fd);
    }
  } unlock{lock_fd, lock_path};
  const std::string runs_path = opt.out_dir + "/runs.csv";
  // The physics of the runs already here must be the physics of the runs to come: one table
  // of runs made with two settings would compare nothing.
  const std::string settings_path = opt.out_dir + "/settings.json";
  if (fs::exists(settings_path)) {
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
  } else {
    if (!read_runs(runs_path).empty())
      std::fprintf(stderr,
                   "adam bench suite: warning: %s has runs but no settings.json (a suite from before the simulation "
                   "options were recorded): its runs cannot be checked against these options; they are recorded now\n",
                   opt.out_dir.c_str());
    write_file_atomically(settings_path, settings_json(opt.simulation));
  }
  std::set<std::string> done;
  for (const RunRecord& r : read_runs(runs_path))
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
      for (int s = 1; s <= (is_deterministic(m) ? 1 : opt.seeds); ++s)
        if (!done.count(key(t.name, m, static_cast<std::uint64_t>(s)))) jobs.push_back({&t, m, static_cast<std::uint64_t>(s)});
  }
  const bool fresh = !fs::exists(runs_path);
  std::ofstream out(runs_path, std::ios::app);
  if (!out) throw std::runtime_error("cannot write " + runs_path);
  if (fresh) out << "task,method,seed,start_fitness,wall_s,status,best_per_evaluation\n" << std::flush;
  std::mutex mu;
  std::atomic<std::size_t> next{0};
  std::atomic<int> finished{0};
  std::string first_error;
  const auto t0 = std::chrono::steady_clock::now();
  int workers = opt.workers > 0 ? opt.workers : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  workers = std::min<int>(workers, static_cast<int>(std::max<std::size_t>(1, jobs.size())));
  auto work = [&] {
    for (;;) {
      if (opt.stop && opt.stop->load()) return;
      const std::size_t i = next.fetch_add(1);
      if (i >= jobs.size()) return;
      try {
        const RunRecord r = run_one(*jobs[i].task, jobs[i].method, jobs[i].seed, opt.budget, opt.simulation, opt.stop);
        if (r.status == kInterrupted) return;
        std::lock_guard<std::mutex> lock(mu);
        out << record_line(r) << "\n" << std::flush;
        const int n = ++finished;
        if (opt.progress) {
          const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          std::fprintf(stderr, "\rsuite: %d/%zu runs  last %s/%s/%llu best %.3f  ETA %.0f s    ", n, jobs.size(),
                       r.task.c_str(), r.method.c_str(), static_cast<unsigned long long>(r.seed), r.best.back(),
                       el / n * static_cast<double>(jobs.size() - static_cast<std::size_t>(n)));
        }
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lock(mu);
        if (first_error.empty())
          first_error = jobs[i].task->name + "/" + jobs[i].method + ": " + e.what();
      }
    }
  };
  if (opt.runner) {
    // Elsewhere (MPI ranks): the same jobs, the same records, appended as they arrive.
    std::vector<SuiteJob> remote;
    for (const Job& j : jobs) remote.push_back({*j.task, j.method, j.seed, opt.budget, opt.simulation});
    opt.runner(remote, [&](std::size_t, const RunRecord& r) {
      if (r.status == kInterrupted) return;  // a run cancelled by the stop: not a result
      out << record_line(r) << "\n" << std::flush;
      const int n = ++finished;
      if (opt.progress)
        std::fprintf(stderr, "\rsuite: %d/%zu runs  last %s/%s/%llu best %.3f    ", n, jobs.size(), r.task.c_str(),
                     r.method.c_str(), static_cast<unsigned long long>(r.seed), r.best.back());
    });
  } else {
    std::vector<std::thread> pool;
    for (int w = 0; w < workers; ++w) pool.emplace_back(work);
    for (auto& t : pool) t.join();
  }
  if (opt.progress && !jobs.empty()) std::fprintf(stderr, "\n");
  out.close();
  if (!first_error.empty()) throw std::runtime_error(first_error);
  write_report(opt);
  return finished.load();
}

namespace {

constexpr const char* kTrialSeedRule = "run seed k uses trial seed trial_seed + k - 1";

/// The command-line option of a recorded field, for messages.
std::string option_of(const std::string& key) {
  static const std::map<std::string, std::string> kOptions = {
      {"time_s", "--time"},           {"dt_s", "--dt"},
      {"stepper", "--exact/--quick"}, {"quick_iterations", "--iterations"},
      {"trials", "--trials"},         {"trial_seed", "--trial-seed"},
      {"statistic", "--statistic"},   {"settle_s", "--settle"},
      {"max_motor_torque_nm", "--max-torque"}, {"max_motor_speed_rps", "--max-speed"},
      {"max_energy_gain", "--max-energy-gain"},
  };
  const auto it = kOptions.find(key);
  return it != kOptions.end() ? it->second : key + " (--legacy-physics)";
}

}  // namespace

std::string settings_json(const SimulationOptions& simulation) {
  nlohmann::json j;
  j["simulation"] = nlohmann::json::parse(simulation_options_to_json(simulation));
  j["trial_seeds"] = kTrialSeedRule;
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
  if (was.value("trial_seeds", std::string()) != now["trial_seeds"].get<std::string>())
    add("trial seeds: recorded '" + was.value("trial_seeds", std::string("(none)")) + "', now '" +
        now["trial_seeds"].get<std::string>() + "'");
  const nlohmann::json& a = was["simulation"];
  const nlohmann::json& b = now["simulation"];
  for (auto it = b.begin(); it != b.end(); ++it) {
    const std::string recorded_value = a.contains(it.key()) ? a[it.key()].dump() : "(none)";
    if (!a.contains(it.key()) || a[it.key()] != it.value())
      add(option_of(it.key()) + ": recorded " + recorded_value + ", given " + it.value().dump());
  }
  for (auto it = a.begin(); it != a.end(); ++it)
    if (!b.contains(it.key())) add(it.key() + ": recorded " + it.value().dump() + ", unknown now");
  return diff;
}

void write_report(const SuiteOptions& opt) {
  const std::vector<RunRecord> runs = read_runs(opt.out_dir + "/runs.csv");
  std::map<std::string, std::map<std::string, std::vector<const RunRecord*>>> by;  // task -> method -> runs
  std::set<std::string> seen;  // a run appended twice (two suites on one folder) counts once
  for (const RunRecord& r : runs)
    if (static_cast<int>(r.best.size()) >= opt.budget && seen.insert(key(r.task, r.method, r.seed)).second)
      by[r.task][r.method].push_back(&r);
  std::ofstream md(opt.out_dir + "/table.md");
  md << "# Refinement suite: median [interquartile range] of the best fitness (m)\n\n"
     << "Each cell: best head distance after that many evaluations, over the seeds run (n).\n"
     << "Every method starts from the script's robot and scores candidates the same way\n"
     << "(invalid candidates score -1). Local methods (LN_*) start from that robot and use no\n"
     << "random numbers, so one run stands for every seed. Produced by `adam bench suite`;\n"
     << "raw curves in runs.csv.\n";
  ReportPage page;
  page.title = "Adam refinement suite";
  page.subtitle = "median best fitness over seeds vs evaluations; table.md has the numbers";
  page.facts = {{"tasks", std::to_string(opt.tasks.size())},
                {"methods", std::to_string(opt.methods.size())},
                {"seeds", std::to_string(opt.seeds)},
                {"budget", std::to_string(opt.budget)},
                {"runs", std::to_string(seen.size())}};
  static const char* kColors[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2",
                                  "#7f7f7f", "#bcbd22", "#17becf", "#000000", "#aec7e8", "#ffbb78", "#98df8a"};
  for (const Task& t : opt.tasks) {
    auto it = by.find(t.name);
    if (it == by.end()) continue;
    md << "\n## " << t.name << " (" << t.params << ", " << fmt(t.time_s, 0) << " s simulated)\n\n| method | n |";
    for (int b : opt.report_budgets) md << " " << b << " |";
    md << "\n|---|---|";
    for (std::size_t i = 0; i < opt.report_budgets.size(); ++i) md << "---|";
    md << "\n";
    std::map<std::uint64_t, double> starts;
    std::map<std::string, double> median_at_200;
    for (const std::string& m : opt.methods) {
      auto mt = it->second.find(m);
      if (mt == it->second.end()) continue;
      md << "| " << m << " | " << (is_deterministic(m) ? "1 (deterministic)" : std::to_string(mt->second.size()))
         << " |";
      for (int b : opt.report_budgets) {
        std::vector<double> v;
        for (const RunRecord* r : mt->second)
          if (static_cast<int>(r->best.size()) >= b) v.push_back(r->best[b - 1]);
        if (v.empty()) {
          md << " - |";
          continue;
        }
        md << " " << fmt(quantile(v, 0.5)) << " [" << fmt(quantile(v, 0.25), 2) << ", " << fmt(quantile(v, 0.75), 2)
           << "] |";
        if (b == 200) median_at_200[m] = quantile(v, 0.5);
      }
      md << "\n";
      for (const RunRecord* r : mt->second) starts[r->seed] = r->start_fitness;
    }
    // Each seed draws its own trials, so the unrefined robot scores per seed (in seed order,
    // whatever order the runs finished in).
    std::vector<double> start_values;
    for (const auto& [seed, f] : starts) start_values.push_back(f);
    md << "\nUnrefined robot: " << fmt(quantile(start_values, 0.5)) << " m (median over " << start_values.size()
       << " seed" << (start_values.size() == 1 ? "" : "s") << ").";
    if (!median_at_200.empty() && median_at_200.count("pagmo_cmaes")) {
      std::string best_m;
      double best_v = -1e300;
      for (const auto& [m, v] : median_at_200)
        if (m != "pagmo_cmaes" && v > best_v) best_v = v, best_m = m;
      const double peer = median_at_200["pagmo_cmaes"];
      md << " At 200 evaluations the best Adam method is " << best_m << " (median " << fmt(best_v) << " m) against "
         << "pagmo2 CMA-ES " << fmt(peer) << " m: " << (best_v > peer ? "Adam's best beats the peer." : "the peer is not beaten.");
    }
    md << "\n\n![convergence](" << t.name << ".svg)\n";

    // Convergence plot: median best-so-far per evaluation, one line per method.
    const int W = 900, H = 520, L = 70, R = 190, T = 40, B = 50;
    double ymin = 1e300, ymax = -1e300;
    std::map<std::string, std::vector<double>> med;
    for (const std::string& m : opt.methods) {
      auto mt = it->second.find(m);
      if (mt == it->second.end()) continue;
      std::vector<double> curve(opt.budget);
      for (int e = 0; e < opt.budget; ++e) {
        std::vector<double> v;
        for (const RunRecord* r : mt->second)
          if (static_cast<int>(r->best.size()) > e) v.push_back(r->best[e]);
        curve[e] = quantile(v, 0.5);
        ymin = std::min(ymin, curve[e]);
        ymax = std::max(ymax, curve[e]);
      }
      med[m] = std::move(curve);
    }
    if (med.empty()) continue;
    if (ymax <= ymin) ymax = ymin + 1;
    {
      // The same curves in the report page, at about 60 log-spaced evaluation counts.
      Chart chart;
      chart.title = t.name + " (" + t.params + ")";
      chart.x_label = "evaluations";
      chart.y_label = "median best fitness (m)";
      std::vector<int> at;
      for (int k = 0; k <= 60; ++k) {
        const int e = static_cast<int>(std::lround(std::pow(static_cast<double>(opt.budget), k / 60.0)));
        if (at.empty() || e > at.back()) at.push_back(e);
      }
      for (int e : at) chart.x.push_back(e);
      for (const std::string& m : opt.methods) {
        auto mt = med.find(m);
        if (mt == med.end()) continue;
        ChartSeries series;
        series.name = m;
        for (int e : at) series.y.push_back(mt->second[e - 1]);
        chart.series.push_back(std::move(series));
      }
      page.charts.push_back(std::move(chart));
    }
    std::ofstream svg(opt.out_dir + "/" + t.name + ".svg");
    svg << "<svg xmlns='http://www.w3.org/2000/svg' width='" << W << "' height='" << H
        << "' font-family='sans-serif' font-size='12'>\n<rect width='100%' height='100%' fill='white'/>\n";
    svg << "<text x='" << L << "' y='24' font-size='15'>" << t.name << ": median best fitness (m) vs evaluations</text>\n";
    auto X = [&](double e) { return L + (W - L - R) * std::log10(e) / std::log10(static_cast<double>(opt.budget)); };
    auto Y = [&](double y) { return H - B - (H - T - B) * (y - ymin) / (ymax - ymin); };
    svg << "<rect x='" << L << "' y='" << T << "' width='" << W - L - R << "' height='" << H - T - B
        << "' fill='none' stroke='#444'/>\n";
    for (int e : {1, 10, 50, 100, 200, 500, 1000, 2000}) {
      if (e > opt.budget) continue;
      svg << "<line x1='" << X(e) << "' x2='" << X(e) << "' y1='" << T << "' y2='" << H - B
          << "' stroke='#ddd'/><text x='" << X(e) - 10 << "' y='" << H - B + 18 << "'>" << e << "</text>\n";
    }
    for (int k = 0; k <= 5; ++k) {
      const double y = ymin + (ymax - ymin) * k / 5;
      svg << "<line x1='" << L << "' x2='" << W - R << "' y1='" << Y(y) << "' y2='" << Y(y)
          << "' stroke='#eee'/><text x='" << 8 << "' y='" << Y(y) + 4 << "'>" << fmt(y, 2) << "</text>\n";
    }
    svg << "<text x='" << (L + W - R) / 2 - 40 << "' y='" << H - 12 << "'>evaluations (log scale)</text>\n";
    int c = 0;
    for (const std::string& m : opt.methods) {
      auto mt = med.find(m);
      if (mt == med.end()) continue;
      const char* col = kColors[c % 14];
      svg << "<polyline fill='none' stroke='" << col << "' stroke-width='1.6' points='";
      for (int e = 0; e < opt.budget; ++e) svg << X(e + 1) << "," << Y(mt->second[e]) << " ";
      svg << "'/>\n<text x='" << W - R + 10 << "' y='" << T + 14 + 16 * c << "' fill='" << col << "'>" << m
          << "</text>\n";
      ++c;
    }
    svg << "</svg>\n";
  }
  write_report_html(opt.out_dir + "/report.html", page);
}

}  // namespace adam::suite
