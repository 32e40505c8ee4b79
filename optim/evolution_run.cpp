#include "adam/evolution_run.hpp"
#include "adam/terrain.hpp"
#include "adam/option_table.hpp"

#include <signal.h>
#include <unistd.h>

#include <cerrno>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>

#include "adam/evaluation.hpp"
#include "adam/fidelity.hpp"
#include "adam/fitness.hpp"
#include "adam/morphology.hpp"
#include "adam/protocol.hpp"
#include "adam/script.hpp"
#include "adam/selection.hpp"
#include "adam/validation.hpp"

namespace adam {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

constexpr const char* kSettingsFile = "settings.json";
constexpr const char* kLogFile = "log.csv";
constexpr const char* kCheckpointFile = "checkpoint.json";
constexpr const char* kBestFile = "best.adam";
constexpr const char* kRefineFile = "refine.csv";
constexpr const char* kFidelityFile = "fidelity.json";
constexpr const char* kPopulationDir = "population";
constexpr const char* kLogHeader =
    "generation,evaluations,best,mean,median,worst,invalid_intersection,invalid_too_large,invalid_simulation,"
    "diversity,mean_modules,evaluated,best_held_out,qd_score,coverage,sim_wall_s,wall_s";
constexpr const char* kArchiveFile = "archive.csv";
constexpr const char* kEvaluationsFile = "evaluations.csv";
constexpr const char* kEvaluationsHeader = "generation,evaluation,valid,fitness,distance_m,modules,cell";
constexpr const char* kArchiveSummaryFile = "archive.json";
constexpr const char* kArchiveDir = "archive";

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

json interval_json(const Interval& i) { return json::array({i.lo, i.hi}); }
Interval interval_from(const json& j) { return {j.at(0).get<double>(), j.at(1).get<double>()}; }

std::string csv_row(const GenerationStats& s, double sim_wall_s, double wall_s, std::int64_t evaluated,
                    double best_held_out) {
  std::ostringstream o;
  o << s.generation << ',' << s.evaluations << ',' << format_number(s.best) << ',' << format_number(s.mean) << ','
    << format_number(s.median) << ',' << format_number(s.worst) << ',' << s.invalid.intersection << ','
    << s.invalid.too_large << ',' << s.invalid.simulation << ',' << format_number(s.diversity) << ','
    << format_number(s.mean_modules) << ',' << evaluated << ',' << format_number(best_held_out) << ','
    << format_number(s.qd_score) << ',' << format_number(s.coverage) << ',' << std::fixed
    << std::setprecision(3) << sim_wall_s << ',' << wall_s << '\n';
  return o.str();
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw std::invalid_argument("cannot read " + p.string());
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string gen_tag(std::int64_t g) {
  std::ostringstream o;
  o << std::setw(4) << std::setfill('0') << g;
  return o.str();
}

std::string rounded(double v) {
  std::ostringstream o;
  o << std::setprecision(4) << v;
  return o.str();
}

std::string robot_file_text(const Individual& ind, std::int64_t generation, const RunSettings& s, double held_out_median,
                            const std::string& fidelity_line = {}) {
  const FitnessFunction& f = find_fitness(s.fitness);
  std::ostringstream o;
  o << "// evolved by adam evolve --seed " << s.seed << ", generation " << generation << "\n"
    << "// fitness (" << f.name << ") " << format_number(ind.fitness) << " " << f.unit << " (" << to_string(s.simulation.statistic)
    << " of " << s.simulation.trials << " training trials); ";
  if (!std::isnan(held_out_median)) o << "held-out median " << rounded(held_out_median) << " " << f.unit << " over " << kHeldOutTrials << " trials; ";
  o << "distance " << rounded(ind.distance_m) << " m, motor energy " << rounded(ind.energy_j)
    << " J in " << format_number(s.simulation.time_s) << " s\n";
  if (!fidelity_line.empty()) o << "// fidelity: " << fidelity_line << "\n";
  // The protocol that scored it, which adam fidelity and adam simulate read (adam/protocol.hpp).
  o << "// reproduce: " << simulate_command(s, "FILE") << "\n"
    << protocol_comment(s.fitness, s.simulation) << write_robot(ind.robot);
  return o.str();
}

/// The files Adam writes in an output folder (what --force replaces).
void remove_run_files(const fs::path& dir) {
  std::error_code ec;
  for (const char* name : {kSettingsFile, kLogFile, kCheckpointFile, kBestFile, kRefineFile, kFidelityFile, kArchiveFile,
                           kArchiveSummaryFile, kEvaluationsFile})
    fs::remove(dir / name, ec);
  fs::remove_all(dir / kArchiveDir, ec);
  if (fs::is_directory(dir, ec)) {
    for (const auto& e : fs::directory_iterator(dir)) {
      const std::string n = e.path().filename().string();
      if (n.rfind("best_gen", 0) == 0 && e.path().extension() == ".adam") fs::remove(e.path(), ec);
    }
  }
  fs::remove_all(dir / kPopulationDir, ec);
}

/// Removes NAME.tmpPID files that write_file_atomically left behind when a process was killed
/// between writing and renaming them (in the folder and population/), unless that process
/// still runs.
void remove_stale_temporaries(const fs::path& dir) {
  std::error_code ec;
  for (const fs::path& d : {dir, dir / kPopulationDir, dir / kArchiveDir}) {
    if (!fs::is_directory(d, ec)) continue;
    std::vector<fs::path> stale;
    for (const auto& e : fs::directory_iterator(d, ec)) {
      const std::string n = e.path().filename().string();
      const std::size_t at = n.rfind(".tmp");
      if (at == std::string::npos || at == 0 || at + 4 == n.size()) continue;
      const std::string digits = n.substr(at + 4);
      if (digits.find_first_not_of("0123456789") != std::string::npos || digits.size() > 9) continue;
      const pid_t pid = static_cast<pid_t>(std::stol(digits));
      if (pid != ::getpid() && ::kill(pid, 0) != 0 && errno == ESRCH) stale.push_back(e.path());
    }
    for (const fs::path& p : stale) fs::remove(p, ec);
  }
}

void append_text(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary | std::ios::app);
  out << text;
  out.flush();
  if (!out) throw std::runtime_error("cannot write " + p.string());
}

/// Keeps the header and the rows of generations <= last (of log.csv or refine.csv).
void truncate_log(const fs::path& p, std::int64_t last, const char* header_text = kLogHeader) {
  std::string out = std::string(header_text) + "\n";
  std::ifstream in(p);
  std::string line;
  bool header = true;
  while (std::getline(in, line)) {
    if (header) {
      header = false;
      continue;
    }
    if (line.empty()) continue;
    const std::int64_t g = std::stoll(line.substr(0, line.find(',')));
    if (g <= last) out += line + "\n";
  }
  write_file_atomically(p.string(), out);
}

void write_final_population(const fs::path& dir, const Population& pop, const RunSettings& s) {
  const fs::path pd = dir / kPopulationDir;
  std::error_code ec;
  fs::remove_all(pd, ec);
  fs::create_directories(pd);
  const std::vector<int> order = rank_order(pop);
  std::ostringstream csv;
  csv << "rank,fitness,valid,modules,file\n";
  for (std::size_t r = 0; r < order.size(); ++r) {
    const Individual& ind = pop.individuals[static_cast<std::size_t>(order[r])];
    std::ostringstream name;
    name << "rank_" << std::setw(3) << std::setfill('0') << r + 1 << ".adam";
    write_file_atomically((pd / name.str()).string(), robot_file_text(ind, pop.generation, s, std::numeric_limits<double>::quiet_NaN()));
    csv << r + 1 << ',' << format_number(ind.fitness) << ',' << (ind.valid ? 1 : 0) << ',' << ind.robot.size() << ','
        << name.str() << '\n';
  }
  write_file_atomically((pd / "population.csv").string(), csv.str());
}

/// The generation loop shared by a new run and a resume.
class Driver {
 public:
  Driver(RunSettings settings, const RunControl& control, fs::path dir)
      : m_s(std::move(settings)), m_c(control), m_dir(std::move(dir)),
        m_algorithm(make_search_algorithm(m_s.search, m_s.ga)), m_archive(m_s.archive, m_s.simulation.cube_size_m),
        m_problem(make_problem()), m_ctx{m_problem, &m_archive, m_s.max_evaluations, m_dir.empty() ? nullptr : &m_records} {}

