// adam.Problem and adam.optimize (docs/python.md): a fixed morphology's continuous
// parameters as a box-bounded problem that any Python optimiser can drive, scored exactly as
// `adam optimize` scores its candidates, and `adam optimize`'s own refinement.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <memory>

#include "adam/continuous_algorithm.hpp"
#include "adam/parallel.hpp"
#include "adam/protocol.hpp"
#include "adam/refine.hpp"
#include "bindings.hpp"

namespace adam::python {
namespace {

std::vector<TunedParam> tuned(const std::vector<std::string>& params) {
  std::string list;
  for (const std::string& p : params) list += (list.empty() ? "" : ",") + p;
  return parse_tuned_params(list);  // std::invalid_argument (ValueError) naming an unknown one
}

/// `adam optimize`'s scoring of a robot's parameters: its defaults (8 trials), the options
/// given, the fitness (default: the task's, as optimize; another one scores by it).
RefineOptions refine_options(py::dict& kwargs, const std::string& fitness_name) {
  SimulationOptions base = default_simulation_options();
  base.trials = kTuningTrials;
  RefineOptions ro;
  ro.simulation = take_options(kwargs, base);
  const FitnessFunction& f = fitness_of(fitness_name, ro.simulation);
  if (std::string(f.name) != default_fitness(ro.simulation))
    ro.objective = [fp = &f](const SimResult& r) { return score(*fp, r); };
  return ro;
}

/// The robot with its protocol comment (format() writes it), so that adam.simulate and
/// adam.fidelity, and the commands given its file, score it as the problem does.
Robot robot_of(const RobotSpec& spec, const RefineOptions& ro, const std::string& fitness) {
  return parse_robot_text(protocol_comment(fitness, ro.simulation) + write_robot(spec), "<problem>");
}

py::array_t<double> array_of(const std::vector<double>& v) {
  return py::array_t<double>(static_cast<py::ssize_t>(v.size()), v.data());
}

/// A robot's parameters as a continuous problem.
class Problem {
 public:
  Problem(const Robot& robot, const std::vector<std::string>& params, const std::vector<std::string>& modules,
          double penalty, const std::string& fitness, const py::kwargs& kwargs)
      : m_options(options_of(kwargs, fitness, penalty)),
        m_fitness(fitness.empty() ? default_fitness(m_options.simulation) : fitness),
        m_start(valid(robot, m_options)),
        m_map(m_start, tuned(params), modules) {}

  std::size_t dimension() const { return m_map.dimension(); }
  py::tuple bounds() const { return py::make_tuple(array_of(m_map.lower()), array_of(m_map.upper())); }
  py::array_t<double> x0() const { return array_of(m_map.encode(m_start)); }
  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const ParamSlot& s : m_map.slots())
      out.push_back(m_start[static_cast<std::size_t>(s.module)].name + "." + tuned_param_name(s.param) +
                    (s.param == TunedParam::Weight ? std::to_string(s.index) : ""));
    return out;
  }

  /// Scores each row of X (or X itself, one point) in parallel with the GIL released; the
  /// scores do not depend on `threads`.
  py::object evaluate(const py::array_t<double, py::array::c_style | py::array::forcecast>& X, int threads) {
    if (threads < 0) throw py::value_error("threads: expected >= 0 (0: one per core)");
    const bool single = X.ndim() == 1;
    if (X.ndim() != 1 && X.ndim() != 2) throw py::value_error("X: expected shape (d,) or (n, d)");
    const auto n = single ? py::ssize_t{1} : X.shape(0);
    const auto d = X.shape(X.ndim() - 1);
    if (static_cast<std::size_t>(d) != dimension())
      throw py::value_error("X: expected " + std::to_string(dimension()) + " columns (the problem's dimension), got " +
                            std::to_string(d));
    std::vector<std::vector<double>> rows(static_cast<std::size_t>(n));
    for (py::ssize_t i = 0; i < n; ++i) rows[static_cast<std::size_t>(i)].assign(X.data() + i * d, X.data() + (i + 1) * d);
    std::vector<double> scores(rows.size());
    {
      py::gil_scoped_release release;
      parallel_for(rows.size(), threads, [&](std::size_t i) {
        scores[i] = evaluate_candidate(m_start, m_map, rows[i], m_options).fitness;
      });
    }
    if (single) return py::float_(scores.front());
    return array_of(scores);
  }

  Robot robot(const std::vector<double>& x) const { return robot_of(m_map.decode(m_start, x), m_options, m_fitness); }

