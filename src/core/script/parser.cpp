// Recursive-descent parser of the Adam script (docs/script.md, "Grammar").
//
// The structure is parsed by iteration (an explicit stack of open limbs), so no input can
// overflow the stack; nesting is still bounded by ScriptLimits::max_nesting. Values are range-checked here, where their source
// location is known; names, faces and body-part uses are checked by expand().
#include <optional>
#include <ostream>

#include "adam/script.hpp"
#include "script/detail/lexer.hpp"

namespace adam {
namespace {

using detail::Token;
using detail::TokenKind;

bool is_orientation(const std::string& s) { return s == "N" || s == "E" || s == "S" || s == "W"; }
bool is_position(const std::string& s) { return s.size() == 2 && s[0] == 'P' && s[1] >= '0' && s[1] <= '9'; }
bool is_keyword(const std::string& s) {
  return s == "STRUCTURE" || s == "PARAMETERS" || s == "ORIENTATION" || s == "CONTROLLER" || s == "true" || s == "false" ||
         is_orientation(s) || is_position(s) || s == "H";
}
bool is_module_name(const std::string& s) { return s.size() > 1 && s[0] == 'H'; }
std::optional<ControllerKind> controller_of(const std::string& s) {
  if (s == "sine") return ControllerKind::Sine;
  if (s == "cpg") return ControllerKind::Cpg;
  if (s == "neural") return ControllerKind::Neural;
  return std::nullopt;
}

Orientation orientation_of(const std::string& s) {
  switch (s[0]) {
    case 'E': return Orientation::E;
    case 'S': return Orientation::S;
    case 'W': return Orientation::W;
    default: return Orientation::N;
  }
}

/// Argument kinds of the parameter functions.
enum class Arg { Bool, Angle, Stop, Fmax, Amplitude, Frequency, Phase, Spring, Damping, Coupling, Feedback, Tau, Bias, Weight };

struct FunctionInfo {
  const char* name;
  ParamCall::Function function;
  std::vector<Arg> args;
};

const std::vector<FunctionInfo>& functions() {
  static const std::vector<FunctionInfo> kFunctions = {
      {"initAngle", ParamCall::Function::InitAngle, {Arg::Angle}},
      {"powered",
       ParamCall::Function::Powered,
       {Arg::Bool, Arg::Stop, Arg::Stop, Arg::Fmax, Arg::Amplitude, Arg::Frequency, Arg::Phase}},
      {"soft", ParamCall::Function::Soft, {Arg::Bool, Arg::Spring, Arg::Damping}},
      {"cpg", ParamCall::Function::Cpg, {Arg::Coupling, Arg::Phase, Arg::Feedback}},
      {"neuron", ParamCall::Function::Neuron, [] {
         std::vector<Arg> a = {Arg::Tau, Arg::Bias};
         a.insert(a.end(), kNeuronInputs, Arg::Weight);
         return a;
       }()},
  };
  return kFunctions;
}

struct Range {
  double lo, hi;
  const char* what;
};
Range range_of(Arg a) {
  switch (a) {
    case Arg::Angle: return {-150, 150, "initial angle"};
    case Arg::Stop: return {-150, 150, "stop"};  // either sign: the magnitude is in [0, 150]
    case Arg::Fmax: return {0, 10000, "maximal force"};
    case Arg::Amplitude: return {0, 180, "amplitude"};
    case Arg::Frequency: return {0, 100, "frequency"};
    case Arg::Phase: return {-360, 360, "phase"};
    case Arg::Spring: return {0, 100000, "spring constant"};
    case Arg::Damping: return {0, 100000, "damping constant"};
    case Arg::Coupling: return {0, 100, "coupling"};
    case Arg::Feedback: return {-100, 100, "feedback gain"};
    case Arg::Tau: return {0.01, 10, "time constant"};
    case Arg::Bias: return {-10, 10, "bias"};
    case Arg::Weight: return {-10, 10, "weight"};
    case Arg::Bool: break;
  }
  return {0, 1, "boolean"};
}

std::string num(double v) { return format_number(v); }

class Parser {
 public:
  Parser(std::vector<Token> tokens, const std::string& file, const ParseOptions& options)
      : m_tokens(std::move(tokens)), m_file(file), m_options(options) {}

