// adam render FILE out.png [--at T] [--size WxH]: a still picture of a robot, made by its
// replay page (docs/viewer.md) in headless Chromium (Debian's chromium, installed by
// scripts/setup_web.sh). The page is written to a temporary folder and opened with
// #still=1&t=T, which hides the controls and draws the robot at time T.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "adam/viewer.hpp"
#include "cli/commands.hpp"
#include "cli/common.hpp"

extern char** environ;

namespace adam::cli {
namespace {

namespace fs = std::filesystem;

/// The Chromium to run: --chromium, else $ADAM_CHROMIUM, else the first of the usual names on PATH.
std::string find_chromium(const std::string& given) {
  if (!given.empty()) return given;
  if (const char* env = std::getenv("ADAM_CHROMIUM"); env && *env) return env;
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path ? path : "/usr/bin");
  std::string dir;
  while (std::getline(dirs, dir, ':'))
    for (const char* name : {"chromium", "chromium-browser", "google-chrome"})
      if (::access((fs::path(dir) / name).c_str(), X_OK) == 0) return (fs::path(dir) / name).string();
  throw std::runtime_error("no Chromium found: install it with scripts/setup_web.sh, or give --chromium PATH");
}

/// Runs `args` with stdout and stderr sent to `log`; returns the exit status (-1: not started).
int run_process(const std::vector<std::string>& args, const fs::path& log) {
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) return -1;
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

}  // namespace

int run_render(int argc, char** argv) {
  CLI::App app{"Simulate an Adam robot and save a still picture of it (PNG) made by its replay page in headless Chromium.",
               "adam render"};
  SimulationOptions opt = default_simulation_options();
  std::string file, png, chromium, camera = "follow", size = "1280x720";
  double at = -1;
  bool keep = false;
  app.add_option("FILE", file, "Adam script")->required();
  app.add_option("OUT", png, "PNG to write")->required();
  app.add_option("--time", opt.time_s, "simulated time in seconds")->check(CLI::NonNegativeNumber)->capture_default_str();
  app.add_option("--at", at, "time of the picture (s); default: the end of the run")->check(CLI::NonNegativeNumber);
  app.add_option("--size", size, "picture size WIDTHxHEIGHT in pixels")->capture_default_str();
  app.add_option("--cube-size", opt.cube_size_m, "edge of a cube in metres")->check(CLI::PositiveNumber);
  app.add_option("--camera", camera, "camera: follow or orbit")->check(CLI::IsMember({"follow", "orbit"}))->capture_default_str();
  app.add_option("--chromium", chromium, "Chromium executable (default: $ADAM_CHROMIUM, else chromium on PATH)");
  app.add_flag("--keep", keep, "keep the temporary page and Chromium's log (their folder is printed)");
  if (int rc = parse_args(app, argc, argv); rc >= 0) return rc;
  int width = 0, height = 0;
  if (char x = 0; !(std::istringstream(size) >> width >> x >> height) || x != 'x' || width < 16 || height < 16 ||
                  width > 8192 || height > 8192) {
    std::cerr << "adam render: --size: expected WIDTHxHEIGHT between 16 and 8192, got " << size << "\n";
    return kExitUsage;
  }
  opt.record_rate_hz = 30;
  return guarded("render", [&] {
    const RobotSpec robot = expand(load_script(file, false));
    const std::string browser = find_chromium(chromium);
    const Replay r = simulate_replay(robot, opt, {fs::path(file).filename().string(), 0.0, camera});
    const double t = at >= 0 ? at : r.result.time_s;

    char tmpl[] = "/tmp/adam-render-XXXXXX";
    if (!::mkdtemp(tmpl)) throw std::runtime_error("cannot make a temporary folder");
    const fs::path dir(tmpl);
    const fs::path page = dir / "page.html";
    write_replay_html(page.string(), r.robot, r.trajectory, r.result, r.options);
    const fs::path out = fs::absolute(png);
    fs::remove(out);
    std::ostringstream url;
    url << "file://" << page.string() << "#still=1&t=" << t;
    const std::vector<std::string> args = {
        browser, "--headless", "--no-sandbox", "--disable-gpu", "--enable-unsafe-swiftshader",
        "--use-angle=swiftshader", "--disable-quic", "--no-first-run", "--disable-background-networking",
        "--disable-component-update", "--disable-sync", "--hide-scrollbars", "--run-all-compositor-stages-before-draw", "--user-data-dir=" + (dir / "profile").string(),
        "--window-size=" + std::to_string(width) + "," + std::to_string(height), "--virtual-time-budget=5000",
        "--screenshot=" + out.string(), url.str()};
    const int status = run_process(args, dir / "chromium.log");
    const bool ok = status == 0 && fs::exists(out) && fs::file_size(out) > 0;
    if (!ok) {
      std::ifstream log(dir / "chromium.log");
      std::cerr << "adam render: " << browser << " failed (status " << status << "); its output:\n" << log.rdbuf() << "\n";
    }
    if (keep) std::cerr << "adam render: page and log kept in " << dir.string() << "\n";
    else fs::remove_all(dir);
    if (!ok) return kExitFailure;
    if (!r.result.valid) std::cerr << "adam render: " << file << ": INVALID: " << r.result.reason << "\n";
    std::cout << out.string() << "\n";
    return kExitOk;
  });
}

}  // namespace adam::cli
