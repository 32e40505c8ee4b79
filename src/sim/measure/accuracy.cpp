// `adam bench accuracy`: error against a converged reference of the same engine, against
// cost (Erez, Tassa and Todorov 2015). See accuracy.hpp for the protocol.
#include "adam/accuracy.hpp"

#include "adam/xml_escape.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <time.h>
#include <unistd.h>

#include "adam/parallel.hpp"
#include "adam/script.hpp"
#include "adam/sim_measure.hpp"

namespace adam::bench {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

AccuracyConfig ode_quick(int iterations, double dt) {
  AccuracyConfig c;
  c.engine = Engine::Ode;
  c.config = "quick it" + std::to_string(iterations);
  c.dt_s = dt;
  c.stepper = Stepper::Quick;
  c.quick_iterations = iterations;
  return c;
}

AccuracyConfig ode_exact(double dt, bool reference = false) {
  AccuracyConfig c;
  c.engine = Engine::Ode;
  c.config = "exact";
  c.dt_s = dt;
  c.stepper = Stepper::Exact;
  c.reference = reference;
  return c;
}

// MuJoCo at one substep: dt is its step (and the control step). The engine's default sets the
// controls every dt and takes `substeps` MuJoCo steps of dt / substeps: "implicit x4".
AccuracyConfig mujoco(MujocoIntegrator integrator, double dt, bool reference = false, int substeps = 1) {
  AccuracyConfig c;
  c.engine = Engine::Mujoco;
  c.config = std::string(to_string(integrator)) + (substeps > 1 ? " x" + std::to_string(substeps) : "");
  c.dt_s = dt;
  c.substeps = substeps;
  c.integrator = integrator;
  c.reference = reference;
  return c;
}

double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double median(std::vector<double> v) { return apply_statistic(TrialStatistic::Median, std::move(v)); }

std::string fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

// JSON ------------------------------------------------------------------------------------

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (unsigned char ch : s) {
    switch (ch) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      default:
        if (ch < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", ch);
          out += buf;
        } else {
          out += static_cast<char>(ch);
        }
    }
  }
  return out + "\"";
}

std::string json_number(double v) { return std::isfinite(v) ? fmt("%.10g", v) : "null"; }

std::string json_bool(bool b) { return b ? "true" : "false"; }

// SVG -------------------------------------------------------------------------------------


const char* family_colour(const std::string& engine, const std::string& config) {
  if (engine == "ode") {
    if (config == "quick it10") return "#1f77b4";
    if (config == "quick it40") return "#17becf";
    return "#2ca02c";  // exact
  }
  if (config == "implicit") return "#d62728";
  if (config == "implicit x4") return "#8c564b";
  if (config == "euler") return "#ff7f0e";
  return "#9467bd";  // rk4
}

std::string family_name(const std::string& engine, const std::string& config) {
  return (engine == "ode" ? "ODE " : "MuJoCo ") + config;
}

}  // namespace

std::vector<AccuracyConfig> accuracy_configs() {
  std::vector<AccuracyConfig> c;
  for (int it : {10, 40})
    for (double dt : {0.01, 0.005, 0.0025}) c.push_back(ode_quick(it, dt));
  for (double dt : {0.01, 0.005}) c.push_back(ode_exact(dt));
  c.push_back(ode_exact(0.00125, true));
  for (double dt : {0.01, 0.005, 0.0025}) c.push_back(mujoco(MujocoIntegrator::Implicit, dt));
  for (double dt : {0.005, 0.0025}) c.push_back(mujoco(MujocoIntegrator::Euler, dt));
  for (double dt : {0.01, 0.005}) c.push_back(mujoco(MujocoIntegrator::Rk4, dt));
  const SimulationOptions d = default_simulation_options();
  c.push_back(mujoco(MujocoIntegrator::Implicit, d.dt_s, false, d.mujoco_substeps));
  c.push_back(mujoco(MujocoIntegrator::Implicit, 0.000625, true));
  return c;
}

