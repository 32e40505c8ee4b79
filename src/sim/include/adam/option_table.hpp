// The one table of simulation options (docs/architecture.md, "Adding a simulation option").
//
// Every field of SimulationOptions has one entry here: its key (in settings.json, in the
// checks' messages and in the MPI wire format), its concern, its range and the words of the
// range's message, the value a run folder made before the field existed resumes with, and
// its command-line flag and help. check_options(), the settings.json codec, the MPI wire
// codec (optim/mpi/wire_format.cpp), the shared command-line flags (src/cli/sim_options.cpp),
// the flag names in messages and `adam simulate` command lines are all made from it, so a new
// option is one entry and its use.
#pragma once

#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "adam/simulation.hpp"

namespace adam {

/// What a field holds.
enum class OptionType : std::uint8_t {
  Real,     ///< double
  Integer,  ///< int
  Seed,     ///< std::uint64_t
  Switch,   ///< bool
  Choice,   ///< one of `names` (an enum or a bool), written as its name
};

/// How the shared command-line options (src/cli/sim_options.cpp) treat a field's flag.
enum class OptionCli : std::uint8_t {
  None,    ///< no flag
  Shared,  ///< every command that simulates adds `flag` from the table
  Own,     ///< `flag` exists, but the commands that have it add it themselves (--exact/--quick,
           ///< --cube-size, --rate): the table gives its name to messages and command lines
};

/// One field of SimulationOptions. Fields not used by a type are left empty.
struct OptionField {
  std::string key{};      ///< "dt_s": settings.json, check_options' messages, `adam simulate` lines
  std::string concern{};  ///< "solver", "world", "contacts", "actuator", "guards", "protocol", "task", "recording"
  OptionType type = OptionType::Real;
  double SimulationOptions::*real = nullptr;
  int SimulationOptions::*integer = nullptr;
  std::uint64_t SimulationOptions::*seed = nullptr;
  bool SimulationOptions::*on = nullptr;
  // Choice: the names of codes 0..n-1, and the field's code.
  std::vector<std::string> names{};
  int (*code)(const SimulationOptions&) = nullptr;
  void (*set_code)(SimulationOptions&, int) = nullptr;
  /// Choice: a spelling other than the name in settings.json and on the command line (the
  /// terrain's "rough:0.6" holds terrain_height_m too); nullptr: the name.
  std::string (*text)(const SimulationOptions&) = nullptr;
  void (*read_text)(SimulationOptions&, const std::string&) = nullptr;  ///< throws std::invalid_argument
  // The range of a Real or Integer (and of a Seed's flag): lo <= v <= hi (or <, `*_open`),
  // finite when `finite`; NaN never passes. `expected` words it: "dt_s: expected <expected>, got 0".
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;
  bool finite = false;
  std::string expected{};
  // settings.json.
  bool saved = true;              ///< false: not in settings.json (a recording, the audit, a part of another key)
  bool infinity_as_null = false;  ///< JSON has no infinity: an unlimited bound is written null
  /// The value (JSON text) of a run folder made before the key existed: the physics it was
  /// made with ("default": today's default); empty: the key is required.
  std::string before{};
  std::string old_key{};  ///< the key's earlier name, read when the key is absent
  // The command line.
  OptionCli cli = OptionCli::None;
  std::string flag{};  ///< "--dt"
  std::string help{};

  /// Whether the value `v` is in the range (Real, Integer, Seed).
  bool admits(double v) const;
  /// The field's value as a number (Choice: its code; Switch: 0 or 1).
  double number(const SimulationOptions& o) const;
  /// The field's value as settings.json writes it.
  nlohmann::json to_json(const SimulationOptions& o) const;
  /// Sets the field from a settings.json value; throws std::invalid_argument naming the key.
  void from_json(SimulationOptions& o, const nlohmann::json& value) const;
  /// Choice: the field's name or text; others: its JSON value as text ("inf" for an unlimited bound).
  std::string value_text(const SimulationOptions& o) const;
  /// Choice: sets the field from its name or text; throws std::invalid_argument "<flag>: expected ...".
  void set_text(SimulationOptions& o, const std::string& value) const;
};

/// Every field of SimulationOptions, in the order of the checks and of `adam simulate` lines.
const std::vector<OptionField>& option_fields();
/// The field with this settings.json key; nullptr for none.
const OptionField* find_option_field(std::string_view key);

/// settings.json's "simulation" object: every saved field.
nlohmann::json options_to_json(const SimulationOptions& options);
/// The options a settings.json object records; a key a run made before the field existed
/// lacks takes the field's `before` value. Throws std::invalid_argument ("settings: stepper:
/// expected quick or exact, got x") or nlohmann::json's errors for a missing required key.
SimulationOptions options_from_json(const nlohmann::json& simulation);

}  // namespace adam