  RunResult run(std::optional<Population> start, double wall_before) {
    const Clock::time_point t0 = Clock::now();
    RunResult result;
    std::int64_t evals_before = 0;
    Population pop;
    if (start) {
      pop = std::move(*start);
      evals_before = pop.evaluations;
    } else {
      pop = m_algorithm->initial_population(m_ctx, m_s.seed);
      record(pop, result, t0, wall_before, 0, true);
    }
    while (pop.generation < m_s.generations && !budget_spent(pop) && !(m_c.stop && m_c.stop->load())) {
      const double best_before = pop.best.fitness;
      const std::int64_t best_gen_before = pop.best_generation;
      // A generation that is refined may be interrupted inside the refinement: only then is
      // the recorded population kept (copied) until the new one is complete.
      const bool refine_now = m_s.refine.enabled() && (pop.generation + 1) % m_s.refine.every == 0;
      Population next = refine_now ? m_algorithm->evolve(pop, m_ctx) : m_algorithm->evolve(std::move(pop), m_ctx);
      MemeticStep memetic;
      if (refine_now) {
        memetic = refine_population(next, m_s.refine, m_s.simulation, find_fitness(m_s.fitness), m_s.threads, m_c.stop);
        // Interrupted inside a refinement: the generation is not recorded; a resume redoes it.
        if (memetic.interrupted) break;
      }
      pop = std::move(next);
      if (!m_dir.empty() && !memetic.rows.empty()) {
        std::string rows;
        for (const MemeticRow& row : memetic.rows) rows += memetic_csv_row(row);
        append_text(m_dir / kRefineFile, rows);
      }
      const bool improved = pop.best_generation != best_gen_before || pop.best.fitness != best_before;
      record(pop, result, t0, wall_before, evals_before, improved);
    }
    result.interrupted = pop.generation < m_s.generations && !budget_spent(pop);
    if (!m_dir.empty()) write_final_population(m_dir, pop, m_s);
    if (!result.interrupted && !(m_c.stop && m_c.stop->load())) {
      result.qd_score_held_out = write_archive(pop);
      write_fidelity(pop);
    }
    result.wall_s = seconds_since(t0);
    result.sim_wall_s = m_sim_wall_total;
    result.total_wall_s = wall_before + result.wall_s;
    result.settings = m_s;
    result.population = std::move(pop);
    return result;
  }