SimulationOptions accuracy_options(const AccuracyConfig& config, double time_s, int trials) {
  SimulationOptions o = held_out(default_simulation_options(), trials);
  o.time_s = time_s;
  o.engine = config.engine;
  o.dt_s = config.dt_s;
  if (config.engine == Engine::Ode) {
    o.stepper = config.stepper;
    o.quick_iterations = config.quick_iterations;
  } else {
    o.mujoco_integrator = config.integrator;
    o.mujoco_substeps = config.substeps;
  }
  return o;
}

bool is_default_config(const AccuracyConfig& config) {
  const SimulationOptions d = default_simulation_options();
  return !config.reference && config.engine == d.engine && config.engine == Engine::Ode &&
         config.stepper == d.stepper && config.dt_s == d.dt_s &&
         (d.stepper == Stepper::Exact || config.quick_iterations == d.quick_iterations);
}

std::vector<std::pair<std::string, RobotSpec>> accuracy_robots(std::vector<std::string>* notes) {
  std::vector<std::pair<std::string, RobotSpec>> robots;
  robots.emplace_back("worm5", worm(5));
  robots.emplace_back("worm20", worm(20));
  robots.emplace_back("quadruped", quadruped());
  namespace fs = std::filesystem;
  const fs::path here = "data/evolved.adam";
  const fs::path source = fs::path(__FILE__).parent_path().parent_path() / "data" / "evolved.adam";
  std::error_code ec;
  fs::path found;
  if (fs::is_regular_file(here, ec))
    found = here;
  else if (fs::is_regular_file(source, ec))
    found = source;
  if (found.empty()) {
    if (notes) notes->push_back("evolved skipped: data/evolved.adam not found (in the working folder or " +
                                source.string() + ")");
    return robots;
  }
  try {
    robots.emplace_back("evolved", load_robot(found.string()));
  } catch (const std::exception& e) {
    if (notes) notes->push_back("evolved skipped: " + std::string(e.what()));
  }
  return robots;
}

std::vector<AccuracySummary> summarize_accuracy(const std::vector<AccuracyRow>& rows) {
  std::vector<AccuracySummary> out;
  std::vector<std::string> order;
  for (const auto& r : rows)
    if (std::find(order.begin(), order.end(), r.robot) == order.end()) order.push_back(r.robot);
  for (const std::string& robot : order) {
    AccuracySummary s;
    s.robot = robot;
    const AccuracyRow* def = nullptr;
    for (const auto& r : rows)
      if (r.robot == robot) {
        s.modules = r.modules;
        if (r.is_default) def = &r;
      }
    s.speedup_applicable = s.modules >= 20;
    if (def && def->valid) {
      s.default_valid = true;
      s.default_error = def->error;
      s.default_wall_s_per_sim_s = def->wall_s_per_sim_s;
      s.default_on_front = true;
      const AccuracyRow* best_mj = nullptr;
      for (const auto& r : rows) {
        if (r.robot != robot || !r.valid || r.reference || &r == def) continue;
        const bool no_worse = r.error <= def->error && r.wall_s_per_sim_s <= def->wall_s_per_sim_s;
        const bool better = r.error < def->error || r.wall_s_per_sim_s < def->wall_s_per_sim_s;
        if (no_worse && better) s.default_on_front = false;
        if (r.engine == "mujoco" && r.error <= def->error &&
            (!best_mj || r.wall_s_per_sim_s < best_mj->wall_s_per_sim_s))
          best_mj = &r;
      }
      if (s.speedup_applicable && best_mj) {
        s.mujoco_match = true;
        s.mujoco_match_config = best_mj->config;
        s.mujoco_match_dt_s = best_mj->dt_s;
        s.speedup_vs_mujoco = best_mj->wall_s_per_sim_s / def->wall_s_per_sim_s;
      }
    }
    out.push_back(s);
  }
  return out;
}

