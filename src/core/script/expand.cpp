// Expansion of body parts into one robot (docs/script.md, "Structure and body parts").
//
// Each use of a part copies it; its modules are renamed `<module>__<part><n>`, n counting
// the part's uses from 1 over the whole expansion, depth first in text order, names
// growing inside out. The size of the expansion is computed per part before anything is
// copied, so an exponential "body-part bomb" is refused at once. The expansion itself
// walks an explicit stack: no recursion, whatever the nesting.
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unordered_map>
#include <unordered_set>

#include "adam/script.hpp"

namespace adam {
namespace {

[[noreturn]] void fail(const SourceLocation& loc, const std::string& message) { throw ParseError(loc, message); }

/// Edit distance of two names (insertions, deletions, substitutions).
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

/// What to suggest for a name no module has, from the expanded `names`: the expansions of
/// its base name (the part before "__": "H_leg" for "H_leg__leg2", which a body part copies
/// as H_leg__leg1, H_leg__leg2, ...), else the nearest name. Empty when nothing is close.
std::string suggest_module(const std::string& name, const std::vector<std::string>& names) {
  const std::string base = name.substr(0, name.find("__"));
  std::vector<std::string> copies;
  for (const std::string& n : names)
    if (n != name && n.size() > base.size() + 2 && n.compare(0, base.size() + 2, base + "__") == 0) copies.push_back(n);
  std::sort(copies.begin(), copies.end());
  if (!copies.empty()) {
    std::string out = " (did you mean " + copies.front() + "?";
    if (copies.size() > 1) {
      out += " the copies of " + base + " are";
      for (std::size_t i = 0; i < copies.size() && i < 8; ++i) out += (i ? ", " : " ") + copies[i];
      if (copies.size() > 8) out += " and " + std::to_string(copies.size() - 8) + " more";
    }
    return out + "; docs/script.md, \"Structure and body parts\")";
  }
  // Short names (Ha, Hb) are all one edit apart: no nearest name for them.
  if (name.size() < 4) return {};
  std::string best;
  std::size_t best_d = std::max<std::size_t>(1, name.size() / 4) + 1;
  for (const std::string& n : names) {
    const std::size_t d = edit_distance(name, n);
    if (d < best_d || (d == best_d && !best.empty() && n < best)) {
      best_d = d;
      best = n;
    }
  }
  return best.empty() ? std::string() : " (did you mean " + best + "?)";
}

/// One function call's effect on a module's parameters.
void apply(HingeParams& p, const ParamCall& c) {
  switch (c.function) {
    case ParamCall::Function::InitAngle:
      p.init_angle_deg = c.args.at(0);
      break;
    case ParamCall::Function::Powered:
      p.powered = c.args.at(0) != 0;
      p.lo_stop_deg = std::fabs(c.args.at(1));
      p.hi_stop_deg = std::fabs(c.args.at(2));
      p.fmax = c.args.at(3);
      p.amplitude_deg = c.args.at(4);
      p.frequency_hz = c.args.at(5);
      p.phase_deg = c.args.at(6);
      break;
    case ParamCall::Function::Soft:
      p.soft = c.args.at(0) != 0;
      p.spring = c.args.at(1);
      p.damping = c.args.at(2);
      break;
    case ParamCall::Function::Cpg:
      p.cpg_coupling = c.args.at(0);
      p.cpg_phase_bias_deg = c.args.at(1);
      p.cpg_feedback = c.args.at(2);
      break;
    case ParamCall::Function::Neuron:
      p.neuron_tau_s = c.args.at(0);
      p.neuron_bias = c.args.at(1);
      for (int k = 0; k < kNeuronInputs; ++k) p.neuron_weights[static_cast<std::size_t>(k)] = c.args.at(2 + k);
      break;
  }
}

std::size_t arity(ParamCall::Function f) {
  switch (f) {
    case ParamCall::Function::InitAngle: return 1;
    case ParamCall::Function::Powered: return 7;
    case ParamCall::Function::Soft: return 3;
    case ParamCall::Function::Cpg: return 3;
    case ParamCall::Function::Neuron: return 2 + kNeuronInputs;
  }
  return 0;
}

struct Instance {
  int part = -1;          ///< index into script.parts, -1 for the main section
  int parent = -1;        ///< enclosing instance
  std::string suffix;     ///< "__leg1": appended to every module created inside
  std::vector<int> node_module;  ///< global module index of each node (head module for part uses)
  // Where the instance's head attaches (from the use site).
  int attach_parent = -1;
  Face attach_at = kDefaultAtFace, attach_with = kDefaultWithFace;
  Orientation attach_orient = Orientation::N;
  SourceLocation use_loc;
  std::size_t next_node = 0;
};


/// Per section: names unique, part uses resolved, faces of the section's own nodes, settings
/// naming the section's own modules, argument counts. Sizes saturate above the limit.
class SectionCheck {
 public:
  SectionCheck(const ScriptSpec& script, const ScriptLimits& limits) : m_cap(limits.max_modules + 1) {
    const int nparts = static_cast<int>(script.parts.size());
    for (int i = 0; i < nparts; ++i) {
      const BodyPartSpec& p = script.parts[i];
      auto [it, fresh] = m_part_index.emplace(p.name, i);
      if (!fresh)
        fail(p.loc, "duplicate body part '" + p.name + "' (first declared at " + script.parts[it->second].loc.str() + ")");
    }
    m_size.assign(nparts, 0);
  }

