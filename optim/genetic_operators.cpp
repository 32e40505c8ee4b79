#include "adam/genetic_operators.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <unordered_set>
#include <utility>
#include <vector>

#include "adam/validation.hpp"

namespace adam {
namespace {

using NameSet = std::unordered_set<std::string>;

std::string fresh_name(const NameSet& names, std::uint64_t& counter) {
  for (;;) {
    std::string n = "H" + std::to_string(counter++);
    if (!names.count(n)) return n;
  }
}

double draw(Rng& rng, const Interval& r) { return rng.uniform(r.lo, r.hi); }

/// Draws the closed-loop genes `controller` reads (none for the sine, which draws nothing).
void draw_controller_genes(HingeParams& p, Rng& rng, const OperatorOptions& o, ControllerKind controller) {
  const GeneRanges& r = o.ranges;
  if (controller == ControllerKind::Cpg) {
    p.cpg_coupling = draw(rng, r.coupling);
    p.cpg_phase_bias_deg = draw(rng, r.phase_bias_deg);
    p.cpg_feedback = draw(rng, r.feedback);
  } else if (controller == ControllerKind::Neural) {
    p.neuron_tau_s = draw(rng, r.tau_s);
    p.neuron_bias = draw(rng, r.bias);
    for (double& w : p.neuron_weights) w = draw(rng, r.weight);
  }
}

/// Draws the numbers of a powered hinge as at initialisation (and sets the flag).
void draw_powered(HingeParams& p, Rng& rng, const OperatorOptions& o, ControllerKind controller) {
  p.powered = true;
  p.lo_stop_deg = draw(rng, o.ranges.stop_deg);
  p.hi_stop_deg = draw(rng, o.ranges.stop_deg);
  p.fmax = draw(rng, o.ranges.fmax);
  p.amplitude_deg = draw(rng, o.ranges.amplitude_deg);
  p.frequency_hz = o.init.frequency_hz;
  const int step = std::max(1, o.init.phase_step_deg);
  p.phase_deg = static_cast<double>(step * rng.below(std::max(1, 360 / step)));
  draw_controller_genes(p, rng, o, controller);
}

void reset_powered(HingeParams& p) {
  const HingeParams d;
  p.powered = false;
  p.lo_stop_deg = d.lo_stop_deg;
  p.hi_stop_deg = d.hi_stop_deg;
  p.fmax = d.fmax;
  p.amplitude_deg = d.amplitude_deg;
  p.frequency_hz = d.frequency_hz;
  p.phase_deg = d.phase_deg;
  p.cpg_coupling = d.cpg_coupling;
  p.cpg_phase_bias_deg = d.cpg_phase_bias_deg;
  p.cpg_feedback = d.cpg_feedback;
  p.neuron_tau_s = d.neuron_tau_s;
  p.neuron_bias = d.neuron_bias;
  p.neuron_weights = d.neuron_weights;
}

/// `r` with `controller`: every operator's child keeps its (mother's, base's) controller.
RobotSpec with_controller(RobotSpec r, ControllerKind controller) {
  r.set_controller(controller);
  return r;
}

void draw_soft(HingeParams& p, Rng& rng, const OperatorOptions& o) {
  p.soft = true;
  p.spring = draw(rng, o.ranges.spring);
  p.damping = draw(rng, o.ranges.damping);
}

void reset_soft(HingeParams& p) {
  p.soft = false;
  p.spring = 0.0;
  p.damping = 0.0;
}

double draw_init_angle(Rng& rng, const OperatorOptions& o) {
  return rng.bernoulli(o.init.p_zero_angle) ? 0.0 : draw(rng, o.ranges.init_angle_deg);
}

/// Mutates the parameters of one hinge of a robot with `controller`; returns true when they changed.
bool mutate_params(HingeParams& p, Rng& rng, const OperatorOptions& o, ControllerKind controller) {
  const GeneMask& m = o.mask;
  const double rate = o.mutation_rate;
  const HingeParams before = p;
  auto redraw = [&](bool evolves, double& v, const Interval& r) {
    if (evolves && rng.bernoulli(rate)) v = draw(rng, r);
  };
  redraw(m.init_angle, p.init_angle_deg, o.ranges.init_angle_deg);
  if (m.powered && rng.bernoulli(rate)) {
    if (p.powered) reset_powered(p);
    else draw_powered(p, rng, o, controller);
  }
  if (p.powered) {
    redraw(m.stops, p.lo_stop_deg, o.ranges.stop_deg);
    redraw(m.stops, p.hi_stop_deg, o.ranges.stop_deg);
    redraw(m.fmax, p.fmax, o.ranges.fmax);
    redraw(m.amplitude, p.amplitude_deg, o.ranges.amplitude_deg);
    redraw(m.frequency, p.frequency_hz, o.ranges.frequency_hz);
    redraw(m.phase, p.phase_deg, o.ranges.phase_deg);
    // The genes the robot's controller reads (the sine reads none, and draws nothing here).
    if (controller == ControllerKind::Cpg) {
      redraw(m.coupling, p.cpg_coupling, o.ranges.coupling);
      redraw(m.phase_bias, p.cpg_phase_bias_deg, o.ranges.phase_bias_deg);
      redraw(m.feedback, p.cpg_feedback, o.ranges.feedback);
    } else if (controller == ControllerKind::Neural) {
      redraw(m.tau, p.neuron_tau_s, o.ranges.tau_s);
      redraw(m.bias, p.neuron_bias, o.ranges.bias);
      for (double& w : p.neuron_weights) redraw(m.weights, w, o.ranges.weight);
    }
  }
  if (m.soft && !p.powered && rng.bernoulli(rate)) {  // elasticity acts only on unpowered hinges
    if (p.soft) reset_soft(p);
    else draw_soft(p, rng, o);
  }
  if (p.soft && !p.powered) {
    redraw(m.spring, p.spring, o.ranges.spring);
    redraw(m.damping, p.damping, o.ranges.damping);
  }
  return !(p == before);
}

Face random_with_face(Rng& rng, const OperatorOptions& o) {
  if (rng.bernoulli(o.init.p_default_with)) return kDefaultWithFace;
  const int k = rng.below(kFaceCount - 1);  // one of the nine other faces
  return k < kDefaultWithFace ? k : k + 1;
}

Orientation random_orientation(Rng& rng, const OperatorOptions& o) {
  if (rng.bernoulli(o.init.p_default_orient)) return Orientation::N;
  return static_cast<Orientation>(1 + rng.below(3));
}

/// A robot under construction or mutation: modules in parent-before-child order, with the
/// faces in use per module (its own WITH face unless it is the head, and its children's AT
/// faces) and the names in use.
class EditTree {
 public:
  explicit EditTree(const RobotSpec& r) : m_mods(r.modules()), m_alive(r.size(), 1), m_used(r.size(), 0) {
    for (std::size_t i = 0; i < m_mods.size(); ++i) {
      m_names.insert(m_mods[i].name);
      if (i > 0) {
        m_used[i] |= bit(m_mods[i].with);
        m_used[static_cast<std::size_t>(m_mods[i].parent)] |= bit(m_mods[i].at);
      }
    }
    m_count = static_cast<int>(m_mods.size());
  }
  EditTree() = default;