AccuracyReport run_accuracy(const std::vector<std::pair<std::string, RobotSpec>>& robots, double time_s, int trials,
                            const std::function<void(const std::string&)>& progress, int threads) {
  if (!(time_s > 0 && std::isfinite(time_s)))
    throw std::invalid_argument("time: expected a finite time > 0 s, got " + fmt("%g", time_s));
  if (trials < 1 || trials > 1000)
    throw std::invalid_argument("trials: expected 1..1000, got " + std::to_string(trials));
  if (threads < 1) throw std::invalid_argument("threads: expected >= 1, got " + std::to_string(threads));
  AccuracyReport report;
  report.time_s = time_s;
  report.trials = trials;
  report.threads = threads;
  const std::vector<AccuracyConfig> configs = accuracy_configs();
  for (const auto& [name, robot] : robots) {
    const auto t0 = std::chrono::steady_clock::now();
    // Every configuration's trials, references included, on `threads` threads: each trial
    // is one job writing its own slot, so the results do not depend on the threads; the
    // costliest configurations (the fine steps) go first so that the pool ends together.
    std::vector<std::vector<SimResult>> results(configs.size(), std::vector<SimResult>(static_cast<std::size_t>(trials)));
    std::vector<std::vector<double>> cpu(configs.size(), std::vector<double>(static_cast<std::size_t>(trials)));
    std::vector<SimulationOptions> options;
    for (const auto& cfg : configs) {
      options.push_back(accuracy_options(cfg, time_s, trials));
      if (std::string e = check_options(options.back()); !e.empty()) throw std::invalid_argument(e);
    }
    std::vector<std::size_t> order(configs.size());
    for (std::size_t c = 0; c < order.size(); ++c) order[c] = c;
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return configs[a].dt_s < configs[b].dt_s; });
    const auto k_trials = static_cast<std::size_t>(trials);
    parallel_for(configs.size() * k_trials, threads, [&](std::size_t job) {
      const std::size_t c = order[job / k_trials], k = job % k_trials;
      const double t_cpu = thread_cpu_s();
      results[c][k] = simulate_trial(robot, options[c], trial_setup(options[c], static_cast<int>(k)));
      cpu[c][k] = thread_cpu_s() - t_cpu;
    });
    int invalid_rows = 0;
    for (std::size_t c = 0; c < configs.size(); ++c) {
      const AccuracyConfig& cfg = configs[c];
      std::size_t ref = 0;
      for (std::size_t j = 0; j < configs.size(); ++j)
        if (configs[j].reference && configs[j].engine == cfg.engine) ref = j;
      const SimulationOptions o = accuracy_options(cfg, time_s, trials);
      const auto settle_steps = static_cast<std::int64_t>(std::llround(o.settle_s / o.dt_s));
      AccuracyRow row;
      row.robot = name;
      row.modules = static_cast<int>(robot.size());
      row.engine = to_string(cfg.engine);
      row.config = cfg.config;
      row.dt_s = cfg.dt_s;
      row.reference = cfg.reference;
      row.is_default = is_default_config(cfg);
      double head = 0;
      std::vector<double> fit, ref_fit;
      for (int k = 0; k < trials; ++k) {
        const SimResult& r = results[c][static_cast<std::size_t>(k)];
        const SimResult& rr = results[ref][static_cast<std::size_t>(k)];
        // The wall time counts building, settling and the window; so do the steps (an
        // invalid trial's settle is not counted: its cost is approximate, the row invalid).
        row.steps += r.steps + (r.valid ? settle_steps : 0);
        row.wall_s += r.wall_time_s;
        row.cpu_s += cpu[c][static_cast<std::size_t>(k)];
        if (!r.valid || !rr.valid) {
          if (row.invalid_trials++ == 0)
            row.reason = "trial " + std::to_string(k) + ": " + (!r.valid ? r.reason : "reference: " + rr.reason);
          continue;
        }
        double d2 = 0;
        for (int i = 0; i < 3; ++i) d2 += (r.head_end[i] - rr.head_end[i]) * (r.head_end[i] - rr.head_end[i]);
        head += std::sqrt(d2) / o.cube_size_m;
        fit.push_back(r.fitness);
        ref_fit.push_back(rr.fitness);
      }
      row.valid = row.invalid_trials == 0;
      row.steps_per_s = row.wall_s > 0 ? static_cast<double>(row.steps) / row.wall_s : kNaN;
      row.wall_s_per_sim_s = 1.0 / (row.steps_per_s * row.dt_s);
      row.cpu_s_per_sim_s = row.steps > 0 ? row.cpu_s / (static_cast<double>(row.steps) * row.dt_s) : kNaN;
      if (row.valid) {
        row.median_fitness_m = median(fit);
        const double ref_median = median(ref_fit);
        row.error = cfg.reference ? 0.0 : head / trials;
        row.fitness_error = cfg.reference ? 0.0 : std::abs(row.median_fitness_m - ref_median) / std::max(ref_median, 0.1);
      } else {
        row.error = row.fitness_error = row.median_fitness_m = kNaN;
        ++invalid_rows;
      }
      report.rows.push_back(row);
    }
    if (progress) {
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      progress(name + " (" + std::to_string(robot.size()) + " modules): " + std::to_string(configs.size()) +
               " configurations x " + std::to_string(trials) + " trials in " + fmt("%.1f", wall) + " s" +
               (invalid_rows ? ", " + std::to_string(invalid_rows) + " invalid" : std::string()));
    }
  }
  report.summaries = summarize_accuracy(report.rows);
  return report;
}

