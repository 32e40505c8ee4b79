#include "cli/common.hpp"
#include "adam/option_table.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <cstdlib>
#include <ctime>
#include <iostream>
#include <iterator>
#include <memory>
#include <new>
#include <regex>
#include <sstream>
#include <string>
#include <utility>

#include <unistd.h>

#include <filesystem>

namespace adam::cli {
namespace {

std::atomic<bool>* g_stop_flag = nullptr;
char g_stop_message[512];
std::size_t g_stop_message_size = 0;

extern "C" void on_stop_signal(int sig) {
  if (g_stop_flag == nullptr || g_stop_flag->exchange(true)) {  // a second signal: stop now
    std::signal(sig, SIG_DFL);
    std::raise(sig);
    return;
  }
  [[maybe_unused]] ssize_t w = ::write(2, g_stop_message, g_stop_message_size);
}

/// Edit distance (insertions, deletions, substitutions, swaps of neighbours) of two words.
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i)
    for (std::size_t j = 1; j <= b.size(); ++j) {
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[a.size()][b.size()];
}

/// Every option of `app` and of the subcommands given on the command line.
std::vector<const CLI::Option*> options_in_use(const CLI::App& app) {
  std::vector<const CLI::Option*> out = app.get_options();
  for (const CLI::App* sub : app.get_subcommands()) {
    auto more = options_in_use(*sub);
    out.insert(out.end(), more.begin(), more.end());
  }
  return out;
}

const CLI::Option* find_option(const CLI::App& app, const std::string& name) {
  for (const CLI::Option* o : options_in_use(app))
    if (o->check_name(name)) return o;
  return nullptr;
}

/// Whether `app` or one of its subcommands has a --json flag.
bool has_json_option(const CLI::App& app) {
  for (const CLI::Option* o : app.get_options())
    if (o->check_lname("json")) return true;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
    if (has_json_option(*sub)) return true;
  return false;
}

bool is_number(const std::string& s) {
  if (s.empty()) return false;
  errno = 0;
  char* end = nullptr;
  std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size();
}

/// "0.000000" and 309 digits of std::to_string(double) as people write them.
std::string short_number(const std::string& s) {
  if (!is_number(s)) return s;
  std::ostringstream o;
  o << std::strtod(s.c_str(), nullptr);
  return o.str();
}

}  // namespace

/// check_options() names the fields of SimulationOptions; a command line names its options
/// ("time_s / dt_s: expected at most 1e+09 steps" becomes "--time / --dt: ...").
std::string option_message(std::string e) {
  // Only the field names before the first ':' (the message itself may hold numbers and units).
  const std::size_t colon = e.find(':');
  std::string head = e.substr(0, colon), tail = colon == std::string::npos ? std::string() : e.substr(colon);
  for (const OptionField& f : option_fields()) {
    if (f.flag.empty() || f.cli == OptionCli::None) continue;
    const std::string& field = f.key;
    const std::string& option = f.flag;
    for (std::size_t at = head.find(field); at != std::string::npos; at = head.find(field, at + 1)) {
      const std::size_t end = at + field.size();
      const bool whole = (at == 0 || head[at - 1] == ' ') && (end == head.size() || head[end] == ' ');
      if (whole) head.replace(at, end - at, option);
    }
  }
  if (head.find("--time") != std::string::npos && head.find("--dt") != std::string::npos)
    tail += " (give a shorter --time or a larger --dt)";
  return head + tail;
}


StopOnSignals::StopOnSignals(std::atomic<bool>& stop, const std::string& message) {
  stop = false;
  const std::string text = "\n" + message + "\n";
  g_stop_message_size = std::min(text.size(), sizeof g_stop_message);
  std::copy_n(text.data(), g_stop_message_size, g_stop_message);
  g_stop_flag = &stop;
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, &m_old_int);
  sigaction(SIGTERM, &sa, &m_old_term);
}

StopOnSignals::~StopOnSignals() {
  sigaction(SIGINT, &m_old_int, nullptr);
  sigaction(SIGTERM, &m_old_term, nullptr);
  g_stop_flag = nullptr;
}

std::string suggest_option(const CLI::App& app, const std::string& word) {
  if (word.size() < 2 || word[0] != '-') return {};
  const std::string given = word.substr(0, word.find('='));
  std::string best;
  std::size_t best_d = std::max<std::size_t>(2, given.size() / 3) + 1;
  for (const CLI::Option* o : options_in_use(app)) {
    std::vector<std::string> names;
    for (const auto& l : o->get_lnames()) names.push_back("--" + l);
    for (const auto& s : o->get_snames()) names.push_back("-" + s);
    for (const auto& n : names) {
      std::size_t d = edit_distance(given, n);
      // A prefix of a long name (--gen for --generations) is as good as one typo.
      if (given.size() >= 4 && n.compare(0, given.size(), given) == 0) d = std::min<std::size_t>(d, 1);
      if (d < best_d) best_d = d, best = n;
    }
  }
  return best;
}