 private:
  RobotProblem make_problem() {
    PlacementOptions placement;
    placement.cube_size_m = m_s.simulation.cube_size_m;
    GeometryGate gate = m_c.gate;
    if (!gate) {
      ValidationOptions validation;
      validation.stop_at_first = true;
      gate = [placement, validation](const RobotSpec& r) { return validate(r, placement, validation).valid; };
    }
    BatchEvaluator inner = m_c.evaluator;
    if (!inner) {
      const SimulationOptions o = m_s.simulation;
      const int workers = m_s.threads;
      inner = [o, workers](const std::vector<RobotSpec>& robots) { return evaluate_many(robots, o, workers); };
    }
    BatchEvaluator timed = [this, inner](const std::vector<RobotSpec>& robots) {
      const Clock::time_point t = Clock::now();
      auto r = inner(robots);
      const double dt = seconds_since(t);
      m_sim_wall_gen += dt;
      m_sim_wall_total += dt;
      return r;
    };
    return RobotProblem(gate, timed, find_fitness(m_s.fitness));
  }

  bool budget_spent(const Population& pop) const {
    return m_s.max_evaluations > 0 && pop.evaluations >= m_s.max_evaluations;
  }

  void record(const Population& pop, RunResult& result, Clock::time_point t0, double wall_before,
              std::int64_t evals_before, bool improved) {
    GenerationStats st = statistics(pop);
    st.qd_score = m_archive.qd_score(pop.archive);
    st.coverage = m_archive.coverage(pop.archive);
    const double session = seconds_since(t0);
    const double wall = wall_before + session;
    if (!m_dir.empty()) {
      if (improved || !m_held_known) update_held_out(pop.best);
      append_text(m_dir / kLogFile, csv_row(st, m_sim_wall_gen, wall, pop.evaluated_last, m_best_held_out));
      std::ostringstream ev;
      for (const EvaluationRecord& e : m_records)
        ev << e.generation << ',' << e.evaluation << ',' << (e.valid ? 1 : 0) << ',' << format_number(e.fitness) << ','
           << format_number(e.distance_m) << ',' << e.modules << ',' << e.cell << '\n';
      append_text(m_dir / kEvaluationsFile, ev.str());
      if (improved && pop.best_generation == pop.generation) {
        const std::string text = robot_file_text(pop.best, pop.best_generation, m_s, m_best_held_out);
        write_file_atomically((m_dir / kBestFile).string(), text);
        write_file_atomically((m_dir / ("best_gen" + gen_tag(pop.generation) + ".adam")).string(), text);
      }
      json cp = {{"format", "adam-evolution-checkpoint"},
                 {"version", 1},
                 {"wall_s", wall},
                 {"population", json::parse(population_to_json(pop))}};
      write_file_atomically((m_dir / kCheckpointFile).string(), cp.dump(1));
    }
    m_sim_wall_gen = 0.0;
    m_records.clear();
    result.rows.push_back(st);
    if (m_c.on_generation) {
      ProgressReport p;
      p.stats = st;
      p.target_generations = m_s.generations;
      p.max_evaluations = m_s.max_evaluations;
      p.wall_s = wall;
      p.evals_per_s = session > 0 ? static_cast<double>(pop.evaluations - evals_before) / session : 0.0;
      ++m_generations_done;
      const double per_gen = session / static_cast<double>(m_generations_done);
      p.eta_s = per_gen * static_cast<double>(std::max<std::int64_t>(0, m_s.generations - pop.generation));
      if (m_s.max_evaluations > 0 && p.evals_per_s > 0)
        p.eta_s = std::min(p.eta_s, static_cast<double>(std::max<std::int64_t>(0, m_s.max_evaluations - pop.evaluations)) /
                                        p.evals_per_s);
      p.improved = improved;
      m_c.on_generation(p);
    }
  }

  RunSettings m_s;
  const RunControl& m_c;
  fs::path m_dir;
  std::unique_ptr<SearchAlgorithm> m_algorithm;
  MorphologyArchive m_archive;
  double m_sim_wall_gen = 0.0;
  bool m_held_known = false;
  double m_best_held_out = 0.0;  // the best robot's score on kHeldOutTrials held-out trials (median)