std::string accuracy_json(const AccuracyReport& report) {
  std::map<std::string, const AccuracySummary*> by_robot;
  for (const auto& s : report.summaries) by_robot[s.robot] = &s;
  std::ostringstream out;
  out << "[";
  for (std::size_t i = 0; i < report.rows.size(); ++i) {
    const AccuracyRow& r = report.rows[i];
    const AccuracySummary* s = by_robot.count(r.robot) ? by_robot[r.robot] : nullptr;
    out << (i ? ",\n" : "\n") << "  {";
    out << "\"robot\": " << json_string(r.robot) << ", \"modules\": " << r.modules
        << ", \"engine\": " << json_string(r.engine) << ", \"config\": " << json_string(r.config)
        << ", \"dt\": " << json_number(r.dt_s) << ", \"reference\": " << json_bool(r.reference)
        << ", \"default\": " << json_bool(r.is_default) << ", \"valid\": " << json_bool(r.valid)
        << ", \"invalid_trials\": " << r.invalid_trials
        << ", \"reason\": " << (r.reason.empty() ? std::string("null") : json_string(r.reason))
        << ", \"error\": " << json_number(r.error) << ", \"fitness_error\": " << json_number(r.fitness_error)
        << ", \"median_fitness_m\": " << json_number(r.median_fitness_m) << ", \"steps\": " << r.steps
        << ", \"wall_s\": " << json_number(r.wall_s) << ", \"steps_per_s\": " << json_number(r.steps_per_s)
        << ", \"wall_s_per_sim_s\": " << json_number(r.wall_s_per_sim_s) << ", \"cpu_s\": " << json_number(r.cpu_s)
        << ", \"cpu_s_per_sim_s\": " << json_number(r.cpu_s_per_sim_s) << ", \"time_s\": " << json_number(report.time_s)
        << ", \"trials\": " << report.trials;
    // The robot's summary, repeated on each of its rows (the output stays one array of rows).
    out << ", \"default_on_front\": " << (s && s->default_valid ? json_bool(s->default_on_front) : "null");
    out << ", \"speedup_vs_mujoco_at_equal_accuracy\": ";
    if (!s || !s->speedup_applicable || !s->default_valid)
      out << "null";
    else if (!s->mujoco_match)
      out << "\"none\"";
    else
      out << json_number(s->speedup_vs_mujoco);
    out << ", \"mujoco_at_equal_accuracy\": ";
    if (s && s->mujoco_match)
      out << "{\"config\": " << json_string(s->mujoco_match_config) << ", \"dt\": " << json_number(s->mujoco_match_dt_s)
          << "}";
    else
      out << "null";
    out << "}";
  }
  out << (report.rows.empty() ? "]" : "\n]");
  return out.str();
}

