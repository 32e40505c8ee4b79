// The robot model: a tree of hinge modules, stored flat in canonical preorder.
//
// A RobotSpec is what the Adam script expands to and what the genetic algorithm
// operates on (the seed's genotype, chapter 4.2). It is plain data: copying it copies
// the robot. Modules are kept in preorder, so the subtree of module i is the
// contiguous range [i, i + subtree_size). Children of a module are ordered by the face
// of the parent they are attached AT (each face carries at most one child), which
// makes the preorder canonical: two RobotSpecs describe the same robot exactly when
// their module vectors compare equal. Every traversal is iterative, so a robot as
// deep as it is long (a 10 000-module worm) never recurses.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "adam/source_location.hpp"

namespace adam {

/// Face of a hinge module, P0..P9 (docs/script.md's face table: P0-P4 on cube 0, P5-P9 on cube 1).
using Face = int;
inline constexpr int kFaceCount = 10;
inline constexpr Face kDefaultAtFace = 9;    ///< limbs and chains attach AT P9 by default
inline constexpr Face kDefaultWithFace = 0;  ///< modules attach WITH P0 by default

/// Orientation of a child about the parent face normal: N=0, E=1, S=2, W=3 quarter turns.
enum class Orientation : std::uint8_t { N = 0, E = 1, S = 2, W = 3 };

/// The cube (0 or 1) that owns a face.
constexpr int cube_of_face(Face f) { return f < 5 ? 0 : 1; }

/// How the robot's powered hinges choose their targets (docs/controllers.md).
enum class ControllerKind : std::uint8_t {
  Sine,    ///< open loop: each hinge follows its own sine (the seed's; the default)
  Cpg,     ///< coupled phase oscillators along the tree, with touch feedback
  Neural,  ///< one CTRNN neuron per powered hinge, fed by sensors, neighbours and an oscillator
};

/// Inputs of a neuron, in the order of its weights (docs/controllers.md has the scales).
inline constexpr int kNeuronInputs = 14;

/// Parameters of one hinge, in the units of the script (degrees, N·m, Hz).
/// Stops are stored as magnitudes: a stop written -60 is kept as 60.
struct HingeParams {
  double init_angle_deg = 0.0;  ///< initial angle, [-150, 150]

  bool powered = false;
  double lo_stop_deg = 90.0;    ///< allowed deviation below the initial angle, [0, 150]
  double hi_stop_deg = 90.0;    ///< allowed deviation above the initial angle, [0, 150]
  double fmax = 100.0;          ///< maximal motor torque (N·m), [0, 10000]
  double amplitude_deg = 0.0;   ///< oscillation amplitude, [0, 180]
  double frequency_hz = 1.0;    ///< oscillation frequency, [0, 100]
  double phase_deg = 0.0;       ///< oscillation phase, [-360, 360]

  bool soft = false;
  double spring = 0.0;          ///< spring constant (N·m/rad), [0, 100000]
  double damping = 0.0;         ///< damping constant (N·m·s/rad), [0, 100000]

  // Closed loop: read only by the controller the robot names (ControllerKind).
  double cpg_coupling = 0.0;        ///< coupling to the nearest powered ancestor (1/s), [0, 100]
  double cpg_phase_bias_deg = 0.0;  ///< phase kept behind that ancestor (degrees), [-360, 360]
  double cpg_feedback = 0.0;        ///< touch feedback gain (rad/s), [-100, 100]
  double neuron_tau_s = 0.1;        ///< time constant (s), [0.01, 10]
  double neuron_bias = 0.0;         ///< [-10, 10]
  std::array<double, kNeuronInputs> neuron_weights{};  ///< each in [-10, 10]

  /// True when the hinge becomes an ODE joint (powered, or elastic and not powered).
  bool is_jointed() const { return powered || soft; }