  /// Re-checks the best robot on held-out trials (their median), so that log.csv shows its
  /// training score next to what it does on trials it was never selected on.
  void update_held_out(const Individual& best) {
    m_best_held_out =
        best.valid ? score(find_fitness(m_s.fitness), simulate(best.robot, held_out_median(m_s.simulation))) : 0.0;
    m_held_known = true;
  }

 public:
  /// The final archive: every elite re-scored on held-out trials (an elite chosen on the
  /// training trials keeps their luck), archive.csv, archive/, archive.json. Returns the
  /// held-out QD-score.
  double write_archive(const Population& pop) {
    if (m_dir.empty()) return 0.0;
    std::vector<Elite> elites = pop.archive;  // the held-out scores are results, not the run's state
    std::vector<RobotSpec> robots;
    for (const Elite& e : elites) robots.push_back(e.individual.robot);
    const SimulationOptions held = held_out_median(m_s.simulation);
    const std::vector<SimResult> results = robots.empty() ? std::vector<SimResult>{} : evaluate_many(robots, held, m_s.threads);
    const FitnessFunction& f = find_fitness(m_s.fitness);
    for (std::size_t i = 0; i < elites.size(); ++i) {
      elites[i].held_out = score(f, results[i]);
      elites[i].held_out_scored = true;
    }
    const fs::path ad = m_dir / kArchiveDir;
    std::error_code ec;
    fs::remove_all(ad, ec);
    fs::create_directories(ad);
    std::ostringstream csv;
    csv << "cell";
    for (const std::string& name : m_s.archive.features) csv << ',' << name;
    // The robot's size is a column of its own unless it is a feature already.
    const bool size_column = std::find(m_s.archive.features.begin(), m_s.archive.features.end(), "modules") ==
                             m_s.archive.features.end();
    csv << ",fitness,held_out" << (size_column ? ",modules" : "") << ",evaluation,file\n";
    for (const Elite& e : elites) {
      std::ostringstream name;
      name << "cell_" << std::setw(5) << std::setfill('0') << e.cell << ".adam";
      write_file_atomically((ad / name.str()).string(),
                            robot_file_text(e.individual, e.individual.born, m_s, e.held_out));
      csv << e.cell;
      for (double v : e.features) csv << ',' << format_number(v);
      csv << ',' << format_number(e.individual.fitness) << ',' << format_number(e.held_out);
      if (size_column) csv << ',' << e.individual.robot.size();
      csv << ',' << e.evaluation << ',' << kArchiveDir << '/' << name.str() << '\n';
    }
    write_file_atomically((m_dir / kArchiveFile).string(), csv.str());
    const double held_qd = m_archive.qd_score(elites, true);
    json summary = {{"format", "adam-archive"},
                    {"version", 1},
                    {"algorithm", m_s.search.algorithm},
                    {"kind", to_string(m_s.archive.kind)},
                    {"features", m_s.archive.features},
                    {"cells", m_archive.total_cells()},
                    {"filled", pop.archive.size()},
                    {"coverage", m_archive.coverage(pop.archive)},
                    {"qd_offset", m_s.archive.qd_offset},
                    {"qd_score", m_archive.qd_score(pop.archive)},
                    {"qd_score_held_out", held_qd},
                    {"evaluations", pop.evaluations},
                    {"held_out_trials", kHeldOutTrials}};
    // The layout of the cells, for the report's map: each feature's binned range and, for a
    // grid, its bins.
    json layout = json::array();
    const auto& table = morphology_feature_table();
    for (std::size_t k = 0; k < m_s.archive.features.size(); ++k) {
      const MorphologyFeatureInfo& fi = table[morphology_feature_index(m_s.archive.features[k])];
      json one = {{"name", fi.name}, {"lo", fi.lo}, {"hi", fi.hi}};
      if (m_s.archive.kind == ArchiveKind::Grid)
        one["bins"] = m_s.archive.bins.empty() ? fi.default_bins : m_s.archive.bins[k];
      layout.push_back(one);
    }
    summary["layout"] = layout;
    write_file_atomically((m_dir / kArchiveSummaryFile).string(), summary.dump(2) + "\n");
    return held_qd;
  }

  /// The fidelity check of the final best robot: fidelity.json, and a line in best.adam.
  void write_fidelity(const Population& pop) {
    if (m_dir.empty() || !pop.best.valid) return;
    // Scored by the run's own fitness function (it scored distance before, whatever --fitness).
    const FidelityReport rep = check_fidelity(pop.best.robot, m_s.simulation, kHeldOutTrials, m_s.threads, {},
                                              fidelity_score(find_fitness(m_s.fitness)));
    std::ostringstream line;
    line << "held-out median / score:";
    for (const FidelityVariant& v : rep.variants) line << " " << v.name << " " << rounded(v.retention) << ",";
    line << " ground work " << rounded(100 * rep.worst_ground_share) << " % of the motors'; "
         << (rep.trustworthy ? "trustworthy" : "NOT trustworthy")
         << "; the same check: adam fidelity FILE (it reads the protocol line below)";
    write_file_atomically((m_dir / kFidelityFile).string(), fidelity_json(rep, 1) + "\n");
    if (!m_held_known) update_held_out(pop.best);
    write_file_atomically((m_dir / kBestFile).string(),
                          robot_file_text(pop.best, pop.best_generation, m_s, m_best_held_out, line.str()));
  }

