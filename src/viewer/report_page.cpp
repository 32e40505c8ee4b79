// Report pages: facts, line charts, a replay and a population scatter plot; and the
// evolution report, built from a run's output folder (optim/include/adam/evolution_run.hpp).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <type_traits>

#include "adam/descriptors.hpp"
#include "adam/morphology.hpp"
#include "adam/placement.hpp"
#include "adam/script.hpp"
#include "adam/viewer.hpp"
#include "adam/terrain.hpp"
#include "detail/page_writer.hpp"
#include "detail/viewer_data.hpp"

namespace adam {

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

json series_json(const std::vector<double>& v, int digits) {
  json a = json::array();
  for (double x : v) a.push_back(detail::rounded(x, digits));
  return a;
}

std::string number_text(double v, int precision = 4) {
  std::ostringstream o;
  o.precision(precision);
  o << v;
  return o.str();
}

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

double to_number(const std::string& s) {
  try {
    std::size_t used = 0;
    const double v = std::stod(s, &used);
    return used > 0 ? v : NAN;
  } catch (const std::exception&) {
    return NAN;
  }
}

/// The "simulation" object of a run's settings.json over `base` (fields it lacks keep their value).
SimulationOptions simulation_from_settings(const fs::path& file, SimulationOptions base) {
  std::ifstream in(file);
  if (!in) return base;
  try {
    const json j = json::parse(in);
    if (!j.contains("simulation") || !j["simulation"].is_object()) return base;
    const json& s = j["simulation"];
    auto get = [&](const char* key, auto& field) {
      if (s.contains(key) && s[key].is_number()) field = s[key].get<std::decay_t<decltype(field)>>();
    };
    get("time_s", base.time_s);
    get("dt_s", base.dt_s);
    get("quick_iterations", base.quick_iterations);
    get("quick_sor_w", base.quick_sor_w);
    get("rng_seed", base.rng_seed);
    get("gravity_mps2", base.gravity_mps2);
    get("cube_size_m", base.cube_size_m);
    get("cube_mass_kg", base.cube_mass_kg);
    get("world_erp", base.world_erp);
    get("world_cfm", base.world_cfm);
    get("motor_gain_per_s", base.motor_gain_per_s);
    get("control_hz", base.control_hz);
    get("sensor_noise", base.sensor_noise);
    get("motor_noise_deg", base.motor_noise_deg);
    get("target_distance_m", base.target_distance_m);
    get("target_bearing_deg", base.target_bearing_deg);
    if (s.contains("terrain") && s["terrain"].is_string()) parse_terrain(s["terrain"].get<std::string>(), base.terrain, base.terrain_height_m);
    get("friction", base.friction);
    get("contact_erp", base.contact_erp);
    get("contact_cfm", base.contact_cfm);
    get("max_contacts", base.max_contacts);
    get("max_speed_mps", base.max_speed_mps);
    get("max_angular_speed_rad_s", base.max_angular_speed_rad_s);
    get("max_angular_speed_rps", base.max_angular_speed_rad_s);  // its name before (the unit was rad/s)
    get("max_accel_mps2", base.max_accel_mps2);
    get("contact_max_correcting_vel", base.contact_max_correcting_vel);
    get("settle_s", base.settle_s);
    get("trial_seed", base.trial_seed);
    get("trial_yaw_deg", base.trial_yaw_deg);
    get("trial_drop_m", base.trial_drop_m);
    get("max_motor_torque_nm", base.max_motor_torque_nm);
    get("max_motor_speed_rad_s", base.max_motor_speed_rad_s);
    // Folders made before the key named its unit: max_motor_speed_rps (it was rad/s too).
    const char* speed_key = s.contains("max_motor_speed_rad_s") ? "max_motor_speed_rad_s" : "max_motor_speed_rps";
    get(speed_key, base.max_motor_speed_rad_s);
    // Runs made before the protocol: no limits, no settling (null: a limit that is off).
    const double inf = std::numeric_limits<double>::infinity();
    if (!s.contains("settle_s")) base.settle_s = 0, base.trial_yaw_deg = 0, base.trial_drop_m = 0;
    if (!s.contains("max_motor_torque_nm") || s["max_motor_torque_nm"].is_null()) base.max_motor_torque_nm = inf;
    if (!s.contains(speed_key) || s[speed_key].is_null()) base.max_motor_speed_rad_s = inf;
    if (!s.contains("contact_max_correcting_vel")) base.contact_max_correcting_vel = 1e30;
    if (s.contains("stepper") && s["stepper"].is_string())
      base.stepper = s["stepper"].get<std::string>() == "exact" ? Stepper::Exact : Stepper::Quick;
  } catch (const json::exception&) {
    // A settings.json being written or edited: keep the given options.
  }
  return base;
}

}  // namespace

