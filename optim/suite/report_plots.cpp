// The report's plots: per task the held-out fixed-budget curves (TASK_fixed_budget.svg) and
// the training curves (TASK.svg), one panel per method family; the fixed-target ECDF over
// tasks (ecdf.svg); report.html with the same charts.
#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <sstream>

#include "adam/evolution_run.hpp"
#include "adam/viewer.hpp"
#include "adam/xml_escape.hpp"
#include "detail/report.hpp"

namespace adam::suite::detail {
namespace {

const char* const kColors[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2",
                               "#7f7f7f", "#bcbd22", "#17becf", "#000000", "#aec7e8", "#ffbb78", "#98df8a",
                               "#c5b0d5", "#c49c94", "#f7b6d2"};
constexpr std::size_t kColorCount = sizeof kColors / sizeof kColors[0];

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

/// The fixed-target ECDF's counts over tasks.
struct Ecdf {
  std::map<std::string, std::vector<double>> reached;  // method -> [checkpoint] pairs reached
  std::map<std::string, double> pairs;                 // method -> pairs
};

/// Adds one task's (run, target) pairs to the ECDF: 10 targets evenly between the median
/// held-out score at the first evaluation (of `firsts`) and `top`, the best at the budget.
void count_targets(const Report& rep, const MethodRuns& runs, const std::vector<double>& firsts, double top, Ecdf& ecdf) {
  const SuiteOptions& opt = rep.opt;
  const std::vector<int>& checkpoints = rep.checkpoints;
  std::map<std::string, std::vector<double>>& reached = ecdf.reached;
  std::map<std::string, double>& pairs = ecdf.pairs;
  if (!firsts.empty() && top > quantile(firsts, 0.5)) {
    const double lo = quantile(firsts, 0.5);
    for (const std::string& m : opt.methods) {
      auto mt = runs.find(m);
      if (mt == runs.end()) continue;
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
}

/// One series a method of the report with runs of the task (in the report's order), named
/// after it; `fill(series, seeds)` gives it its points from the method's runs by seed.
template <class Fill>
std::vector<ChartSeries> method_series(const Report& rep, const MethodRuns& runs, Fill fill) {
  std::vector<ChartSeries> out;
  for (const std::string& m : rep.opt.methods) {
    auto mt = runs.find(m);
    if (mt == runs.end()) continue;
    ChartSeries s;
    s.name = m;
    fill(s, mt->second);
    out.push_back(std::move(s));
  }
  return out;
}

/// One task's held-out fixed-budget figure (TASK_fixed_budget.svg, its charts on `page`) and
/// its pairs of the ECDF; false when no method of the report has runs of the task.
bool fixed_budget_plot(const Report& rep, const Task& t, const MethodRuns& runs, ReportPage& page, Ecdf& ecdf) {
  const SuiteOptions& opt = rep.opt;
  const std::vector<int>& checkpoints = rep.checkpoints;
  const std::vector<double> cx(checkpoints.begin(), checkpoints.end());
  std::vector<double> firsts;
  double top = -1e300;
  const std::vector<ChartSeries> fixed = method_series(rep, runs, [&](ChartSeries& s, const auto& seeds) {
    for (int c : checkpoints) {
      std::vector<double> v;
      for (const auto& [seed, r] : seeds)
        if (!std::isnan(heldout_at(*r, c))) v.push_back(heldout_at(*r, c));
      s.y.push_back(v.empty() ? NAN : quantile(v, 0.5));
      s.lo.push_back(v.empty() ? NAN : quantile(v, 0.25));
      s.hi.push_back(v.empty() ? NAN : quantile(v, 0.75));
    }
    for (const auto& [seed, r] : seeds) {
      if (!std::isnan(heldout_at(*r, checkpoints.front()))) firsts.push_back(heldout_at(*r, checkpoints.front()));
      if (!std::isnan(heldout_at(*r, opt.budget))) top = std::max(top, heldout_at(*r, opt.budget));
    }
  });
  if (fixed.empty()) return false;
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
  count_targets(rep, runs, firsts, top, ecdf);
  return true;
}

/// One task's training figure (TASK.svg, its charts on `page`): the best score seen (the
/// luckiest evaluation), at about 60 log-spaced evaluation counts.
void training_plot(const Report& rep, const Task& t, const MethodRuns& runs, ReportPage& page) {
  const SuiteOptions& opt = rep.opt;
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
  train.series = method_series(rep, runs, [&](ChartSeries& s, const auto& seeds) {
    for (int e : at) {
      std::vector<double> v;
      for (const auto& [seed, r] : seeds) v.push_back(r->best[e - 1]);
      s.y.push_back(quantile(v, 0.5));
    }
  });
  const std::vector<Panel> train_panels = family_panels(train.series);
  write_file_atomically(opt.out_dir + "/" + t.name + ".svg",
                        svg_figure(t.name + ": median best training score (m), the luckiest evaluation",
                                   "y: training score (m); x: evaluations", train.x, train_panels, true));
  train.series.clear();
  add_panel_charts(page, train, train_panels);
}

/// The fixed-target ECDF over tasks (ecdf.svg, its charts on `page`).
void ecdf_plot(const Report& rep, Ecdf& counts, ReportPage& page) {
  const SuiteOptions& opt = rep.opt;
  const std::vector<double> cx(rep.checkpoints.begin(), rep.checkpoints.end());
  std::map<std::string, std::vector<double>>& reached = counts.reached;
  std::map<std::string, double>& pairs = counts.pairs;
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

}  // namespace

void write_plots(const Report& rep) {
  const SuiteOptions& opt = rep.opt;
  ReportPage page;
  page.title = "Adam refinement suite";
  page.subtitle = "held-out scores of the best-so-far solutions against evaluations; table.md has the tests";
  page.facts = {{"tasks", std::to_string(opt.tasks.size())},
                {"methods", std::to_string(opt.methods.size())},
                {"seeds", std::to_string(opt.seeds)},
                {"budget", std::to_string(opt.budget)},
                {"runs", std::to_string(rep.run_count)}};
  // Fixed-target ECDF: per task, 10 targets evenly between the median held-out score at the
  // first evaluation and the best held-out score any run reached at the budget; a (run,
  // target) pair is reached at the first held-out budget whose score (or an earlier one's)
  // is at least the target.
  Ecdf ecdf;
  ReportPage training_page;  // the training charts, drawn after the held-out ones
  for (const Task& t : opt.tasks) {
    auto it = rep.by.find(t.name);
    if (it == rep.by.end()) continue;
    if (!fixed_budget_plot(rep, t, it->second, page, ecdf)) continue;
    training_plot(rep, t, it->second, training_page);
  }
  ecdf_plot(rep, ecdf, page);
  for (Chart& c : training_page.charts) page.charts.push_back(std::move(c));
  write_report_html(opt.out_dir + "/report.html", page);
}

}  // namespace adam::suite::detail