  /// Checks section `sec` (part `self`, -1 for the main section), whose uses of parts must
  /// have been checked before: sets `use` (the part index of each node, -1 for modules) and
  /// returns the number of modules the section expands to (at most the limit + 1).
  std::size_t check(const BodyPartSpec& sec, int self, std::vector<int>& use) {
    if (sec.nodes.empty()) fail(sec.loc, "expected a structure with at least one module");
    std::unordered_map<std::string, const NodeSpec*> names;
    std::vector<std::uint16_t> used(sec.nodes.size(), 0);
    std::size_t total = 0;
    use.assign(sec.nodes.size(), -1);
    for (std::size_t i = 0; i < sec.nodes.size(); ++i) {
      const NodeSpec& n = sec.nodes[i];
      if (n.parent >= static_cast<int>(i) || (i > 0 && n.parent < 0) || (i == 0 && n.parent != -1))
        fail(n.loc, "internal: node '" + n.name + "' has an invalid parent");
      if (n.at < 0 || n.at >= kFaceCount || n.with < 0 || n.with >= kFaceCount)
        fail(n.loc, "position out of range for '" + n.name + "': expected P0..P9");
      if (n.is_part) {
        auto it = m_part_index.find(n.name);
        if (it == m_part_index.end()) fail(n.loc, "unknown body part '" + n.name + "'");
        if (it->second == self) fail(n.loc, "body part '" + n.name + "' uses itself");
        if (self >= 0 && it->second > self) fail(n.loc, "body part '" + n.name + "' is used before it is declared");
        use[i] = it->second;
        total = std::min(m_cap, total + m_size[it->second]);
      } else {
        auto [it, fresh] = names.emplace(n.name, &n);
        if (!fresh) fail(n.loc, "duplicate identifier '" + n.name + "' (first at " + it->second->loc.str() + ")");
        total = std::min(m_cap, total + 1);
      }
      if (n.parent >= 0) {
        const NodeSpec& p = sec.nodes[n.parent];
        const std::uint16_t bit = static_cast<std::uint16_t>(1u << n.at);
        if ((used[n.parent] & bit) || (p.parent >= 0 && p.with == n.at))
          fail(n.loc, "face P" + std::to_string(n.at) + " of '" + p.name + "' is already used");
        used[n.parent] |= bit;
      }
    }
    check_settings(sec, self, names);
    if (self >= 0) m_size[self] = total;
    return total;
  }

 private:
  void check_settings(const BodyPartSpec& sec, int self,
                      const std::unordered_map<std::string, const NodeSpec*>& names) const {
    for (const ParamCall& c : sec.params) {
      if (c.args.size() != arity(c.function)) fail(c.loc, "internal: wrong number of arguments");
      if (c.target != "H" && self >= 0 && !names.count(c.target))
        fail(c.loc, "unknown module '" + c.target + "' in body part '" + sec.name + "'" +
                        suggest_module(c.target, [&] {
                          std::vector<std::string> v;
                          for (const auto& [k, node] : names) v.push_back(k);
                          return v;
                        }()));
    }
  }