MorphologyPoint describe_morphology(const RobotSpec& robot, double fitness, bool valid, double cube_size_m) {
  MorphologyPoint p;
  p.fitness = fitness;
  p.valid = valid;
  p.modules = static_cast<int>(robot.size());
  for (const Module& m : robot.modules()) {
    const HingeKind k = hinge_kind(m.params);
    p.powered += k == HingeKind::Powered;
    p.elastic += k == HingeKind::Elastic;
  }
  if (robot.empty()) return p;
  try {
    PlacementOptions po;
    po.cube_size_m = cube_size_m;
    const Placement placement = place(robot, po);
    const Descriptors d = compute_descriptors(robot, placement);
    p.limbs = d.limbs;
    p.tree_depth = d.tree_depth;
    p.hull_volume_m3 = d.hull_volume_m3;
    p.footprint_area_m2 = d.footprint_area_m2;
    const Eigen::Vector3d e = d.extents();
    p.height_m = e.z();
    p.length_m = std::max(e.x(), e.y());
  } catch (const std::exception&) {
    p.tree_depth = robot.tree_depth();  // placement or CGAL refused: keep what needs no geometry
  }
  return p;
}

std::string report_html(const ReportPage& page) {
  json charts = json::array();
  for (const Chart& c : page.charts) {
    json series = json::array();
    for (const ChartSeries& s : c.series) {
      if (s.y.size() != c.x.size())
        throw std::invalid_argument("chart '" + c.title + "', series '" + s.name + "': expected " +
                                    std::to_string(c.x.size()) + " values, got " + std::to_string(s.y.size()));
      json one = {{"name", s.name}, {"y", series_json(s.y, 6)}};
      if (!s.lo.empty() || !s.hi.empty()) {  // a band: both of x's length
        if (s.lo.size() != c.x.size() || s.hi.size() != c.x.size())
          throw std::invalid_argument("chart '" + c.title + "', series '" + s.name + "': expected a band (lo, hi) of " +
                                      std::to_string(c.x.size()) + " values each, got " + std::to_string(s.lo.size()) +
                                      " and " + std::to_string(s.hi.size()));
        one["lo"] = series_json(s.lo, 6);
        one["hi"] = series_json(s.hi, 6);
      }
      series.push_back(std::move(one));
    }
    json chart = {{"title", c.title}, {"x_label", c.x_label}, {"y_label", c.y_label}, {"x", series_json(c.x, 6)},
                  {"series", series}, {"y_from_zero", c.y_from_zero}, {"x_log", c.x_log}};
    if (std::isfinite(c.y_min) && std::isfinite(c.y_max)) {
      if (!(c.y_min < c.y_max))
        throw std::invalid_argument("chart '" + c.title + "': expected y_min < y_max, got " + std::to_string(c.y_min) +
                                    " and " + std::to_string(c.y_max));
      chart["y_range"] = {c.y_min, c.y_max};
    }
    charts.push_back(std::move(chart));
  }
  json facts = json::array();
  for (const auto& [k, v] : page.facts) facts.push_back({k, v});
  json data = {{"page", "report"}, {"title", page.title}, {"subtitle", page.subtitle}, {"facts", facts},
               {"charts", charts}, {"refresh_s", page.refresh_s}};
  if (page.replay) {
    json r = detail::replay_json(*page.replay);
    r["title"] = page.replay_title;
    data["replay"] = r;
  }
  if (page.archive) {
    const ArchiveMap& a = *page.archive;
    json axes = json::array(), elites = json::array();
    for (const ArchiveMap::Axis& x : a.axes) axes.push_back({{"name", x.name}, {"lo", x.lo}, {"hi", x.hi}, {"bins", x.bins}});
    for (const ArchiveMap::Elite& e : a.elites) {
      json f = json::array();
      for (double v : e.features) f.push_back(detail::rounded(v, 6));
      json one = {{"cell", e.cell}, {"features", f}, {"fitness", detail::rounded(e.fitness, 6)},
                  {"held_out", detail::rounded(e.held_out, 6)}, {"modules", e.modules}, {"file", e.file}};
      if (e.replay) {
        json r = detail::replay_json(*e.replay);
        r["title"] = "cell " + std::to_string(e.cell) + ": " + e.file;
        one["replay"] = r;
      }
      elites.push_back(std::move(one));
    }
    data["archive"] = {{"kind", a.kind}, {"axes", axes}, {"cells", a.cells}, {"qd_score", a.qd_score},
                       {"qd_score_held_out", a.qd_score_held_out}, {"coverage", a.coverage}, {"elites", elites},
                       {"fitness_unit", page.fitness_unit}};
  }
  if (!page.population.empty()) {
    json points = json::array();
    for (const MorphologyPoint& p : page.population)
      points.push_back({{"fitness", detail::rounded(p.fitness, 6)}, {"valid", p.valid}, {"best", p.best},
                        {"modules", p.modules}, {"limbs", p.limbs}, {"tree_depth", p.tree_depth},
                        {"powered", p.powered}, {"elastic", p.elastic},
                        {"hull_volume_m3", detail::rounded(p.hull_volume_m3, 4)},
                        {"footprint_area_m2", detail::rounded(p.footprint_area_m2, 4)},
                        {"height_m", detail::rounded(p.height_m, 4)}, {"length_m", detail::rounded(p.length_m, 4)}});
    json keys = json::array({json::array({"modules", "modules"}), json::array({"fitness", page.fitness_unit.empty() ? std::string("fitness") : "fitness (" + page.fitness_unit + ")"}),
                             json::array({"limbs", "limbs"}), json::array({"tree_depth", "tree depth"}),
                             json::array({"powered", "powered hinges"}), json::array({"elastic", "elastic hinges"}),
                             json::array({"hull_volume_m3", "hull volume (m³)"}),
                             json::array({"footprint_area_m2", "footprint area (m²)"}),
                             json::array({"height_m", "height (m)"}), json::array({"length_m", "length (m)"})});
    data["population"] = {{"title", page.population_title}, {"points", points}, {"keys", keys},
                          {"x", "modules"}, {"y", "fitness"}};
  }
  return detail::render_page(page.title.empty() ? std::string("Adam report") : page.title, data);
}

