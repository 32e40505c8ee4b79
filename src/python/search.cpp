// adam.evolve (docs/python.md): `adam evolve` from Python. The options are the command's,
// turned into a run's settings by the same function (complete_run_settings), and the result
// is the command's --json summary (evolution_summary_json), so that a call and the command
// with the same options make the same run folder and say the same of it.
#include <pybind11/stl.h>

#include <cfloat>
#include <limits>
#include <type_traits>

#include "adam/evolve_settings.hpp"
#include "adam/reports.hpp"
#include "adam/viewer.hpp"
#include "bindings.hpp"

namespace adam::python {
namespace {

std::string shown(const py::handle& v) { return py::str(py::repr(v)); }

/// The command's flag of a keyword: refine_evals is --refine-evals.
std::string flag_of(std::string name) {
  for (char& ch : name)
    if (ch == '_') ch = '-';
  return "--" + name;
}

/// The keywords of a call, taken one by one into a run's settings: each one taken (and not
/// None, which means the default) counts as its flag given.
class Keywords {
 public:
  Keywords(py::dict& kwargs, EvolveChoices& choices) : m_kw(kwargs), m_c(choices) {}

  std::optional<py::object> take(const char* name) {
    if (!m_kw.contains(name)) return std::nullopt;
    py::object v = m_kw[name];
    PyDict_DelItemString(m_kw.ptr(), name);
    if (v.is_none()) return std::nullopt;
    m_c.given.insert(flag_of(name));
    return v;
  }

  template <class T>
  void number(const char* name, OptionBounds<T> b, T& field) {
    const std::optional<py::object> v = take(name);
    if (!v) return;
    const bool integer = py::isinstance<py::int_>(*v) && !py::isinstance<py::bool_>(*v);
    if (!(integer || (std::is_floating_point_v<T> && py::isinstance<py::float_>(*v))))
      throw py::value_error(std::string(name) + ": expected " + (std::is_integral_v<T> ? "an integer" : "a number") +
                            ", got " + shown(*v));
    // Compared in Python: an integer of any size, and NaN, are refused here, not by a cast.
    const py::object lo = py::cast(b.lo), hi = py::cast(b.hi);
    const int above = PyObject_RichCompareBool(v->ptr(), lo.ptr(), Py_GE);
    const int below = PyObject_RichCompareBool(v->ptr(), hi.ptr(), Py_LE);
    if (above != 1 || below != 1) {
      PyErr_Clear();
      throw py::value_error(std::string(name) + ": expected " + expected(b, lo, hi, above == 1) + ", got " + shown(*v));
    }
    field = v->cast<T>();
  }

  void text(const char* name, std::string& field) {
    if (const std::optional<py::object> v = take(name)) field = text_of(name, *v);
  }
  void flag(const char* name, bool& field) {
    if (const std::optional<py::object> v = take(name)) {
      if (!py::isinstance<py::bool_>(*v)) throw py::value_error(std::string(name) + ": expected True or False, got " + shown(*v));
      field = v->cast<bool>();
    }
  }
  /// A comma-separated list as the command takes it: a Python list (of words or whole
  /// numbers), or the text itself.
  void list(const char* name, std::string& field) {
    const std::optional<py::object> v = take(name);
    if (!v) return;
    field.clear();
    for (const std::string& item : items(name, *v)) {
      // One entry each: the command's list would read "a," as "a".
      if (item.find_first_not_of(' ') == std::string::npos || (!py::isinstance<py::str>(*v) && item.find(',') != std::string::npos))
        throw py::value_error(std::string(name) + ": expected one word or number per entry, got " + shown(*v));
      field += (field.empty() ? "" : ",") + item;
    }
  }
  /// A repeatable option (--range): a list, or one value.
  void repeated(const char* name, std::vector<std::string>& field) {
    if (const std::optional<py::object> v = take(name)) field = items(name, *v);
  }