 private:
  double m_sim_wall_total = 0.0;
  std::int64_t m_generations_done = 0;
  RobotProblem m_problem;
  std::vector<EvaluationRecord> m_records;  // this generation's, for evaluations.csv
  SearchContext m_ctx;
};

void check_settings(const RunSettings& s) {
  find_fitness(s.fitness);
  if (s.generations < 0)
    throw std::invalid_argument("generations: expected >= 0, got " + std::to_string(s.generations));
  if (const std::string e = check_options(s.simulation); !e.empty()) throw std::invalid_argument("simulation: " + e);
  if (const std::string e = s.ga.check(); !e.empty()) throw std::invalid_argument(e);
  if (const std::string e = s.refine.check(); !e.empty()) throw std::invalid_argument(e);
  if (const std::string e = s.search.check(); !e.empty()) throw std::invalid_argument(e);
  if (const std::string e = s.archive.check(); !e.empty()) throw std::invalid_argument(e);
  if (s.max_evaluations < 0)
    throw std::invalid_argument("max_evaluations: expected >= 0, got " + std::to_string(s.max_evaluations));
  if (s.max_evaluations > 0 && s.max_evaluations < s.ga.population_size)
    throw std::invalid_argument("max_evaluations: expected at least the population (" +
                                std::to_string(s.ga.population_size) + "), got " + std::to_string(s.max_evaluations));
  if (s.refine.enabled() && (s.search.algorithm != "ga" || s.max_evaluations > 0))
    throw std::invalid_argument("refine: works with the ga algorithm and without a budget of evaluations (its own "
                                "evaluations are not counted in it)");
  if (s.search.algorithm == "map-elites" && !s.ga.operators.mask.structure)
    throw std::invalid_argument("algorithm map-elites: expected an evolving structure (its archive is over "
                                "morphology), got a frozen one (evolve " + s.ga.operators.mask.to_string() + ")");
}

void start_folder(const fs::path& dir, const RunSettings& s) {
  fs::create_directories(dir);
  write_file_atomically((dir / kSettingsFile).string(), settings_to_json(s));
  write_file_atomically((dir / kLogFile).string(), std::string(kLogHeader) + "\n");
  write_file_atomically((dir / kEvaluationsFile).string(), std::string(kEvaluationsHeader) + "\n");
  if (s.refine.enabled())
    write_file_atomically((dir / kRefineFile).string(), std::string(memetic_csv_header()) + "\n");
}

}  // namespace

const std::vector<std::pair<const char*, const char*>>& simulation_option_flags() {
  static const std::vector<std::pair<const char*, const char*>> kFlags = [] {
    std::vector<std::pair<const char*, const char*>> v;
    for (const OptionField& f : option_fields())
      if (f.saved && !f.flag.empty()) v.emplace_back(f.key.c_str(), f.flag.c_str());
    return v;
  }();
  return kFlags;
}

const char* simulation_option_flag(const std::string& key) {
  for (const auto& [k, flag] : simulation_option_flags())
    if (key == k) return flag;
  return nullptr;
}

std::string simulate_command(const RunSettings& s, const std::string& file) {
  const SimulationOptions d = default_simulation_options();
  std::string c = "adam simulate " + file + " --time " + format_number(s.simulation.time_s);
  if (s.fitness != default_fitness(s.simulation)) c += " --fitness " + s.fitness;
  if (s.simulation.stepper != d.stepper) c += s.simulation.stepper == Stepper::Exact ? " --exact" : " --quick";
  const json run = options_to_json(s.simulation), def = options_to_json(d);
  auto text = [](const json& v) {
    if (v.is_null()) return std::string("inf");  // the JSON of an unlimited bound
    if (v.is_string()) return v.get<std::string>();
    if (v.is_number_float()) return format_number(v.get<double>());
    return v.dump();
  };
  for (const auto& [key, flag] : simulation_option_flags())
    if (std::string(key) != "time_s" && std::string(key) != "stepper" && run.contains(key) && run.at(key) != def.at(key))
      c += std::string(" ") + flag + " " + text(run.at(key));
  // Settings `adam simulate` has no option for: name them, so that nobody expects equality.
  std::string other;
  for (const auto& [key, value] : run.items()) {
    if (!simulation_option_flag(key) && value != def.at(key)) other += (other.empty() ? "" : ", ") + key + " " + value.dump();
  }
  if (!other.empty()) c += "  (differs from its defaults in: " + other + "; see settings.json)";
  return c;
}