  const std::size_t m_cap;
  std::unordered_map<std::string, int> m_part_index;
  std::vector<std::size_t> m_size;  ///< modules of each part's expansion (saturated)
};

/// The last node of each part's head chain (following the non-limb children from the head).
std::vector<int> chain_tails(const ScriptSpec& script) {
  const int nparts = static_cast<int>(script.parts.size());
  std::vector<int> tail(nparts, 0);
  for (int i = 0; i < nparts; ++i) {
    const auto& nodes = script.parts[i].nodes;
    for (std::size_t k = 1; k < nodes.size(); ++k)
      if (!nodes[k].is_limb && nodes[k].parent == tail[i]) tail[i] = static_cast<int>(k);
  }
  return tail;
}

/// The modules of the expansion, and the instance (part use) that made each.
struct Expansion {
  std::vector<Module> modules;
  std::vector<int> module_instance;  ///< instance that created each module
  std::vector<Instance> instances;   ///< [0]: the main section
};

/// Where a node attaches: a section's head takes the use site's attachment.
struct Attachment {
  int parent = -1;
  Face at = kDefaultAtFace, with = kDefaultWithFace;
  Orientation orient = Orientation::N;
  SourceLocation where;
};

class Expander {
 public:
  Expander(const ScriptSpec& script, const std::vector<std::vector<int>>& resolved, std::size_t total)
      : m_script(script), m_resolved(resolved), m_tail(chain_tails(script)), m_use_count(script.parts.size(), 0) {
    m_x.modules.reserve(total);
  }

  /// Expansion, depth first in text order, on an explicit stack.
  Expansion run() {
    const int nparts = static_cast<int>(m_script.parts.size());
    std::vector<Instance>& instances = m_x.instances;
    instances.push_back(Instance{});
    instances[0].node_module.assign(m_script.main.nodes.size(), -1);
    std::vector<int> stack{0};
    while (!stack.empty()) {
      Instance& inst = instances[stack.back()];
      const int inst_id = stack.back();
      const BodyPartSpec& sec = inst.part < 0 ? m_script.main : m_script.parts[inst.part];
      const std::vector<int>& use = m_resolved[inst.part < 0 ? nparts : inst.part];
      if (inst.next_node >= sec.nodes.size()) {
        stack.pop_back();
        if (!stack.empty()) {
          // What follows a part use (its limbs, the chain) hangs from the part's chain tail.
          Instance& outer = instances[stack.back()];
          outer.node_module[outer.next_node - 1] = inst.node_module[m_tail[inst.part]];
        }
        continue;
      }
      const std::size_t k = inst.next_node++;
      const NodeSpec& n = sec.nodes[k];
      const Attachment a = attachment(inst, n, k);
      if (n.is_part) {
        instances.push_back(use_of(use[k], inst_id, a));  // invalidates `inst`
        stack.push_back(static_cast<int>(instances.size()) - 1);
        continue;
      }
      add_module(n, inst_id, a);
      instances[inst_id].node_module[k] = static_cast<int>(m_x.modules.size()) - 1;
    }
    return std::move(m_x);
  }

 private:
  Attachment attachment(const Instance& inst, const NodeSpec& n, std::size_t k) const {
    Attachment a;
    a.at = n.at;
    a.with = n.with;
    a.orient = n.orient;
    a.where = n.loc;
    if (k == 0) {
      a.parent = inst.attach_parent;
      a.at = inst.attach_at;
      a.with = inst.attach_with;
      a.orient = inst.attach_orient;
      if (inst.part >= 0) a.where = inst.use_loc;
    } else {
      a.parent = inst.node_module[n.parent];
    }
    return a;
  }

  /// The instance of a use of part `pi` inside instance `outer`, attached at `a`.
  Instance use_of(int pi, int outer, const Attachment& a) {
    Instance child;
    child.part = pi;
    child.parent = outer;
    child.suffix = "__" + m_script.parts[pi].name + std::to_string(++m_use_count[pi]);
    child.node_module.assign(m_script.parts[pi].nodes.size(), -1);
    child.attach_parent = a.parent;
    child.attach_at = a.at;
    child.attach_with = a.with;
    child.attach_orient = a.orient;
    child.use_loc = a.where;
    return child;
  }

