// adam check FILE [--json] [--sweep]: parse, expand, place and validate a robot.
#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <nlohmann/json.hpp>

#include "adam/reports.hpp"
#include "adam/validation.hpp"
#include "cli/commands.hpp"
#include "cli/common.hpp"

namespace adam::cli {
namespace {

std::string human(double v) {
  std::ostringstream o;
  o << std::setprecision(4) << (std::fabs(v) < 1e-12 ? 0.0 : v);
  return o.str();
}

/// What adam check found out about a robot.
void print_module_list(const RobotSpec& robot) {
  for (std::size_t i = 0; i < robot.size(); ++i) {
    const Module& m = robot[i];
    std::cout << "  " << std::string(2 * robot.depth(static_cast<int>(i)), ' ') << m.name << "  "
              << hinge_kind_name(hinge_kind(m.params));
    if (m.parent >= 0)
      std::cout << "  at P" << m.at << " of " << robot[m.parent].name << " with P" << m.with << " "
                << orientation_name(m.orient);
    if (m.params.init_angle_deg != 0) std::cout << "  initAngle " << human(m.params.init_angle_deg);
    std::cout << "\n";
  }
}

void print_check_text(const std::string& name, const ScriptSpec& script, const RobotSpec& robot, const RobotCheck& c,
                      bool list) {
  const GeometryCheck& geo = c.geometry;
  int powered = 0, elastic = 0;
  for (const Module& m : robot.modules()) {
    if (m.params.powered)
      ++powered;
    else if (m.params.soft)
      ++elastic;
  }
  const Descriptors& d = geo.descriptors;
  std::cout << name << ": " << (geo.validation.valid ? "valid" : "INVALID") << ", " << robot.size()
            << " modules (" << powered << " powered, " << elastic << " elastic, "
            << robot.size() - powered - elastic << " rigid), " << script.parts.size() << " body parts";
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
  if (c.sweep) {
    std::cout << "  hinge sweep: " << c.sweep->hinges.size() << " jointed hinges, "
              << (c.sweep->collision_free ? "no motion collides" : "some motions collide") << "\n";
    for (const HingeSweep& h : c.sweep->hinges) {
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
  bool json = false, debug = false, list = false;
  CheckOptions copt;
  app.add_option("FILE", file, "Adam script (- reads standard input)")->required();
  app.add_flag("--json", json, "print one JSON object (valid, modules, cubes, intersections, descriptors)");
  app.add_flag("--debug", debug, "print the parser's progress (the seed's -debug)");
  app.add_flag("--modules", list, "list every module with its attachment and kind");
  app.add_flag("--sweep", copt.sweep, "also sweep every powered or elastic hinge across its stop range");
  app.add_option("--sweep-samples", copt.sweep_samples, "angles tested per hinge by --sweep, evenly spaced over its stop range (2 to 1000)")
      ->check(CLI::Range(2, 1000))
      ->capture_default_str();
  app.add_option("--cube-size", copt.cube_size_m, "edge of a cube, in metres")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--cube-mass", copt.cube_mass_kg, "mass of a cube, in kilograms")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--tolerance", copt.tolerance_rel,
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
    const RobotCheck c = check_robot(robot, copt);
    const int rc = c.geometry.validation.valid ? kExitOk : kExitFailure;
    if (json) {
      print_json(check_json(name, script, robot, c));
      return rc;
    }
    print_check_text(name, script, robot, c, list);
    if (!c.geometry.validation.valid) throw_if_invalid(robot, c.geometry.validation);
    return rc;
  }, json);
}

}  // namespace adam::cli