void write_report_html(const std::string& path, const ReportPage& page) {
  detail::write_text_atomically(path, report_html(page));
}

std::vector<Chart> evolution_charts(const std::string& log_csv_path, std::vector<std::pair<std::string, std::string>>* facts,
                                    const std::string& fitness_unit) {
  const std::string unit_suffix = fitness_unit.empty() ? std::string() : " " + fitness_unit;
  std::ifstream in(log_csv_path);
  if (!in) throw std::runtime_error("cannot read " + log_csv_path);
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(log_csv_path + ": expected a header line, got an empty file");
  const std::vector<std::string> header = split_csv_line(line);
  std::map<std::string, std::vector<double>> col;
  for (const std::string& h : header) col[h];
  if (!col.count("generation"))
    throw std::runtime_error(log_csv_path + ": expected a 'generation' column, got header '" + line + "'");
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const std::vector<std::string> cells = split_csv_line(line);
    for (std::size_t i = 0; i < header.size(); ++i) col[header[i]].push_back(i < cells.size() ? to_number(cells[i]) : NAN);
  }
  const std::vector<double>& gen = col["generation"];
  const std::size_t n = gen.size();
  auto has = [&](const char* name) { return col.count(name) > 0; };
  std::vector<Chart> charts;
  auto chart = [&](std::string title, std::string y_label, std::vector<std::pair<std::string, std::string>> series,
                   bool from_zero) {
    Chart c{std::move(title), "generation", std::move(y_label), gen, {}, from_zero};
    for (auto& [column, name] : series)
      if (has(column.c_str())) c.series.push_back({name, col[column]});
    if (!c.series.empty()) charts.push_back(std::move(c));
  };
  chart("fitness", fitness_unit.empty() ? "fitness" : "fitness (" + fitness_unit + ")", {{"best", "best"}, {"best_held_out", "best, held-out trials"}, {"median", "median"}, {"mean", "mean"}}, false);
  chart("invalid robots per generation", "robots",
        {{"invalid_intersection", "self-intersecting"}, {"invalid_too_large", "too large"},
         {"invalid_simulation", "simulation blew up"}},
        true);
  if (has("evaluations") && has("wall_s")) {
    const std::vector<double>& ev = col["evaluations"];
    const std::vector<double>& wall = col["wall_s"];
    std::vector<double> rate(n, NAN);
    for (std::size_t i = 0; i < n; ++i) {
      const double de = i ? ev[i] - ev[i - 1] : ev[i];
      const double dw = i ? wall[i] - wall[i - 1] : wall[i];
      if (dw > 0) rate[i] = de / dw;
    }
    charts.push_back({"evaluations per second", "generation", "evaluations / s", gen, {{"evaluations / s", rate}}, true});
  }
  chart("structure", "modules per robot", {{"mean_modules", "mean modules"}}, true);
  chart("diversity", "distinct structures / N", {{"diversity", "diversity"}}, true);
  // The archive every algorithm fills (optim/include/adam/archive.hpp), against the budget spent.
  if (has("evaluations") && has("qd_score")) {
    charts.push_back({"QD-score of the archive", "evaluations", "QD-score (training)", col["evaluations"],
                      {{"QD-score", col["qd_score"]}}, true});
    if (has("coverage"))
      charts.push_back({"archive coverage", "evaluations", "filled cells / cells", col["evaluations"],
                        {{"coverage", col["coverage"]}}, true});
  }

  if (facts && n > 0) {
    const std::size_t last = n - 1;
    auto add = [&](const char* label, const char* column, int precision, const std::string& unit = "") {
      if (has(column) && std::isfinite(col[column][last]))
        facts->emplace_back(label, number_text(col[column][last], precision) + unit);
    };
    add("generation", "generation", 10);
    add("evaluations", "evaluations", 12);
    if (has("best")) {
      const auto& b = col["best"];
      double best = -INFINITY;
      for (double v : b) if (std::isfinite(v)) best = std::max(best, v);
      if (std::isfinite(best)) facts->emplace_back("best fitness", number_text(best) + unit_suffix);
    }
    add("median fitness", "median", 4, unit_suffix);
    if (has("wall_s") && has("evaluations") && col["wall_s"][last] > 0) {
      facts->emplace_back("wall time", number_text(col["wall_s"][last], 4) + " s");
      facts->emplace_back("evaluations / s", number_text(col["evaluations"][last] / col["wall_s"][last], 4));
    }
    double invalid = 0;
    for (const char* c : {"invalid_intersection", "invalid_too_large", "invalid_simulation"})
      if (has(c)) for (double v : col[c]) if (std::isfinite(v)) invalid += v;
    facts->emplace_back("invalid robots", number_text(invalid, 12));
  }
  return charts;
}

