// The reports of the commands as JSON objects: `adam check --json`, `adam simulate --json`,
// `adam fidelity --json` and `adam evolve --json` print them, and the Python module
// (docs/python.md) returns them as dicts, so both interfaces say the same of a robot or a run.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "adam/evolution_run.hpp"
#include "adam/fidelity.hpp"
#include "adam/fitness.hpp"
#include "adam/geometry_json.hpp"
#include "adam/robot_spec.hpp"
#include "adam/script.hpp"
#include "adam/sim_model.hpp"
#include "adam/simulation.hpp"
#include "adam/source_location.hpp"

namespace adam {

/// "N", "E", "S", "W": an attachment's orientation as check reports it.
const char* orientation_name(Orientation o);

/// What `adam check` measures of a robot (its flags --cube-size, --cube-mass, --tolerance,
/// --sweep, --sweep-samples).
struct CheckOptions {
  double cube_size_m = 1.0;
  double cube_mass_kg = 1.0;
  double tolerance_rel = 1e-6;  ///< overlap depth that counts, as a fraction of the cube edge
  bool sweep = false;           ///< also sweep every jointed hinge across its stops
  int sweep_samples = 13;
};

/// The geometry check of a robot, its hinge sweep (with `sweep`) and the rigid bodies and
/// joints every engine builds (none when a hinge cannot be built, e.g. a stop outside
/// (-180, 180)).
struct RobotCheck {
  GeometryCheck geometry;
  std::optional<SweepReport> sweep;
  std::optional<SimModel> model;
};
RobotCheck check_robot(const RobotSpec& robot, const CheckOptions& options);

/// `adam check --json`'s object of the robot expanded from `script`; `name` is the input's
/// name. With an invalid robot it holds "error" as error_json() writes it.
nlohmann::json check_json(const std::string& name, const ScriptSpec& script, const RobotSpec& robot,
                          const RobotCheck& check);

/// The JSON of an error: {"error": {"message": M}} for a usage error; for a script that does
/// not parse or a robot that is invalid (`located`), {"file", "valid": false, "error": {"file",
/// "line", "column", "message"}} as `adam check --json` prints it (line and column only when
/// known; `file` is `fallback_file` when the error has none).
nlohmann::json error_json(const std::string& message, const LocatedError* located = nullptr,
                          const std::string& fallback_file = std::string());

/// An evaluation scored by a fitness function: each trial's score and the statistic's.
struct ScoredResult {
  const FitnessFunction* fitness = nullptr;
  std::vector<double> trial_scores;
  double score = 0;
};
ScoredResult score_result(const FitnessFunction& fitness, const SimResult& result);

/// `adam simulate --json`'s object (without "record", which the command adds): `file` is the
/// input's name, `protocol_line` the line of the protocol the file records when it was applied.
nlohmann::json simulation_json(const std::string& file, const RobotSpec& robot, const SimulationOptions& options,
                               const SimResult& result, const ScoredResult& scored, std::optional<int> protocol_line);

/// `adam fidelity --json`'s object: fidelity_json() of the report with the input's name, the
/// protocol checked (every option, as settings.json records them) and the line it came from,
/// the training trials' scores and the held-out trials per variant.
nlohmann::json fidelity_report_json(const std::string& file, const FidelityReport& report,
                                    const SimulationOptions& protocol, const FitnessFunction& fitness,
                                    int held_out_trials, std::optional<int> protocol_line);

/// What `adam evolve` reports of a run (in folder `dir`) that found a valid robot, beside
/// the RunResult: the unit of its score, what the folder records of its champion, and how to
/// replay it.
struct EvolutionSummary {
  std::string dir, unit;
  double held = 0;          ///< held-out median of the best robot (NaN: none)
  std::string simulate_it;  ///< the command that replays the best robot (with --record best.html)
  nlohmann::json fidelity;  ///< the champion's fidelity verdict: trustworthy, reasons, file, check (null: none)
};
EvolutionSummary summarize_evolution(const std::string& dir, const RunResult& result);

/// `adam evolve --json`'s object: the score (its key naming its unit, docs/cli.md), the
/// counts, the archive, the files of the run and, for an interrupted run, how to resume it.
nlohmann::json evolution_summary_json(const RunResult& result, const EvolutionSummary& summary);

}  // namespace adam
