// adam simulate FILE [--time T] [--dt DT] [--json] [--record traj.json]: simulate a robot
// and report its fitness (seed chapter 6), head positions, motor energy and validity.
#include <chrono>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "adam/placement.hpp"
#include "adam/simulation.hpp"
#include "adam/validation.hpp"
#include "adam/viewer.hpp"
#include "cli/commands.hpp"
#include "cli/common.hpp"

namespace adam::cli {

int run_simulate(int argc, char** argv) {
  CLI::App app{"Simulate an Adam robot in ODE and report its fitness.", "adam simulate"};
  SimulationOptions opt = default_simulation_options();
  std::string file, record;
  bool json = false, debug = false, exact = false;
  double rate = 30;
  app.add_option("FILE", file, "Adam script")->required();
  app.add_option("--time", opt.time_s, "simulated time in seconds")->check(CLI::NonNegativeNumber)->capture_default_str();
  app.add_option("--dt", opt.dt_s, "step size in seconds")->check(CLI::Range(1e-6, 1.0))->capture_default_str();
  app.add_option("--seed", opt.rng_seed, "seed of QuickStep's constraint reordering")->capture_default_str();
  app.add_flag("--exact", exact, "use ODE's dWorldStep (Dantzig LCP) instead of QuickStep");
  auto* record_opt = app.add_option("--record", record, "write body poses to this file: .json (raw trajectory) or .html "
                                    "(3-D replay page); no name: FILE's name with .html")->expected(0, 1);
  app.add_option("--rate", rate, "recording rate in frames per simulated second")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--cube-size", opt.cube_size_m, "edge of a cube in metres")->check(CLI::PositiveNumber);
  app.add_flag("--json", json, "print one JSON object");
  app.add_flag("--debug", debug, "print the parser's progress (the seed's -debug)");
  if (int rc = parse_args(app, argc, argv); rc >= 0) return rc;
  if (exact) opt.stepper = Stepper::Exact;
  if (record_opt->count() > 0 && record.empty()) record = std::filesystem::path(file).stem().string() + ".html";
  if (!record.empty()) opt.record_rate_hz = rate;
  return guarded("simulate", [&] {
    const RobotSpec robot = expand(load_script(file, debug));
    PlacementOptions po;
    po.cube_size_m = opt.cube_size_m;
    const Placement placement = place(robot, po);
    const ValidationReport check = validate(placement);
    SimResult r;
    if (!check.valid) {
      r.reason = "self-intersecting robot: " + robot[check.intersections[0].first].name + " and " +
                 robot[check.intersections[0].second].name + " overlap";
    } else {
      Simulation sim(robot, placement, opt);
      r = sim.run();
      if (record.ends_with(".html"))  // the replay page (adam_viewer, docs/viewer.md)
        write_replay_html(record, robot, sim.trajectory(), r, {std::filesystem::path(file).filename().string()});
      else if (!record.empty())
        write_trajectory_json(sim.trajectory(), record);
    }
    if (json) {
      nlohmann::json out = {{"file", file},
                            {"valid", r.valid},
                            {"reason", r.reason},
                            {"fitness", r.fitness},
                            {"head_start", r.head_start},
                            {"head_end", r.head_end},
                            {"time", r.time_s},
                            {"dt", opt.dt_s},
                            {"steps", r.steps},
                            {"wall_time", r.wall_time_s},
                            {"energy", r.energy_j},
                            {"modules", robot.size()},
                            {"bodies", r.bodies},
                            {"joints", r.joints},
                            {"ode_messages", r.ode_messages},
                            {"state_hash", r.state_hash}};
      if (!record.empty()) out["record"] = record;
      std::cout << out.dump(2) << "\n";
    } else {
      auto v = [](const std::array<double, 3>& p) {
        return "(" + std::to_string(p[0]) + ", " + std::to_string(p[1]) + ", " + std::to_string(p[2]) + ")";
      };
      std::cout << file << ": " << (r.valid ? "valid" : "INVALID: " + r.reason) << "\n"
                << "  fitness     " << r.fitness << " m\n"
                << "  head start  " << v(r.head_start) << " m\n"
                << "  head end    " << v(r.head_end) << " m\n"
                << "  time        " << r.time_s << " s in " << r.steps << " steps of " << opt.dt_s << " s\n"
                << "  wall time   " << r.wall_time_s << " s\n"
                << "  energy      " << r.energy_j << " J (motors)\n"
                << "  bodies      " << r.bodies << ", hinge joints " << r.joints << "\n";
      if (r.ode_messages > 0) std::cout << "  ODE warnings " << r.ode_messages << "\n";
      if (!record.empty()) std::cout << "  recorded    " << record << "\n";
    }
    return r.valid ? kExitOk : kExitFailure;
  });
}

}  // namespace adam::cli