std::vector<MorphologyPoint> read_population_morphology(const std::string& dir, double cube_size_m) {
  std::vector<MorphologyPoint> out;
  std::ifstream in(fs::path(dir) / "checkpoint.json");
  if (!in) return out;
  json j;
  try {
    j = json::parse(in);
  } catch (const json::exception&) {
    return out;
  }
  const json* pop = j.contains("population") ? &j["population"] : &j;
  if (!pop->contains("individuals") || !(*pop)["individuals"].is_array()) return out;
  int best = -1;
  for (const json& ind : (*pop)["individuals"]) {
    const std::string text = ind.value("robot", std::string());
    if (text.empty()) continue;
    RobotSpec robot;
    try {
      robot = parse_robot(text, "checkpoint.json");
    } catch (const std::exception&) {
      continue;
    }
    const bool valid = ind.value("valid", false);
    const double fitness = ind.value("fitness", 0.0);
    out.push_back(describe_morphology(robot, fitness, valid, cube_size_m));
    if (valid && (best < 0 || fitness > out[static_cast<std::size_t>(best)].fitness)) best = static_cast<int>(out.size()) - 1;
  }
  if (best >= 0) out[static_cast<std::size_t>(best)].best = true;
  return out;
}

std::optional<ArchiveMap> read_archive_map(const std::string& dir) {
  const fs::path d(dir);
  std::ifstream js(d / "archive.json");
  std::ifstream csv(d / "archive.csv");
  if (!js || !csv) return std::nullopt;
  try {
    const json j = json::parse(js);
    ArchiveMap a;
    a.kind = j.at("kind").get<std::string>();
    a.cells = j.at("cells").get<std::int64_t>();
    a.qd_score = j.at("qd_score").get<double>();
    a.qd_score_held_out = j.at("qd_score_held_out").get<double>();
    a.coverage = j.at("coverage").get<double>();
    if (j.contains("layout")) {
      for (const json& x : j.at("layout"))
        a.axes.push_back({x.at("name").get<std::string>(), x.at("lo").get<double>(), x.at("hi").get<double>(), x.value("bins", 0)});
    } else {  // archives written before the layout was recorded: each feature's own range and bins
      for (const std::string& name : j.at("features").get<std::vector<std::string>>()) {
        const MorphologyFeatureInfo& f = morphology_feature_table()[morphology_feature_index(name)];
        a.axes.push_back({f.name, f.lo, f.hi, a.kind == "grid" ? f.default_bins : 0});
      }
    }
    std::string line;
    if (!std::getline(csv, line)) return std::nullopt;
    const std::vector<std::string> header = split_csv_line(line);
    auto column = [&](const std::string& name) {
      const auto it = std::find(header.begin(), header.end(), name);
      return it == header.end() ? -1 : static_cast<int>(it - header.begin());
    };
    const int cell = column("cell"), fitness = column("fitness"), held = column("held_out"), file = column("file");
    std::vector<int> feature;
    for (const ArchiveMap::Axis& x : a.axes) feature.push_back(column(x.name));
    if (cell < 0 || fitness < 0 || held < 0 || file < 0) return std::nullopt;
    while (std::getline(csv, line)) {
      if (line.empty()) continue;
      const std::vector<std::string> c = split_csv_line(line);
      if (c.size() != header.size()) return std::nullopt;
      ArchiveMap::Elite e;
      e.cell = std::stoll(c[static_cast<std::size_t>(cell)]);
      for (int k : feature) e.features.push_back(k < 0 ? NAN : to_number(c[static_cast<std::size_t>(k)]));
      e.fitness = to_number(c[static_cast<std::size_t>(fitness)]);
      e.held_out = to_number(c[static_cast<std::size_t>(held)]);
      e.file = c[static_cast<std::size_t>(file)];
      const int m = column("modules");
      if (m >= 0) e.modules = static_cast<int>(to_number(c[static_cast<std::size_t>(m)]));
      a.elites.push_back(std::move(e));
    }
    return a;
  } catch (const std::exception&) {
    return std::nullopt;  // an archive being written or edited: no map
  }
}