  int size() const { return static_cast<int>(m_mods.size()); }
  int alive_count() const { return m_count; }
  bool alive(int i) const { return m_alive[static_cast<std::size_t>(i)] != 0; }
  Module& module(int i) { return m_mods[static_cast<std::size_t>(i)]; }
  bool face_free(int i, Face f) const { return !(m_used[static_cast<std::size_t>(i)] & bit(f)); }
  const NameSet& names() const { return m_names; }

  /// Free faces of module i, increasing, optionally excluding one.
  std::vector<Face> free_faces(int i, Face except = -1) const {
    std::vector<Face> out;
    for (Face f = 0; f < kFaceCount; ++f)
      if (f != except && face_free(i, f)) out.push_back(f);
    return out;
  }

  /// Adds a module (its name must be fresh) AT face `at` of `parent` (-1: the head).
  int add(Module m, int parent, Face at) {
    m.parent = parent;
    if (parent >= 0) {
      m.at = at;
      m_used[static_cast<std::size_t>(parent)] |= bit(at);
    } else {
      m.at = kDefaultAtFace;
      m.with = kDefaultWithFace;
      m.orient = Orientation::N;
    }
    m_names.insert(m.name);
    m_mods.push_back(std::move(m));
    m_alive.push_back(1);
    m_used.push_back(parent >= 0 ? bit(m_mods.back().with) : 0);
    ++m_count;
    return size() - 1;
  }

