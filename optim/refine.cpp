#include "adam/refine.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "adam/continuous_algorithm.hpp"
#include "adam/parallel.hpp"
#include "adam/validation.hpp"

namespace adam {
namespace {

// Bounds in script units: kGenes' `refine` column (genes.hpp, docs/refinement.md).
const Interval& bounds(TunedParam p) { return gene_of(p).refine; }

double& field(HingeParams& h, TunedParam p, int index) {
  switch (p) {
    case TunedParam::Coupling: return h.cpg_coupling;
    case TunedParam::PhaseBias: return h.cpg_phase_bias_deg;
    case TunedParam::Feedback: return h.cpg_feedback;
    case TunedParam::Tau: return h.neuron_tau_s;
    case TunedParam::Bias: return h.neuron_bias;
    case TunedParam::Weight: return h.neuron_weights.at(static_cast<std::size_t>(index));
    case TunedParam::Phase: return h.phase_deg;
    case TunedParam::Amplitude: return h.amplitude_deg;
    case TunedParam::Frequency: return h.frequency_hz;
    case TunedParam::InitAngle: return h.init_angle_deg;
    case TunedParam::LoStop: return h.lo_stop_deg;
    case TunedParam::HiStop: return h.hi_stop_deg;
    case TunedParam::Fmax: return h.fmax;
  }
  throw std::invalid_argument("unknown tuned parameter");
}

/// Wraps a phase into [-180, 180).
double wrap_phase(double deg) {
  double w = std::fmod(deg + 180.0, 360.0);
  if (w < 0) w += 360.0;
  return w - 180.0;
}

}  // namespace

std::vector<TunedParam> parse_tuned_params(const std::string& list) {
  std::vector<TunedParam> out;
  std::stringstream ss(list);
  std::string item;
  auto add = [&out](const char* name) {
    // The convention's snake-case names (docs/cli.md); the script's camel case stays an alias.
    for (const GeneInfo& g : kGenes)
      if (g.tunable && names_gene(g, name)) {
        if (std::find(out.begin(), out.end(), g.param) == out.end()) out.push_back(g.param);
        return true;
      }
    return false;
  };
  while (std::getline(ss, item, ',')) {
    if (item.empty()) continue;
    bool found = false;
    for (const GeneGroup& group : kGeneGroups)
      if (item == group.name) {
        for (const char* member : group.members) add(member);
        found = true;
      }
    if (!found) found = add(item.c_str());
    if (!found) throw std::invalid_argument("unknown parameter '" + item + "': expected one of " + tuned_param_names());
  }
  if (out.empty()) throw std::invalid_argument("expected at least one parameter to tune, got '" + list + "'");
  return out;
}

const char* tuned_param_name(TunedParam p) {
  const GeneInfo& g = gene_of(p);
  return g.alias ? g.alias : g.name;
}

ParameterMap::ParameterMap(const RobotSpec& robot, const std::vector<TunedParam>& params,
                           const std::vector<std::string>& modules)
    : m_params(params) {
  std::vector<int> chosen;
  if (modules.empty()) {
    for (std::size_t i = 0; i < robot.size(); ++i)
      if (robot[i].params.powered) chosen.push_back(static_cast<int>(i));
    if (chosen.empty()) throw std::invalid_argument("the robot has no powered hinge to tune");
  } else {
    for (const std::string& name : modules) {
      const int i = robot.find(name);
      if (i < 0) throw std::invalid_argument("unknown module '" + name + "'");
      if (!robot[i].params.powered) throw std::invalid_argument("module '" + name + "' is not powered");
      if (std::find(chosen.begin(), chosen.end(), i) == chosen.end()) chosen.push_back(i);
    }
  }
  const bool phases = std::find(params.begin(), params.end(), TunedParam::Phase) != params.end();
  if (phases) m_reference = chosen.front();
  // A CPG edge belongs to the hinge below it: a hinge with no powered ancestor has none.
  auto has_powered_ancestor = [&robot](int m) {
    for (int up = robot[static_cast<std::size_t>(m)].parent; up >= 0; up = robot[static_cast<std::size_t>(up)].parent)
      if (robot[static_cast<std::size_t>(up)].params.powered) return true;
    return false;
  };
  for (int m : chosen)
    for (TunedParam p : params) {
      if (p == TunedParam::Phase && m == m_reference) continue;
      if ((p == TunedParam::Coupling || p == TunedParam::PhaseBias) && !has_powered_ancestor(m)) continue;
      if (p == TunedParam::Weight) {
        for (int k = 0; k < kNeuronInputs; ++k) m_slots.push_back({m, p, k, bounds(p).lo, bounds(p).hi});
        continue;
      }
      m_slots.push_back({m, p, 0, bounds(p).lo, bounds(p).hi});
    }
  if (m_slots.empty())
    throw std::invalid_argument("nothing to tune: one powered hinge keeps the reference phase; tune more hinges or "
                                "other parameters");
}

std::vector<double> ParameterMap::lower() const {
  std::vector<double> v;
  for (const auto& s : m_slots) v.push_back(s.lower);
  return v;
}
std::vector<double> ParameterMap::upper() const {
  std::vector<double> v;
  for (const auto& s : m_slots) v.push_back(s.upper);
  return v;
}
bool ParameterMap::moves_geometry() const {
  for (const auto& s : m_slots)
    if (s.param == TunedParam::InitAngle) return true;
  return false;
}

std::vector<double> ParameterMap::encode(const RobotSpec& robot) const {
  std::vector<double> x;
  for (const auto& s : m_slots) {
    HingeParams p = robot[s.module].params;
    double v = field(p, s.param, s.index);
    if (periodic(s.param)) v = wrap_phase(v);
    x.push_back(std::clamp(v, s.lower, s.upper));
  }
  return x;
}

RobotSpec ParameterMap::decode(const RobotSpec& base, const std::vector<double>& x) const {
  if (x.size() != m_slots.size())
    throw std::invalid_argument("decode: expected " + std::to_string(m_slots.size()) + " values, got " +
                                std::to_string(x.size()));
  RobotSpec out = base;
  for (std::size_t k = 0; k < x.size(); ++k) {
    const ParamSlot& s = m_slots[k];
    if (std::isnan(x[k])) throw std::invalid_argument("decode: expected a number, got NaN at coordinate " + std::to_string(k));
    double v = periodic(s.param) ? wrap_phase(x[k]) : x[k];
    field(out.params(static_cast<std::size_t>(s.module)), s.param, s.index) = std::clamp(v, s.lower, s.upper);
  }
  return out;
}

const std::vector<std::string>& refine_algorithms() {
  static const std::vector<std::string> kAlgorithms = {
      "LN_BOBYQA", "LN_COBYLA",  "LN_SBPLX", "LN_NELDERMEAD", "LN_NEWUOA_BOUND",
      "GN_CRS2_LM", "GN_ISRES", "GN_ESCH",  "GN_DIRECT_L",   "G_MLSL_LDS",
  };
  return kAlgorithms;
}

SimResult simulate_trials(const RobotSpec& robot, const SimulationOptions& options, int threads) {
  // Invalid options: simulate() says why, before any trial.
  if (threads <= 1 || options.trials <= 1 || !check_options(options).empty()) return simulate(robot, options);
  std::vector<SimResult> trials(static_cast<std::size_t>(options.trials));
  parallel_for(trials.size(), threads, [&](std::size_t k) {
    trials[k] = simulate_trial(robot, options, trial_setup(options, static_cast<int>(k)));
  });
  return aggregate_trials(std::move(trials), options.statistic);
}

RefineEval evaluate_robot(const RobotSpec& robot, bool gate, const RefineOptions& o, std::optional<SimResult>* sim) {
  RefineEval e;
  if (sim) sim->reset();
  bool ok = true;
  if (gate) {
    PlacementOptions popt;
    popt.cube_size_m = o.simulation.cube_size_m;
    ValidationOptions vopt;
    vopt.stop_at_first = true;
    if (!validate(robot, popt, vopt).valid) {
      ok = false;
      e.reason = "self-intersection";
    }
  }
  if (ok) {
    const SimResult s = simulate_trials(robot, o.simulation, o.trial_threads);
    if (sim) *sim = s;
    if (!s.valid) {
      ok = false;
      e.reason = s.reason.empty() ? "simulation failed" : s.reason;
    } else {
      e.fitness = o.objective ? o.objective(s) : s.fitness;
      if (!std::isfinite(e.fitness)) {
        ok = false;
        e.reason = "non-finite fitness";
      }
    }
  }
  e.valid = ok;
  // Below every valid score: with a target progress can be far below the penalty's -1.
  if (!ok) e.fitness = std::min(o.penalty, invalid_fitness(o.simulation) - 1.0);
  return e;
}

RefineEval evaluate_candidate(const RobotSpec& start, const ParameterMap& map, const std::vector<double>& x,
                              const RefineOptions& o, std::optional<SimResult>* sim) {
  const RobotSpec robot = map.decode(start, x);
  RefineEval e = evaluate_robot(robot, map.moves_geometry(), o, sim);
  e.x = map.encode(robot);
  return e;
}

RefineResult refine(const RobotSpec& start, const ParameterMap& map, const RefineOptions& options) {
  if (options.max_evals < 1)
    throw std::invalid_argument("refine: expected a budget of at least 1 evaluation, got " +
                                std::to_string(options.max_evals));
  const std::unique_ptr<ContinuousAlgorithm> algorithm = make_continuous_algorithm(options.algorithm);
  const ContinuousProblem problem(start, map, options);
  RefineResult result;
  result.best_robot = start;
  auto on_eval = [&](const RefineEval& e, const RobotSpec& robot, const std::optional<SimResult>& sim) {
    result.evaluations = e.index;
    if (e.index == 1) {
      result.start_fitness = e.fitness;
      result.start_x = e.x;
    }
    if (e.index == 1 || e.fitness > result.best_fitness) {
      result.best_fitness = e.fitness;
      result.best_x = e.x;
      result.best_robot = robot;
      result.best_result = sim;
    }
    if (options.on_eval) options.on_eval(e);
    result.trace.push_back(e);
  };
  result.status = algorithm->run(problem, options.max_evals, options.seed, options.stop, on_eval);
  if (result.evaluations == 0) {  // stopped before anything ran: still report the start
    result.best_robot = start;
    result.start_x = result.best_x = map.encode(start);
  }
  return result;
}

}  // namespace adam