std::string usage_message(const CLI::App& app, const CLI::ParseError& e) {
  const std::string what = e.what();
  std::smatch m;
  if (dynamic_cast<const CLI::ExtrasError*>(&e)) {
    const std::vector<std::string> extras = app.remaining(true);
    for (const std::string& x : extras) {
      if (x.size() < 2 || x[0] != '-' || is_number(x)) continue;
      const std::string hint = suggest_option(app, x);
      return "unknown option '" + x.substr(0, x.find('=')) + "'" + (hint.empty() ? "" : " (did you mean " + hint + "?)");
    }
    return what;
  }
  // CLI::Range: "--time: Value abc not in range 0.000000 to 1797...(309 digits).000000".
  static const std::regex kRange(R"(^(\S+): Value (.*) not in range (\S+) to (\S+)$)");
  if (std::regex_match(what, m, kRange)) {
    const std::string name = m[1], value = m[2], lo = m[3], hi = m[4];
    if (!is_number(value)) return name + ": '" + value + "' is not a number";
    if (!std::isfinite(std::strtod(value.c_str(), nullptr)))  // "inf is out of range: expected >= 0" reads wrong
      return name + ": " + value + " is not a finite number" +
             (name == "--time" ? " (a run must end: give the simulated seconds)" : "");
    const CLI::Option* o = find_option(app, name);
    const std::string type = o ? o->get_type_name() : std::string();
    if (type.find("POSITIVE") != std::string::npos) return name + ": " + value + " is out of range: expected a number > 0";
    if (type.find("NONNEGATIVE") != std::string::npos)
      return name + ": " + value + " is out of range: expected a number >= 0";
    return name + ": " + value + " is out of range [" + short_number(lo) + ", " + short_number(hi) + "]";
  }
  // A value that does not convert to the option's type: "Could not convert: --seed = abc".
  static const std::regex kConvert(R"(^Could not convert: (\S+) = (.*)$)");
  if (std::regex_match(what, m, kConvert)) {
    const std::string name = m[1], value = m[2];
    const CLI::Option* o = find_option(app, name);
    const std::string type = o ? o->get_type_name() : std::string();
    const bool whole = type.rfind("INT", 0) == 0 || type.rfind("UINT", 0) == 0;
    if (whole && is_number(value)) return name + ": '" + value + "' is not a whole number";
    if (whole || type.rfind("FLOAT", 0) == 0 || !is_number(value)) return name + ": '" + value + "' is not a number";
  }
  return what;
}

namespace {
/// CLI11's help with the groups in one order in every command: Options, Protocol, Task,
/// Physics, Output, then any other (CLI11 lists them in the order their first option was
/// added, which differs between commands).
class GroupedFormatter : public CLI::Formatter {
 public:
  std::string make_help(const CLI::App* app, std::string name, CLI::AppFormatMode mode) const override {
    if (mode == CLI::AppFormatMode::Sub) return make_expanded(app);
    std::stringstream out;
    if (app->get_name().empty() && app->get_parent() != nullptr && app->get_group() != "Subcommands")
      out << app->get_group() << ':';
    out << make_description(app) << make_usage(app, name) << make_positionals(app);
    std::vector<std::string> groups = {"Options", kGroupProtocol, kGroupTask, kGroupPhysics, kGroupOutput};
    for (const std::string& g : app->get_groups())
      if (std::find(groups.begin(), groups.end(), g) == groups.end()) groups.push_back(g);
    bool first = true;
    for (const std::string& group : groups) {
      const std::vector<const CLI::Option*> opts = app->get_options([&](const CLI::Option* o) {
        return o->get_group() == group && o->nonpositional();
      });
      if (opts.empty()) continue;
      out << (first ? "" : "\n") << make_group(group, false, opts);
      first = false;
    }
    out << make_subcommands(app, mode) << '\n' << make_footer(app);
    return out.str();
  }
};
}  // namespace

void group_options(CLI::App& app) {
  app.formatter(std::make_shared<GroupedFormatter>());
  // The groups every command shares; the simulation options get theirs where they are added
  // (add_simulation_options). The rest stay under "Options".
  static const std::pair<const char*, const char*> kGroups[] = {
      {"json", kGroupOutput},     {"out", kGroupOutput},    {"record", kGroupOutput}, {"force", kGroupOutput},
      {"rate", kGroupOutput},     {"quiet", kGroupOutput},  {"progress", kGroupOutput}, {"no-report", kGroupOutput},
      {"trace", kGroupOutput},    {"keep", kGroupOutput},   {"svg", kGroupOutput},    {"debug", kGroupOutput},
      {"fitness", kGroupTask},    {"cube-size", kGroupPhysics}, {"cube-mass", kGroupPhysics},
      {"motor-gain", kGroupPhysics}, {"friction", kGroupPhysics}, {"protocol-trials", kGroupProtocol},
  };
  for (CLI::Option* o : app.get_options())
    for (const auto& [name, group] : kGroups)
      if (o->check_lname(name) && o->get_group() == "Options") o->group(group);
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) group_options(*sub);
}

