// NLopt refinement of a fixed morphology (seed, chapter 3.7: "evolve only the phases").
//
// The structure of the robot stays as it is; chosen continuous parameters of its powered
// hinges become one vector x that NLopt maximises the fitness over. A ParameterMap is the
// vector <-> robot mapping: bounds are the `refine` column of kGenes (genes.hpp), inside the
// script's ranges (docs/script.md), phases are periodic (wrapped into [-180, 180)) and one
// reference phase stays fixed because only relative phases matter. Candidates that move geometry (initial angles) pass the FCL gate
// before they are simulated; an invalid or failed simulation scores a finite penalty.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "adam/genes.hpp"  // TunedParam and its bounds (kGenes)
#include "adam/robot_spec.hpp"
#include "adam/simulation.hpp"

namespace adam {

/// Parses "phase,amplitude,..." (the tunable rows of kGenes by name or alias: init_angle,
/// lo_stop, hi_stop, fmax, amplitude, frequency, phase, coupling, phase_bias, feedback, tau,
/// bias, weight; initAngle, loStop, hiStop are aliases; the groups of kGeneGroups:
/// couplings = coupling,phase_bias; weights = bias and the 14 weights).
/// Throws std::invalid_argument naming the unknown entry.
std::vector<TunedParam> parse_tuned_params(const std::string& list);
/// The refinement's name of a parameter, its row's alias or name ("phase", "initAngle", ...).
const char* tuned_param_name(TunedParam p);

/// One coordinate of the vector.
struct ParamSlot {
  int module = 0;       ///< index into the robot
  TunedParam param = TunedParam::Phase;
  int index = 0;        ///< which weight (TunedParam::Weight)
  double lower = 0, upper = 0;  ///< bounds in script units (degrees, Hz, N·m)
};

/// The vector <-> robot mapping of one robot.
class ParameterMap {
 public:
  /// Tunes `params` of the powered hinges named in `modules` (empty: every powered hinge).
  /// The first tuned module keeps its phase (the reference). Throws std::invalid_argument for
  /// an unknown or unpowered module, or when nothing is left to tune.
  ParameterMap(const RobotSpec& robot, const std::vector<TunedParam>& params,
               const std::vector<std::string>& modules = {});

  std::size_t dimension() const { return m_slots.size(); }
  const std::vector<ParamSlot>& slots() const { return m_slots; }
  /// The parameters it was made for, in their order (the restricted GA evolves these).
  const std::vector<TunedParam>& params() const { return m_params; }
  std::vector<double> lower() const;
  std::vector<double> upper() const;
  /// Index of the module whose phase stays fixed (-1 when phases are not tuned).
  int reference_module() const { return m_reference; }
  /// True when some coordinate moves geometry (initial angles).
  bool moves_geometry() const;

  /// The robot's current values (phases wrapped into the bounds).
  std::vector<double> encode(const RobotSpec& robot) const;
  /// `base` with the values of x written in; x is clamped into the bounds and phases are
  /// wrapped first (NLopt's COBYLA may step outside the bounds). Throws std::invalid_argument
  /// when x has the wrong size or a NaN.
  RobotSpec decode(const RobotSpec& base, const std::vector<double>& x) const;

