// The `adam` executable: dispatches to the subcommands, and accepts the seed's own
// single-dash options (`-open FILE`, `-pop N`, `-mut R`, `-debug`) as aliases.
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "cli/common.hpp"

namespace {

struct Command {
  const char* name;
  int (*run)(int, char**);
  const char* summary;
};

const Command kCommands[] = {
    {"check", adam::cli::run_check, "parse, expand, place and validate a robot; report modules and geometry"},
    {"fmt", adam::cli::run_fmt, "print (or rewrite with -i) the canonical form of a script"},
    {"simulate", adam::cli::run_simulate, "simulate a robot in ODE; report fitness, energy, validity"},
    {"fidelity", adam::cli::run_fidelity, "is a robot's fitness physics? held-out trials, finer steps, energy audit"},
    {"evolve", adam::cli::run_evolve, "co-evolve bodies and controllers with the tree GA"},
    {"view", adam::cli::run_view, "simulate a robot and write its 3-D replay page (HTML)"},
    {"render", adam::cli::run_render, "simulate a robot and save a picture of it (PNG, headless Chromium)"},
    {"optimize", adam::cli::run_optimize, "refine oscillator parameters of a fixed morphology with NLopt"},
    {"export", adam::cli::run_export, "write a robot for other simulators: MJCF (MuJoCo) or URDF (ROS, Gazebo)"},
    {"bench", adam::cli::run_bench, "benchmarks: adam bench sim (throughput), accuracy (error against cost), suite (refinement), mpi"},
};

void usage(std::ostream& out) {
  out << "adam: evolve and simulate modular robots\n\n"
         "usage: adam <command> [options]   (adam <command> --help for its options)\n\n"
         "commands:\n";
  for (const Command& c : kCommands) out << "  " << c.name << std::string(10 - std::strlen(c.name), ' ') << c.summary << "\n";
  out << "\nThe seed's options are accepted too: adam -open FILE [-debug]\n";
}

/// Rewrites the seed's single-dash spelling into a subcommand line.
std::vector<std::string> translate_seed_options(int argc, char** argv) {
  std::vector<std::string> out;
  std::string file;
  std::vector<std::string> rest;
  bool evolve = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-open" && i + 1 < argc) {
      file = argv[++i];
    } else if (a == "-debug") {
      rest.push_back("--debug");
    } else if ((a == "-pop" || a == "-mut") && i + 1 < argc) {
      evolve = true;
      rest.push_back("-" + a);
      rest.push_back(argv[++i]);
    } else {
      rest.push_back(a);
    }
  }
  if (evolve) {
    // `Adam -pop N -mut R` runs the GA; with -open FILE it starts from that robot.
    out.push_back("evolve");
    if (!file.empty()) {
      out.push_back("--from");
      out.push_back(file);
    }
  } else if (!file.empty()) {
    out.push_back("simulate");  // the seed's `Adam -open file` builds and simulates the robot
    out.push_back(file);
  }
  for (auto& r : rest) out.push_back(r);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    usage(std::cerr);
    return 2;
  }
  const std::string first = argv[1];
  if (first == "--help" || first == "-h" || first == "help") {
    usage(std::cout);
    return 0;
  }
  if (first == "--version") {
    std::cout << "adam 0.1.0\n";
    return 0;
  }
  std::vector<std::string> args;
  if (first.size() > 1 && first[0] == '-' && first[1] != '-') {
    const std::string last = argv[argc - 1];
    if (last == "-open" || last == "-pop" || last == "-mut") {
      std::cerr << "adam: " << last << (last == "-open" ? " needs a FILE" : " needs a value")
                << " (the seed's spelling: adam -open FILE [-debug] [-pop N] [-mut R])\n";
      return 2;
    }
    args = translate_seed_options(argc, argv);
  } else {
    for (int i = 1; i < argc; ++i) args.emplace_back(argv[i]);
  }
  if (args.empty()) {
    usage(std::cerr);
    return 2;
  }
  if (args[0] == "bench" && args.size() > 1 && args[1] == "mpi") {
    args.erase(args.begin());  // argv[0] of the MPI benchmark is "mpi"
    std::vector<char*> cargv;
    for (auto& a : args) cargv.push_back(a.data());
    cargv.push_back(nullptr);
    return adam::cli::run_bench_mpi(static_cast<int>(args.size()), cargv.data());
  }
  if (args[0] == "bench" && args.size() > 1 && args[1] == "suite") {
    args.erase(args.begin());  // argv[0] of the suite is "suite"
    std::vector<char*> cargv;
    for (auto& a : args) cargv.push_back(a.data());
    cargv.push_back(nullptr);
    return adam::cli::run_bench_suite(static_cast<int>(args.size()), cargv.data());
  }
  for (const Command& c : kCommands) {
    if (args[0] != c.name) continue;
    std::vector<char*> cargv;
    for (auto& a : args) cargv.push_back(a.data());
    cargv.push_back(nullptr);
    return c.run(static_cast<int>(args.size()), cargv.data());
  }
  std::vector<std::string> names;
  for (const Command& c : kCommands) names.emplace_back(c.name);
  const std::string hint = adam::cli::nearest_word(args[0], names);
  std::cerr << "adam: unknown command '" << args[0] << "'" << (hint.empty() ? "" : " (did you mean " + hint + "?)")
            << "\n\n";
  usage(std::cerr);
  return 2;
}