  /// Module attached AT face f of module i, or -1.
  int child_at(int i, Face f) const {
    for (int c = i + 1; c < size(); ++c)
      if (m_alive[static_cast<std::size_t>(c)] && m_mods[static_cast<std::size_t>(c)].parent == i &&
          m_mods[static_cast<std::size_t>(c)].at == f)
        return c;
    return -1;
  }
  bool has_child_at(int i, Face f) const { return child_at(i, f) >= 0; }

  /// Deletes the subtree rooted at c (c > 0).
  void remove_subtree(int c) {
    const Module& root = m_mods[static_cast<std::size_t>(c)];
    m_used[static_cast<std::size_t>(root.parent)] &= static_cast<std::uint16_t>(~bit(root.at));
    m_alive[static_cast<std::size_t>(c)] = 0;
    m_names.erase(root.name);
    --m_count;
    for (int j = c + 1; j < size(); ++j) {  // parents come before children
      const auto sj = static_cast<std::size_t>(j);
      if (m_alive[sj] && !m_alive[static_cast<std::size_t>(m_mods[sj].parent)]) {
        m_alive[sj] = 0;
        m_names.erase(m_mods[sj].name);
        --m_count;
      }
    }
  }

  /// Moves module i to face `at` of its parent.
  void move_at(int i, Face at) {
    Module& m = m_mods[static_cast<std::size_t>(i)];
    auto& pu = m_used[static_cast<std::size_t>(m.parent)];
    pu = static_cast<std::uint16_t>((pu & ~bit(m.at)) | bit(at));
    m.at = at;
  }
  /// Changes the WITH face of module i (i > 0).
  void move_with(int i, Face with) {
    Module& m = m_mods[static_cast<std::size_t>(i)];
    auto& u = m_used[static_cast<std::size_t>(i)];
    u = static_cast<std::uint16_t>((u & ~bit(m.with)) | bit(with));
    m.with = with;
  }

  RobotSpec build(const std::array<double, 3>& head_orientation) const {
    std::vector<int> index(m_mods.size(), -1);
    std::vector<Module> out;
    out.reserve(static_cast<std::size_t>(m_count));
    for (std::size_t i = 0; i < m_mods.size(); ++i) {
      if (!m_alive[i]) continue;
      index[i] = static_cast<int>(out.size());
      Module m = m_mods[i];
      m.parent = m.parent < 0 ? -1 : index[static_cast<std::size_t>(m.parent)];
      out.push_back(std::move(m));
    }
    return RobotSpec::from_modules(std::move(out), head_orientation);
  }

 private:
  static std::uint16_t bit(Face f) { return static_cast<std::uint16_t>(1u << f); }