int parse_args(CLI::App& app, int argc, char** argv, std::string* usage_error) {
  group_options(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    const std::string message = app.get_name() + ": " + usage_message(app, e);
    std::cerr << message << "\n(run with --help for usage)\n";
    if (usage_error) *usage_error = message;
    // --json given to a command that has it: the error is the one JSON value on stdout.
    bool wants_json = false;
    for (int i = 1; i < argc; ++i) wants_json = wants_json || std::string(argv[i]) == "--json";
    if (wants_json && has_json_option(app)) print_json(error_json(message));
    return kExitUsage;
  }
  return -1;
}

int guarded(const std::string& command, const std::function<int()>& body, bool json) {
  auto located = [&](const LocatedError& e, int code) {
    std::cerr << e.what() << "\n";
    if (json) print_json(error_json(e.message(), &e));
    return code;
  };
  try {
    return body();
  } catch (const ValidationError& e) {
    return located(e, kExitFailure);
  } catch (const ParseError& e) {
    return located(e, kExitUsage);
  } catch (const std::invalid_argument& e) {
    return report_error(json, "adam " + command + ": " + e.what(), kExitUsage);
  } catch (const std::bad_alloc&) {
    return report_error(json, "adam " + command + ": out of memory", kExitFailure);
  } catch (const std::exception& e) {
    return report_error(json, "adam " + command + ": " + e.what(), kExitFailure);
  }
}

void print_json(const nlohmann::json& j) {
  std::cout << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
}

std::string valid_utf8(const std::string& text) {
  return nlohmann::json::parse(nlohmann::json(text).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace))
      .get<std::string>();
}

int report_error(bool json, const std::string& message, int code) {
  std::cerr << message << "\n";
  if (json) print_json(error_json(message));
  return code;
}

std::string nearest_word(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = std::max<std::size_t>(1, word.size() / 3) + 1;  // "fly" is not "fmt"
  for (const std::string& c : candidates) {
    std::size_t d = edit_distance(word, c);
    if (word.size() >= 3 && c.compare(0, word.size(), word) == 0) d = std::min<std::size_t>(d, 1);  // a prefix
    if (d < best_d) best_d = d, best = c;
  }
  return best;
}

void check_output_file(const std::string& option, const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const std::string head = option + " " + path + ": ";
  if (fs::is_directory(path, ec)) throw std::invalid_argument(head + "it is a folder; give a file name");
  const fs::path parent = fs::path(path).parent_path();
  const std::string folder = parent.empty() ? std::string(".") : parent.string();
  if (!fs::exists(folder, ec)) throw std::invalid_argument(head + "the folder " + folder + " does not exist");
  if (!fs::is_directory(folder, ec)) throw std::invalid_argument(head + folder + " is not a folder");
  // Permissions alone do not say it (root, read-only mounts such as /sys): try.
  std::string probe = (fs::path(folder) / ".adam-write-test-XXXXXX").string();
  const int fd = ::mkstemp(probe.data());
  if (fd < 0) {
    const int err = errno;
    throw std::invalid_argument(head + "cannot write in the folder " + folder + ": " + std::strerror(err));
  }
  ::close(fd);
  ::unlink(probe.c_str());
}

std::string input_name(const std::string& path) { return path == "-" ? "<stdin>" : path; }

std::string read_input(const std::string& path, std::size_t max_bytes) {
  if (path != "-") return read_script_file(path, max_bytes);
  // Standard input can be read once: keep it for a second reader in the same command.
  static std::string text;
  static bool read = false;
  if (!read) {
    read = true;
    char buf[65536];
    while (std::cin.read(buf, sizeof buf) || std::cin.gcount() > 0) {
      text.append(buf, static_cast<std::size_t>(std::cin.gcount()));
      if (text.size() > max_bytes)
        throw ParseError(SourceLocation{input_name(path), 0, 0},
                         "the input is larger than the limit of " + std::to_string(max_bytes) + " bytes");
    }
    if (std::cin.bad()) throw ParseError(SourceLocation{input_name(path), 0, 0}, "cannot read standard input");
  }
  return text;
}

ScriptSpec load_script(const std::string& path, bool debug) {
  ParseOptions options;
  if (debug) options.trace = &std::cerr;
  const std::string text = read_input(path, options.limits.max_file_bytes);
  return parse_script(text, input_name(path), options);
}

void print_warnings(const RobotSpec& robot, std::ostream& out, std::size_t max_lines) {
  const std::vector<ScriptWarning> warnings = robot_warnings(robot);
  for (std::size_t i = 0; i < warnings.size() && i < max_lines; ++i) out << warnings[i].str() << "\n";
  if (warnings.size() > max_lines)
    out << "warning: and " << warnings.size() - max_lines << " more modules both powered and soft\n";
}

std::string default_out_folder(const std::string& command) {
  char stamp[32];
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  localtime_r(&now, &tm);
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", &tm);
  const std::string base = "runs/" + command + "-" + stamp;
  std::string dir = base;
  for (int k = 2; std::filesystem::exists(dir); ++k) dir = base + "-" + std::to_string(k);
  return dir;
}

}  // namespace adam::cli
