// The reports of check, simulate and fidelity (adam/reports.hpp), moved here from the
// commands so that the command line and the Python module build them once.
#include "adam/reports.hpp"

#include <stdexcept>

#include "adam/evolution_run.hpp"
#include "adam/placement.hpp"
#include "adam/validation.hpp"

namespace adam {
namespace {

using json = nlohmann::json;

json module_json(const RobotSpec& robot, std::size_t i) {
  const Module& m = robot[i];
  const HingeParams& p = m.params;
  json j = {{"name", m.name},
            {"parent", m.parent >= 0 ? json(robot[m.parent].name) : json(nullptr)},
            {"at", m.at},
            {"with", m.with},
            {"orientation", orientation_name(m.orient)},
            {"kind", hinge_kind_name(hinge_kind(p))},
            {"init_angle_deg", p.init_angle_deg}};
  if (p.powered)
    j["powered"] = {{"lo_stop_deg", p.lo_stop_deg}, {"hi_stop_deg", p.hi_stop_deg}, {"fmax_nm", p.fmax},
                    {"amplitude_deg", p.amplitude_deg}, {"frequency_hz", p.frequency_hz}, {"phase_deg", p.phase_deg}};
  if (p.soft) j["soft"] = {{"spring", p.spring}, {"damping", p.damping}};
  if (p.powered && robot.controller() == ControllerKind::Cpg)
    j["cpg"] = {{"coupling_per_s", p.cpg_coupling}, {"phase_bias_deg", p.cpg_phase_bias_deg},
                {"feedback_rad_per_s", p.cpg_feedback}};
  if (p.powered && robot.controller() == ControllerKind::Neural)
    j["neuron"] = {{"tau_s", p.neuron_tau_s}, {"bias", p.neuron_bias}, {"weights", p.neuron_weights}};
  if (m.loc.known()) j["line"] = m.loc.line, j["column"] = m.loc.column;
  return j;
}

json line_or_null(std::optional<int> line) { return line ? json(*line) : json(nullptr); }

}  // namespace

const char* orientation_name(Orientation o) {
  static const char* kNames[] = {"N", "E", "S", "W"};
  return kNames[static_cast<int>(o)];
}

RobotCheck check_robot(const RobotSpec& robot, const CheckOptions& options) {
  GeometryOptions gopt;
  gopt.placement.cube_size_m = options.cube_size_m;
  gopt.validation.tolerance_rel = options.tolerance_rel;
  gopt.descriptors.cube_mass_kg = options.cube_mass_kg;
  RobotCheck c{check_geometry(robot, gopt), std::nullopt, std::nullopt};
  if (options.sweep) {
    SweepOptions sopt;
    sopt.samples = options.sweep_samples;
    sopt.validation = gopt.validation;
    c.sweep = sweep_hinges(robot, gopt.placement, sopt);
  }
  // The rigid bodies and hinge joints every engine and exporter builds (adam/sim_model.hpp).
  SimulationOptions sim_opt = default_simulation_options();
  sim_opt.cube_size_m = options.cube_size_m;
  sim_opt.cube_mass_kg = options.cube_mass_kg;
  try {
    c.model = compile(robot, place(robot, gopt.placement), sim_opt);
  } catch (const std::invalid_argument&) {
    // A hinge no engine builds (e.g. a stop outside (-180, 180)): no model to count.
  }
  return c;
}

json check_json(const std::string& name, const ScriptSpec& script, const RobotSpec& robot, const RobotCheck& c) {
  json out = geometry_json(robot, c.geometry);
  out["file"] = name;
  if (!c.geometry.validation.valid) {
    try {
      throw_if_invalid(robot, c.geometry.validation);
    } catch (const ValidationError& e) {
      out["error"] = error_json(e.message(), &e, name)["error"];
    }
  }
  json warnings = json::array();
  for (const ScriptWarning& w : robot_warnings(robot)) {
    json j = {{"module", w.module}, {"message", w.message}};
    if (w.loc.known()) j["line"] = w.loc.line, j["column"] = w.loc.column;
    warnings.push_back(j);
  }
  if (!warnings.empty()) out["warnings"] = warnings;
  out["body_parts"] = script.parts.size();
  out["controller"] = controller_name(robot.controller());
  if (c.model) {
    out["bodies"] = c.model->bodies.size();
    out["joints"] = c.model->joints.size();
    out["mass_kg"] = c.model->total_mass_kg;
  }
  json mods = json::array();
  for (std::size_t i = 0; i < robot.size(); ++i) mods.push_back(module_json(robot, i));
  out["module_list"] = mods;
  if (c.sweep) out["sweep"] = sweep_json(robot, *c.sweep);
  return out;
}

json error_json(const std::string& message, const LocatedError* located, const std::string& fallback_file) {
  if (!located) return {{"error", {{"message", message}}}};
  const SourceLocation& loc = located->location();
  const std::string file = loc.file.empty() ? fallback_file : loc.file;
  json err = {{"file", file}, {"message", message}};
  if (loc.known()) err["line"] = loc.line, err["column"] = loc.column;
  return {{"file", file}, {"valid", false}, {"error", err}};
}

ScoredResult score_result(const FitnessFunction& fitness, const SimResult& result) {
  ScoredResult s;
  s.fitness = &fitness;
  for (const SimResult& t : result.trials) s.trial_scores.push_back(score(fitness, t));
  s.score = score(fitness, result);
  return s;
}

json simulation_json(const std::string& file, const RobotSpec& robot, const SimulationOptions& opt, const SimResult& r,
                     const ScoredResult& sc, std::optional<int> protocol_line) {
  const FitnessFunction& fitness = *sc.fitness;
  // One score per evaluation, its key naming its unit (docs/cli.md, "Keys and units").
  json out = {{"file", file},
              {"valid", r.valid},
              {"statistic", to_string(opt.statistic)},
              {"trial_seed", opt.trial_seed},
              {"fitness", fitness.name},
              {"score_unit", fitness.unit},
              {"protocol_line", line_or_null(protocol_line)},
              {"head_start_m", r.head_start},
              {"head_end_m", r.head_end},
              {"time_s", r.time_s},
              {"settle_s", opt.settle_s},
              {"dt_s", opt.dt_s},
              {"engine", to_string(opt.engine)},
              {"stepper", opt.stepper == Stepper::Exact ? "exact" : "quick"},
              {"steps", r.steps},
              {"wall_time_s", r.wall_time_s},
              {"energy_j", r.energy_j},
              {"motor_work_j", r.motor_work_j},
              {"ground_work_j", r.ground_work_j},
              {"unexplained_work_j", r.unexplained_work_j},
              {"max_penetration_m", r.max_penetration_m},
              {"airborne_fraction", r.airborne_fraction},
              {"max_body_speed_mps", r.max_body_speed_mps},
              {"max_excess_energy_j", r.max_excess_energy_j},
              {"modules", robot.size()},
              {"bodies", r.bodies},
              {"joints", r.joints},
              {"engine_warnings", r.engine_warnings},
              {"state_hash", r.state_hash}};
  out[key_with_unit("score", fitness.unit)] = sc.score;
  out[key_with_unit("trial_scores", fitness.unit)] = sc.trial_scores;
  if (r.has_target) out["target_m"] = r.target;  // trial 0's, in the frame of head_start_m and head_end_m
  out["ode_messages"] = r.engine_warnings;  // the old name (docs/cli.md); it counted MuJoCo's warnings too
  if (!r.valid) out["reason"] = r.reason;
  return out;
}

json fidelity_report_json(const std::string& file, const FidelityReport& rep, const SimulationOptions& protocol,
                          const FitnessFunction& f, int held_out_trials, std::optional<int> protocol_line) {
  std::vector<double> train;
  for (const SimResult& t : rep.training.trials) train.push_back(t.valid ? f.score(t) : t.fitness);
  json out = json::parse(fidelity_json(rep));
  out["file"] = file;
  // Every option of the protocol checked, as a run folder's settings.json records them,
  // and where it came from: FILE's protocol line (null: the defaults and the command line).
  out["protocol"] = json::parse(simulation_options_to_json(protocol));
  out["protocol_line"] = line_or_null(protocol_line);
  out[key_with_unit("training_trials", rep.score_unit)] = train;
  out["held_out_trials"] = held_out_trials;
  return out;
}

}  // namespace adam