void write_file_atomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp" + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    out.flush();
    if (!out) {
      std::remove(tmp.c_str());
      throw std::runtime_error("cannot write " + tmp);
    }
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot rename " + tmp + " to " + path + ": " + ec.message());
  }
}

std::string simulation_options_to_json(const SimulationOptions& options) { return options_to_json(options).dump(2); }

SimulationOptions simulation_options_from_json(const std::string& text) { return options_from_json(json::parse(text)); }

std::string settings_to_json(const RunSettings& s) {
  const OperatorOptions& op = s.ga.operators;
  const GeneRanges& r = op.ranges;
  const InitOptions& in = op.init;
  json j = {
      {"format", "adam-evolution-settings"},
      {"version", 1},
      {"seed", s.seed},
      {"generations", s.generations},
      {"threads", s.threads},
      {"fitness", s.fitness},
      {"population", s.ga.population_size},
      {"replace", s.ga.children_per_generation()},
      {"invalid", to_string(s.ga.invalid)},
      {"max_attempts", s.ga.max_attempts},
      {"mutate", s.ga.mutate_parents ? "all" : "children"},
      {"mutation_rate", op.mutation_rate},
      {"max_modules", op.max_modules},
      {"evolve", op.mask.to_string()},
      {"ranges",
       {{"init_angle_deg", interval_json(r.init_angle_deg)},
        {"stop_deg", interval_json(r.stop_deg)},
        {"fmax", interval_json(r.fmax)},
        {"amplitude_deg", interval_json(r.amplitude_deg)},
        {"frequency_hz", interval_json(r.frequency_hz)},
        {"phase_deg", interval_json(r.phase_deg)},
        {"spring", interval_json(r.spring)},
        {"damping", interval_json(r.damping)},
        {"coupling", interval_json(r.coupling)},
        {"phase_bias_deg", interval_json(r.phase_bias_deg)},
        {"feedback", interval_json(r.feedback)},
        {"tau_s", interval_json(r.tau_s)},
        {"bias", interval_json(r.bias)},
        {"weight", interval_json(r.weight)}}},
      {"init",
       {{"max_depth", in.max_depth},
        {"max_limbs", in.max_limbs},
        {"p_chain", in.p_chain},
        {"p_limb", in.p_limb},
        {"p_default_with", in.p_default_with},
        {"p_default_orient", in.p_default_orient},
        {"p_zero_angle", in.p_zero_angle},
        {"p_rigid", in.p_rigid},
        {"p_powered", in.p_powered},
        {"frequency_hz", in.frequency_hz},
        {"phase_step_deg", in.phase_step_deg},
        {"controller", controller_name(in.controller)}}},
      {"simulation", options_to_json(s.simulation)},
      {"from_file", s.from_file},
      {"from_robot", s.ga.seed_robot ? write_robot(*s.ga.seed_robot) : std::string()},
  };
  j["algorithm"] = s.search.algorithm;
  j["crossover_rate"] = s.search.crossover_rate;
  j["selection"] = s.search.selection;
  j["emitters"] = s.search.emitters;
  j["max_evaluations"] = s.max_evaluations;
  j["archive"] = {{"kind", to_string(s.archive.kind)},
                  {"features", s.archive.features},
                  {"bins", s.archive.bins},
                  {"cells", s.archive.cells},
                  {"qd_offset", s.archive.qd_offset}};
  if (s.refine.enabled())
    j["refine"] = {{"algorithm", s.refine.algorithm},
                   {"evals", s.refine.evals},
                   {"every", s.refine.every},
                   {"top", s.refine.top},
                   {"params", s.refine.params}};
  return j.dump(2) + "\n";
}

