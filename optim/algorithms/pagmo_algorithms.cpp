// pagmo2's algorithms as continuous algorithms: the suite's peers (docs/suite.md gives their
// settings). Only this file of adam_optim includes pagmo.
#include <cmath>
#include <limits>
#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/algorithms/de.hpp>
#include <pagmo/algorithms/pso.hpp>
#include <pagmo/algorithms/sade.hpp>
#include <pagmo/algorithms/xnes.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <stdexcept>

#include "algorithms/families.hpp"

namespace adam::algorithms {
namespace {

/// pagmo user-defined problem: minimise minus the score, every evaluation through the
/// Evaluator. pagmo runs whole generations; once the budget is spent (or the run stopped),
/// the rest of them get the worst value without a simulation and are not counted. What
/// came before is untouched, so the candidates up to the budget are those of a run that was
/// never cut, and pagmo ends by itself (its generations are limited, and a population of
/// worst values is flat for its tolerances). No exception crosses pagmo.
struct PagmoProblem {
  Evaluator* evaluator = nullptr;
  std::vector<double> lower, upper;
  pagmo::vector_double fitness(const pagmo::vector_double& x) const {
    if (evaluator->done()) return {std::numeric_limits<double>::max()};
    return {-evaluator->evaluate(x).fitness};
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const { return {lower, upper}; }
};

/// One peer: its name, pagmo2's algorithm with `gens` generations, and its population size.
struct Peer {
  const char* name;
  pagmo::algorithm (*make)(unsigned gens, unsigned seed);
  /// CMA-ES's default lambda 4 + floor(3 ln n) when true, else 10 (SADE needs 7 at least;
  /// more would leave few generations).
  bool lambda_population;
};

const Peer kPeers[] = {
    // pagmo's defaults, sigma0 0.5, force_bounds
    {"pagmo_cmaes",
     [](unsigned gens, unsigned seed) {
       return pagmo::algorithm(pagmo::cmaes(gens, -1, -1, -1, -1, 0.5, 1e-6, 1e-6, false, true, seed));
     },
     true},
    // pagmo's defaults (learning rates from the dimension), sigma0 0.5, force_bounds
    {"pagmo_xnes",
     [](unsigned gens, unsigned seed) {
       return pagmo::algorithm(pagmo::xnes(gens, -1, -1, -1, 0.5, 1e-6, 1e-6, false, true, seed));
     },
     true},
    // jDE adaptation (variant_adptv 1) of DE/rand/1/exp (variant 2)
    {"pagmo_sade",
     [](unsigned gens, unsigned seed) { return pagmo::algorithm(pagmo::sade(gens, 2, 1, 1e-6, 1e-6, false, seed)); },
     false},
    // F 0.8, CR 0.9, DE/rand/1/exp
    {"pagmo_de",
     [](unsigned gens, unsigned seed) { return pagmo::algorithm(pagmo::de(gens, 0.8, 0.9, 2, 1e-6, 1e-6, seed)); },
     false},
    // canonical constriction PSO (variant 5), lbest ring of 4 neighbours
    {"pagmo_pso",
     [](unsigned gens, unsigned seed) {
       return pagmo::algorithm(pagmo::pso(gens, 0.7298, 2.05, 2.05, 0.5, 5, 2, 4, false, seed));
     },
     false},
};

class PagmoAlgorithm final : public ContinuousAlgorithm {
 public:
  explicit PagmoAlgorithm(const Peer& peer) : m_peer(peer) {}
  std::string name() const override { return m_peer.name; }

 protected:
  std::string search(const ContinuousProblem& problem, Evaluator& evaluator, std::uint64_t seed) const override {
    pagmo::problem prob(PagmoProblem{&evaluator, problem.lower(), problem.upper()});
    const std::size_t n = problem.dimension();
    const unsigned size =
        m_peer.lambda_population ? 4u + static_cast<unsigned>(std::floor(3.0 * std::log(static_cast<double>(n)))) : 10u;
    // The start point is the first individual, the others are uniform in the bounds; pushing
    // an individual evaluates it.
    pagmo::population pop(prob, 0u, static_cast<unsigned>(seed));
    pop.push_back(problem.x0());
    SplitMix64 rng(seed * 0x9E3779B97F4A7C15ull + 7);
    for (unsigned i = 1; i < size; ++i) pop.push_back(uniform_point(problem, rng));
    // More generations than the budget needs: the budget ends the run.
    pagmo::algorithm algo = m_peer.make(static_cast<unsigned>(evaluator.budget_evals()), static_cast<unsigned>(seed));
    algo.evolve(pop);
    if (evaluator.spent()) return "BUDGET";
    return evaluator.stopped() ? "FORCED_STOP" : "CONVERGED";
  }

 private:
  const Peer& m_peer;
};

}  // namespace

const std::vector<std::string>& pagmo_names() {
  static const std::vector<std::string> kNames = [] {
    std::vector<std::string> names;
    for (const Peer& p : kPeers) names.emplace_back(p.name);
    return names;
  }();
  return kNames;
}

std::unique_ptr<ContinuousAlgorithm> make_pagmo(const std::string& name) {
  for (const Peer& p : kPeers)
    if (name == p.name) return std::make_unique<PagmoAlgorithm>(p);
  throw std::invalid_argument("unknown pagmo2 algorithm '" + name + "'");
}

}  // namespace adam::algorithms
