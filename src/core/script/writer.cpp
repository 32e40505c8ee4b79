// Writers of the Adam script, following the seed's formatting rules (chapter 3.6):
// a new line for every limb, indented one level deeper than the module it hangs from;
// the chain goes on at the module's own level; one parameter call per line. Both writers
// walk the tree with an explicit stack, so deep robots never recurse.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <functional>
#include <sstream>
#include <stdexcept>

#include "adam/enum_names.hpp"
#include "adam/script.hpp"

namespace adam {
namespace {

constexpr const char* kIndent = "  ";
/// Limbs deeper than this are not indented further: indentation would make the text of a
/// deeply nested robot quadratic in its depth (10 000 levels would need 100 MB).
constexpr int kMaxIndentLevels = 64;
const char kOrientationLetter[4] = {'N', 'E', 'S', 'W'};

/// A tree to write: for each node its name, attachment, limbs (in order) and chain child.
struct WriteNode {
  std::string name;
  Face at = kDefaultAtFace, with = kDefaultWithFace;
  Orientation orient = Orientation::N;
  std::vector<int> limbs;
  int chain = -1;
  const std::vector<std::string>* comments = nullptr;
};

std::string prefix(const WriteNode& n) {
  std::string s;
  if (n.with != kDefaultWithFace) s += "P" + std::to_string(n.with) + " ";
  if (n.orient != Orientation::N) s += std::string(1, kOrientationLetter[static_cast<int>(n.orient)]) + " ";
  return s;
}

void write_comments(std::string& out, const std::vector<std::string>* comments, const std::string& indent) {
  if (!comments) return;
  for (const auto& c : *comments) out += indent + c + "\n";
}

/// Writes the structure rooted at node 0, every line starting with `base`.
void write_structure(std::string& out, const std::vector<WriteNode>& nodes, const std::string& base) {
  struct Frame {
    int node;          // current node of this chain
    int depth;         // limb depth of this chain
    std::size_t limb;  // next limb of `node` to write
    bool started;      // `node` itself has been written
  };
  auto indent = [&](int depth) {
    std::string s = base;
    for (int i = 0; i < std::min(depth, kMaxIndentLevels); ++i) s += kIndent;
    return s;
  };
  bool line_open = false;  // something has been written on the current line
  auto begin_node = [&](const WriteNode& n, int depth, bool limb_open) {
    if (n.comments && !n.comments->empty()) {
      if (line_open) out += "\n";
      write_comments(out, n.comments, indent(depth));
      out += indent(depth);
      if (limb_open) out += "P" + std::to_string(n.at) + "(";
    } else if (!line_open) {
      out += indent(depth);
      if (limb_open) out += "P" + std::to_string(n.at) + "(";
    } else if (!limb_open) {
      out += " ";
    } else {
      out += "P" + std::to_string(n.at) + "(";
    }
    out += prefix(n) + n.name;
    line_open = true;
  };
  std::vector<Frame> stack{{0, 0, 0, false}};
  while (!stack.empty()) {
    Frame& f = stack.back();
    const WriteNode& n = nodes[f.node];
    if (!f.started) {
      begin_node(n, f.depth, /*limb_open=*/false);
      f.started = true;
    }
    if (f.limb < n.limbs.size()) {
      const int l = n.limbs[f.limb++];
      out += "\n";
      line_open = false;
      const int depth = f.depth + 1;
      begin_node(nodes[l], depth, /*limb_open=*/true);
      stack.push_back({l, depth, 0, true});
      continue;
    }
    if (n.chain >= 0) {
      if (!n.limbs.empty()) {
        out += "\n";
        line_open = false;
      }
      f.node = n.chain;
      f.limb = 0;
      f.started = false;
      continue;
    }
    const bool is_limb = stack.size() > 1;
    stack.pop_back();
    if (is_limb) out += ")";
  }
  out += "\n";
}

}  // namespace

constexpr EnumName<ControllerKind> kControllers[] = {
    {ControllerKind::Sine, "sine"}, {ControllerKind::Cpg, "cpg"}, {ControllerKind::Neural, "neural"}};

const char* controller_name(ControllerKind k) { return enum_name(k, kControllers); }

ControllerKind parse_controller_name(const std::string& name) {
  return parse_enum_name(name, kControllers, "controller");
}

namespace {

const char* function_name(ParamCall::Function f) {
  switch (f) {
    case ParamCall::Function::InitAngle: return "initAngle";
    case ParamCall::Function::Powered: return "powered";
    case ParamCall::Function::Soft: return "soft";
    case ParamCall::Function::Cpg: return "cpg";
    case ParamCall::Function::Neuron: return "neuron";
  }
  return "?";
}

std::string call_text(const std::string& target, ParamCall::Function f, const std::vector<double>& args) {
  std::string s = target + "." + function_name(f) + "(";
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (i > 0) s += ", ";
    const bool is_bool = i == 0 && (f == ParamCall::Function::Powered || f == ParamCall::Function::Soft);
    s += is_bool ? (args[i] != 0 ? "true" : "false") : format_number(args[i]);
  }
  return s + ")";
}

/// Puts the children of every node of a section in canonical order, so that one robot has
/// one text: limbs by increasing face, and a limb AT P9 written as the chain's next module
/// (`Ha P9(Hb)` is `Ha Hb`). Two exceptions keep the text's meaning:
/// - the order of body part uses decides their expanded names (`H_leg__leg1`), so a node's
///   children keep their written order when sorting would swap two subtrees that use parts;
/// - in a body part, a P9 limb on the part's head chain stays a limb: the chain's last
///   module is where whatever follows a use of the part hangs (its tail).
void canonical_children(const BodyPartSpec& sec, bool is_part, std::vector<WriteNode>& nodes) {
  const std::size_t n = sec.nodes.size();
  std::vector<char> uses_part(n, 0), on_head_chain(n, 0);
  for (std::size_t i = n; i-- > 0;) {
    if (sec.nodes[i].is_part) uses_part[i] = 1;
    if (sec.nodes[i].parent >= 0 && uses_part[i]) uses_part[sec.nodes[i].parent] = 1;
  }
  if (n > 0) on_head_chain[0] = 1;
  for (std::size_t i = 1; i < n; ++i)
    if (!sec.nodes[i].is_limb && on_head_chain[sec.nodes[i].parent]) on_head_chain[i] = 1;
  for (std::size_t p = 0; p < n; ++p) {
    WriteNode& w = nodes[p];
    std::vector<int> order = w.limbs;
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return nodes[a].at < nodes[b].at; });
    std::vector<int> before, after;  // subtrees with part uses, in written and in sorted order
    for (int c : w.limbs)
      if (uses_part[c]) before.push_back(c);
    for (int c : order)
      if (uses_part[c]) after.push_back(c);
    if (before != after) order = w.limbs;
    const bool may_chain = w.chain < 0 && !order.empty() && nodes[order.back()].at == kDefaultAtFace &&
                           !(is_part && on_head_chain[p]);
    if (may_chain) {
      w.chain = order.back();
      order.pop_back();
    }
    w.limbs = std::move(order);
  }
}

