// NLopt's derivative-free methods (refine_algorithms()) as continuous algorithms: the start
// point is scored first, then NLopt runs until the Evaluator says the budget is spent.
#include <algorithm>
#include <nlopt.hpp>
#include <stdexcept>

#include "algorithms/families.hpp"

namespace adam::algorithms {
namespace {

/// NLopt's enum of one of refine_algorithms() (the G_MLSL local method is checked here too).
nlopt::algorithm algorithm_of(const std::string& name) {
  const auto& list = refine_algorithms();
  if (std::find(list.begin(), list.end(), name) == list.end()) {
    std::string all;
    for (const auto& a : list) all += (all.empty() ? "" : ", ") + a;
    throw std::invalid_argument("unknown algorithm '" + name + "': expected one of " + all);
  }
  return static_cast<nlopt::algorithm>(nlopt_algorithm_from_string(name.c_str()));
}

struct Context {
  Evaluator* evaluator = nullptr;
  bool budget_hit = false;
  /// Set after the start has been scored: NLopt's first call, if it asks for the start again
  /// (local methods begin at x0), gets that score without a second simulation.
  bool start_pending = false;
  std::vector<double> start_x;
  double start_score = 0;
};

double score(Context& c, const std::vector<double>& x) {
  if (c.start_pending) {
    c.start_pending = false;
    if (x == c.start_x && c.evaluator->evaluations() > 0) return c.start_score;
  }
  // NLopt's own way to end a run from inside its objective.
  if (c.evaluator->done()) {
    c.budget_hit = c.evaluator->spent();
    throw nlopt::forced_stop();
  }
  return c.evaluator->evaluate(x).fitness;
}

double objective_thunk(const std::vector<double>& x, std::vector<double>& grad, void* data) {
  (void)grad;  // derivative-free methods only
  return score(*static_cast<Context*>(data), x);
}

/// opt.optimize() from x, with its outcome as refine()'s status.
std::string optimize(nlopt::opt& opt, std::vector<double> x, const Context& ctx) {
  double value = 0;
  try {
    switch (opt.optimize(x, value)) {
      case nlopt::MAXEVAL_REACHED: return "MAXEVAL_REACHED";
      case nlopt::FTOL_REACHED: return "FTOL_REACHED";
      case nlopt::XTOL_REACHED: return "XTOL_REACHED";
      case nlopt::STOPVAL_REACHED: return "STOPVAL_REACHED";
      case nlopt::MAXTIME_REACHED: return "MAXTIME_REACHED";
      default: return "SUCCESS";
    }
  } catch (const nlopt::forced_stop&) {
    return ctx.budget_hit ? "MAXEVAL_REACHED" : "FORCED_STOP";
  } catch (const nlopt::roundoff_limited&) {
    return "ROUNDOFF_LIMITED";
  } catch (const std::runtime_error& e) {
    // NLopt's generic failure (e.g. a method that cannot handle the dimension): keep the best.
    return std::string("FAILURE: ") + e.what();
  }
}

class NloptAlgorithm final : public ContinuousAlgorithm {
 public:
  explicit NloptAlgorithm(const std::string& name) : m_name(name), m_algorithm(algorithm_of(name)) {}
  std::string name() const override { return m_name; }

 protected:
  std::string search(const ContinuousProblem& problem, Evaluator& evaluator, std::uint64_t seed) const override {
    const RefineOptions& options = problem.options();
    const std::size_t n = problem.dimension();
    nlopt::opt opt(m_algorithm, static_cast<unsigned>(n));
    nlopt::srand(static_cast<unsigned long>(seed));  // NLopt's generator is global; set per run
    opt.set_lower_bounds(problem.lower());
    opt.set_upper_bounds(problem.upper());
    Context ctx;
    ctx.evaluator = &evaluator;
    opt.set_max_objective(objective_thunk, &ctx);
    opt.set_maxeval(evaluator.budget_evals());
    if (m_algorithm == nlopt::G_MLSL_LDS || m_algorithm == nlopt::G_MLSL) {
      nlopt::opt local(algorithm_of(options.local_algorithm), static_cast<unsigned>(n));
      local.set_xtol_rel(1e-4);
      opt.set_local_optimizer(local);
    }
    const bool local = m_name.rfind("LN_", 0) == 0;  // begins at the start point
    if (local) {
      std::vector<double> step(n);
      for (std::size_t k = 0; k < n; ++k) step[k] = options.initial_step_rel * (problem.upper()[k] - problem.lower()[k]);
      opt.set_initial_step(step);
    }
    // Score the start point first, whatever the method, so that "before" is always measured and
    // refinement never returns something worse: global methods start from their own samples,
    // and BOBYQA moves a start that lies within its first step of a bound before it evaluates
    // anything (so its first evaluation was not the start). The local methods then begin at
    // the start and get its score back (their runs are what they were); a global method that
    // samples the start again pays for it, as it always did, so its seeded runs are unchanged.
    try {
      ctx.start_score = score(ctx, problem.x0());
      ctx.start_pending = local;
      ctx.start_x = problem.x0();
    } catch (const nlopt::forced_stop&) {
    }
    return optimize(opt, problem.x0(), ctx);
  }

 private:
  std::string m_name;
  nlopt::algorithm m_algorithm;
};

}  // namespace

std::unique_ptr<ContinuousAlgorithm> make_nlopt(const std::string& name) { return std::make_unique<NloptAlgorithm>(name); }

}  // namespace adam::algorithms
