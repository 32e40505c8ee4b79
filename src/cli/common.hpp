// Helpers shared by the subcommands: loading scripts with errors mapped to exit codes.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>

#include "adam/script.hpp"

namespace adam::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;  ///< an invalid robot or a failed run
inline constexpr int kExitUsage = 2;    ///< a usage or parse error

/// Parses the command line of a subcommand; on --help prints it and returns 0, on a usage
/// error prints the message and returns 2; otherwise returns -1 (go on).
int parse_args(CLI::App& app, int argc, char** argv);

/// Runs `body`, mapping ParseError and usage errors to 2, ValidationError and other
/// failures to 1, each printed on stderr as "adam <command>: message".
int guarded(const std::string& command, const std::function<int()>& body);

/// Reads and parses a script; `debug` writes the parser's trace to stderr.
ScriptSpec load_script(const std::string& path, bool debug);

}  // namespace adam::cli