void write_section(std::string& out, const BodyPartSpec& sec, const std::string& base, bool is_part) {
  std::vector<WriteNode> nodes(sec.nodes.size());
  for (std::size_t i = 0; i < sec.nodes.size(); ++i) {
    const NodeSpec& n = sec.nodes[i];
    nodes[i].name = n.name;
    nodes[i].at = n.at;
    nodes[i].with = n.with;
    nodes[i].orient = n.orient;
    nodes[i].comments = &n.comments;
    if (n.parent >= 0) {
      if (n.is_limb)
        nodes[n.parent].limbs.push_back(static_cast<int>(i));
      else
        nodes[n.parent].chain = static_cast<int>(i);
    }
  }
  canonical_children(sec, is_part, nodes);
  out += base + "STRUCTURE\n";
  if (!nodes.empty()) write_structure(out, nodes, base + kIndent);
  write_comments(out, &sec.params_comments, base);
  out += base + "PARAMETERS\n";
  for (const ParamCall& c : sec.params) {
    write_comments(out, &c.comments, base + kIndent);
    out += base + kIndent + call_text(c.target, c.function, c.args) + "\n";
  }
  write_comments(out, &sec.end_comments, base + kIndent);
}

}  // namespace

std::string format_number(double v) {
  if (v == 0) return "0";  // also for -0
  char buf[512];
  // Plain decimals for everyday magnitudes, exponent notation beyond; both the shortest
  // text that reads back as exactly v.
  const double a = std::fabs(v);
  const auto fmt = (a >= 1e-4 && a < 1e15) ? std::chars_format::fixed : std::chars_format::general;
  auto res = std::to_chars(buf, buf + sizeof buf, v, fmt);
  return std::string(buf, res.ptr);
}

std::string write_script(const ScriptSpec& script) {
  std::string out;
  for (const BodyPartSpec& part : script.parts) {
    write_comments(out, &part.comments, "");
    out += part.name + " {\n";
    write_section(out, part, kIndent, /*is_part=*/true);
    out += "}\n\n";
  }
  write_comments(out, &script.orientation_comments, "");
  if (script.head_orientation_deg) {
    const auto& r = *script.head_orientation_deg;
    out += "ORIENTATION(" + format_number(r[0]) + ", " + format_number(r[1]) + ", " + format_number(r[2]) + ")\n";
  }
  write_comments(out, &script.controller_comments, "");
  if (script.controller) out += std::string("CONTROLLER(") + controller_name(*script.controller) + ")\n";
  write_comments(out, &script.main.comments, "");
  write_section(out, script.main, "", /*is_part=*/false);
  return out;
}

