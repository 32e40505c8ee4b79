// adam check FILE [--json] [--sweep]: parse, expand, place and validate a robot.
#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <nlohmann/json.hpp>

#include <optional>

#include "adam/sim_model.hpp"

#include "adam/geometry_json.hpp"
#include "cli/commands.hpp"
#include "cli/common.hpp"

namespace adam::cli {
namespace {

const char* orientation_name(Orientation o) {
  static const char* kNames[] = {"N", "E", "S", "W"};
  return kNames[static_cast<int>(o)];
}

const char* kind_of(const HingeParams& p) { return p.powered ? "powered" : p.soft ? "elastic" : "rigid"; }

nlohmann::json module_json(const RobotSpec& robot, std::size_t i) {
  const Module& m = robot[i];
  const HingeParams& p = m.params;
  nlohmann::json j = {{"name", m.name},
                      {"parent", m.parent >= 0 ? nlohmann::json(robot[m.parent].name) : nlohmann::json(nullptr)},
                      {"at", m.at},
                      {"with", m.with},
                      {"orientation", orientation_name(m.orient)},
                      {"kind", kind_of(p)},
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

/// A number for people: four significant digits, no exponent for everyday sizes.
std::string human(double v) {
  std::ostringstream o;
  o << std::setprecision(4) << (std::fabs(v) < 1e-12 ? 0.0 : v);
  return o.str();
}

/// What adam check found out about a robot.
struct CheckResult {
  std::string name;  ///< the input's name
  const ScriptSpec& script;
  const RobotSpec& robot;
  const GeometryCheck& geo;
  const std::optional<SweepReport>& swept;
  const std::optional<SimModel>& model;  ///< the rigid bodies and joints as simulated (none: a hinge no engine builds)
};

void print_check_json(const CheckResult& c) {
  const RobotSpec& robot = c.robot;
  nlohmann::json out = geometry_json(robot, c.geo);
  out["file"] = c.name;
  if (!c.geo.validation.valid) {
    try {
      throw_if_invalid(robot, c.geo.validation);
    } catch (const ValidationError& e) {
      out["error"] = error_json(e.message(), &e, c.name)["error"];
    }
  }
  nlohmann::json warnings = nlohmann::json::array();
  for (const ScriptWarning& w : robot_warnings(robot)) {
    nlohmann::json j = {{"module", w.module}, {"message", w.message}};
    if (w.loc.known()) j["line"] = w.loc.line, j["column"] = w.loc.column;
    warnings.push_back(j);
  }
  if (!warnings.empty()) out["warnings"] = warnings;
  out["body_parts"] = c.script.parts.size();
  out["controller"] = controller_name(robot.controller());
  if (c.model) {
    out["bodies"] = c.model->bodies.size();
    out["joints"] = c.model->joints.size();
    out["mass_kg"] = c.model->total_mass_kg;
  }
  nlohmann::json mods = nlohmann::json::array();
  for (std::size_t i = 0; i < robot.size(); ++i) mods.push_back(module_json(robot, i));
  out["module_list"] = mods;
  if (c.swept) out["sweep"] = sweep_json(robot, *c.swept);
  print_json(out);
}

/// --modules: every module, indented by its depth, with its attachment and kind.
void print_module_list(const RobotSpec& robot) {
  for (std::size_t i = 0; i < robot.size(); ++i) {
    const Module& m = robot[i];
    std::cout << "  " << std::string(2 * robot.depth(static_cast<int>(i)), ' ') << m.name << "  "
              << kind_of(m.params);
    if (m.parent >= 0)
      std::cout << "  at P" << m.at << " of " << robot[m.parent].name << " with P" << m.with << " "
                << orientation_name(m.orient);
    if (m.params.init_angle_deg != 0) std::cout << "  initAngle " << human(m.params.init_angle_deg);
    std::cout << "\n";
  }
}

void print_check_text(const CheckResult& c, bool list) {
  const RobotSpec& robot = c.robot;
  const GeometryCheck& geo = c.geo;
  int powered = 0, elastic = 0;
  for (const Module& m : robot.modules()) {
    if (m.params.powered)
      ++powered;
    else if (m.params.soft)
      ++elastic;
  }
  const Descriptors& d = geo.descriptors;
  std::cout << c.name << ": " << (geo.validation.valid ? "valid" : "INVALID") << ", " << robot.size()
            << " modules (" << powered << " powered, " << elastic << " elastic, "
            << robot.size() - powered - elastic << " rigid), " << c.script.parts.size() << " body parts";
  if (c.model) std::cout << ", " << c.model->bodies.size() << " rigid bodies as simulated and exported";
  if (robot.controller() != ControllerKind::Sine)
    std::cout << ", controller " << controller_name(robot.controller()) << " (docs/controllers.md)";
  std::cout << "\n";
  if (!geo.validation.valid) std::cout << "  " << validation_message(robot, geo.validation) << "\n";
  std::cout << "  tree depth " << d.tree_depth << ", " << d.limbs << " limbs, mass " << human(d.total_mass_kg)
            << " kg, extents " << human(d.extents().x()) << " x " << human(d.extents().y()) << " x "
            << human(d.extents().z()) << " m\n"
            << "  convex hull " << human(d.hull_volume_m3) << " m^3, footprint "
            << human(d.footprint_area_m2) << " m^2, centre of mass "
            << (d.com_inside_footprint ? "inside" : "outside") << " the footprint (margin "
            << human(d.stability_margin_m) << " m)\n";
  if (c.swept) {
    std::cout << "  hinge sweep: " << c.swept->hinges.size() << " jointed hinges, "
              << (c.swept->collision_free ? "no motion collides" : "some motions collide") << "\n";
    for (const HingeSweep& h : c.swept->hinges) {
      if (h.collisions.empty()) continue;
      const SweepCollision& sc = h.collisions.front();
      std::cout << "    " << robot[h.module].name << " (" << human(h.lo_deg) << ".."
                << human(h.hi_deg) << " deg): " << h.collisions.size() << " collisions, first at "
                << human(sc.angle_deg) << " deg between '" << robot[sc.module_a].name << "' and '"
                << robot[sc.module_b].name << "'\n";
    }
  }
  if (list) print_module_list(robot);
}

}  // namespace

int run_check(int argc, char** argv) {
  CLI::App app{"Parse, expand, place and validate an Adam robot; report its modules and geometry.", "adam check"};
  std::string file;
  bool json = false, debug = false, sweep = false, list = false;
  double cube_size = 1.0, cube_mass = 1.0, tolerance = 1e-6;
  int sweep_samples = 13;
  app.add_option("FILE", file, "Adam script (- reads standard input)")->required();
  app.add_flag("--json", json, "print one JSON object (valid, modules, cubes, intersections, descriptors)");
  app.add_flag("--debug", debug, "print the parser's progress (the seed's -debug)");
  app.add_flag("--modules", list, "list every module with its attachment and kind");
  app.add_flag("--sweep", sweep, "also sweep every powered or elastic hinge across its stop range");
  app.add_option("--sweep-samples", sweep_samples, "angles tested per hinge by --sweep, evenly spaced over its stop range (2 to 1000)")
      ->check(CLI::Range(2, 1000))
      ->capture_default_str();
  app.add_option("--cube-size", cube_size, "edge of a cube, in metres")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--cube-mass", cube_mass, "mass of a cube, in kilograms")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--tolerance", tolerance,
                 "overlap depth that counts as an intersection, as a fraction of the cube edge (1e-6: 1 um for 1 m cubes)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  if (int rc = parse_args(app, argc, argv); rc >= 0) return rc;
  const std::string name = input_name(file);
  ScriptSpec script;
  RobotSpec robot;
  if (json) {
    // One JSON object whatever happens: a script that does not parse is {"valid": false, "error": ...}.
    try {
      script = load_script(file, debug);
      robot = expand(script);
    } catch (const ParseError& e) {
      std::cerr << e.what() << "\n";
      print_json(error_json(e.message(), &e, name));
      return kExitUsage;
    }
  }
  return guarded("check", [&] {
    if (!json) {
      script = load_script(file, debug);
      robot = expand(script);
    }
    print_warnings(robot, std::cerr);
    GeometryOptions gopt;
    gopt.placement.cube_size_m = cube_size;
    gopt.validation.tolerance_rel = tolerance;
    gopt.descriptors.cube_mass_kg = cube_mass;
    const GeometryCheck geo = check_geometry(robot, gopt);
    std::optional<SweepReport> swept;
    if (sweep) {
      SweepOptions sopt;
      sopt.samples = sweep_samples;
      sopt.validation = gopt.validation;
      swept = sweep_hinges(robot, gopt.placement, sopt);
    }
    const int rc = geo.validation.valid ? kExitOk : kExitFailure;
    // The rigid bodies and hinge joints every engine and exporter builds (adam/sim_model.hpp).
    SimulationOptions sim_opt = default_simulation_options();
    sim_opt.cube_size_m = cube_size;
    sim_opt.cube_mass_kg = cube_mass;
    PlacementOptions popt;
    popt.cube_size_m = cube_size;
    std::optional<SimModel> model;
    try {
      model = compile(robot, place(robot, popt), sim_opt);
    } catch (const std::invalid_argument&) {
      // A hinge ODE could not simulate (e.g. a stop outside (-180, 180)): no model to count.
    }
    const CheckResult c{name, script, robot, geo, swept, model};
    if (json) {
      print_check_json(c);
      return rc;
    }
    print_check_text(c, list);
    if (!geo.validation.valid) throw_if_invalid(robot, geo.validation);
    return rc;
  }, json);
}

}  // namespace adam::cli