 private:
  std::vector<ParamSlot> m_slots;
  std::vector<TunedParam> m_params;
  int m_reference = -1;
};

/// The NLopt algorithms Adam offers, by NLopt's own names (LN_BOBYQA, GN_CRS2_LM, ...);
/// refine() runs these and the other methods of continuous_algorithm_names().
const std::vector<std::string>& refine_algorithms();

/// One evaluation during refinement.
struct RefineEval {
  int index = 0;               ///< 1-based evaluation count
  double fitness = 0;          ///< score given to NLopt (the penalty when invalid)
  bool valid = false;
  std::string reason;          ///< why the candidate was invalid
  double best = 0;             ///< best score so far
  std::vector<double> x;       ///< the candidate, after clamping
};

/// Trials per evaluation when tuning (`adam optimize`, adam.Problem), not evolve's 4: a tuner
/// that evaluates neighbouring points of one body again and again over-fits a small fixed
/// set of starts. Measured on the quadruped's phases (papers/refinement): with 4, 2 of 5
/// tuned gaits were trustworthy; with 8, 5 of 5.
inline constexpr int kTuningTrials = 8;

/// Options of refine(); defaults documented in docs/refinement.md.
struct RefineOptions {
  std::string algorithm = "GN_CRS2_LM";       ///< a continuous_algorithm_names() entry; default chosen by measurement (docs/refinement.md); seeded by `seed`
  std::string local_algorithm = "LN_BOBYQA";  ///< the local method of G_MLSL / G_MLSL_LDS
  int max_evals = 200;                        ///< evaluation budget, start point included
  std::uint64_t seed = 0;                     ///< NLopt's random generator (global methods)
  double initial_step_rel = 0.1;              ///< local methods: first step, share of each range
  double penalty = -1.0;                      ///< score of an invalid or failed candidate (with a target: at most invalid_fitness() - 1, below every valid progress)
  SimulationOptions simulation = default_simulation_options();
  /// Score of a valid run; default: SimResult::fitness (head distance, seed chapter 6).
  std::function<double(const SimResult&)> objective;
  std::function<void(const RefineEval&)> on_eval;  ///< called after every evaluation
  const std::atomic<bool>* stop = nullptr;         ///< set to stop early (Ctrl-C); best kept
  /// Threads that run the trials of one evaluation (simulate_trials; <= 1: one after the
  /// other). Nothing but the wall time depends on it.
  int trial_threads = 1;
};

/// Outcome of a refinement.
struct RefineResult {
  RobotSpec best_robot;
  std::vector<double> start_x, best_x;
  double start_fitness = 0;    ///< the first evaluation's: the start point's (the restricted GA: its first robot's)
  double best_fitness = 0;
  int evaluations = 0;
  std::string status;          ///< ContinuousAlgorithm::run()'s: NLopt's result, "FORCED_STOP", "BUDGET", ...
  std::vector<RefineEval> trace;
  /// The simulation of best_robot (when it was simulated: not when the gate refused it or
  /// nothing ran), so a caller can keep its distance, energy and state hash.
  std::optional<SimResult> best_result;
};

/// simulate(robot, options) with the trials run on up to `threads` threads (<= 1, or one
/// trial: simulate() itself). Each trial depends only on (robot, options, k) and the trials
/// are aggregated in trial order, so the result is bit-identical to simulate() for any
/// number of threads (only wall_time_s, a measurement, differs). Thread safe.
SimResult simulate_trials(const RobotSpec& robot, const SimulationOptions& options, int threads);

/// Scores one candidate exactly as refine() does: decode (clamp, wrap), FCL gate when the
/// map moves geometry, simulate, objective; the penalty when invalid. Thread safe.
/// Fills index/best of the result with 0: the caller keeps the count. When `sim` is given it
/// receives the simulation's result (reset when nothing was simulated).
RefineEval evaluate_candidate(const RobotSpec& start, const ParameterMap& map, const std::vector<double>& x,
                              const RefineOptions& options, std::optional<SimResult>* sim = nullptr);
/// Scores a whole robot as evaluate_candidate() scores a decoded one: the FCL gate when
/// `gate`, simulate, objective; the penalty when invalid (x of the result left empty). For
/// robots that come from elsewhere than a ParameterMap (the GA of the suite), and for
/// re-scoring a refined robot on other trials. Thread safe.
RefineEval evaluate_robot(const RobotSpec& robot, bool gate, const RefineOptions& options,
                          std::optional<SimResult>* sim = nullptr);

/// Refines `start`'s parameters in `map` with options.algorithm, by name through
/// make_continuous_algorithm() (continuous_algorithm.hpp). The start point is evaluated
/// first (it counts against the budget). Throws std::invalid_argument for an unknown
/// algorithm or a budget < 1.
RefineResult refine(const RobotSpec& start, const ParameterMap& map, const RefineOptions& options);

}  // namespace adam
