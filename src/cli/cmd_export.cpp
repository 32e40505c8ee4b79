// adam export FILE --format mjcf|urdf [-o OUT] [--force]: the robot, placed at its initial
// angles on the ground and compiled as the engines compile it, written as MJCF (MuJoCo) or
// URDF (ROS, Gazebo, Isaac) on standard output or to OUT (docs/export.md).
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <string>

#include "adam/evolution_run.hpp"
#include "adam/export.hpp"
#include "adam/placement.hpp"
#include "adam/sim_model.hpp"
#include "adam/validation.hpp"
#include "cli/commands.hpp"
#include "cli/common.hpp"
#include "cli/sim_options.hpp"

namespace adam::cli {
namespace {

/// option_message() with the options only this command has.
std::string export_option_message(const std::string& e) {
  std::string m = option_message(e);
  static const std::pair<const char*, const char*> kNames[] = {
      {"cube_mass_kg", "--cube-mass"}, {"motor_gain_per_s", "--motor-gain"}, {"friction", "--friction"}};
  for (const auto& [field, option] : kNames)
    if (m.rfind(field, 0) == 0 && m.size() > std::string(field).size() && m[std::string(field).size()] == ':')
      return option + m.substr(std::string(field).size());
  return m;
}

/// A friction coefficient: a number >= 0, or `inf` (does not slip; MuJoCo gets 1e3).
CLI::Validator friction_coefficient() {
  return CLI::Validator(
      [](std::string& v) -> std::string {
        char* end = nullptr;
        const double x = std::strtod(v.c_str(), &end);
        if (v.empty() || end != v.c_str() + v.size() || std::isnan(x)) return "'" + v + "' is not a number";
        if (!(x >= 0)) return v + " is out of range: expected a number >= 0 (inf: does not slip)";
        return std::string();
      },
      "NONNEGATIVE");
}

}  // namespace

int run_export(int argc, char** argv) {
  CLI::App app{"Write an Adam robot for other simulators: MJCF (MuJoCo 2.2) or URDF (ROS, Gazebo, Isaac).",
               "adam export"};
  SimulationOptions opt = default_simulation_options();
  SimulationFlags flags;
  std::string file, format, out;
  bool debug = false, force = false;
  app.add_option("FILE", file, "Adam script (- reads standard input)")->required();
  app.add_option("--format", format,
                 "mjcf: the whole model MuJoCo runs (floor, contacts, solver, servos); urdf: links, joints, "
                 "inertias and boxes (no floor, springs or controller)")
      ->required()
      ->transform(CLI::IsMember({"mjcf", "urdf"}, CLI::ignore_case));  // MJCF, URDF: as the formats are written
  app.add_option("-o,--out", out, "file to write (default: standard output)");
  app.add_flag("--force", force, "overwrite the --out file when it exists");
  // The shared simulation options: the servo limits, the step and MuJoCo's integrator go
  // into the model (the protocol's trials do not).
  add_simulation_options(app, opt, flags);
  // The model's own quantities (the shared options do not have them).
  auto add = [&](const std::string& name, double& value, const std::string& help, const CLI::Validator& check) {
    app.add_option(name, value, help)->check(check)->capture_default_str();
  };
  add("--cube-size", opt.cube_size_m, "edge of a cube (m)", CLI::PositiveNumber);
  add("--cube-mass", opt.cube_mass_kg, "mass of a cube (kg)", CLI::PositiveNumber);
  add("--motor-gain", opt.motor_gain_per_s,
      "the controller's gain (1/s): commanded speed = gain * (target - angle); MJCF only", CLI::NonNegativeNumber);
  add("--friction", opt.friction, "Coulomb friction coefficient of every contact (inf: does not slip); MJCF only",
      friction_coefficient());
  app.add_flag("--debug", debug, "print the parser's progress (the seed's -debug)");
  if (int rc = parse_simulation_args("export", app, argc, argv, opt, flags, export_option_message); rc >= 0) return rc;
  if (!out.empty() && !force && std::filesystem::exists(out)) {
    std::cerr << "adam export: " << out << " exists; give --force to overwrite it, or another --out\n";
    return kExitUsage;
  }
  return guarded("export", [&] {
    if (!out.empty()) check_output_file("-o", out);
    const RobotSpec robot = expand(load_script(file, debug));
    print_warnings(robot, std::cerr);
    PlacementOptions po;
    po.cube_size_m = opt.cube_size_m;
    const Placement placement = place(robot, po);
    // An intersecting robot is no robot: refused as `adam check` refuses it (exit 1).
    throw_if_invalid(robot, validate(placement));
    const SimModel model = compile(robot, placement, opt);
    const std::string name = file == "-" ? std::string("stdin") : std::filesystem::path(file).stem().string();
    const std::string text = format == "mjcf" ? mjcf(model, opt, name, nullptr, &robot) : urdf(model, name);
    // A closed-loop controller is not what either format runs: say what is lost, and write
    // its genes where they can go (MJCF's custom fields, a sidecar JSON beside -o).
    const std::string controller = controller_json(robot, opt);
    std::string sidecar;
    if (!controller.empty()) {
      const std::string kind = robot.controller() == ControllerKind::Cpg ? "cpg" : "neural";
      if (!out.empty()) sidecar = std::filesystem::path(out).replace_extension(".controller.json").string();
      std::string where;
      if (format == "mjcf")
        where = std::string("in the MJCF's custom fields adam.controller and adam.") + (kind == "cpg" ? "cpg" : "neuron") + ".<joint>";
      if (!sidecar.empty()) where += (where.empty() ? "in " : " and in ") + sidecar;
      if (sidecar.empty()) where += std::string(where.empty() ? "nowhere" : "") + " (-o FILE also writes them as JSON in FILE's .controller.json)";
      std::cerr << "adam export: warning: " << input_name(file) << " has CONTROLLER(" << kind << "), which "
                << (format == "mjcf" ? "MJCF" : "URDF") << " cannot run: its motors describe only each hinge's "
                << "open-loop sine, so a program that loads it gets that gait, not Adam's. Lost: the "
                << (kind == "cpg" ? "CPG's couplings, phase biases and touch feedback"
                                  : "neurons' time constants, biases and sensor weights")
                << ", and the sensing every " << sig(1 / opt.control_hz, 3) << " s. The genes are written " << where
                << " (docs/export.md)\n";
      if (!sidecar.empty() && !force && std::filesystem::exists(sidecar))
        throw std::invalid_argument(sidecar + " exists; give --force to overwrite it, or another --out");
    }
    if (out.empty()) {
      std::cout << text << std::flush;
      if (!std::cout) throw std::runtime_error("cannot write standard output");
    } else {
      write_file_atomically(out, text);
      if (!sidecar.empty()) write_file_atomically(sidecar, controller);
    }
    return kExitOk;
  });
}

}  // namespace adam::cli
