// The options every command that simulates shares: step and solver, the actuator, and the
// evaluation protocol (settling, trials, their seed and statistic). One definition, so that
// `simulate`, `fidelity`, `evolve`, `optimize` and `bench suite` spell and check them alike
// (docs/cli.md).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "adam/simulation.hpp"

namespace adam::cli {

/// What add_simulation_options() adds to a command beside the fields it sets directly.
struct SimulationFlags {
  bool exact = false;           ///< --exact
  bool quick = false;           ///< --quick
  bool legacy = false;          ///< --legacy-physics
  std::map<std::string, std::string> choices;  ///< a Choice field's key -> the value given (empty: keep)
  CLI::Option* time = nullptr;  ///< --time, for commands that need to know whether it was given
};

/// Adds the option table's shared flags (adam/option_table.hpp: --time, --dt, --trials,
/// --trial-seed with a --seed alias where `seed_alias`, --engine, --terrain, ...), --exact,
/// --quick and --legacy-physics.
SimulationFlags& add_simulation_options(CLI::App& app, SimulationOptions& options, SimulationFlags& flags,
                                        bool seed_alias = false);

/// Applies the flags after parsing (legacy physics first, so that explicit options given with
/// it still win) and checks the result; throws std::invalid_argument with the option's name.
void finish_simulation_options(SimulationOptions& options, const SimulationFlags& flags, const CLI::App& app);

/// parse_args, then finish_simulation_options, for the commands that print their own refusals
/// (export, render, view): an option finish_simulation_options refuses is printed on stderr as
/// "adam COMMAND: " + message(what) and gives kExitUsage. Otherwise parse_args' code: 0 after
/// --help, kExitUsage after a usage error, -1 to go on.
int parse_simulation_args(const std::string& command, CLI::App& app, int argc, char** argv, SimulationOptions& options,
                          const SimulationFlags& flags, const std::function<std::string(const std::string&)>& message);

/// What a command did with the protocol a robot file records (adam/protocol.hpp).
struct ProtocolUse {
  bool recorded = false;   ///< the file records a protocol and it was applied
  bool ignored = false;    ///< the file records one, but --ignore-protocol or --legacy-physics set it aside
  int line = 0;            ///< its line in the file
  std::string fitness;     ///< the fitness it records
  std::string options;     ///< the recorded options that differ from the defaults, as flags ("--target 5 ...")
  std::string replaced;    ///< options of the command line that replaced recorded values ("--time, --dt")
};

/// Applies the protocol FILE records (its `// protocol:` comment) to `options` and, when
/// --fitness was not given, to `fitness`: every option not given on the command line takes
/// the recorded value (options given win). `flag_names` renames a key's flag for a command
/// whose option differs (fidelity's protocol trials are --protocol-trials). Without a
/// recorded protocol, or with `ignore`, nothing changes. Call after finish_simulation_options.
/// A protocol comment that cannot be read throws ParseError at its place (exit 2).
ProtocolUse apply_recorded_protocol(const std::string& file, const CLI::App& app, SimulationOptions& options,
                                    std::string& fitness, bool ignore,
                                    const std::vector<std::pair<std::string, std::string>>& flag_names = {});
/// The line a command prints on stderr about the protocol it used: "adam fidelity: scored by
/// the protocol best.adam records (line 5): --fitness efficiency --target 5; given here:
/// --time" (or that the file records none, so the defaults and the command line apply).
std::string protocol_note(const std::string& command, const std::string& file, const ProtocolUse& use);

// apply_legacy_physics(): adam/simulation.hpp.

/// Why `robot` cannot be built, as `adam check` says it (what() of its ValidationError:
/// "x3.adam:1:17: modules 'Hc' and 'Hb' intersect (depth 0.5 m)"); empty when it is valid.
/// Every command that scores a robot validates it first with this.
std::string invalid_robot_message(const RobotSpec& robot, double cube_size_m);
/// Throws check's ValidationError (exit 1 through guarded) when `robot` is invalid.
void require_valid_robot(const RobotSpec& robot, double cube_size_m);

/// `v` rounded to `digits` significant digits, for figures people read (not for files read back).
std::string sig(double v, int digits = 4);


}  // namespace adam::cli
