// adam render FILE out.png|-o out.png [--at T] [--size WxH] [--force]: a still picture of a robot, made by its
// replay page (docs/viewer.md) in headless Chromium (Debian's chromium, installed by
// scripts/setup_web.sh). The page is written to a temporary folder and opened with
// #still=1&t=T, which hides the controls and draws the robot at time T.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "adam/viewer.hpp"
#include "cli/commands.hpp"
#include "cli/common.hpp"
#include "cli/sim_options.hpp"

extern char** environ;

namespace adam::cli {
namespace {

namespace fs = std::filesystem;

/// `name` as an executable: itself when it holds a '/', else the first match on PATH; empty
/// when there is none.
std::string executable(const std::string& name) {
  if (name.find('/') != std::string::npos)
    return ::access(name.c_str(), X_OK) == 0 && !fs::is_directory(name) ? name : std::string();
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path ? path : "/usr/bin");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    const fs::path p = fs::path(dir.empty() ? "." : dir) / name;
    if (::access(p.c_str(), X_OK) == 0 && !fs::is_directory(p)) return p.string();
  }
  return {};
}

/// The Chromium to run: --chromium, else $ADAM_CHROMIUM, else the first of the usual names
/// on PATH. Throws std::invalid_argument for a given program that is not there (a usage
/// error), std::runtime_error when none is installed.
std::string find_chromium(const std::string& given) {
  std::string wanted = given, from = "--chromium";
  if (wanted.empty())
    if (const char* env = std::getenv("ADAM_CHROMIUM"); env && *env) wanted = env, from = "$ADAM_CHROMIUM";
  if (!wanted.empty()) {
    const std::string found = executable(wanted);
    if (found.empty()) {
      std::error_code ec;
      const bool there = wanted.find('/') != std::string::npos && fs::exists(wanted, ec);
      throw std::invalid_argument(from + " " + wanted + ": program not found" +
                                  (there ? " (the file exists but is not an executable program)"
                                         : wanted.find('/') != std::string::npos ? " (no such file)" : " on PATH"));
    }
    return found;
  }
  for (const char* name : {"chromium", "chromium-browser", "google-chrome"})
    if (std::string found = executable(name); !found.empty()) return found;
  throw std::runtime_error("no Chromium found: install it with scripts/setup_web.sh, or give --chromium PATH");
}

/// What Chromium wrote, without the D-Bus and GPU chatter it prints on every headless run
/// (no session bus in a container, ReadPixels stalls):
/// the last `max_lines` lines that remain.
std::string useful_log(const fs::path& log, std::size_t max_lines = 20) {
  std::ifstream in(log);
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line)) {
    bool noise = line.empty();
    for (const char* n : {"dbus", "DBus", "D-Bus", "bus.cc", "Failed to connect to the bus", "GL Driver Message",
                          "Fontconfig"})
      noise = noise || line.find(n) != std::string::npos;
    if (noise) continue;
    lines.push_back(line);
  }
  std::string out;
  for (std::size_t i = lines.size() > max_lines ? lines.size() - max_lines : 0; i < lines.size(); ++i)
    out += "  | " + lines[i] + "\n";
  return out;
}

/// How a run of Chromium ended, in words.
std::string status_text(int status, int spawn_errno) {
  if (status == -1) return std::string("could not be started: ") + std::strerror(spawn_errno);
  if (status == 0) return "exited normally but wrote no picture";
  if (status > 128) return "was killed by signal " + std::to_string(status - 128);
  return "exited with status " + std::to_string(status);
}

bool ends_with_png(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".png";
}

/// Runs `args` with stdout and stderr sent to `log`; returns the exit status, 128 + the
/// signal that killed it, or -1 when it could not be started (`spawn_errno` then says why).
int run_process(const std::vector<std::string>& args, const fs::path& log, int& spawn_errno) {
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
  spawn_errno = rc;
  if (rc != 0) return -1;
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) {
    spawn_errno = errno;
    return -1;
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

}  // namespace