 private:
  /// The bounds in words: "2 .. 1000000", or the side that was crossed of a bound that is
  /// only the type's ("0 or more"), or "a finite number".
  template <class T>
  static std::string expected(OptionBounds<T> b, const py::object& lo, const py::object& hi, bool above_lo) {
    const bool lo_own = std::is_unsigned_v<T> || b.lo != std::numeric_limits<T>::lowest();
    const bool hi_own = b.hi != std::numeric_limits<T>::max();
    if (lo_own && hi_own) return shown(lo) + " .. " + shown(hi);
    if (!lo_own && !hi_own) return "a finite number";
    return above_lo ? "at most " + shown(hi) : "at least " + shown(lo);
  }
  static std::string text_of(const char* name, const py::handle& v) {
    if (!py::isinstance<py::str>(v)) throw py::value_error(std::string(name) + ": expected a string, got " + shown(v));
    return v.cast<std::string>();
  }
  static std::vector<std::string> items(const char* name, const py::handle& v) {
    if (py::isinstance<py::str>(v)) return {v.cast<std::string>()};
    if (!py::isinstance<py::list>(v) && !py::isinstance<py::tuple>(v))
      throw py::value_error(std::string(name) + ": expected a list or a string, got " + shown(v));
    std::vector<std::string> out;
    for (const py::handle& item : v) {
      const bool whole = py::isinstance<py::int_>(item) && !py::isinstance<py::bool_>(item);
      out.push_back(whole ? std::string(py::str(item)) : text_of(name, item));
    }
    return out;
  }