RunSettings settings_from_json(const std::string& text) {
  try {
    const json j = json::parse(text);
    if (j.at("format").get<std::string>() != "adam-evolution-settings")
      throw std::invalid_argument("settings: expected format adam-evolution-settings");
    RunSettings s;
    s.seed = j.at("seed").get<std::uint64_t>();
    s.generations = j.at("generations").get<std::int64_t>();
    s.threads = j.at("threads").get<int>();
    s.fitness = j.at("fitness").get<std::string>();
    s.ga.population_size = j.at("population").get<int>();
    s.ga.replace = j.at("replace").get<int>();
    s.ga.invalid = parse_invalid_policy(j.at("invalid").get<std::string>());
    s.ga.max_attempts = j.at("max_attempts").get<int>();
    s.ga.mutate_parents = j.value("mutate", std::string("all")) == "all";  // runs before --mutate: the seed's
    OperatorOptions& op = s.ga.operators;
    op.mutation_rate = j.at("mutation_rate").get<double>();
    op.max_modules = j.at("max_modules").get<int>();
    const std::string evolve = j.at("evolve").get<std::string>();
    op.mask = evolve == "all" ? GeneMask{} : GeneMask::parameters_only(evolve);
    const json& r = j.at("ranges");
    op.ranges.init_angle_deg = interval_from(r.at("init_angle_deg"));
    op.ranges.stop_deg = interval_from(r.at("stop_deg"));
    op.ranges.fmax = interval_from(r.at("fmax"));
    op.ranges.amplitude_deg = interval_from(r.at("amplitude_deg"));
    op.ranges.frequency_hz = interval_from(r.at("frequency_hz"));
    op.ranges.phase_deg = interval_from(r.at("phase_deg"));
    op.ranges.spring = interval_from(r.at("spring"));
    op.ranges.damping = interval_from(r.at("damping"));
    // Runs made before closed-loop genes evolved sine robots, which read none of these.
    const GeneRanges defaults;
    auto range_or = [&r](const char* key, const Interval& d) { return r.contains(key) ? interval_from(r.at(key)) : d; };
    op.ranges.coupling = range_or("coupling", defaults.coupling);
    op.ranges.phase_bias_deg = range_or("phase_bias_deg", defaults.phase_bias_deg);
    op.ranges.feedback = range_or("feedback", defaults.feedback);
    op.ranges.tau_s = range_or("tau_s", defaults.tau_s);
    op.ranges.bias = range_or("bias", defaults.bias);
    op.ranges.weight = range_or("weight", defaults.weight);
    const json& in = j.at("init");
    op.init.max_depth = in.at("max_depth").get<int>();
    op.init.max_limbs = in.at("max_limbs").get<int>();
    op.init.p_chain = in.at("p_chain").get<double>();
    op.init.p_limb = in.at("p_limb").get<double>();
    op.init.p_default_with = in.at("p_default_with").get<double>();
    op.init.p_default_orient = in.at("p_default_orient").get<double>();
    op.init.p_zero_angle = in.at("p_zero_angle").get<double>();
    op.init.p_rigid = in.at("p_rigid").get<double>();
    op.init.p_powered = in.at("p_powered").get<double>();
    op.init.frequency_hz = in.at("frequency_hz").get<double>();
    op.init.phase_step_deg = in.at("phase_step_deg").get<int>();
    op.init.controller = parse_controller_name(in.value("controller", std::string("sine")));
    s.simulation = options_from_json(j.at("simulation"));
    s.from_file = j.at("from_file").get<std::string>();
    const std::string from = j.at("from_robot").get<std::string>();
    if (!from.empty()) s.ga.seed_robot = parse_robot(from, "<settings.json from_robot>");
    // Runs made before the search algorithms were tree-GA runs without a budget, and their
    // archive (which changes nothing in the run) is the default one.
    s.search.algorithm = j.value("algorithm", std::string("ga"));
    s.search.crossover_rate = j.value("crossover_rate", SearchSettings{}.crossover_rate);
    s.search.selection = j.value("selection", std::string("uniform"));  // absent: runs before the option
    s.search.emitters = j.value("emitters", 0);
    s.max_evaluations = j.value("max_evaluations", std::int64_t{0});
    if (j.contains("archive")) {
      const json& a = j.at("archive");
      s.archive.kind = parse_archive_kind(a.at("kind").get<std::string>());
      s.archive.features = a.at("features").get<std::vector<std::string>>();
      s.archive.bins = a.at("bins").get<std::vector<int>>();
      s.archive.cells = a.at("cells").get<int>();
      s.archive.qd_offset = a.at("qd_offset").get<double>();
    }
    if (j.contains("refine")) {  // absent: a run without --refine (and every run before it existed)
      const json& m = j.at("refine");
      s.refine.algorithm = m.at("algorithm").get<std::string>();
      s.refine.evals = m.at("evals").get<int>();
      s.refine.every = m.at("every").get<int>();
      s.refine.top = m.at("top").get<int>();
      s.refine.params = m.at("params").get<std::string>();
    }
    return s;
  } catch (const json::exception& e) {
    throw std::invalid_argument(std::string("settings: malformed settings.json: ") + e.what());
  }
}

RunResult run_evolution(const RunSettings& settings, const RunControl& control) {
  check_settings(settings);
  fs::path dir;
  if (!control.out_dir.empty()) {
    dir = control.out_dir;
    std::error_code ec;
    if (fs::exists(dir, ec)) {
      if (!control.force)
        throw OutputFolderExists("output folder '" + dir.string() +
                                 "' exists; choose another --out, --resume it, or add --force to replace its run");
      remove_run_files(dir);
    }
    start_folder(dir, settings);
  }
  Driver d(settings, control, dir);
  return d.run(std::nullopt, 0.0);
}

