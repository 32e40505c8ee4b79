// adam check FILE [--json] [--sweep]: parse, expand, place and validate a robot.
#include <iostream>
#include <nlohmann/json.hpp>

#include "adam/placement.hpp"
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
    j["powered"] = {{"lo_stop_deg", p.lo_stop_deg}, {"hi_stop_deg", p.hi_stop_deg}, {"fmax", p.fmax},
                    {"amplitude_deg", p.amplitude_deg}, {"frequency_hz", p.frequency_hz}, {"phase_deg", p.phase_deg}};
  if (p.soft) j["soft"] = {{"spring", p.spring}, {"damping", p.damping}};
  if (m.loc.known()) j["line"] = m.loc.line, j["column"] = m.loc.column;
  return j;
}

}  // namespace

int run_check(int argc, char** argv) {
  CLI::App app{"Parse, expand, place and validate an Adam robot; report its modules and geometry.", "adam check"};
  std::string file;
  bool json = false, debug = false;
  double cube_size = 1.0;
  app.add_option("FILE", file, "Adam script")->required();
  app.add_flag("--json", json, "print one JSON object");
  app.add_flag("--debug", debug, "print the parser's progress (the seed's -debug)");
  app.add_option("--cube-size", cube_size, "edge of a cube in metres")->check(CLI::PositiveNumber);
  if (int rc = parse_args(app, argc, argv); rc >= 0) return rc;
  return guarded("check", [&] {
    const ScriptSpec script = load_script(file, debug);
    const RobotSpec robot = expand(script);
    PlacementOptions popt;
    popt.cube_size_m = cube_size;
    const Placement placement = place(robot, popt);
    if (json) {
      nlohmann::json out;
      out["file"] = file;
      out["modules"] = robot.size();
      nlohmann::json mods = nlohmann::json::array();
      for (std::size_t i = 0; i < robot.size(); ++i) mods.push_back(module_json(robot, i));
      out["module_list"] = mods;
      nlohmann::json cubes = nlohmann::json::array();
      for (std::size_t i = 0; i < robot.size(); ++i)
        for (int k = 0; k < 2; ++k) {
          const Pose& c = placement.cube(i, k);
          nlohmann::json rot = nlohmann::json::array();
          for (int r = 0; r < 3; ++r) rot.push_back({c.rotation(r, 0), c.rotation(r, 1), c.rotation(r, 2)});
          cubes.push_back({{"module", robot[i].name},
                           {"cube", k},
                           {"center", {c.position.x(), c.position.y(), c.position.z()}},
                           {"rotation", rot}});
        }
      out["cubes"] = cubes;
      std::cout << out.dump(2) << "\n";
      return kExitOk;
    }
    int powered = 0, elastic = 0;
    for (const Module& m : robot.modules()) {
      if (m.params.powered)
        ++powered;
      else if (m.params.soft)
        ++elastic;
    }
    std::cout << file << ": " << robot.size() << " modules (" << powered << " powered, " << elastic
              << " elastic, " << robot.size() - powered - elastic << " rigid), " << script.parts.size()
              << " body parts, tree depth " << robot.tree_depth() << "\n";
    for (std::size_t i = 0; i < robot.size(); ++i) {
      const Module& m = robot[i];
      std::cout << "  " << std::string(2 * robot.depth(static_cast<int>(i)), ' ') << m.name << "  " << kind_of(m.params);
      if (m.parent >= 0)
        std::cout << "  at P" << m.at << " of " << robot[m.parent].name << " with P" << m.with << " "
                  << orientation_name(m.orient);
      if (m.params.init_angle_deg != 0) std::cout << "  initAngle " << format_number(m.params.init_angle_deg);
      std::cout << "\n";
    }
    return kExitOk;
  });
}

}  // namespace adam::cli