std::string accuracy_text(const AccuracyReport& report) {
  std::ostringstream out;
  char line[256];
  std::snprintf(line, sizeof line, "%-10s %7s %-6s %-11s %9s %10s %10s %11s %10s %10s %s\n", "robot", "modules",
                "engine", "config", "dt", "error", "fit_err", "steps/s", "wall/sim", "cpu/sim", "valid");
  out << line;
  for (const auto& r : report.rows) {
    const std::string err = r.valid ? fmt("%.4g", r.error) : "invalid";
    const std::string ferr = r.valid ? fmt("%.4g", r.fitness_error) : "invalid";
    std::string mark = r.reference ? " (reference)" : r.is_default ? " (default)" : "";
    std::string valid = r.valid ? "yes" : "no (" + std::to_string(r.invalid_trials) + " of " +
                                              std::to_string(report.trials) + ": " + r.reason + ")";
    std::snprintf(line, sizeof line, "%-10s %7d %-6s %-11s %9g %10s %10s %11.0f %10.4g %10.4g ", r.robot.c_str(),
                  r.modules, r.engine.c_str(), r.config.c_str(), r.dt_s, err.c_str(), ferr.c_str(), r.steps_per_s,
                  r.wall_s_per_sim_s, r.cpu_s_per_sim_s);
    out << line << valid << mark << "\n";
  }
  out << "error = mean over " << report.trials << " held-out trials of |head_end - reference's| / cube edge after "
      << fmt("%g", report.time_s)
      << " s (1 s settle before); fit_err = |median fitness - reference's| / max(reference's, 0.1 m); references: "
         "ODE exact dt 0.00125, MuJoCo implicit dt 0.000625, each engine against its own; steps/s and wall/sim "
         "(wall seconds per simulated second) in wall time, build and settle included; cpu/sim: the same in the trial's "
         "thread CPU time; "
      << report.threads << " thread(s)\n";
  for (const auto& s : report.summaries) {
    out << s.robot << " (" << s.modules << " modules): ";
    if (!s.default_valid) {
      out << "the default (ode exact dt 0.01) is invalid\n";
      continue;
    }
    out << "default (ode exact dt 0.01) error " << fmt("%.4g", s.default_error) << ", "
        << fmt("%.4g", s.default_wall_s_per_sim_s) << " wall s per sim s, "
        << (s.default_on_front ? "on" : "not on") << " the Pareto front";
    if (s.speedup_applicable) {
      if (s.mujoco_match)
        out << "; at equal accuracy MuJoCo " << s.mujoco_match_config << " dt " << fmt("%g", s.mujoco_match_dt_s)
            << " (error <= the default's) costs " << fmt("%.3g", s.speedup_vs_mujoco)
            << "x the default's wall time per simulated s: speedup " << fmt("%.3g", s.speedup_vs_mujoco)
            << (s.speedup_vs_mujoco < 1 ? " (MuJoCo " + fmt("%.3g", 1 / s.speedup_vs_mujoco) + "x faster)"
                                        : " (the default " + fmt("%.3g", s.speedup_vs_mujoco) + "x faster)");
      else
        out << "; at equal accuracy: none (no MuJoCo configuration is as accurate)";
    }
    out << "\n";
  }
  for (const auto& n : report.notes) out << "note: " << n << "\n";
  return out.str();
}

