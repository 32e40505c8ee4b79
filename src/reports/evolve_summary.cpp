// The summary of an evolution run (adam/reports.hpp), moved here from `adam evolve` so that
// the command line and adam.evolve report a run with the same keys and values.
#include <cmath>
#include <limits>

#include "adam/reports.hpp"

namespace adam {
namespace {

using json = nlohmann::json;

/// The champion's fidelity check as the summary reports it (null: none to report).
json fidelity_summary(const std::string& dir, const RunResult& r) {
  if (dir.empty() || r.interrupted) return nullptr;
  const std::optional<RecordedFidelity> f = recorded_fidelity(dir);
  if (!f) return nullptr;
  return {{"trustworthy", f->trustworthy}, {"reasons", f->reasons},
          {"file", dir + "/fidelity.json"}, {"check", "adam fidelity " + dir + "/best.adam"}};
}

json null_or(bool known, const json& value) { return known ? value : json(nullptr); }

}  // namespace

EvolutionSummary summarize_evolution(const std::string& dir, const RunResult& r) {
  EvolutionSummary m;
  m.dir = dir;
  m.unit = find_fitness(r.settings.fitness).unit;
  m.held = dir.empty() ? std::nan("") : last_held_out(dir);
  // The command, then --record, then what it cannot reproduce (simulate_command's note).
  m.simulate_it = simulate_command(r.settings, dir + "/best.adam");
  const std::size_t note = m.simulate_it.find("  (");
  m.simulate_it.insert(note == std::string::npos ? m.simulate_it.size() : note, " --record best.html");
  m.fidelity = fidelity_summary(dir, r);
  return m;
}

json evolution_summary_json(const RunResult& r, const EvolutionSummary& m) {
  const Population& pop = r.population;
  const RunSettings& s = r.settings;
  const std::string& dir = m.dir;
  const bool limited = s.generations != std::numeric_limits<std::int64_t>::max();
  json j = {{"fitness", s.fitness},
            {"score_unit", m.unit},
            {"best_generation", pop.best_generation},
            {"generations", pop.generation},
            {"target_generations", null_or(limited, s.generations)},
            {"evaluations", pop.evaluations},
            {"algorithm", s.search.algorithm},
            {"max_evaluations", null_or(s.max_evaluations > 0, s.max_evaluations)},
            {"archive_cells_filled", pop.archive.size()},
            {"qd_score", null_or(!r.rows.empty(), r.rows.empty() ? 0.0 : r.rows.back().qd_score)},
            {"archive", dir + "/archive.csv"},
            {"wall_time_s", r.total_wall_s},
            {"interrupted", r.interrupted},
            {"out", dir},
            {"best_robot", dir + "/best.adam"},
            {"report", dir + "/report.html"},
            {"simulate", m.simulate_it}};
  j[key_with_unit("best_score", m.unit)] = pop.best.fitness;
  j[key_with_unit("held_out_median", m.unit)] = null_or(!std::isnan(m.held), m.held);
  j["fidelity"] = m.fidelity;
  if (r.interrupted) j["resume"] = "adam evolve --resume " + dir;
  return j;
}

}  // namespace adam