  void add_module(const NodeSpec& n, int inst_id, const Attachment& a) {
    const std::vector<Instance>& instances = m_x.instances;
    if (a.parent >= 0) {
      const std::uint16_t bit = static_cast<std::uint16_t>(1u << a.at);
      if (m_used[a.parent] & bit)
        fail(a.where, "face P" + std::to_string(a.at) + " of module '" + m_x.modules[a.parent].name + "' is already used");
      m_used[a.parent] |= bit;
    }
    Module m;
    m.name = n.name;
    for (int i = inst_id; i > 0; i = instances[i].parent) m.name += instances[i].suffix;
    m.parent = a.parent;
    m.at = a.parent >= 0 ? a.at : kDefaultAtFace;
    m.with = a.parent >= 0 ? a.with : kDefaultWithFace;
    m.orient = a.parent >= 0 ? a.orient : Orientation::N;
    m.loc = n.loc;
    for (int i = inst_id; i > 0; i = instances[i].parent) m.uses.insert(m.uses.begin(), instances[i].use_loc);
    m_x.modules.push_back(std::move(m));
    m_used.push_back(a.parent >= 0 ? static_cast<std::uint16_t>(1u << a.with) : 0);
    m_x.module_instance.push_back(inst_id);
  }

  const ScriptSpec& m_script;
  const std::vector<std::vector<int>>& m_resolved;
  const std::vector<int> m_tail;
  std::vector<int> m_use_count;
  std::vector<std::uint16_t> m_used;  ///< faces in use per module
  Expansion m_x;
};

/// Names unique over the whole expansion: name -> module index.
std::unordered_map<std::string, int> unique_names(const std::vector<Module>& modules) {
  std::unordered_map<std::string, int> lookup;
  for (std::size_t i = 0; i < modules.size(); ++i) {
    auto [it, fresh] = lookup.emplace(modules[i].name, static_cast<int>(i));
    if (!fresh)
      fail(modules[i].loc, "module name '" + modules[i].name + "' of the expansion collides with the module at " +
                               modules[it->second].loc.str());
  }
  return lookup;
}

/// Parameters: built-in < main H. < part H. (outer to inner) < part settings < main settings.
void assign_params(const ScriptSpec& script, Expansion& x) {
  std::vector<Module>& modules = x.modules;
  const std::vector<Instance>& instances = x.instances;
  const std::unordered_map<std::string, int> lookup = unique_names(modules);
  for (const ParamCall& c : script.main.params)
    if (c.target != "H" && !lookup.count(c.target)) {
      std::vector<std::string> names;
      names.reserve(modules.size());
      for (const Module& m : modules) names.push_back(m.name);
      fail(c.loc, "unknown module '" + c.target + "'" + suggest_module(c.target, names));
    }
  for (std::size_t i = 0; i < modules.size(); ++i) {
    HingeParams p;
    for (const ParamCall& c : script.main.params)
      if (c.target == "H") apply(p, c);
    std::vector<int> chain;  // instances from innermost to outermost (main excluded)
    for (int j = x.module_instance[i]; j > 0; j = instances[j].parent) chain.push_back(j);
    for (auto it = chain.rbegin(); it != chain.rend(); ++it)
      for (const ParamCall& c : script.parts[instances[*it].part].params)
        if (c.target == "H") apply(p, c);
    if (!chain.empty()) {
      const Instance& inner = instances[chain.front()];
      const std::string local = modules[i].name.substr(
          0, modules[i].name.size() - [&] {
            std::size_t n = 0;
            for (int j : chain) n += instances[j].suffix.size();
            return n;
          }());
      for (const ParamCall& c : script.parts[inner.part].params)
        if (c.target == local) apply(p, c);
    }
    for (const ParamCall& c : script.main.params)
      if (c.target == modules[i].name) apply(p, c);
    const std::string bad = check_params(p);
    if (!bad.empty()) fail(modules[i].loc, "module '" + modules[i].name + "': " + bad);
    modules[i].params = p;
  }
}

}  // namespace

std::string check_params(const HingeParams& p) {
  auto out = [](const char* what, double v, double lo, double hi) -> std::string {
    if (std::isfinite(v) && v >= lo && v <= hi) return {};
    return std::string(what) + " " + format_number(v) + " is out of range [" + format_number(lo) + ", " +
           format_number(hi) + "]";
  };
  for (const std::string& m : {out("initial angle", p.init_angle_deg, -150, 150),
                               out("low stop", p.lo_stop_deg, 0, 150), out("high stop", p.hi_stop_deg, 0, 150),
                               out("maximal force", p.fmax, 0, 10000), out("amplitude", p.amplitude_deg, 0, 180),
                               out("frequency", p.frequency_hz, 0, 100), out("phase", p.phase_deg, -360, 360),
                               out("spring constant", p.spring, 0, 100000),
                               out("damping constant", p.damping, 0, 100000),
                               out("coupling", p.cpg_coupling, 0, 100),
                               out("phase bias", p.cpg_phase_bias_deg, -360, 360),
                               out("feedback gain", p.cpg_feedback, -100, 100),
                               out("time constant", p.neuron_tau_s, 0.01, 10), out("bias", p.neuron_bias, -10, 10)})
    if (!m.empty()) return m;
  for (double w : p.neuron_weights)
    if (const std::string m = out("weight", w, -10, 10); !m.empty()) return m;
  return {};
}

RobotSpec expand(const ScriptSpec& script, const ScriptLimits& limits) {
  const int nparts = static_cast<int>(script.parts.size());
  SectionCheck sections(script, limits);
  std::vector<std::vector<int>> resolved(nparts + 1);  // part index of each node (-1 for modules)
  for (int i = 0; i < nparts; ++i) sections.check(script.parts[i], i, resolved[i]);
  const std::size_t total = sections.check(script.main, -1, resolved[nparts]);
  if (total > limits.max_modules)
    fail(script.main.loc, "the robot expands to more than " + std::to_string(limits.max_modules) +
                              " modules (the limit); body parts used too often?");
  Expansion x = Expander(script, resolved, total).run();
  assign_params(script, x);
  std::array<double, 3> orientation{0, 0, 0};
  if (script.head_orientation_deg) orientation = *script.head_orientation_deg;
  RobotSpec robot = RobotSpec::from_modules(std::move(x.modules), orientation);
  if (script.controller) robot.set_controller(*script.controller);
  return robot;
}

std::string ScriptWarning::str() const {
  const std::string where = loc.str();
  return (where.empty() ? std::string() : where + ": ") + "warning: " + message;
}

std::vector<ScriptWarning> robot_warnings(const RobotSpec& robot) {
  std::vector<ScriptWarning> out;
  for (const Module& m : robot.modules())
    if (m.params.powered && m.params.soft)
      out.push_back({m.loc, m.name,
                     "module '" + m.name +
                         "' is both powered and soft: powered wins (the motor drives it; its spring and damping are "
                         "ignored)"});
  return out;
}

std::string read_script_file(const std::string& path, std::size_t max_bytes) {
  const SourceLocation where{path, 0, 0};
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status))
    throw ParseError(where, "cannot open the file: " +
                                (ec ? ec.message() : std::string(std::strerror(ENOENT))));
  if (std::filesystem::is_directory(status))
    throw ParseError(where, "cannot read the file: it is a directory, not an Adam script");
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw ParseError(where, "cannot open the file" + (errno ? ": " + std::string(std::strerror(errno)) : std::string()));
  std::string text;
  char buf[65536];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    text.append(buf, static_cast<std::size_t>(in.gcount()));
    if (text.size() > max_bytes)
      throw ParseError(SourceLocation{path, 0, 0},
                       "the file is larger than the limit of " + std::to_string(max_bytes) + " bytes");
  }
  if (in.bad())
    throw ParseError(where, "cannot read the file" + (errno ? ": " + std::string(std::strerror(errno)) : std::string()));
  return text;
}

RobotSpec load_robot(const std::string& path, const ParseOptions& options) {
  return parse_robot(read_script_file(path, options.limits.max_file_bytes), path, options);
}

}  // namespace adam