std::string accuracy_svg(const AccuracyReport& report) {
  std::vector<std::string> robots;
  for (const auto& r : report.rows)
    if (std::find(robots.begin(), robots.end(), r.robot) == robots.end()) robots.push_back(r.robot);
  const double pw = 380, ph = 290, ml = 62, mr = 14, mt = 26, mb = 44, legend_h = 44;
  const int cols = robots.size() > 1 ? 2 : 1;
  const int rows_n = static_cast<int>((robots.size() + 1) / 2);
  const double width = cols * pw, height = legend_h + std::max(1, rows_n) * ph;
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height
    << "\" viewBox=\"0 0 " << width << " " << height << "\" font-family=\"sans-serif\" font-size=\"10\">\n";
  o << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  o << "<text x=\"8\" y=\"14\" font-size=\"11\">adam bench accuracy: error against its engine's reference "
       "(ODE exact dt 0.00125, MuJoCo implicit dt 0.000625) vs wall s per simulated s; "
    << report.trials << " trials, " << fmt("%g", report.time_s) << " s; points labelled by dt</text>\n";
  const std::vector<std::pair<std::string, std::string>> families = {
      {"ode", "quick it10"}, {"ode", "quick it40"}, {"ode", "exact"},
      {"mujoco", "implicit"}, {"mujoco", "euler"}, {"mujoco", "rk4"}, {"mujoco", "implicit x4"}};
  for (std::size_t f = 0; f < families.size(); ++f) {
    const double x = 8 + static_cast<double>(f) * 118, y = 32;
    o << "<line x1=\"" << x << "\" y1=\"" << y - 3 << "\" x2=\"" << x + 18 << "\" y2=\"" << y - 3 << "\" stroke=\""
      << family_colour(families[f].first, families[f].second) << "\" stroke-width=\"2\"/>";
    o << "<text x=\"" << x + 22 << "\" y=\"" << y << "\">" << family_name(families[f].first, families[f].second)
      << "</text>\n";
  }
  o << "<circle cx=\"" << 8 + 6 * 118 + 6 << "\" cy=\"29\" r=\"6\" fill=\"none\" stroke=\"black\" stroke-width=\"1.5\"/>"
    << "<text x=\"" << 8 + 6 * 118 + 16 << "\" y=\"32\">default</text>\n";
  for (std::size_t p = 0; p < robots.size(); ++p) {
    const double ox = static_cast<double>(p % 2) * pw, oy = legend_h + static_cast<double>(p / 2) * ph;
    std::vector<const AccuracyRow*> pts;
    for (const auto& r : report.rows)
      if (r.robot == robots[p] && !r.reference && r.valid && r.error > 0 && r.wall_s_per_sim_s > 0 &&
          std::isfinite(r.wall_s_per_sim_s))
        pts.push_back(&r);
    int modules = 0;
    for (const auto& r : report.rows)
      if (r.robot == robots[p]) modules = r.modules;
    o << "<g>\n<text x=\"" << ox + ml << "\" y=\"" << oy + 16 << "\" font-size=\"12\" font-weight=\"bold\">"
      << xml_escape(robots[p]) << " (" << modules << " modules)</text>\n";
    const double x0 = ox + ml, x1 = ox + pw - mr, y0 = oy + ph - mb, y1 = oy + mt;
    o << "<rect x=\"" << x0 << "\" y=\"" << y1 << "\" width=\"" << x1 - x0 << "\" height=\"" << y0 - y1
      << "\" fill=\"none\" stroke=\"#888\"/>\n";
    if (pts.empty()) {
      o << "<text x=\"" << (x0 + x1) / 2 << "\" y=\"" << (y0 + y1) / 2
        << "\" text-anchor=\"middle\">no valid configuration with error &gt; 0</text>\n</g>\n";
      continue;
    }
    double lx_lo = 1e300, lx_hi = -1e300, ly_lo = 1e300, ly_hi = -1e300;
    for (const AccuracyRow* r : pts) {
      lx_lo = std::min(lx_lo, std::log10(r->wall_s_per_sim_s));
      lx_hi = std::max(lx_hi, std::log10(r->wall_s_per_sim_s));
      ly_lo = std::min(ly_lo, std::log10(r->error));
      ly_hi = std::max(ly_hi, std::log10(r->error));
    }
    lx_lo = std::floor(lx_lo);
    lx_hi = std::max(std::ceil(lx_hi), lx_lo + 1);
    ly_lo = std::floor(ly_lo);
    ly_hi = std::max(std::ceil(ly_hi), ly_lo + 1);
    auto X = [&](double v) { return x0 + (std::log10(v) - lx_lo) / (lx_hi - lx_lo) * (x1 - x0); };
    auto Y = [&](double v) { return y0 - (std::log10(v) - ly_lo) / (ly_hi - ly_lo) * (y0 - y1); };
    for (double d = lx_lo; d <= lx_hi + 1e-9; ++d) {
      const double x = X(std::pow(10.0, d));
      o << "<line x1=\"" << x << "\" y1=\"" << y0 << "\" x2=\"" << x << "\" y2=\"" << y1
        << "\" stroke=\"#eee\"/><text x=\"" << x << "\" y=\"" << y0 + 13 << "\" text-anchor=\"middle\">1e"
        << static_cast<int>(d) << "</text>\n";
    }
    for (double d = ly_lo; d <= ly_hi + 1e-9; ++d) {
      const double y = Y(std::pow(10.0, d));
      o << "<line x1=\"" << x0 << "\" y1=\"" << y << "\" x2=\"" << x1 << "\" y2=\"" << y
        << "\" stroke=\"#eee\"/><text x=\"" << x0 - 4 << "\" y=\"" << y + 3 << "\" text-anchor=\"end\">1e"
        << static_cast<int>(d) << "</text>\n";
    }
    o << "<text x=\"" << (x0 + x1) / 2 << "\" y=\"" << y0 + 30
      << "\" text-anchor=\"middle\">wall s per simulated s</text>\n";
    o << "<text x=\"" << ox + 14 << "\" y=\"" << (y0 + y1) / 2 << "\" text-anchor=\"middle\" transform=\"rotate(-90 "
      << ox + 14 << " " << (y0 + y1) / 2 << ")\">error (cube edges)</text>\n";
    for (const auto& [engine, config] : families) {
      std::vector<const AccuracyRow*> fam;
      for (const AccuracyRow* r : pts)
        if (r->engine == engine && r->config == config) fam.push_back(r);
      if (fam.empty()) continue;
      std::sort(fam.begin(), fam.end(), [](const AccuracyRow* a, const AccuracyRow* b) { return a->dt_s > b->dt_s; });
      const char* colour = family_colour(engine, config);
      o << "<polyline fill=\"none\" stroke=\"" << colour << "\" stroke-width=\"1.5\" points=\"";
      for (const AccuracyRow* r : fam) o << fmt("%.1f", X(r->wall_s_per_sim_s)) << "," << fmt("%.1f", Y(r->error)) << " ";
      o << "\"/>\n";
      for (const AccuracyRow* r : fam) {
        const double x = X(r->wall_s_per_sim_s), y = Y(r->error);
        o << "<circle cx=\"" << fmt("%.1f", x) << "\" cy=\"" << fmt("%.1f", y) << "\" r=\"2.5\" fill=\"" << colour
          << "\"><title>" << family_name(engine, config) << " dt " << fmt("%g", r->dt_s) << ": error "
          << fmt("%.4g", r->error) << ", " << fmt("%.4g", r->wall_s_per_sim_s) << " wall s per sim s</title></circle>";
        o << "<text x=\"" << fmt("%.1f", x + 4) << "\" y=\"" << fmt("%.1f", y - 3) << "\" font-size=\"8\" fill=\""
          << colour << "\">" << fmt("%g", r->dt_s) << "</text>\n";
        if (r->is_default)
          o << "<circle cx=\"" << fmt("%.1f", x) << "\" cy=\"" << fmt("%.1f", y)
            << "\" r=\"6\" fill=\"none\" stroke=\"black\" stroke-width=\"1.5\"/>\n";
      }
    }
    o << "</g>\n";
  }
  o << "</svg>\n";
  return o.str();
}

void write_accuracy_svg(const AccuracyReport& report, const std::string& path) {
  const std::string text = accuracy_svg(report);
  const std::string tmp = path + ".tmp" + std::to_string(::getpid());
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) throw std::runtime_error("cannot write " + tmp);
    f << text;
    f.close();
    if (!f) {
      std::remove(tmp.c_str());
      throw std::runtime_error("cannot write " + tmp);
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot write " + path + " (rename from " + tmp + " failed)");
  }
}

}  // namespace adam::bench