 private:
  static RefineOptions options_of(const py::kwargs& kwargs, const std::string& fitness, double penalty) {
    py::dict rest(kwargs);
    RefineOptions ro = refine_options(rest, fitness);
    refuse_unknown(rest, "Problem");
    ro.penalty = penalty;
    return ro;
  }
  /// The robot, once it is known to be valid (an intersecting robot is no robot).
  static const RobotSpec& valid(const Robot& robot, const RefineOptions& ro) {
    require_valid(robot, ro.simulation.cube_size_m);
    return robot.spec;
  }

  // In this order: the options decide the cube size the robot is validated at.
  RefineOptions m_options;
  std::string m_fitness;
  RobotSpec m_start;
  ParameterMap m_map;
};

/// adam.optimize: refine() with a progress callback; Ctrl-C (or an exception in the
/// callback) stops it after the evaluation in progress, keeping the best so far.
py::dict optimize(const Robot& robot, const std::vector<std::string>& params, const std::vector<std::string>& modules,
                  const std::string& algorithm, int evals, std::uint64_t seed, int threads, const py::object& progress,
                  py::kwargs kwargs) {
  py::dict rest(kwargs);
  RefineOptions ro = refine_options(rest, "");
  refuse_unknown(rest, "optimize");
  if (evals < 1) throw py::value_error("evals: expected >= 1");
  if (threads < 0) throw py::value_error("threads: expected >= 0 (0: one per core)");
  require_valid(robot, ro.simulation.cube_size_m);
  ro.algorithm = algorithm;
  ro.max_evals = evals;
  ro.seed = seed;
  ro.trial_threads = thread_count(threads);
  const ParameterMap map(robot.spec, tuned(params), modules);
  SearchCallback callback;
  ro.stop = callback.stop();
  ro.on_eval = [&](const RefineEval& e) {
    callback([&] {
      if (!progress.is_none()) progress(e.index, e.fitness, e.best);
    });
  };
  RefineResult r;
  {
    py::gil_scoped_release release;
    r = refine(robot.spec, map, ro);
  }
  const bool interrupted = callback.interrupted();
  std::vector<double> trace;
  for (const RefineEval& e : r.trace) trace.push_back(e.fitness);
  py::dict out;
  out["robot"] = robot_of(r.best_robot, ro, default_fitness(ro.simulation));
  out["x"] = array_of(r.best_x);
  out["x0"] = array_of(r.start_x);
  out["score"] = r.best_fitness;
  out["start_score"] = r.start_fitness;
  out["evaluations"] = r.evaluations;
  out["status"] = r.status;
  out["trace"] = array_of(trace);
  out["interrupted"] = interrupted;
  out["state_hash"] = r.best_result ? py::object(py::int_(r.best_result->state_hash)) : py::object(py::none());
  return out;
}

}  // namespace

void bind_problem(py::module_& m) {
  py::class_<Problem>(m, "Problem",
                      "A fixed robot's continuous parameters as a box-bounded maximisation problem, scored as "
                      "`adam optimize` scores candidates (docs/python.md).")
      .def(py::init<const Robot&, const std::vector<std::string>&, const std::vector<std::string>&, double,
                    const std::string&, const py::kwargs&>(),
           py::arg("robot"), py::arg("params") = std::vector<std::string>{"phase"},
           py::arg("modules") = std::vector<std::string>{}, py::arg("penalty") = -1.0, py::arg("fitness") = "")
      .def_property_readonly("dimension", &Problem::dimension)
      .def_property_readonly("bounds", &Problem::bounds, "(lower, upper): two arrays of the dimension")
      .def_property_readonly("x0", &Problem::x0, "the robot's own values")
      .def_property_readonly("names", &Problem::names, "each coordinate's module and parameter")
      .def("evaluate", &Problem::evaluate, py::arg("X"), py::arg("threads") = 0,
           "Scores of the rows of X (n, d), in parallel with the GIL released; a point (d,) gives one score. "
           "Invalid candidates score the penalty. Independent of threads.")
      .def("robot", &Problem::robot, py::arg("x"), "The robot of a point (clamped into the bounds, phases wrapped).");
  m.def("optimize", &optimize, py::arg("robot"), py::arg("params") = std::vector<std::string>{"phase"},
        py::arg("modules") = std::vector<std::string>{}, py::arg("algorithm") = RefineOptions{}.algorithm,
        py::arg("evals") = RefineOptions{}.max_evals, py::arg("seed") = 1, py::arg("threads") = 0,
        py::arg("progress") = py::none(),
        "Refines a robot's parameters as `adam optimize` does; progress(evaluation, score, best) is called after "
        "each evaluation. Ctrl-C stops after the evaluation in progress and returns the best so far (interrupted).");
  m.def("algorithms", [] { return continuous_algorithm_names(); }, "The continuous methods optimize() takes by name.");
}

}  // namespace adam::python
