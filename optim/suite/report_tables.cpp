// The report's tables: stats.csv and controllers.csv (every number, full precision), table.md
// (held-out medians, intervals and tests per task and budget; the controllers compared) and
// fidelity.md (the checks of the final robots); write_report() writes the whole report.
#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include "adam/evolution_run.hpp"
#include "adam/fidelity.hpp"
#include "detail/records.hpp"
#include "detail/report.hpp"

namespace adam::suite {
namespace detail {

void write_stats_csv(const Report& rep) {
  const SuiteOptions& opt = rep.opt;
  const std::vector<StatRow>& rows = rep.rows;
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

void write_controllers_csv(const Report& rep) {
  const SuiteOptions& opt = rep.opt;
  const std::vector<ControllerRow>& controllers = rep.controllers;
  if (controllers.empty()) return;
  std::ostringstream csv;
  csv << "environment,method,budget,controller,n,median,sine_n,sine_median,ratio,p_vs_sine,p_holm,a12_vs_sine\n";
  for (const ControllerRow& c : controllers)
    csv << c.env << "," << c.row->method << "," << c.row->budget << "," << c.controller << "," << c.row->heldout.size()
        << "," << csv_number(c.row->median) << "," << c.sine->heldout.size() << "," << csv_number(c.sine->median) << ","
        << csv_number(c.ratio) << "," << csv_number(c.p) << "," << csv_number(c.p_holm) << "," << csv_number(c.a12)
        << "\n";
  write_file_atomically(opt.out_dir + "/controllers.csv", csv.str());
}

namespace {

/// table.md's opening: what a cell and a test are, and the tasks not yet complete.
void table_intro(std::ostringstream& md, const Report& rep) {
  const SuiteOptions& opt = rep.opt;
  const std::vector<std::string>& incomplete = rep.incomplete;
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
}

/// table.md's section of each tabled task: a table per report budget, the best NLopt method
/// against the peer, the task's figures.
void task_tables(std::ostringstream& md, const Report& rep) {
  const SuiteOptions& opt = rep.opt;
  const std::vector<StatRow>& rows = rep.rows;
  const std::vector<int>& budgets = rep.budgets;
  const int trials = opt.simulation.trials;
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
}

/// table.md's table of the controllers compared (none without closed-loop tasks).
void controllers_table(std::ostringstream& md, const Report& rep) {
  const std::vector<ControllerRow>& controllers = rep.controllers;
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
}

/// fidelity.md from the checks in fidelity.csv of the tabled runs (the first check of each),
/// and table.md's line naming it; nothing when none of them was checked.
void fidelity_section(std::ostringstream& md, const Report& rep) {
  const SuiteOptions& opt = rep.opt;
  const std::map<std::string, MethodRuns>& by = rep.by;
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

}  // namespace

void write_table_md(const Report& rep) {
  std::ostringstream md;
  table_intro(md, rep);
  task_tables(md, rep);
  controllers_table(md, rep);
  fidelity_section(md, rep);
  md << "\n![fixed-target ECDF over tasks](ecdf.svg)\n";
  write_file_atomically(rep.opt.out_dir + "/table.md", md.str());
}

}  // namespace detail

void write_report(const SuiteOptions& command) {
  detail::Report rep;
  detail::collect_runs(rep, command);
  detail::compute_stats(rep);
  detail::write_stats_csv(rep);
  detail::compare_controllers(rep);
  detail::write_controllers_csv(rep);
  detail::write_table_md(rep);
  detail::write_plots(rep);
}

}  // namespace adam::suite
