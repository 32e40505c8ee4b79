// adam fmt FILE [-i] [--check] [--expand]: the canonical form of a script.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <system_error>

#include "cli/commands.hpp"
#include "cli/common.hpp"

namespace adam::cli {
namespace {

/// Replaces `path` by `text` atomically (temporary file in the same folder + rename),
/// keeping the file's permissions; the original is untouched on any failure.
void write_atomically(const std::string& path, const std::string& text) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  const fs::path tmp = target.parent_path() / (".#" + target.filename().string() + ".adam-fmt.tmp");
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
    out << text;
    out.flush();
    if (!out) {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw std::runtime_error("cannot write " + tmp.string());
    }
  }
  std::error_code ec;
  fs::permissions(tmp, fs::status(target).permissions(), ec);
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw std::runtime_error("cannot replace " + path + ": " + ec.message());
  }
}

}  // namespace

int run_fmt(int argc, char** argv) {
  CLI::App app{"Print the canonical form of an Adam script (the seed's formatting rules, chapter 3.6).", "adam fmt"};
  std::string file;
  bool in_place = false, check = false, expand_parts = false, debug = false;
  app.add_option("FILE", file, "Adam script (- reads standard input)")->required();
  app.add_flag("-i,--in-place", in_place, "rewrite FILE in place (atomically) instead of printing");
  app.add_flag("--check", check, "print nothing; exit 1 when FILE is not in canonical form");
  app.add_flag("--expand", expand_parts, "print the expanded robot: body parts copied, defaults folded in");
  app.add_flag("--debug", debug, "print the parser's progress (the seed's -debug)");
  if (int rc = parse_args(app, argc, argv); rc >= 0) return rc;
  if (in_place && file == "-") {
    std::cerr << "adam fmt: -i rewrites a file; standard input cannot be rewritten (drop -i to print)\n";
    return kExitUsage;
  }
  return guarded("fmt", [&] {
    const std::string original = read_input(file);
    ScriptSpec script = load_script(file, debug);  // the same text (standard input is read once)
    RobotSpec robot = expand(script);  // semantic errors are reported by fmt too
    print_warnings(robot, std::cerr);
    const std::string text = expand_parts ? write_robot(robot) : write_script(script);
    if (check) {
      if (text == original) return kExitOk;
      if (file == "-")
        std::cerr << input_name(file) << ": not in canonical form (adam fmt - prints it)\n";
      else
        std::cerr << file << ": not in canonical form (run adam fmt -i " << file << ")\n";
      return kExitFailure;
    }
    if (in_place) {
      if (text != original) write_atomically(file, text);
      return kExitOk;
    }
    std::cout << text;
    return kExitOk;
  });
}

}  // namespace adam::cli