std::string write_robot(const RobotSpec& robot) {
  std::string out;
  const auto& r = robot.head_orientation_deg();
  if (r[0] != 0 || r[1] != 0 || r[2] != 0)
    out += "ORIENTATION(" + format_number(r[0]) + ", " + format_number(r[1]) + ", " + format_number(r[2]) + ")\n";
  if (robot.controller() != ControllerKind::Sine)
    out += std::string("CONTROLLER(") + controller_name(robot.controller()) + ")\n";
  std::vector<WriteNode> nodes(robot.size());
  for (std::size_t i = 0; i < robot.size(); ++i) {
    const Module& m = robot[i];
    nodes[i].name = m.name;
    nodes[i].at = m.at;
    nodes[i].with = m.with;
    nodes[i].orient = m.orient;
    if (m.parent >= 0) {
      // Children are in canonical order (increasing face); P9 continues the chain.
      if (m.at == kDefaultAtFace)
        nodes[m.parent].chain = static_cast<int>(i);
      else
        nodes[m.parent].limbs.push_back(static_cast<int>(i));
    }
  }
  out += "STRUCTURE\n";
  if (!nodes.empty()) write_structure(out, nodes, kIndent);
  out += "PARAMETERS\n";
  const HingeParams d;
  for (const Module& m : robot.modules()) {
    const HingeParams& p = m.params;
    if (p.init_angle_deg != d.init_angle_deg)
      out += std::string(kIndent) + call_text(m.name, ParamCall::Function::InitAngle, {p.init_angle_deg}) + "\n";
    if (p.powered != d.powered || p.lo_stop_deg != d.lo_stop_deg || p.hi_stop_deg != d.hi_stop_deg ||
        p.fmax != d.fmax || p.amplitude_deg != d.amplitude_deg || p.frequency_hz != d.frequency_hz ||
        p.phase_deg != d.phase_deg)
      out += std::string(kIndent) +
             call_text(m.name, ParamCall::Function::Powered,
                       {p.powered ? 1.0 : 0.0, p.lo_stop_deg, p.hi_stop_deg, p.fmax, p.amplitude_deg, p.frequency_hz,
                        p.phase_deg}) +
             "\n";
    if (p.soft != d.soft || p.spring != d.spring || p.damping != d.damping)
      out += std::string(kIndent) +
             call_text(m.name, ParamCall::Function::Soft, {p.soft ? 1.0 : 0.0, p.spring, p.damping}) + "\n";
    if (p.cpg_coupling != d.cpg_coupling || p.cpg_phase_bias_deg != d.cpg_phase_bias_deg ||
        p.cpg_feedback != d.cpg_feedback)
      out += std::string(kIndent) +
             call_text(m.name, ParamCall::Function::Cpg, {p.cpg_coupling, p.cpg_phase_bias_deg, p.cpg_feedback}) +
             "\n";
    if (p.neuron_tau_s != d.neuron_tau_s || p.neuron_bias != d.neuron_bias || p.neuron_weights != d.neuron_weights) {
      std::vector<double> args = {p.neuron_tau_s, p.neuron_bias};
      args.insert(args.end(), p.neuron_weights.begin(), p.neuron_weights.end());
      out += std::string(kIndent) + call_text(m.name, ParamCall::Function::Neuron, args) + "\n";
    }
  }
  return out;
}

ScriptSpec script_with_overrides(const ScriptSpec& script, const RobotSpec& before, const RobotSpec& after) {
  ScriptSpec out = script;
  for (std::size_t i = 0; i < after.size(); ++i) {
    const HingeParams& a = after[i].params;
    const HingeParams& b = before[i].params;
    if (a.init_angle_deg != b.init_angle_deg) {
      ParamCall c;
      c.target = after[i].name;
      c.function = ParamCall::Function::InitAngle;
      c.args = {a.init_angle_deg};
      out.main.params.push_back(c);
    }
    if (a.phase_deg != b.phase_deg || a.amplitude_deg != b.amplitude_deg || a.frequency_hz != b.frequency_hz ||
        a.lo_stop_deg != b.lo_stop_deg || a.hi_stop_deg != b.hi_stop_deg || a.fmax != b.fmax) {
      ParamCall c;
      c.target = after[i].name;
      c.function = ParamCall::Function::Powered;
      c.args = {a.powered ? 1.0 : 0.0, a.lo_stop_deg, a.hi_stop_deg, a.fmax, a.amplitude_deg, a.frequency_hz,
                a.phase_deg};
      out.main.params.push_back(c);
    }
  }
  return out;
}

}  // namespace adam