RunResult resume_evolution(const std::string& dir_name, std::optional<std::int64_t> generations,
                           std::optional<int> threads, const RunControl& control,
                           std::optional<std::int64_t> max_evaluations) {
  const fs::path dir = dir_name;
  std::error_code ec;
  if (!fs::exists(dir / kSettingsFile, ec))
    throw std::invalid_argument("'" + dir_name + "' holds no evolution run (no " + kSettingsFile + ")");
  RunSettings s = settings_from_json(read_text(dir / kSettingsFile));
  if (generations) s.generations = *generations;
  if (threads) s.threads = *threads;
  if (max_evaluations) s.max_evaluations = *max_evaluations;
  const bool changed = generations || threads || max_evaluations;
  check_settings(s);
  remove_stale_temporaries(dir);
  if (!fs::exists(dir / kCheckpointFile, ec)) {
    // Killed before the first checkpoint: start again from the recorded settings.
    if (changed) write_file_atomically((dir / kSettingsFile).string(), settings_to_json(s));
    Driver d(s, control, dir);
    remove_run_files(dir);
    start_folder(dir, s);
    RunResult r = d.run(std::nullopt, 0.0);
    r.restarted = true;
    return r;
  }
  json cp;
  try {
    cp = json::parse(read_text(dir / kCheckpointFile));
  } catch (const json::exception& e) {
    throw std::invalid_argument("checkpoint: malformed " + (dir / kCheckpointFile).string() + ": " + e.what());
  }
  Population pop = population_from_json(cp.at("population").dump());
  const bool fixed_size = s.search.algorithm != "map-elites";  // map-elites: a generation's children, up to N
  if (fixed_size ? static_cast<int>(pop.individuals.size()) != s.ga.population_size
                 : static_cast<int>(pop.individuals.size()) > s.ga.population_size)
    throw std::invalid_argument("checkpoint: expected " + std::to_string(s.ga.population_size) + " individuals, got " +
                                std::to_string(pop.individuals.size()));
  // The checkpoint has reached the target: no generation runs, and settings.json keeps the
  // generations run (never a smaller target). The run's final files are still written, as a
  // kill after the last checkpoint may have left them unwritten.
  const bool complete = pop.generation >= s.generations || (s.max_evaluations > 0 && pop.evaluations >= s.max_evaluations);
  if (complete) {
    s = settings_from_json(read_text(dir / kSettingsFile));
    if (threads) s.threads = *threads;
    // The driver's target is where the checkpoint is (nothing runs), whatever the recorded
    // target: a run stopped at 1 of 4 generations and resumed "up to 1" must not run to 4.
    s.generations = pop.generation;
    s.max_evaluations = 0;
  } else if (changed) {
    write_file_atomically((dir / kSettingsFile).string(), settings_to_json(s));
  }
  Driver d(s, control, dir);
  truncate_log(dir / kLogFile, pop.generation);
  // Runs made before evaluations.csv have none: it starts at the resumed generation.
  if (fs::exists(dir / kEvaluationsFile, ec)) truncate_log(dir / kEvaluationsFile, pop.generation, kEvaluationsHeader);
  else write_file_atomically((dir / kEvaluationsFile).string(), std::string(kEvaluationsHeader) + "\n");
  if (s.refine.enabled()) truncate_log(dir / kRefineFile, pop.generation, memetic_csv_header());
  RunResult r = d.run(std::move(pop), cp.at("wall_s").get<double>());
  r.complete_already = complete;
  return r;
}

bool resume_restarts(const std::string& dir_name) {
  const fs::path dir = dir_name;
  std::error_code ec;
  return fs::exists(dir / kSettingsFile, ec) && !fs::exists(dir / kCheckpointFile, ec);
}

std::optional<RunSettings> recorded_settings(const std::string& dir) {
  try {
    return settings_from_json(read_text(fs::path(dir) / kSettingsFile));
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

SimulationOptions recorded_simulation(const std::string& dir) {
  const std::optional<RunSettings> s = recorded_settings(dir);
  return s ? s->simulation : default_simulation_options();
}

std::string recorded_fitness_unit(const std::string& dir) {
  const std::optional<RunSettings> s = recorded_settings(dir);
  try {
    return s ? find_fitness(s->fitness).unit : "m";
  } catch (const std::exception&) {
    return "m";
  }
}

double last_held_out(const std::string& dir) {
  std::ifstream in(fs::path(dir) / kLogFile);
  std::string header, line, last;
  if (!std::getline(in, header)) return std::nan("");
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  auto fields = [](const std::string& l) {
    std::vector<std::string> f;
    std::stringstream ss(l);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    return f;
  };
  const std::vector<std::string> h = fields(header), v = fields(last);
  for (std::size_t i = 0; i < h.size() && i < v.size(); ++i)
    if (h[i] == "best_held_out") {
      try {
        return std::stod(v[i]);
      } catch (const std::exception&) {
        return std::nan("");
      }
    }
  return std::nan("");
}

std::optional<RecordedFidelity> recorded_fidelity(const std::string& dir) {
  std::ifstream in(fs::path(dir) / kFidelityFile);
  if (!in) return std::nullopt;
  try {
    const json f = json::parse(in);
    RecordedFidelity r;
    r.trustworthy = f.at("trustworthy").get<bool>();
    r.reasons = f.at("reasons").get<std::vector<std::string>>();
    return r;
  } catch (const json::exception&) {
    return std::nullopt;  // being written by another process: no verdict to report
  }
}

}  // namespace adam