  py::dict& m_kw;
  EvolveChoices& m_c;
};

/// Population, operators, algorithm, archive, budget and fitness (the command's
/// add_search_options).
void take_search(Keywords& k, RunSettings& s, EvolveChoices& c) {
  namespace b = evolve_bounds;
  k.number("pop", b::pop, s.ga.population_size);
  k.number("mut", b::mut, s.ga.operators.mutation_rate);
  k.number("generations", b::generations, c.generations);
  k.text("algorithm", s.search.algorithm);
  k.number("evals", b::evals, s.max_evaluations);
  k.text("archive", c.archive);
  k.list("features", c.features);
  k.list("bins", c.bins);
  k.number("cells", b::cells, s.archive.cells);
  k.number("crossover_rate", b::crossover_rate, s.search.crossover_rate);
  k.text("selection", s.search.selection);
  k.number("emitters", b::emitters, s.search.emitters);
  // The command checks none (the run refuses an infinite one).
  k.number("qd_offset", OptionBounds<double>{std::numeric_limits<double>::lowest(), DBL_MAX}, s.archive.qd_offset);
  k.number("seed", b::seed, s.seed);
  k.number("threads", b::threads, c.threads);
  k.number("replace", b::replace, s.ga.replace);
  k.text("invalid", c.invalid);
  k.text("mutate", c.mutate);
  k.text("fitness", s.fitness);
}

/// The initial robots, their genes and the memetic refinement (add_robot_options).
void take_robots(Keywords& k, RunSettings& s, EvolveChoices& c) {
  namespace b = evolve_bounds;
  k.number("max_modules", b::max_modules, s.ga.operators.max_modules);
  k.text("controller", c.controller);
  k.number("frequency", b::frequency, s.ga.operators.init.frequency_hz);
  k.repeated("range", c.ranges);
  k.list("evolve", c.evolve);
  k.text("refine", s.refine.algorithm);
  k.number("refine_evals", b::refine_evals, s.refine.evals);
  k.number("refine_every", b::refine_every, s.refine.every);
  k.number("refine_top", b::refine_top, s.refine.top);
  k.list("refine_params", s.refine.params);
}

/// What a call asks besides the run's settings.
struct Call {
  RunSettings settings;
  EvolveChoices choices;
  bool no_report = false;
};

/// Every keyword of a call: evolve's options, then the simulation's; any other is refused.
Call take_all(py::dict& kwargs) {
  Call call;
  Keywords k(kwargs, call.choices);
  take_search(k, call.settings, call.choices);
  take_robots(k, call.settings, call.choices);
  k.flag("no_report", call.no_report);
  call.settings.simulation = take_options(kwargs, call.settings.simulation);
  refuse_unknown(kwargs, "evolve");
  return call;
}

/// A new run's settings: the keywords and the seed robot, completed as the command does.
Call new_run(py::dict& kwargs, const py::object& from_robot) {
  Call call = take_all(kwargs);
  if (!from_robot.is_none()) {
    if (!py::isinstance<Robot>(from_robot)) throw py::value_error("from_robot: expected an adam.Robot, got " + shown(from_robot));
    const Robot& robot = from_robot.cast<const Robot&>();
    call.choices.from_file = robot.name;
    call.choices.seed_robot = [spec = robot.spec] { return spec; };
  }
  complete_run_settings(call.settings, call.choices);
  return call;
}

/// With resume: the keywords a run can change (the command's resume_conflict), after every
/// keyword is known to be one.
Call resume_options(const py::dict& kwargs, const std::string& out, bool force, const py::object& from_robot) {
  auto all = py::reinterpret_steal<py::dict>(PyDict_Copy(kwargs.ptr()));
  Call call = take_all(all);
  std::string conflict = !out.empty() ? "out" : force ? "force" : !from_robot.is_none() ? "from_robot" : "";
  for (const auto& item : kwargs) {
    const std::string name = item.first.cast<std::string>();
    if (conflict.empty() && name != "generations" && name != "evals" && name != "threads" && name != "no_report" &&
        !item.second.is_none())
      conflict = name;
  }
  if (!conflict.empty())
    throw py::value_error(conflict + " cannot be combined with resume (a run keeps its settings; resume takes "
                          "generations, evals and threads)");
  return call;
}

std::string path_of(const py::object& p, const char* name) {
  if (p.is_none()) return {};
  try {
    return py::module_::import("os").attr("fspath")(p).cast<std::string>();
  } catch (const py::error_already_set&) {
    throw py::value_error(std::string(name) + ": expected a folder name (str or os.PathLike), got " + shown(p));
  } catch (const py::cast_error&) {
    throw py::value_error(std::string(name) + ": expected a folder name as str, got " + shown(p));
  }
}

py::object none_or(bool known, std::int64_t v) { return known ? py::object(py::int_(v)) : py::object(py::none()); }

/// What progress() is given after each generation.
py::dict progress_dict(const ProgressReport& p) {
  const GenerationStats& s = p.stats;
  py::dict d;
  d["generation"] = s.generation;
  d["evaluations"] = s.evaluations;
  d["best"] = s.best;
  d["mean"] = s.mean;
  d["median"] = s.median;
  d["worst"] = s.worst;
  d["invalid"] = py::dict(py::arg("intersection") = s.invalid.intersection, py::arg("too_large") = s.invalid.too_large,
                          py::arg("simulation") = s.invalid.simulation);
  d["diversity"] = s.diversity;
  d["mean_modules"] = s.mean_modules;
  d["valid"] = s.valid;
  d["qd_score"] = s.qd_score;
  d["coverage"] = s.coverage;
  d["target_generations"] = none_or(p.target_generations != std::numeric_limits<std::int64_t>::max(), p.target_generations);
  d["max_evaluations"] = none_or(p.max_evaluations > 0, p.max_evaluations);
  d["wall_s"] = p.wall_s;
  d["evals_per_s"] = p.evals_per_s;
  d["eta_s"] = p.eta_s;
  d["improved"] = p.improved;
  return d;
}

/// The final report.html, as the command writes it after a complete run (a failure is a
/// warning: the report is a view of the run, not its data).
void write_report(const std::string& dir, const RunResult& r) {
  std::string failure;
  {
    py::gil_scoped_release release;
    try {
      write_finished_evolution_report(dir, find_fitness(r.settings.fitness).unit);
    } catch (const std::exception& e) {
      failure = e.what();
    }
  }
  if (!failure.empty() && PyErr_WarnEx(PyExc_RuntimeWarning, ("report.html not written: " + failure).c_str(), 1) != 0)
    throw py::error_already_set();
}

/// The command's --json summary of the run, with "resume" the folder itself (what
/// adam.evolve(resume=...) takes) and "robot" the best robot.
py::dict summary_of(const std::string& dir, const RunResult& r) {
  if (r.population.best_generation < 0 && r.interrupted) {
    // Nothing to return but the checkpoint: Ctrl-C stays Ctrl-C.
    PyErr_SetString(PyExc_KeyboardInterrupt, ("evolve: interrupted before any robot was valid; continue with "
                                              "adam.evolve(resume='" + dir + "')").c_str());
    throw py::error_already_set();
  }
  if (r.population.best_generation < 0) throw std::runtime_error("evolve: no robot of the run was valid");
  py::dict d = to_python(evolution_summary_json(r, summarize_evolution(dir, r)));
  if (r.interrupted) d["resume"] = dir;
  const std::string best = dir + "/best.adam";
  d["robot"] = parse_robot_text(read_script_file(best, ScriptLimits{}.max_file_bytes), best);
  return d;
}

py::dict evolve(const py::object& out_arg, const py::object& resume_arg, bool force, const py::object& progress,
                const py::object& from_robot, py::kwargs kwargs) {
  const std::string out = path_of(out_arg, "out"), resume = path_of(resume_arg, "resume");
  if (!progress.is_none() && !PyCallable_Check(progress.ptr()))
    throw py::value_error("progress: expected a function of one dict, got " + shown(progress));
  if (resume.empty() && out.empty())
    throw py::value_error("out: expected the run's folder (a new run needs one; or resume=FOLDER to continue a run)");
  py::dict rest(kwargs);
  const Call call = resume.empty() ? new_run(rest, from_robot) : resume_options(rest, out, force, from_robot);
  const std::string dir = resume.empty() ? out : resume;
  if (!resume.empty() && resume_restarts(resume) &&
      PyErr_WarnEx(PyExc_UserWarning, (resume + " has no checkpoint: the run starts again from generation 0").c_str(), 1) != 0)
    throw py::error_already_set();
  SearchCallback callback;
  RunControl control;
  control.out_dir = out;
  control.force = force;
  control.stop = callback.stop();
  // Every generation, with or without progress: Ctrl-C is seen there.
  control.on_generation = [&](const ProgressReport& p) {
    callback([&] {
      if (!progress.is_none()) progress(progress_dict(p));
    });
  };
  RunResult r;
  {
    py::gil_scoped_release release;
    if (resume.empty()) {
      r = run_evolution(call.settings, control);
    } else {
      const std::set<std::string>& given = call.choices.given;
      auto opt = [&](const char* flag, auto v) { return given.count(flag) ? std::optional(v) : std::nullopt; };
      r = resume_evolution(resume, opt("--generations", call.choices.generations), opt("--threads", call.choices.threads),
                           control, opt("--evals", call.settings.max_evaluations));
    }
  }
  callback.interrupted();  // an error of progress other than Ctrl-C is raised here
  if (!call.no_report && !r.interrupted) write_report(dir, r);
  return summary_of(dir, r);
}

}  // namespace

void bind_search(py::module_& m) {
  m.def("evolve", &evolve, py::arg("out") = py::none(), py::arg("resume") = py::none(), py::arg("force") = false,
        py::arg("progress") = py::none(), py::arg("from_robot") = py::none(),
        R"(Runs `adam evolve` (docs/cli.md): co-evolves robots' bodies and controllers into the folder `out`.

Options are the command's, by flag name with underscores (pop, generations, evals, algorithm, archive,
features, bins, ..., refine_params; lists as Python lists or comma-separated strings; range a list of
NAME=LO:HI), with its defaults, and the simulation options (adam.option_names()). `from_robot` (an
adam.Robot) is --from. `resume=FOLDER` continues a run (only generations, evals and threads may be
given). `progress(dict)` is called after each generation (generation, evaluations, best, mean, median,
coverage, qd_score, evals_per_s, eta_s, improved, target_generations, max_evaluations, ...).
Ctrl-C, or a KeyboardInterrupt raised by progress, stops the run after the generation in progress:
it is checkpointed and the call returns with "interrupted": True and "resume": the folder; another
exception of progress is raised once the run has stopped. report.html is written at the end of a
complete run unless no_report=True (the command also refreshes it while it runs; `adam view FOLDER`
rewrites it).
Returns the dict `adam evolve --json` prints (wall-clock figures aside, the same for the same
options), with "robot": the best robot (adam.Robot, its protocol comment included), and "resume"
(of an interrupted run) the folder itself rather than the command line. Errors:
ValueError naming the option (combinations in the command's words, e.g. "--bins needs --archive
grid"), TypeError for an unknown keyword, adam.ValidationError for an invalid from_robot.)");
}

}  // namespace adam::python