std::string write_evolution_report(const std::string& dir, const EvolutionReportOptions& options,
                                   const std::vector<MorphologyPoint>& population) {
  const fs::path d(dir);
  const SimulationOptions sim =
      options.simulation_from_settings ? simulation_from_settings(d / "settings.json", options.simulation) : options.simulation;
  ReportPage page;
  page.title = options.title;
  page.charts = evolution_charts((d / "log.csv").string(), &page.facts, options.fitness_unit);
  page.fitness_unit = options.fitness_unit;
  page.subtitle = std::string("Run folder ") + fs::absolute(d).lexically_normal().string() +
                  (options.running ? " — the run is going on; this page reloads itself." : "");
  page.refresh_s = options.running ? options.refresh_s : 0;
  if (options.replay && fs::exists(d / "best.adam")) {
    try {
      const RobotSpec best = load_robot((d / "best.adam").string());
      page.replay = simulate_replay(best, sim, {"best robot", 0.0, "follow"});
      page.replay_title = "best robot so far (best.adam), simulated for " + number_text(sim.time_s) + " s";
    } catch (const std::exception&) {
      // A best.adam that does not parse (being replaced, or edited by hand) leaves no replay.
    }
  }
  // The champion's fidelity check (written by evolve at the end of a run).
  if (std::ifstream f(d / "fidelity.json"); f) {
    try {
      const json j = json::parse(f);
      std::string ret;
      for (const json& v : j.at("variants"))
        ret += (ret.empty() ? "" : ", ") + v.at("name").get<std::string>() + " " + number_text(v.at("retention").get<double>(), 3);
      page.facts.emplace_back("fidelity of the best robot", j.at("trustworthy").get<bool>() ? "trustworthy" : "NOT trustworthy");
      page.facts.emplace_back("held-out median / score", ret);
      page.facts.emplace_back("ground's work / motors' (worst trial)",
                              number_text(100 * j.at("audit").at("worst_ground_share").get<double>(), 3) + " %");
    } catch (const std::exception&) {
      // A fidelity.json being written or edited: no facts from it.
    }
  }
  page.population = population.empty() ? read_population_morphology(dir, sim.cube_size_m) : population;
  page.archive = read_archive_map(dir);
  if (page.archive && !options.running && static_cast<int>(page.archive->elites.size()) <= options.max_archive_replays) {
    SimulationOptions rec = sim;
    rec.record_rate_hz = 10.0;  // a replay per elite: 10 frames a second keep the page small
    for (ArchiveMap::Elite& e : page.archive->elites) {
      try {
        const RobotSpec robot = load_robot((d / e.file).string());
        e.modules = static_cast<int>(robot.size());
        e.replay = simulate_replay(robot, rec, {"cell " + std::to_string(e.cell), 0.0, "follow"});
      } catch (const std::exception&) {
        // An elite's script that is missing or does not parse: its point stays, without a replay.
      }
    }
  }
  const std::string path = options.path.empty() ? (d / "report.html").string() : options.path;
  write_report_html(path, page);
  return path;
}

std::string write_finished_evolution_report(const std::string& dir, const std::string& fitness_unit) {
  EvolutionReportOptions o;
  o.running = false;
  o.fitness_unit = fitness_unit;
  return write_evolution_report(dir, o);
}

}  // namespace adam