  ScriptSpec run() {
    ScriptSpec script;
    script.file = m_file;
    m_script = &script;
    // Body part declarations: an identifier followed by '{'.
    while (peek().kind == TokenKind::Ident && peek(1).kind == TokenKind::LBrace) {
      BodyPartSpec part;
      const Token& name = peek();
      part.loc = loc(name);
      part.name = name.text;
      if (is_keyword(name.text))
        fail(name, "expected a body part name, found the keyword " + detail::describe(name));
      if (name.text[0] == 'H')
        fail(name, "body part names must not start with 'H' (reserved for hinge modules): found '" + name.text + "'");
      rule("body part '" + name.text + "'");
      advance();
      advance();  // '{'
      part.comments = take_comments();
      parse_bodypart(part, /*in_part=*/true);
      expect(TokenKind::RBrace, "'}'");
      script.parts.push_back(std::move(part));
    }
    if (header("ORIENTATION", "headOrient", script.orientation_loc, script.orientation_comments)) {
      std::array<double, 3> r{};
      for (int i = 0; i < 3; ++i) {
        if (i > 0) expect(TokenKind::Comma, "','");
        r[i] = expect_number();
        if (r[i] < -360 || r[i] > 360)
          fail(previous(), "head orientation angle " + num(r[i]) + " is out of range [-360, 360]");
      }
      expect(TokenKind::RParen, "')'");
      script.head_orientation_deg = r;
    }
    if (header("CONTROLLER", "controller", script.controller_loc, script.controller_comments)) {
      const Token& kind = peek();
      if (kind.kind != TokenKind::Ident || !controller_of(kind.text))
        fail(kind, "expected sine, cpg or neural found " + detail::describe(kind));
      script.controller = controller_of(kind.text);
      advance();
      expect(TokenKind::RParen, "')'");
    }
    script.main.loc = loc(peek());
    parse_bodypart(script.main, /*in_part=*/false);
    if (peek().kind != TokenKind::End)
      fail(peek(), "expected a parameter setting or end of file, found " + detail::describe(peek()));
    script.main.end_comments = take_comments_through_current();
    trace_line();
    return script;
  }

 private:
  /// The start of the script header `word(...)` (ORIENTATION, CONTROLLER) when it comes next:
  /// traces `rule_name`, records where it stands and the comments before it, and takes the
  /// word and its '('. False (nothing taken) when the next token is not `word`.
  bool header(const char* word, const char* rule_name, SourceLocation& at, std::vector<std::string>& comments) {
    if (peek().kind != TokenKind::Ident || peek().text != word) return false;
    rule(rule_name);
    at = loc(peek());
    advance();
    comments = take_comments();
    expect(TokenKind::LParen, "'('");
    return true;
  }

  // ---- token access -------------------------------------------------------------------
  const Token& peek(std::size_t ahead = 0) const {
    const std::size_t i = std::min(m_pos + ahead, m_tokens.size() - 1);
    return m_tokens[i];
  }
  const Token& previous() const { return m_tokens[m_pos == 0 ? 0 : m_pos - 1]; }
  void advance() {
    const Token& t = m_tokens[m_pos];
    for (const auto& c : t.comments) m_pending.push_back(c);
    if (m_options.trace) *m_options.trace << ' ' << t.text;
    if (m_pos + 1 < m_tokens.size()) ++m_pos;
  }
  std::vector<std::string> take_comments() {
    std::vector<std::string> out;
    out.swap(m_pending);
    return out;
  }
  /// The pending comments and those written just before the current token, which then no
  /// longer travel with it: for what the writer puts before that token (PARAMETERS, '}').
  std::vector<std::string> take_comments_through_current() {
    std::vector<std::string> out = take_comments();
    auto& before = m_tokens[std::min(m_pos, m_tokens.size() - 1)].comments;
    for (auto& c : before) out.push_back(std::move(c));
    before.clear();
    return out;
  }
  SourceLocation loc(const Token& t) const { return SourceLocation{m_file, t.line, t.column}; }

  [[noreturn]] void fail(const Token& at, const std::string& message) const {
    ParseError error(loc(at), message);
    if (m_options.trace) *m_options.trace << " --> " << error.what() << '\n';
    throw error;
  }
  [[noreturn]] void fail_with(const ParseError& error) const {
    if (m_options.trace) *m_options.trace << " --> " << error.what() << '\n';
    throw error;
  }
  /// The error expand() finds in what has been parsed so far (the body parts before this
  /// one and `part`'s structure, without parameters), if it has a place in the text.
  std::optional<ParseError> error_before_parameters(const BodyPartSpec& part, bool in_part) const {
    ScriptSpec partial;
    partial.file = m_file;
    partial.parts = m_script->parts;
    if (in_part) {
      partial.parts.push_back(part);
      partial.parts.back().params.clear();
      NodeSpec use;  // a main structure that only uses this part
      use.name = part.name;
      use.is_part = true;
      partial.main.nodes.push_back(use);
    } else {
      partial.main.nodes = part.nodes;
    }
    try {
      expand(partial, m_options.limits);
    } catch (const ParseError& e) {
      if (e.location().known()) return e;
    }
    return std::nullopt;
  }
  void expect(TokenKind kind, const char* what) {
    if (peek().kind != kind) fail(peek(), std::string("expected ") + what + " found " + detail::describe(peek()));
    advance();
  }
  double expect_number() {
    if (peek().kind != TokenKind::Number) fail(peek(), "expected a number found " + detail::describe(peek()));
    const double v = peek().value;
    advance();
    return v;
  }
  void rule(const std::string& name) {
    if (!m_options.trace) return;
    trace_line();
    *m_options.trace << peek().line << ':' << peek().column << " --> " << name << ':';
    m_trace_open = true;
  }
  void trace_line() {
    if (m_options.trace && m_trace_open) *m_options.trace << '\n';
    m_trace_open = false;
  }

