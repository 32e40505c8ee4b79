// adam view FILE [--out page.html] [--time T] [--force]: simulate a robot and write its 3-D replay
// page (docs/viewer.md), one self-contained HTML file; prints the page's path.
// adam view RUN_DIR: (re)writes the evolution report RUN_DIR/report.html of an `adam evolve`
// output folder.
#include <filesystem>
#include <iostream>

#include "adam/evolution_run.hpp"
#include "adam/viewer.hpp"
#include "cli/commands.hpp"
#include "cli/common.hpp"
#include "cli/sim_options.hpp"

namespace adam::cli {

int run_view(int argc, char** argv) {
  CLI::App app{"Simulate an Adam robot and write its 3-D replay as one self-contained HTML page.", "adam view"};
  SimulationOptions opt = default_simulation_options();
  std::string file, out, camera = "follow";
  double rate = 30, start = 0;
  bool debug = false, force = false;
  app.add_option("FILE", file,
                 "Adam script (- reads standard input), or the output folder of adam evolve (writes its report.html)")
      ->required();
  app.add_option("--out,-o", out,
                 "page to write (default: FILE's name with .html, in the current folder; for a run folder, its "
                 "report.html)");
  // The shared simulation options: the page replays the protocol's trial 0, as simulate
  // --record does (--seed is an alias of --trial-seed).
  SimulationFlags flags;
  add_simulation_options(app, opt, flags, /*seed_alias=*/true);
  app.add_option("--rate", rate, "recorded frames per simulated second")->check(CLI::Range(1.0, 1000.0))->capture_default_str();
  app.add_option("--cube-size", opt.cube_size_m, "edge of a cube in metres")->check(CLI::PositiveNumber);
  app.add_option("--camera", camera, "camera at the start: follow or orbit")->check(CLI::IsMember({"follow", "orbit"}))->capture_default_str();
  app.add_option("--at", start, "time shown when the page opens, in seconds, at most --time")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_flag("--force", force, "overwrite the page when it exists");
  app.add_flag("--debug", debug, "print the parser's progress (the seed's -debug)");
  if (int rc = parse_simulation_args("view", app, argc, argv, opt, flags, option_message); rc >= 0) return rc;
  opt.record_rate_hz = rate;
  const bool run_dir = file != "-" && std::filesystem::is_directory(file);
  if (run_dir && !std::filesystem::exists(std::filesystem::path(file) / "log.csv")) {
    if (std::filesystem::exists(std::filesystem::path(file) / "settings.json"))
      std::cerr << "adam view: " << file << " has no log.csv yet: its run has not finished the initial population "
                << "(continue it with adam evolve --resume " << file << ")\n";
    else
      std::cerr << "adam view: " << file << " is not an evolve run folder (no settings.json, no log.csv); give a "
                << "folder adam evolve wrote (runs/evolve-DATE-TIME) or an Adam script\n";
    return kExitUsage;
  }
  if (!run_dir && start > opt.time_s) {
    std::cerr << "adam view: --at " << start << " is after the end of the run (--time " << opt.time_s
              << " s); give a larger --time or an earlier --at\n";
    return kExitUsage;
  }
  if (!run_dir && out.empty())
    out = (file == "-" ? std::string("stdin") : std::filesystem::path(file).stem().string()) + ".html";
  // RUN_DIR/report.html belongs to the run and is rewritten; any other page needs --force.
  if (!out.empty() && !force && std::filesystem::exists(out)) {
    std::cerr << "adam view: " << out << " exists; give --force to overwrite it, or another --out\n";
    return kExitUsage;
  }
  return guarded("view", [&] {
    if (!out.empty()) check_output_file("-o", out);  // before the simulation
    if (run_dir) {
      EvolutionReportOptions ro;
      ro.running = false;
      ro.simulation = opt;
      ro.path = out;  // empty: RUN_DIR/report.html; otherwise only the page asked for
      ro.fitness_unit = recorded_fitness_unit(file);
      const std::string page = write_evolution_report(file, ro);
      std::cout << std::filesystem::absolute(page).lexically_normal().string() << "\n";
      return kExitOk;
    }
    const RobotSpec robot = expand(load_script(file, debug));
    print_warnings(robot, std::cerr);
    // An invalid robot's page shows it standing still; the message is check's (file:line:column).
    const std::string invalid = invalid_robot_message(robot, opt.cube_size_m);
    const Replay r = simulate_replay(robot, opt, {std::filesystem::path(input_name(file)).filename().string(), start, camera});
    write_replay_html(out, r.robot, r.trajectory, r.result, r.options);
    if (!invalid.empty()) std::cerr << invalid << "\n";
    else if (!r.result.valid) std::cerr << "adam view: " << input_name(file) << ": INVALID: " << r.result.reason << "\n";
    std::cout << std::filesystem::absolute(out).lexically_normal().string() << "\n";
    return r.result.valid ? kExitOk : kExitFailure;
  });
}

}  // namespace adam::cli