  std::vector<Module> m_mods;
  std::vector<char> m_alive;
  std::vector<std::uint16_t> m_used;
  NameSet m_names;
  int m_count = 0;
};

Module new_module(Rng& rng, const OperatorOptions& o, const NameSet& names, std::uint64_t& counter,
                  ControllerKind controller) {
  Module m;
  m.name = fresh_name(names, counter);
  m.with = random_with_face(rng, o);
  m.orient = random_orientation(rng, o);
  m.params = random_hinge(rng, o, controller);
  return m;
}

/// Copies the closed-loop genes `mask` evolves from `from` to `to`.
void copy_masked_controller_genes(HingeParams& to, const HingeParams& from, const GeneMask& m) {
  if (m.coupling) to.cpg_coupling = from.cpg_coupling;
  if (m.phase_bias) to.cpg_phase_bias_deg = from.cpg_phase_bias_deg;
  if (m.feedback) to.cpg_feedback = from.cpg_feedback;
  if (m.tau) to.neuron_tau_s = from.neuron_tau_s;
  if (m.bias) to.neuron_bias = from.neuron_bias;
  if (m.weights) to.neuron_weights = from.neuron_weights;
}

/// Copies the fields `mask` evolves from `from` to `to` (a flag carries its numbers along).
void copy_masked(HingeParams& to, const HingeParams& from, const GeneMask& m) {
  if (m.init_angle) to.init_angle_deg = from.init_angle_deg;
  if (m.powered) {
    to.powered = from.powered;
    to.lo_stop_deg = from.lo_stop_deg;
    to.hi_stop_deg = from.hi_stop_deg;
    to.fmax = from.fmax;
    to.amplitude_deg = from.amplitude_deg;
    to.frequency_hz = from.frequency_hz;
    to.phase_deg = from.phase_deg;
    to.cpg_coupling = from.cpg_coupling;
    to.cpg_phase_bias_deg = from.cpg_phase_bias_deg;
    to.cpg_feedback = from.cpg_feedback;
    to.neuron_tau_s = from.neuron_tau_s;
    to.neuron_bias = from.neuron_bias;
    to.neuron_weights = from.neuron_weights;
  }
  if (m.stops) to.lo_stop_deg = from.lo_stop_deg, to.hi_stop_deg = from.hi_stop_deg;
  if (m.fmax) to.fmax = from.fmax;
  if (m.amplitude) to.amplitude_deg = from.amplitude_deg;
  if (m.frequency) to.frequency_hz = from.frequency_hz;
  if (m.phase) to.phase_deg = from.phase_deg;
  if (m.soft) to.soft = from.soft, to.spring = from.spring, to.damping = from.damping;
  if (m.spring) to.spring = from.spring;
  if (m.damping) to.damping = from.damping;
  copy_masked_controller_genes(to, from, m);
}

constexpr int kMaskFields = 16;
constexpr const char* kMaskNames[kMaskFields] = {"init_angle", "powered", "stops",    "fmax",       "amplitude", "frequency",
                                                 "phase",      "soft",    "spring",   "damping",    "coupling",  "phase_bias",
                                                 "feedback",   "tau",     "bias",     "weights"};

bool* mask_field(GeneMask& m, int k) {
  bool* fields[kMaskFields] = {&m.init_angle, &m.powered, &m.stops,  &m.fmax,     &m.amplitude, &m.frequency,
                               &m.phase,      &m.soft,    &m.spring, &m.damping,  &m.coupling,  &m.phase_bias,
                               &m.feedback,   &m.tau,     &m.bias,   &m.weights};
  return fields[k];
}

/// The mask's field of a refinement parameter.
bool* tuned_field(GeneMask& m, TunedParam p) {
  switch (p) {
    case TunedParam::InitAngle: return &m.init_angle;
    case TunedParam::LoStop:
    case TunedParam::HiStop: return &m.stops;
    case TunedParam::Fmax: return &m.fmax;
    case TunedParam::Amplitude: return &m.amplitude;
    case TunedParam::Frequency: return &m.frequency;
    case TunedParam::Phase: return &m.phase;
    case TunedParam::Coupling: return &m.coupling;
    case TunedParam::PhaseBias: return &m.phase_bias;
    case TunedParam::Feedback: return &m.feedback;
    case TunedParam::Tau: return &m.tau;
    case TunedParam::Bias: return &m.bias;
    case TunedParam::Weight: return &m.weights;
  }
  throw std::invalid_argument("unknown tuned parameter");
}

}  // namespace

GeneMask GeneMask::parameters_only(const std::string& list) {
  GeneMask m;
  m.structure = false;
  for (int k = 0; k < kMaskFields; ++k) *mask_field(m, k) = false;
  std::stringstream ss(list);
  std::string item;
  int n = 0;
  while (std::getline(ss, item, ',')) {
    item.erase(0, item.find_first_not_of(" \t"));
    item.erase(item.find_last_not_of(" \t") + 1);
    if (item.empty()) continue;
    int found = -1;
    for (int k = 0; k < kMaskFields; ++k)
      if (item == kMaskNames[k]) found = k;
    if (found < 0) {
      std::string all;
      for (int k = 0; k < kMaskFields; ++k) all += (k ? ", " : "") + std::string(kMaskNames[k]);
      throw std::invalid_argument("unknown parameter '" + item + "', expected one of " + all);
    }
    *mask_field(m, found) = true;
    ++n;
  }
  if (n == 0) throw std::invalid_argument("expected at least one parameter name, got '" + list + "'");
  return m;
}

GeneMask GeneMask::parameters_only(const std::vector<TunedParam>& params) {
  if (params.empty()) throw std::invalid_argument("expected at least one parameter, got none");
  GeneMask m;
  m.structure = false;
  for (int k = 0; k < kMaskFields; ++k) *mask_field(m, k) = false;
  for (TunedParam p : params) *tuned_field(m, p) = true;
  return m;
}

std::string GeneMask::to_string() const {
  if (*this == GeneMask{}) return "all";
  GeneMask copy = *this;
  std::string out;
  for (int k = 0; k < kMaskFields; ++k)
    if (*mask_field(copy, k)) out += (out.empty() ? "" : ",") + std::string(kMaskNames[k]);
  return out;
}

std::string fresh_module_name(const RobotSpec& robot, std::uint64_t& counter) {
  for (;;) {
    std::string n = "H" + std::to_string(counter++);
    if (robot.find(n) < 0) return n;
  }
}

HingeParams random_hinge(Rng& rng, const OperatorOptions& o, ControllerKind controller) {
  HingeParams p;
  p.init_angle_deg = draw_init_angle(rng, o);
  const double u = rng.uniform01();
  if (u < o.init.p_rigid) {
    // rigid
  } else if (u < o.init.p_rigid + o.init.p_powered) {
    draw_powered(p, rng, o, controller);
  } else {
    draw_soft(p, rng, o);
  }
  return p;
}

RobotSpec random_robot(Rng& rng, const OperatorOptions& o, std::uint64_t& counter) {
  EditTree t;
  std::vector<int> depth;
  const ControllerKind c = o.init.controller;
  t.add(new_module(rng, o, t.names(), counter, c), -1, kDefaultAtFace);
  depth.push_back(0);
  for (int i = 0; i < t.size(); ++i) {  // breadth first: new modules are appended
    if (depth[static_cast<std::size_t>(i)] >= o.init.max_depth) continue;
    const int d = depth[static_cast<std::size_t>(i)] + 1;
    if (rng.bernoulli(o.init.p_chain) && t.face_free(i, kDefaultAtFace) && t.alive_count() < o.max_modules) {
      t.add(new_module(rng, o, t.names(), counter, c), i, kDefaultAtFace);
      depth.push_back(d);
    }
    for (int l = 0; l < o.init.max_limbs; ++l) {
      if (!rng.bernoulli(o.init.p_limb) || t.alive_count() >= o.max_modules) continue;
      const std::vector<Face> free = t.free_faces(i, kDefaultAtFace);
      if (free.empty()) break;
      const Face f = free[static_cast<std::size_t>(rng.below(static_cast<int>(free.size())))];
      t.add(new_module(rng, o, t.names(), counter, c), i, f);
      depth.push_back(d);
    }
  }
  return with_controller(t.build({0, 0, 0}), c);
}

RobotSpec randomize_parameters(const RobotSpec& base, Rng& rng, const OperatorOptions& o) {
  const GeneMask& m = o.mask;
  std::vector<Module> mods = base.modules();
  for (Module& mod : mods) {
    HingeParams& p = mod.params;
    if (m.init_angle) p.init_angle_deg = draw_init_angle(rng, o);
    if (m.powered) {
      if (rng.bernoulli(o.init.p_powered)) draw_powered(p, rng, o, base.controller());
      else reset_powered(p);
    }
    if (m.soft) {
      if (rng.bernoulli(1.0 - o.init.p_rigid - o.init.p_powered)) draw_soft(p, rng, o);
      else reset_soft(p);
    }
    if (p.powered) {
      if (m.stops) p.lo_stop_deg = draw(rng, o.ranges.stop_deg), p.hi_stop_deg = draw(rng, o.ranges.stop_deg);
      if (m.fmax) p.fmax = draw(rng, o.ranges.fmax);
      if (m.amplitude) p.amplitude_deg = draw(rng, o.ranges.amplitude_deg);
      if (m.frequency) p.frequency_hz = o.init.frequency_hz;
      if (m.phase) {
        const int step = std::max(1, o.init.phase_step_deg);
        p.phase_deg = static_cast<double>(step * rng.below(std::max(1, 360 / step)));
      }
    }
    if (p.powered && !m.powered) {  // the genes the mask evolves, as draw_powered draws them
      HingeParams g = p;
      draw_controller_genes(g, rng, o, base.controller());
      copy_masked_controller_genes(p, g, m);
    }
    if (p.soft && !p.powered) {
      if (m.spring) p.spring = draw(rng, o.ranges.spring);
      if (m.damping) p.damping = draw(rng, o.ranges.damping);
    }
  }
  return with_controller(RobotSpec::from_modules(std::move(mods), base.head_orientation_deg()), base.controller());
}

bool mutate(RobotSpec& robot, Rng& rng, const OperatorOptions& o, std::uint64_t& counter) {
  if (robot.empty()) return false;
  const double rate = o.mutation_rate;
  if (!o.mask.structure) {
    bool changed = false;
    for (std::size_t i = 0; i < robot.size(); ++i) changed |= mutate_params(robot.params(i), rng, o, robot.controller());
    return changed;
  }
  EditTree t(robot);
  bool changed = false;
  const int n0 = t.size();
  for (int i = 0; i < n0; ++i) {
    if (!t.alive(i)) continue;
    changed |= mutate_params(t.module(i).params, rng, o, robot.controller());
    if (i > 0) {
      if (rng.bernoulli(rate)) {  // AT face: another free face of the parent
        const Module& m = t.module(i);
        const std::vector<Face> free = t.free_faces(m.parent);
        if (!free.empty()) {
          t.move_at(i, free[static_cast<std::size_t>(rng.below(static_cast<int>(free.size())))]);
          changed = true;
        }
      }
      if (rng.bernoulli(rate)) {  // WITH face: another face not carrying a child
        const std::vector<Face> free = t.free_faces(i);
        if (!free.empty()) {
          t.move_with(i, free[static_cast<std::size_t>(rng.below(static_cast<int>(free.size())))]);
          changed = true;
        }
      }
      if (rng.bernoulli(rate)) {  // orientation: one of the three others
        Module& m = t.module(i);
        m.orient = static_cast<Orientation>((static_cast<int>(m.orient) + 1 + rng.below(3)) % 4);
        changed = true;
      }
    }
    for (Face f = 0; f < kFaceCount; ++f) {  // every attachable face
      if (i > 0 && f == t.module(i).with) continue;
      if (!rng.bernoulli(rate)) continue;
      const int c = t.child_at(i, f);
      if (c >= 0) {
        t.remove_subtree(c);
        changed = true;
      } else if (t.alive_count() < o.max_modules) {
        t.add(new_module(rng, o, t.names(), counter, robot.controller()), i, f);
        changed = true;
      }
    }
  }
  if (changed) robot = with_controller(t.build(robot.head_orientation_deg()), robot.controller());
  return changed;
}

RobotSpec crossover(const RobotSpec& mother, const RobotSpec& father, Rng& rng, const OperatorOptions& o,
                    std::uint64_t& counter) {
  if (mother.empty() || father.empty())
    throw std::invalid_argument("crossover: expected two non-empty parents, got sizes " +
                                std::to_string(mother.size()) + " and " + std::to_string(father.size()));
  const int i = rng.below(static_cast<int>(mother.size()));
  if (!o.mask.structure) {
    if (!same_structure(mother, father))
      throw std::invalid_argument("crossover: a frozen structure expects parents of the same structure");
    std::vector<Module> mods = mother.modules();
    const int end = i + mother[static_cast<std::size_t>(i)].subtree_size;
    for (int k = i; k < end; ++k)
      copy_masked(mods[static_cast<std::size_t>(k)].params, father[static_cast<std::size_t>(k)].params, o.mask);
    return with_controller(RobotSpec::from_modules(std::move(mods), mother.head_orientation_deg()), mother.controller());
  }
  const int j = rng.below(static_cast<int>(father.size()));
  const Module& fj = father[static_cast<std::size_t>(j)];
  const int fend = j + fj.subtree_size;

  std::vector<Module> out;
  std::vector<int> index(mother.size(), -1);
  NameSet names;
  int parent = -1;
  Face at = kDefaultAtFace;
  if (i > 0) {
    const Module& mi = mother[static_cast<std::size_t>(i)];
    const int mend = i + mi.subtree_size;
    for (int k = 0; k < static_cast<int>(mother.size()); ++k) {
      if (k >= i && k < mend) continue;
      Module m = mother[static_cast<std::size_t>(k)];
      m.parent = m.parent < 0 ? -1 : index[static_cast<std::size_t>(m.parent)];
      index[static_cast<std::size_t>(k)] = static_cast<int>(out.size());
      names.insert(m.name);
      out.push_back(std::move(m));
    }
    parent = index[static_cast<std::size_t>(mi.parent)];
    at = mi.at;
  }
  const int offset = static_cast<int>(out.size());
  for (int k = j; k < fend; ++k) {
    Module m = father[static_cast<std::size_t>(k)];
    if (k == j) {
      m.parent = parent;
      m.at = at;
      if (parent < 0) {  // the father's subtree becomes the whole robot
        m.at = kDefaultAtFace;
        m.with = kDefaultWithFace;
        m.orient = Orientation::N;
      } else if (j == 0) {
        // The father's head had no WITH face of its own; give it a free one (P0 when free).
        std::uint16_t used = 0;
        for (int c : father.children(0)) used |= static_cast<std::uint16_t>(1u << father[static_cast<std::size_t>(c)].at);
        std::vector<Face> free;
        for (Face f = 0; f < kFaceCount; ++f)
          if (!(used & (1u << f))) free.push_back(f);
        if (free.empty()) return mother;  // a head with ten limbs cannot be attached anywhere
        m.with = (used & (1u << kDefaultWithFace)) ? free[static_cast<std::size_t>(rng.below(static_cast<int>(free.size())))]
                                                   : kDefaultWithFace;
      }
    } else {
      m.parent = m.parent - j + offset;
    }
    out.push_back(std::move(m));
  }
  // Father modules whose name the mother keeps are renamed.
  NameSet all = names;
  for (int k = offset; k < static_cast<int>(out.size()); ++k) all.insert(out[static_cast<std::size_t>(k)].name);
  for (int k = offset; k < static_cast<int>(out.size()); ++k) {
    Module& m = out[static_cast<std::size_t>(k)];
    if (names.count(m.name)) {
      m.name = fresh_name(all, counter);
      all.insert(m.name);
    }
  }
  // The child is the mother's robot and keeps her controller; a father's subtree brings its
  // genes along (they are its modules' parameters).
  return with_controller(RobotSpec::from_modules(std::move(out), mother.head_orientation_deg()), mother.controller());
}

std::uint64_t structure_hash(const RobotSpec& robot) {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&](std::uint64_t v) {
    for (int b = 0; b < 8; ++b) {
      h ^= (v >> (8 * b)) & 0xFF;
      h *= 1099511628211ull;
    }
  };
  mix(robot.size());
  for (const Module& m : robot.modules()) {
    mix(static_cast<std::uint64_t>(m.parent + 1));
    mix(static_cast<std::uint64_t>(m.at) | static_cast<std::uint64_t>(m.with) << 8 |
        static_cast<std::uint64_t>(m.orient) << 16);
  }
  return h;
}

