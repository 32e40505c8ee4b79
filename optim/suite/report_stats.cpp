// The report's statistics: which runs of runs.csv are tabled (complete tasks only), each
// (task, method, budget)'s held-out median with its bootstrap interval, the Mann-Whitney tests
// against the peer and the best method with Holm's correction over the table, and the
// closed-loop controllers against the open-loop sine.
#include <algorithm>
#include <cmath>
#include <set>

#include "adam/suite_stats.hpp"
#include "detail/report.hpp"

namespace adam::suite::detail {
namespace {

/// FNV-1a of a text: a portable seed for each bootstrap.
std::uint64_t fnv1a(const std::string& text) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : text) h = (h ^ c) * 0x100000001b3ull;
  return h;
}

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

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  if (v.empty()) return NAN;
  const double pos = q * static_cast<double>(v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(std::floor(pos));
  const double frac = pos - static_cast<double>(i);
  return i + 1 < v.size() ? v[i] * (1 - frac) + v[i + 1] * frac : v[i];
}

std::string fmt(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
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

void collect_runs(Report& rep, const SuiteOptions& command) {
  rep.runs = read_runs(command.out_dir + "/runs.csv");
  rep.opt = report_scope(command, rep.runs);
  const std::vector<RunRecord>& runs = rep.runs;
  const SuiteOptions& opt = rep.opt;
  // task -> method -> seed -> run; the first line of a (task, method, seed) counts (a run
  // appended twice, by two suites on one folder, counts once).
  std::map<std::string, MethodRuns>& by = rep.by;
  for (const RunRecord& r : runs)
    if (static_cast<int>(r.best.size()) >= opt.budget) by[r.task][r.method].emplace(r.seed, &r);
  // Only a complete task (every method, every seed) is tabled: statistics over part of its
  // runs (an interrupted suite) would compare unequal samples and change Holm's family for the
  // tasks that are complete. An incomplete one is named with its count instead.
  std::vector<std::string>& incomplete = rep.incomplete;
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
  std::size_t& run_count = rep.run_count;
  for (const auto& [task, methods] : by)
    for (const auto& [method, seeds] : methods) run_count += seeds.size();
  rep.checkpoints = heldout_budgets(opt.budget);
  const std::vector<int>& checkpoints = rep.checkpoints;
  std::vector<int>& budgets = rep.budgets;  // the report budgets that are held-out budgets
  for (int b : opt.report_budgets)
    if (std::find(checkpoints.begin(), checkpoints.end(), b) != checkpoints.end()) budgets.push_back(b);
}

void compute_stats(Report& rep) {
  const SuiteOptions& opt = rep.opt;
  const std::map<std::string, MethodRuns>& by = rep.by;
  const std::vector<int>& budgets = rep.budgets;
  std::vector<StatRow>& rows = rep.rows;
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
}

void compare_controllers(Report& rep) {
  const std::vector<StatRow>& rows = rep.rows;
  // For every closed-loop task ENV_cpg or ENV_neural whose ENV_sine is in the table: each
  // method's held-out scores against the same method's on the sine, at each budget. Its own
  // Holm family; controllers.csv has the numbers.
  std::vector<ControllerRow>& controllers = rep.controllers;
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
}

}  // namespace adam::suite::detail