  friend bool operator==(const HingeParams&, const HingeParams&) = default;
};

/// One hinge module of an expanded robot.
struct Module {
  std::string name;                 ///< unique within the robot (expanded names: H_t__toe1__leg1)
  int parent = -1;                  ///< index of the parent module, -1 for the head
  Face at = kDefaultAtFace;         ///< face of the parent this module is attached AT
  Face with = kDefaultWithFace;     ///< own face that touches the parent
  Orientation orient = Orientation::N;
  HingeParams params;
  int subtree_size = 1;             ///< modules in the subtree rooted here, itself included
  SourceLocation loc;               ///< where the module was written (not part of equality)
  /// For a module of a body part: where each use of a part that made it is written, outermost
  /// first (the use in the main section, then the use inside that part, ...); empty for a
  /// module of the main section. Not part of equality. Errors between two copies of a part
  /// are reported at the uses (validation's message).
  std::vector<SourceLocation> uses;

  /// Equality of the robot's content; the source location is ignored.
  friend bool operator==(const Module& a, const Module& b) {
    return a.name == b.name && a.parent == b.parent && a.at == b.at && a.with == b.with &&
           a.orient == b.orient && a.params == b.params && a.subtree_size == b.subtree_size;
  }
};

/// A robot: modules in canonical preorder, the head at index 0, and the head's orientation.
class RobotSpec {
 public:
  RobotSpec() = default;

  /// Builds a robot from modules given in any parent-before-child order. Only `name`,
  /// `parent` (index into `modules`), `at`, `with`, `orient`, `params` and `loc` are read;
  /// the result is sorted into canonical preorder. Throws std::invalid_argument when the
  /// parents do not form one tree rooted at modules[0], a name repeats, or a face carries
  /// two modules.
  static RobotSpec from_modules(std::vector<Module> modules,
                                std::array<double, 3> head_orientation_deg = {0, 0, 0});

  /// Modules in canonical preorder; index 0 is the head.
  const std::vector<Module>& modules() const { return m_modules; }
  std::size_t size() const { return m_modules.size(); }
  bool empty() const { return m_modules.empty(); }
  const Module& operator[](std::size_t i) const { return m_modules[i]; }

  /// Rotation of the head about world x, then y, then z (degrees).
  const std::array<double, 3>& head_orientation_deg() const { return m_head_orientation_deg; }
  void set_head_orientation_deg(const std::array<double, 3>& r) { m_head_orientation_deg = r; }

  /// How the powered hinges choose their targets (the script's CONTROLLER; Sine by default).
  ControllerKind controller() const { return m_controller; }
  void set_controller(ControllerKind k) { m_controller = k; }

  /// Index of the module called `name` (the look-up table of the seed, chapter 5.1), or -1.
  int find(const std::string& name) const;

  /// Mutable access to one module's parameters (structure stays as it is).
  HingeParams& params(std::size_t i) { return m_modules[i].params; }

  /// Children of module i, in canonical order (increasing AT face).
  std::vector<int> children(int i) const;

  /// Module attached AT face f of module i, or -1 when the face is free.
  int child_at(int i, Face f) const;

  /// Depth of module i (the head has depth 0).
  int depth(int i) const;
  /// Largest depth of any module (0 for a single module).
  int tree_depth() const;

  friend bool operator==(const RobotSpec& a, const RobotSpec& b) {
    return a.m_modules == b.m_modules && a.m_head_orientation_deg == b.m_head_orientation_deg &&
           a.m_controller == b.m_controller;
  }
  friend bool operator!=(const RobotSpec& a, const RobotSpec& b) { return !(a == b); }

 private:
  void rebuild_lookup();

  std::vector<Module> m_modules;
  std::array<double, 3> m_head_orientation_deg{0, 0, 0};
  ControllerKind m_controller = ControllerKind::Sine;
  std::unordered_map<std::string, int> m_lookup;
};

/// Kind of a module's hinge: check reports it and a replay colours the cubes by it.
enum class HingeKind { Rigid, Powered, Elastic };
/// Powered when params.powered (also when soft too, as the simulation does), Elastic when
/// only soft, otherwise Rigid.
HingeKind hinge_kind(const HingeParams& params);
/// "rigid", "powered" or "elastic".
const char* hinge_kind_name(HingeKind kind);

}  // namespace adam