int run_render(int argc, char** argv) {
  CLI::App app{"Simulate an Adam robot and save a still picture of it (PNG) made by its replay page in headless Chromium.",
               "adam render"};
  SimulationOptions opt = default_simulation_options();
  std::string file, png, chromium, camera = "follow", size = "1280x720";
  double at = -1;
  bool keep = false, force = false;
  app.add_option("FILE", file, "Adam script (- reads standard input)")->required();
  auto* out_pos = app.add_option("OUT", png, "picture to write, a .png file (or give it with -o/--out)");
  app.add_option("-o,--out", png, "picture to write, a .png file (the convention of every command, docs/cli.md)")
      ->excludes(out_pos);
  SimulationFlags flags;  // the shared simulation options: the picture is of the protocol's trial 0
  add_simulation_options(app, opt, flags, /*seed_alias=*/true);
  app.add_option("--at", at, "time of the picture, in seconds, at most --time (default: the end of the run)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--size", size, "picture size WIDTHxHEIGHT in pixels")->capture_default_str();
  app.add_option("--cube-size", opt.cube_size_m, "edge of a cube in metres")->check(CLI::PositiveNumber);
  app.add_option("--camera", camera, "camera: follow or orbit")->check(CLI::IsMember({"follow", "orbit"}))->capture_default_str();
  app.add_option("--chromium", chromium, "Chromium executable (default: $ADAM_CHROMIUM, else chromium on PATH)");
  app.add_flag("--keep", keep, "keep the temporary page and Chromium's log (their folder is printed)");
  app.add_flag("--force", force, "overwrite OUT when it exists");
  if (int rc = parse_simulation_args("render", app, argc, argv, opt, flags, option_message); rc >= 0) return rc;
  if (png.empty()) {
    std::cerr << "adam render: give the picture to write: adam render FILE OUT.png (or -o OUT.png)\n";
    return kExitUsage;
  }
  if (!ends_with_png(png)) {
    std::cerr << "adam render: " << png << ": the picture is written as PNG; give a file name ending in .png\n";
    return kExitUsage;
  }
  if (at > opt.time_s) {
    std::cerr << "adam render: --at " << at << " is after the end of the run (--time " << opt.time_s
              << " s); give a larger --time or an earlier --at\n";
    return kExitUsage;
  }
  if (!force && fs::exists(png)) {
    std::cerr << "adam render: " << png << " exists; give --force to overwrite it\n";
    return kExitUsage;
  }
  int width = 0, height = 0;
  if (char x = 0; !(std::istringstream(size) >> width >> x >> height) || x != 'x' || width < 16 || height < 16 ||
                  width > 8192 || height > 8192) {
    std::cerr << "adam render: --size: expected WIDTHxHEIGHT between 16 and 8192, got " << size << "\n";
    return kExitUsage;
  }
  opt.record_rate_hz = 30;
  return guarded("render", [&] {
    check_output_file("-o", png);  // before the simulation, and in words rather than Chromium's
    const RobotSpec robot = expand(load_script(file, false));
    print_warnings(robot, std::cerr);
    const std::string browser = find_chromium(chromium);
    const std::string invalid = invalid_robot_message(robot, opt.cube_size_m);
    const Replay r = simulate_replay(robot, opt, {fs::path(input_name(file)).filename().string(), 0.0, camera});
    const double t = at >= 0 ? at : r.result.time_s;

    char tmpl[] = "/tmp/adam-render-XXXXXX";
    if (!::mkdtemp(tmpl)) throw std::runtime_error("cannot make a temporary folder");
    const fs::path dir(tmpl);
    const fs::path page = dir / "page.html";
    write_replay_html(page.string(), r.robot, r.trajectory, r.result, r.options);
    const fs::path out = fs::absolute(png);
    // Chromium writes the picture itself; a stale one must not pass for a new one.
    fs::remove(out);
    std::ostringstream url;
    url << "file://" << page.string() << "#still=1&t=" << t;
    const std::vector<std::string> args = {
        browser, "--headless", "--no-sandbox", "--disable-gpu", "--enable-unsafe-swiftshader",
        "--use-angle=swiftshader", "--disable-quic", "--no-first-run", "--disable-background-networking",
        "--disable-component-update", "--disable-sync", "--hide-scrollbars", "--run-all-compositor-stages-before-draw", "--user-data-dir=" + (dir / "profile").string(),
        "--window-size=" + std::to_string(width) + "," + std::to_string(height), "--virtual-time-budget=5000",
        "--screenshot=" + out.string(), url.str()};
    int spawn_errno = 0;
    const int status = run_process(args, dir / "chromium.log", spawn_errno);
    std::error_code ec;
    const bool ok = status == 0 && fs::exists(out, ec) && fs::file_size(out, ec) > 0;
    if (!ok) {
      // Only now is Chromium's output worth reading; its D-Bus noise is left out.
      const std::string log = useful_log(dir / "chromium.log");
      std::cerr << "adam render: " << browser << " " << status_text(status, spawn_errno) << " (making " << out.string() << ")"
                << (log.empty() ? std::string(" (it printed nothing else; --keep keeps its log)\n")
                                : std::string("; its output:\n") + log);
    }
    if (keep) std::cerr << "adam render: page and log kept in " << dir.string() << "\n";
    else fs::remove_all(dir);
    if (!ok) return kExitFailure;
    std::cout << out.string() << "\n";
    // Like adam view: the picture of a robot that cannot be simulated is written, and the
    // command fails.
    if (!invalid.empty()) {
      std::cerr << invalid << "\n";  // check's message (file:line:column)
      return kExitFailure;
    }
    if (!r.result.valid) {
      std::cerr << "adam render: " << input_name(file) << ": INVALID: " << r.result.reason << "\n";
      return kExitFailure;
    }
    return kExitOk;
  });
}

}  // namespace adam::cli
