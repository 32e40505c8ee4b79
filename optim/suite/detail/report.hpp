// Private to adam_suite: the report of a results folder (write_report()) in its steps. The
// statistics (report_stats.cpp) fill a Report from runs.csv; the tables (report_tables.cpp:
// stats.csv, controllers.csv, table.md, fidelity.md) and the plots (report_plots.cpp: the
// SVGs and report.html) are written from it.
#pragma once

#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "adam/suite.hpp"
#include "adam/suite_stats.hpp"

namespace adam::suite::detail {

/// Linear-interpolation quantile q of v (NaN when v is empty).
double quantile(std::vector<double> v, double q);
/// v with `digits` decimals.
std::string fmt(double v, int digits = 3);
/// A p-value or effect size for table.md: 7 significant digits (a recomputation agrees to
/// 1e-6), "-" when the comparison was not made.
std::string fmt_stat(double v);
/// Full precision for stats.csv; empty when not made.
std::string csv_number(double v);
/// The held-out score of a run at `budget` (NaN when it has none there).
double heldout_at(const RunRecord& r, int budget);
/// The family a method is drawn with: 17 lines on one chart cannot be told apart.
std::string method_family(const std::string& m);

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

/// One closed-loop controller's row against the open-loop sine's, the same method and budget.
struct ControllerRow {
  std::string env, controller;
  const StatRow* row = nullptr;
  const StatRow* sine = nullptr;
  double p = NAN, p_holm = NAN, a12 = NAN, ratio = NAN;
};

/// method -> seed -> run
using MethodRuns = std::map<std::string, std::map<std::uint64_t, const RunRecord*>>;

/// What the report is written from. Filled in place (its pointers point into itself).
struct Report {
  std::vector<RunRecord> runs;  ///< runs.csv
  SuiteOptions opt;             ///< the command's tasks and methods, then the folder's others
  /// task -> method -> seed -> run: the first line of a run whose curve reaches the budget,
  /// complete tasks only
  std::map<std::string, MethodRuns> by;
  std::vector<std::string> incomplete;  ///< "TASK (N of M runs)", not tabled
  std::size_t run_count = 0;            ///< runs in `by`
  std::vector<int> checkpoints;         ///< heldout_budgets(opt.budget)
  std::vector<int> budgets;             ///< the report budgets that are held-out budgets
  std::vector<StatRow> rows;            ///< by task, budget, method
  std::vector<ControllerRow> controllers;
};

/// Reads out_dir/runs.csv into `rep`: the report's scope, the complete tasks' runs, the budgets.
void collect_runs(Report& rep, const SuiteOptions& command);
/// The table's rows: medians, bootstrap intervals, tests against the peer and the best, Holm.
void compute_stats(Report& rep);
/// The controllers' comparisons (docs/suite.md, "Closed-loop tasks"), their own Holm family.
void compare_controllers(Report& rep);

/// stats.csv and controllers.csv (when there are controllers).
void write_stats_csv(const Report& rep);
void write_controllers_csv(const Report& rep);
/// table.md, and fidelity.md when fidelity.csv has checks of the tabled runs.
void write_table_md(const Report& rep);
/// One SVG per task of the held-out fixed-budget curves and of the training curves, the
/// fixed-target ECDF over tasks (ecdf.svg) and report.html with them.
void write_plots(const Report& rep);

}  // namespace adam::suite::detail
