// adam view FILE [--out page.html] [--time T]: simulate a robot and write its 3-D replay
// page (docs/viewer.md), one self-contained HTML file; prints the page's path.
// adam view RUN_DIR: (re)writes the evolution report RUN_DIR/report.html of an `adam evolve`
// output folder.
#include <filesystem>
#include <iostream>

#include "adam/viewer.hpp"
#include "cli/commands.hpp"
#include "cli/common.hpp"

namespace adam::cli {

int run_view(int argc, char** argv) {
  CLI::App app{"Simulate an Adam robot and write its 3-D replay as one self-contained HTML page.", "adam view"};
  SimulationOptions opt = default_simulation_options();
  std::string file, out, camera = "follow";
  double rate = 30, start = 0;
  bool debug = false;
  app.add_option("FILE", file, "Adam script, or the output folder of adam evolve (writes its report.html)")->required();
  app.add_option("--out,-o", out, "page to write (default: FILE's name with .html, in the current folder)");
  app.add_option("--time", opt.time_s, "simulated time in seconds")->check(CLI::NonNegativeNumber)->capture_default_str();
  app.add_option("--dt", opt.dt_s, "step size in seconds")->check(CLI::Range(1e-6, 1.0))->capture_default_str();
  app.add_option("--seed", opt.rng_seed, "seed of QuickStep's constraint reordering")->capture_default_str();
  app.add_option("--rate", rate, "recorded frames per simulated second")->check(CLI::Range(1.0, 1000.0))->capture_default_str();
  app.add_option("--cube-size", opt.cube_size_m, "edge of a cube in metres")->check(CLI::PositiveNumber);
  app.add_option("--camera", camera, "camera at the start: follow or orbit")->check(CLI::IsMember({"follow", "orbit"}))->capture_default_str();
  app.add_option("--at", start, "time shown when the page opens (s)")->check(CLI::NonNegativeNumber);
  app.add_flag("--debug", debug, "print the parser's progress (the seed's -debug)");
  if (int rc = parse_args(app, argc, argv); rc >= 0) return rc;
  opt.record_rate_hz = rate;
  return guarded("view", [&] {
    if (std::filesystem::is_directory(file)) {
      EvolutionReportOptions ro;
      ro.running = false;
      ro.simulation = opt;
      std::string page = write_evolution_report(file, ro);
      if (!out.empty()) {
        std::filesystem::copy_file(page, out, std::filesystem::copy_options::overwrite_existing);
        page = out;
      }
      std::cout << std::filesystem::absolute(page).lexically_normal().string() << "\n";
      return kExitOk;
    }
    const RobotSpec robot = expand(load_script(file, debug));
    if (out.empty()) out = std::filesystem::path(file).stem().string() + ".html";
    const Replay r = simulate_replay(robot, opt, {std::filesystem::path(file).filename().string(), start, camera});
    write_replay_html(out, r.robot, r.trajectory, r.result, r.options);
    if (!r.result.valid) std::cerr << "adam view: " << file << ": INVALID: " << r.result.reason << "\n";
    std::cout << std::filesystem::absolute(out).lexically_normal().string() << "\n";
    return r.result.valid ? kExitOk : kExitFailure;
  });
}

}  // namespace adam::cli