bool same_structure(const RobotSpec& a, const RobotSpec& b) {
  if (a.size() != b.size() || a.head_orientation_deg() != b.head_orientation_deg()) return false;
  for (std::size_t k = 0; k < a.size(); ++k) {
    const Module &x = a[k], &y = b[k];
    if (x.parent != y.parent || x.at != y.at || x.with != y.with || x.orient != y.orient) return false;
  }
  return true;
}

const std::vector<GeneRangeInfo>& gene_range_table() {
  static const std::vector<GeneRangeInfo> kTable = [] {
    std::vector<GeneRangeInfo> t;
    for (const GeneInfo& g : kGenes) {
      // Rows that share a range (the two stops) are adjacent and give it once.
      if (!g.range_name || (!t.empty() && t.back().field == g.ga_field)) continue;
      t.push_back({g.range_name, g.ga_field, g.script.lo, g.script.hi, g.unit});
    }
    return t;
  }();
  return kTable;
}

void set_gene_range(GeneRanges& ranges, const std::string& assignment) {
  const std::size_t eq = assignment.find('='), colon = assignment.find(':', eq == std::string::npos ? 0 : eq);
  if (eq == std::string::npos || colon == std::string::npos)
    throw std::invalid_argument("--range " + assignment + ": expected NAME=LO:HI, e.g. fmax=0:200");
  const std::string name = assignment.substr(0, eq);
  const GeneRangeInfo* info = nullptr;
  std::string names;
  for (const GeneRangeInfo& g : gene_range_table()) {
    if (name == g.name) info = &g;
    names += (names.empty() ? "" : ", ") + std::string(g.name);
  }
  if (!info) throw std::invalid_argument("--range " + assignment + ": unknown gene '" + name + "' (expected one of " + names + ")");
  auto number = [&](const std::string& text) {
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(v))
      throw std::invalid_argument("--range " + assignment + ": expected a number, got '" + text + "'");
    return v;
  };
  const Interval r{number(assignment.substr(eq + 1, colon - eq - 1)), number(assignment.substr(colon + 1))};
  if (r.lo > r.hi) throw std::invalid_argument("--range " + assignment + ": expected LO <= HI");
  if (r.lo < info->script_lo || r.hi > info->script_hi) {
    std::ostringstream o;
    o << "--range " << assignment << ": expected bounds inside the script's range [" << info->script_lo << ", "
      << info->script_hi << "] " << info->unit;
    throw std::invalid_argument(o.str());
  }
  ranges.*(info->field) = r;
}

std::vector<RobotSpec> valid_random_robots(int count, std::uint64_t seed, const OperatorOptions& options) {
  Rng rng(seed);
  std::uint64_t counter = 0;
  std::vector<RobotSpec> robots;
  while (static_cast<int>(robots.size()) < count) {
    RobotSpec r = random_robot(rng, options, counter);
    if (validate(r).valid) robots.push_back(std::move(r));
  }
  return robots;
}

}  // namespace adam
