// The Adam script: its syntax tree, parser, expansion into a robot, and writers.
//
// parse_script() reads text into a ScriptSpec, which keeps the body parts, the text order
// of limbs and every source location, so that `adam fmt` can write the same script back
// in canonical form. expand() turns a ScriptSpec into one RobotSpec: body parts are
// copied at each use and renamed (docs/script.md: `<module>__<part><n>`), parameters are
// layered (built-in < main H. < part H. < part settings < main settings) and ranges,
// names and faces are checked. write_script() and write_robot() follow the seed's
// formatting rules (chapter 3.6).
#pragma once

#include <array>
#include <cstddef>
#include <iosfwd>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "adam/robot_spec.hpp"
#include "adam/source_location.hpp"

namespace adam {

/// Limits that keep hostile input cheap to refuse.
struct ScriptLimits {
  std::size_t max_file_bytes = 4u << 20;  ///< larger files are refused before lexing
  int max_nesting = 10000;                ///< limbs nested deeper are refused (as many as modules)
  std::size_t max_modules = 10000;        ///< modules after expansion (counted before expanding)
};

/// One parameter-setting call: `Ha.powered(true, 60, 60, 100, 30, 1, 0)` or `H.soft(...)`.
struct ParamCall {
  enum class Function { InitAngle, Powered, Soft, Cpg, Neuron };
  std::string target;               ///< module name, or "H" for the hinge defaults
  Function function = Function::InitAngle;
  std::vector<double> args;         ///< booleans as 0/1, stops as written (sign kept)
  SourceLocation loc;               ///< of the target
  std::vector<SourceLocation> arg_locs;  ///< one per argument
  std::vector<std::string> comments;     ///< `//` comments written before the call

  bool operator==(const ParamCall& o) const {
    return target == o.target && function == o.function && args == o.args;
  }
};

/// One node of a structure as written: a module or a use of a body part.
struct NodeSpec {
  std::string name;        ///< module identifier (starts with H) or body part name
  bool is_part = false;    ///< true when `name` refers to a body part
  int parent = -1;         ///< index into BodyPartSpec::nodes, -1 for the head of the part
  bool is_limb = false;    ///< attached in parentheses `Pk( ... )`; false: next in a chain
  Face at = kDefaultAtFace;
  Face with = kDefaultWithFace;
  Orientation orient = Orientation::N;
  bool wrote_with = false;    ///< the WITH position was written explicitly
  bool wrote_orient = false;  ///< the orientation was written explicitly
  SourceLocation loc;
  std::vector<std::string> comments;  ///< `//` comments written before the node

  bool operator==(const NodeSpec& o) const {
    return name == o.name && is_part == o.is_part && parent == o.parent && is_limb == o.is_limb &&
           at == o.at && with == o.with && orient == o.orient;
  }
};

/// A body part, or the main section: STRUCTURE and PARAMETERS.
struct BodyPartSpec {
  std::string name;              ///< empty for the main section
  SourceLocation loc;
  std::vector<NodeSpec> nodes;   ///< in text order; parents come before children
  std::vector<ParamCall> params; ///< in text order
  std::vector<std::string> comments;         ///< before the declaration (or STRUCTURE)
  std::vector<std::string> params_comments;  ///< before PARAMETERS
  std::vector<std::string> end_comments;     ///< after the last call (before '}' or the end)

  bool operator==(const BodyPartSpec& o) const {
    return name == o.name && nodes == o.nodes && params == o.params;
  }
};

/// A whole script.
struct ScriptSpec {
  std::string file;                                      ///< name used in messages
  std::vector<BodyPartSpec> parts;                       ///< declared body parts, in order
  std::optional<std::array<double, 3>> head_orientation_deg;  ///< ORIENTATION(rx, ry, rz)
  SourceLocation orientation_loc;
  std::vector<std::string> orientation_comments;  ///< before ORIENTATION
  std::optional<ControllerKind> controller;       ///< CONTROLLER(sine | cpg | neural)
  SourceLocation controller_loc;
  std::vector<std::string> controller_comments;   ///< before CONTROLLER
  BodyPartSpec main;

  bool operator==(const ScriptSpec& o) const {
    return parts == o.parts && head_orientation_deg == o.head_orientation_deg && controller == o.controller &&
           main == o.main;
  }
};

/// Options of the parser.
struct ParseOptions {
  ScriptLimits limits;
  std::ostream* trace = nullptr;  ///< --debug: the parser's progress is written here
};

/// Parses a script. `file` names the source in messages. Throws ParseError
/// ("file:line:column: expected X found Y") on any syntax error or exceeded limit.
ScriptSpec parse_script(std::string_view text, const std::string& file = "<input>",
                        const ParseOptions& options = {});

/// Expands body parts into one robot and applies the parameters. Throws ParseError at the
/// offending place: unknown or duplicate identifiers, a part that uses itself or a part
/// declared after it, a face used twice, values out of range, too many modules.
RobotSpec expand(const ScriptSpec& script, const ScriptLimits& limits = {});

/// parse_script + expand.
RobotSpec parse_robot(std::string_view text, const std::string& file = "<input>",
                      const ParseOptions& options = {});

/// Reads a file and parses it into a robot. Throws ParseError (also when the file cannot
/// be read or is larger than the limit).
RobotSpec load_robot(const std::string& path, const ParseOptions& options = {});
/// Reads a file into a string, refusing files over `max_bytes`. Throws ParseError.
std::string read_script_file(const std::string& path, std::size_t max_bytes);

/// The script's name of a controller kind: "sine", "cpg" or "neural".
const char* controller_name(ControllerKind kind);
/// The kind a controller name names; throws std::invalid_argument listing the names.
ControllerKind parse_controller_name(const std::string& name);

/// Canonical text of a script, body parts kept (what `adam fmt` prints).
std::string write_script(const ScriptSpec& script);
/// Canonical text of an expanded robot, no body parts; only parameters that differ from
/// the built-in defaults. parse_robot(write_robot(r)) == r.
std::string write_robot(const RobotSpec& robot);
/// `script` with main-section settings appended that give its robot `before` (the script's
/// expansion) the hinge parameters of `after` (the same modules, other parameter values):
/// an initAngle call for each changed initial angle, a powered call for each changed motor.
/// Main-section settings override everything else, so the body parts stay as written.
/// Parameters no such call sets (soft, the closed-loop controllers') are not carried over:
/// compare expand() of the result with `after`.
ScriptSpec script_with_overrides(const ScriptSpec& script, const RobotSpec& before, const RobotSpec& after);

/// A remark about a robot that parses and expands but may not say what was meant.
struct ScriptWarning {
  SourceLocation loc;   ///< where the module concerned was written
  std::string module;   ///< its (expanded) name
  std::string message;  ///< without the location
  /// "file:line:column: warning: message".
  std::string str() const;
};

/// Warnings about an expanded robot, in module order: a module both powered and soft
/// (powered wins: the simulation drives it and ignores the spring and damper).
std::vector<ScriptWarning> robot_warnings(const RobotSpec& robot);

/// Checks the ranges of one hinge's parameters; returns an empty string when valid,
/// otherwise a message naming the field and the range.
std::string check_params(const HingeParams& p);

/// Shortest text that reads back as exactly `v` (used by the writers).
std::string format_number(double v);

}  // namespace adam