  // ---- grammar --------------------------------------------------------------------------
  void parse_bodypart(BodyPartSpec& part, bool in_part) {
    if (!(peek().kind == TokenKind::Ident && peek().text == "STRUCTURE")) {
      if (!in_part && peek().kind == TokenKind::Ident && peek(1).kind != TokenKind::LBrace &&
          m_pos > 0 && previous().kind == TokenKind::RBrace)
        fail(peek(), "expected '{' after the body part name, found " + detail::describe(peek(1)));
      fail(peek(), "expected STRUCTURE found " + detail::describe(peek()));
    }
    rule("structure");
    advance();
    if (part.comments.empty()) part.comments = take_comments();
    parse_structure(part);
    if (!(peek().kind == TokenKind::Ident && peek().text == "PARAMETERS")) {
      // A structure that names an unknown part or uses a face twice is the real mistake more
      // often than the missing keyword: report the first such error of what was read.
      if (auto earlier = error_before_parameters(part, in_part)) fail_with(*earlier);
      fail(peek(), "expected PARAMETERS found " + detail::describe(peek()));
    }
    part.params_comments = take_comments_through_current();
    rule("parameters");
    advance();
    parse_parameters(part, in_part);
    if (in_part) part.end_comments = take_comments_through_current();
  }

  /// structure = [pos] [orient] node { pos "(" structure ")" | [pos] [orient] node }.
  /// Iterative: `open` holds, for each limb whose ')' is still to come, the node the limb
  /// hangs from, so no nesting can overflow the stack.
  void parse_structure(BodyPartSpec& part) {
    std::vector<int> open;
    int current = parse_node(part, -1, kDefaultAtFace, /*is_limb=*/false, /*allow_attach=*/false);
    for (;;) {
      const Token& t = peek();
      if (t.kind == TokenKind::Ident && is_position(t.text) && peek(1).kind == TokenKind::LParen) {
        const Face face = t.text[1] - '0';
        if (static_cast<int>(open.size()) >= m_options.limits.max_nesting)
          fail(t, "limbs nested deeper than " + std::to_string(m_options.limits.max_nesting) + " levels");
        rule("limb P" + std::to_string(face));
        advance();
        advance();  // '('
        open.push_back(current);
        current = parse_node(part, current, face, /*is_limb=*/true, /*allow_attach=*/true);
        continue;
      }
      if (t.kind == TokenKind::Ident && t.text != "PARAMETERS" && t.text != "STRUCTURE" && t.text != "ORIENTATION" &&
          t.text != "CONTROLLER" && t.text != "true" && t.text != "false" && t.text != "H") {
        current = parse_node(part, current, kDefaultAtFace, /*is_limb=*/false, /*allow_attach=*/true);
        continue;
      }
      if (open.empty()) return;
      expect(TokenKind::RParen, "')'");
      current = open.back();
      open.pop_back();
    }
  }

  int parse_node(BodyPartSpec& part, int parent, Face at, bool is_limb, bool allow_attach) {
    NodeSpec node;
    node.parent = parent;
    node.is_limb = is_limb;
    node.at = at;
    const Token& first = peek();
    if (first.kind == TokenKind::Ident && is_position(first.text)) {
      if (!allow_attach)
        fail(first, "expected the head module, found the position '" + first.text +
                        "' (the head is not attached to anything)");
      node.with = first.text[1] - '0';
      node.wrote_with = true;
      advance();
    }
    if (peek().kind == TokenKind::Ident && is_orientation(peek().text)) {
      if (!allow_attach)
        fail(peek(), "expected the head module, found the orientation '" + peek().text +
                         "' (the head is not attached to anything)");
      node.orient = orientation_of(peek().text);
      node.wrote_orient = true;
      advance();
    }
    const Token& name = peek();
    if (name.kind != TokenKind::Ident || is_keyword(name.text) || name.text == "STRUCTURE" ||
        name.text == "PARAMETERS" || name.text == "ORIENTATION" || name.text == "CONTROLLER")
      fail(name, "expected a module or body part found " + detail::describe(name));
    node.name = name.text;
    node.is_part = !is_module_name(name.text);
    node.loc = loc(name);
    advance();
    node.comments = take_comments();
    part.nodes.push_back(std::move(node));
    return static_cast<int>(part.nodes.size()) - 1;
  }

