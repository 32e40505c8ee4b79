// Helpers shared by the subcommands: loading scripts with errors mapped to exit codes.
#pragma once

#include <CLI/CLI.hpp>
#include <atomic>
#include <csignal>
#include <cstddef>
#include <functional>
#include <iosfwd>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "adam/reports.hpp"
#include "adam/script.hpp"

namespace adam::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;  ///< an invalid robot or a failed run
inline constexpr int kExitUsage = 2;    ///< a usage or parse error
/// Interrupted by SIGINT/SIGTERM: what is finished is kept and the command says how to
/// continue (128 + SIGINT, what a shell reports for a program stopped by Ctrl-C).
inline constexpr int kExitInterrupted = 130;

/// While alive, SIGINT and SIGTERM set `stop` and print `message` on stderr (the command
/// then finishes what it can keep and exits with kExitInterrupted); a second signal ends the
/// process at once, as the signal does by default. Restores the previous handlers on exit.
class StopOnSignals {
 public:
  StopOnSignals(std::atomic<bool>& stop, const std::string& message);
  ~StopOnSignals();
  StopOnSignals(const StopOnSignals&) = delete;
  StopOnSignals& operator=(const StopOnSignals&) = delete;

 private:
  struct sigaction m_old_int {};
  struct sigaction m_old_term {};
};

/// A message of check_options() with the options' names instead of SimulationOptions'
/// fields ("time_s / dt_s: expected at most 1e+09 steps" becomes "--time / --dt: ...").
std::string option_message(std::string message);

/// The groups of options in every command's --help (besides CLI11's "Options").
inline constexpr const char* kGroupProtocol = "Protocol (how a robot is scored)";
inline constexpr const char* kGroupTask = "Task";
inline constexpr const char* kGroupPhysics = "Physics";
inline constexpr const char* kGroupOutput = "Output";
/// Puts the options every command shares in their group (--json, --out, --force, ... in
/// Output; --fitness in Task); parse_args calls it.
void group_options(CLI::App& app);

/// Parses the command line of a subcommand; on --help prints it and returns 0, on a usage
/// error prints the message and returns 2 (and stores it in `usage_error` when given; when
/// the command has --json and it was given, also prints error_json(message) on stdout);
/// otherwise returns -1 (go on).
int parse_args(CLI::App& app, int argc, char** argv, std::string* usage_error = nullptr);

/// Runs `body`, mapping ParseError and usage errors to 2, ValidationError and other
/// failures to 1, each printed on stderr as "adam <command>: message". With `json` (the
/// command's --json), the error is also printed on stdout as error_json() (docs/cli.md:
/// stdout holds one JSON value whatever happens); `body` must not have printed its own.
int guarded(const std::string& command, const std::function<int()>& body, bool json = false);

/// Prints `j` on stdout, indented by 2, as the one JSON value of a --json command. A string
/// that is not UTF-8 (a file name is bytes, and may be Latin-1) has each invalid byte
/// written as U+FFFD instead of aborting (nlohmann's default).
void print_json(const nlohmann::json& j);
/// `text` with each byte that is not part of valid UTF-8 replaced by U+FFFD: for names kept
/// in JSON files written elsewhere (settings.json's from_file).
std::string valid_utf8(const std::string& text);

// error_json(): adam/reports.hpp.
/// Prints `message` on stderr and, with `json`, error_json(message) on stdout; returns `code`.
int report_error(bool json, const std::string& message, int code);

/// The word of `candidates` nearest to `word` (edit distance, a swap of neighbours counting
/// one), or empty when none is close: "simulate" for "simulte".
std::string nearest_word(const std::string& word, const std::vector<std::string>& candidates);

/// Refuses an output file whose folder cannot take it, before any work is done: throws
/// std::invalid_argument naming `option` and the path ("-o no/dir/w.html: the folder no/dir
/// does not exist") when the folder is missing, is not a folder, or cannot be written to
/// (tried by creating and removing a file in it), or when `path` is itself a folder.
void check_output_file(const std::string& option, const std::string& path);

/// A new folder for a command given no --out: runs/COMMAND-YYYYMMDD-HHMMSS (local time), with
/// -2, -3, ... when that exists (two runs started in one second get a folder each).
std::string default_out_folder(const std::string& command);


/// Reads and parses a script; `debug` writes the parser's trace to stderr. `-` reads
/// standard input (named "<stdin>" in messages).
ScriptSpec load_script(const std::string& path, bool debug);

/// The text of a script file, or of standard input for `-` (read once and kept, so two
/// readers in one command see the same text). Throws ParseError naming the file and why.
std::string read_input(const std::string& path, std::size_t max_bytes = ScriptLimits{}.max_file_bytes);
/// The name of an input in messages: `path`, or "<stdin>" for `-`.
std::string input_name(const std::string& path);

/// Prints robot_warnings() of `robot` on `out`, one per line, at most `max_lines` of them
/// (then how many more).
void print_warnings(const RobotSpec& robot, std::ostream& out, std::size_t max_lines = 10);

/// The message for a command-line error: CLI11's, made precise where it is vague (an
/// unknown option with the nearest known one, "not a number", ranges without 309 digits).
std::string usage_message(const CLI::App& app, const CLI::ParseError& e);
/// The option of `app` (or of its subcommands in use) nearest to `word`, e.g. "--time" for
/// "--tim"; empty when none is close.
std::string suggest_option(const CLI::App& app, const std::string& word);

}  // namespace adam::cli
