// The tree GA's genetic operators on the genotype, which is the robot itself (seed 4.2-4.4).
//
//  - random_robot(): initialisation (4.4). A tree of depth <= max_depth in which every
//    module may continue its chain at the default position P9 and carries at most
//    max_limbs limbs on other faces; default WITH faces and orientations are more likely;
//    hinges are rigid or powered more often than elastic; every powered hinge gets the
//    same frequency and a phase that is a multiple of 30 degrees.
//  - mutate(): 4.3. Each value mutates with probability `rate`: booleans flip, numbers are
//    redrawn uniformly from their GeneRanges interval, a module's AT face, WITH face and
//    orientation move to another random free choice, and every attachable face mutates: a
//    free face grows a new random module, an occupied one loses its limb (the subtree).
//    Values of a hinge mutate only while they act on it (powered numbers while powered; the
//    elastic flag, spring and damping while not powered); a hinge that becomes powered or
//    elastic draws fresh numbers as at initialisation, one that stops being so gets the
//    built-in defaults back. So a mutation that changes the genotype changes the robot.
//  - crossover(): 4.3. The child is a copy of the mother in which one uniformly chosen
//    subtree (every module of the look-up table equally likely) is replaced by a uniformly
//    chosen subtree of the father. With a frozen structure (GeneMask::structure false) the
//    swap exchanges the evolved parameters of corresponding subtrees instead.
// None of them validates geometry: the GA passes every new robot through its gate.
// Module names stay unique: new modules and father modules whose name the mother already
// uses are named "H<n>" from a counter the population keeps.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "adam/genes.hpp"  // Interval, GeneRanges and their defaults (kGenes)
#include "adam/rng.hpp"
#include "adam/robot_spec.hpp"

namespace adam {

/// One GA range of kGenes (genes.hpp): its name (for --range NAME=LO:HI and messages), the
/// field, and the script's own limits that a range must stay inside (docs/script.md).
struct GeneRangeInfo {
  const char* name;
  Interval GeneRanges::*field;
  double script_lo, script_hi;
  const char* unit;
};
/// The rows of kGenes with a GA range, in its order, the two stops once as "stop": init_angle,
/// stop, fmax, amplitude, frequency, phase, spring, damping, coupling, phase_bias, feedback,
/// tau, bias, weight.
const std::vector<GeneRangeInfo>& gene_range_table();
/// Applies "NAME=LO:HI" to `ranges`. Throws std::invalid_argument naming what is wrong.
void set_gene_range(GeneRanges& ranges, const std::string& assignment);

/// What evolves. Default: everything (co-evolution of body and control).
struct GeneMask {
  bool structure = true;  ///< attachments, growth, deletion and subtree crossover
  bool init_angle = true;
  bool powered = true;    ///< the powered flag
  bool stops = true;      ///< low and high stop
  bool fmax = true;
  bool amplitude = true;
  bool frequency = true;
  bool phase = true;
  bool soft = true;       ///< the elastic flag
  bool spring = true;
  bool damping = true;
  bool coupling = true;   ///< CPG genes (CONTROLLER(cpg) robots only)
  bool phase_bias = true;
  bool feedback = true;
  bool tau = true;        ///< neuron genes (CONTROLLER(neural) robots only)
  bool bias = true;
  bool weights = true;

  /// A frozen structure with only the listed parameters evolving: a comma-separated list of
  /// init_angle, powered, stops, fmax, amplitude, frequency, phase, soft, spring, damping,
  /// coupling, phase_bias, feedback, tau, bias, weights.
  /// Throws std::invalid_argument naming an unknown entry (expected one of ...).
  static GeneMask parameters_only(const std::string& list);
  /// The same for the refinement's parameters (parse_tuned_params(), which expands the
  /// groups of kGeneGroups): lo_stop and hi_stop give stops, weight gives weights. Throws
  /// std::invalid_argument for an empty list.
  static GeneMask parameters_only(const std::vector<TunedParam>& params);
  /// "all" for the default mask, otherwise the comma-separated list parameters_only() reads.
  std::string to_string() const;

  friend bool operator==(const GeneMask&, const GeneMask&) = default;
};

/// Shape and biases of random robots (seed 4.4).
struct InitOptions {
  int max_depth = 3;                 ///< largest tree depth (head = 0)
  int max_limbs = 2;                 ///< limbs per hinge besides the chain link at P9
  double p_chain = 0.5;              ///< a module below max_depth continues its chain at P9
  double p_limb = 0.35;              ///< each of the max_limbs limbs is grown with this probability
  double p_default_with = 0.75;      ///< WITH face P0
  double p_default_orient = 0.75;    ///< orientation N
  double p_zero_angle = 0.5;         ///< initial angle 0, else uniform in its interval
  double p_rigid = 0.45;             ///< hinge kinds: rigid, powered, elastic (the rest)
  double p_powered = 0.45;
  double frequency_hz = 1.0;         ///< the one frequency of every initial powered hinge
  int phase_step_deg = 30;           ///< initial phases are multiples of this, in [0, 360)
  ControllerKind controller = ControllerKind::Sine;  ///< the controller of random robots (a seed robot keeps its own)
};

/// Everything the operators need.
struct OperatorOptions {
  GeneRanges ranges;
  InitOptions init;
  GeneMask mask;
  double mutation_rate = 0.01;  ///< probability of each value (and face) mutating, [0, 1]
  int max_modules = 50;         ///< mutation never grows a robot beyond this
};

/// Fresh module name "H<counter>" not used in `robot`; advances the counter.
std::string fresh_module_name(const RobotSpec& robot, std::uint64_t& counter);

/// Random hinge parameters as at initialisation, with the genes `controller` reads when the
/// hinge is powered (none for the sine: its random draws are those of before controllers).
HingeParams random_hinge(Rng& rng, const OperatorOptions& options, ControllerKind controller = ControllerKind::Sine);

/// A random robot (seed 4.4) of at most options.max_modules modules. Not validated. Names
/// come from `counter`.
RobotSpec random_robot(Rng& rng, const OperatorOptions& options, std::uint64_t& counter);

/// `count` random robots that pass the FCL gate (1 m cubes), drawn from Rng(seed) as the GA's
/// initialisation draws them: the fixed workload of the evaluation benchmarks.
std::vector<RobotSpec> valid_random_robots(int count, std::uint64_t seed, const OperatorOptions& options = {});

/// `base` with every parameter the mask evolves drawn as at initialisation and the
/// structure unchanged: the random individual of a frozen-structure run.
RobotSpec randomize_parameters(const RobotSpec& base, Rng& rng, const OperatorOptions& options);

/// Mutates `robot` in place (seed 4.3). Returns true when the robot changed.
bool mutate(RobotSpec& robot, Rng& rng, const OperatorOptions& options, std::uint64_t& counter);

/// Crossover (seed 4.3). Throws std::invalid_argument for an empty parent, or, with a frozen
/// structure, for parents of different structure.
RobotSpec crossover(const RobotSpec& mother, const RobotSpec& father, Rng& rng, const OperatorOptions& options,
                    std::uint64_t& counter);

/// Hash of the structure only (parents, faces, orientations; no names, no parameters).
std::uint64_t structure_hash(const RobotSpec& robot);
/// True when the two robots have the same structure (module by module, names ignored).
bool same_structure(const RobotSpec& a, const RobotSpec& b);

}  // namespace adam