  void parse_parameters(BodyPartSpec& part, bool in_part) {
    for (;;) {
      const Token& target = peek();
      if (target.kind == TokenKind::End || (in_part && target.kind == TokenKind::RBrace)) return;
      if (target.kind != TokenKind::Ident || (target.text != "H" && !is_module_name(target.text)) ||
          (is_keyword(target.text) && target.text != "H")) {
        if (in_part)
          fail(target, "expected a parameter setting (module.function(...)) or '}' found " + detail::describe(target));
        if (target.kind == TokenKind::Ident && peek(1).kind == TokenKind::LBrace)
          fail(target, "expected a parameter setting (module.function(...)) or end of file found " +
                           detail::describe(target) + " (body parts are declared before the main STRUCTURE)");
        fail(target, "expected a parameter setting (module.function(...)) or end of file found " +
                         detail::describe(target));
      }
      rule("parameter " + target.text);
      ParamCall call;
      call.target = target.text;
      call.loc = loc(target);
      advance();
      call.comments = take_comments();
      expect(TokenKind::Dot, "'.'");
      const Token& fn = peek();
      if (fn.kind != TokenKind::Ident) fail(fn, "expected a function name found " + detail::describe(fn));
      const FunctionInfo* info = nullptr;
      for (const auto& f : functions())
        if (fn.text == f.name) info = &f;
      if (!info) fail(fn, "unknown function '" + fn.text + "': expected initAngle, powered, soft, cpg or neuron");
      call.function = info->function;
      advance();
      expect(TokenKind::LParen, "'('");
      for (std::size_t i = 0; i < info->args.size(); ++i) {
        if (i > 0) expect(TokenKind::Comma, "','");
        const Token& a = peek();
        call.arg_locs.push_back(loc(a));
        if (info->args[i] == Arg::Bool) {
          if (a.kind != TokenKind::Ident || (a.text != "true" && a.text != "false"))
            fail(a, "expected true or false found " + detail::describe(a));
          call.args.push_back(a.text == "true" ? 1.0 : 0.0);
          advance();
          continue;
        }
        if (a.kind != TokenKind::Number) fail(a, "expected a number found " + detail::describe(a));
        const Range r = range_of(info->args[i]);
        if (a.value < r.lo || a.value > r.hi) {
          if (info->args[i] == Arg::Stop)
            fail(a, std::string(r.what) + " " + a.text + " is out of range: its magnitude must be in [0, 150]");
          fail(a, std::string(r.what) + " " + a.text + " is out of range [" + num(r.lo) + ", " + num(r.hi) + "]");
        }
        call.args.push_back(a.value);
        advance();
      }
      if (peek().kind == TokenKind::Comma)
        fail(peek(), std::string("expected ')' found ',' (") + info->name + " takes " +
                         std::to_string(info->args.size()) + " arguments)");
      expect(TokenKind::RParen, "')'");
      part.params.push_back(std::move(call));
    }
  }

  std::vector<Token> m_tokens;
  std::size_t m_pos = 0;
  const ScriptSpec* m_script = nullptr;  ///< the script being built (body parts read so far)
  const std::string& m_file;
  const ParseOptions& m_options;
  std::vector<std::string> m_pending;
  bool m_trace_open = false;
};

}  // namespace

ScriptSpec parse_script(std::string_view text, const std::string& file, const ParseOptions& options) {
  if (text.size() > options.limits.max_file_bytes)
    throw ParseError(SourceLocation{file, 0, 0}, "script is " + std::to_string(text.size()) +
                                                     " bytes, larger than the limit of " +
                                                     std::to_string(options.limits.max_file_bytes));
  std::vector<Token> tokens;
  try {
    tokens = detail::tokenize(text, file);
  } catch (const ParseError& e) {
    if (options.trace) *options.trace << "--> " << e.what() << '\n';
    throw;
  }
  return Parser(std::move(tokens), file, options).run();
}

RobotSpec parse_robot(std::string_view text, const std::string& file, const ParseOptions& options) {
  return expand(parse_script(text, file, options), options.limits);
}

}  // namespace adam
