// Keyword arguments to simulation options, JSON to Python objects, a robot's recorded
// protocol, Python called from a search (bindings.hpp).
#include <pybind11/stl.h>

#include <cmath>
#include <stdexcept>

#include "adam/evolution_run.hpp"
#include "adam/option_table.hpp"
#include "adam/protocol.hpp"
#include "bindings.hpp"

namespace adam::python {
namespace {

/// The Python name of a field: its flag's without the dashes ("--trial-seed": trial_seed),
/// else its key (stepper, friction, ...).
std::string python_name(const OptionField& f) {
  if (f.cli == OptionCli::None || f.flag.find('/') != std::string::npos) return f.key;
  std::string n = f.flag.substr(2);
  for (char& c : n)
    if (c == '-') c = '_';
  return n;
}

/// The fields a keyword may set: every field settings.json records (a recording, the audit
/// and the terrain's height, a part of `terrain`, are the calls' own).
bool settable(const OptionField& f) { return f.saved; }

double number_of(const OptionField& f, const std::string& name, const py::handle& v) {
  if (py::isinstance<py::bool_>(v) || !(py::isinstance<py::int_>(v) || py::isinstance<py::float_>(v)))
    throw py::value_error(name + ": expected a number, got " + std::string(py::str(py::repr(v))));
  const double x = v.cast<double>();
  if ((f.type == OptionType::Integer || f.type == OptionType::Seed) && !py::isinstance<py::int_>(v))
    throw py::value_error(name + ": expected an integer, got " + std::string(py::str(py::repr(v))));
  if (!f.admits(x)) throw py::value_error(name + ": expected " + f.expected + ", got " + std::string(py::str(py::repr(v))));
  return x;
}

void set_field(const OptionField& f, const std::string& name, const py::handle& v, SimulationOptions& o) {
  switch (f.type) {
    case OptionType::Real: o.*f.real = number_of(f, name, v); break;
    case OptionType::Integer: o.*f.integer = static_cast<int>(number_of(f, name, v)); break;
    case OptionType::Seed:
      number_of(f, name, v);
      o.*f.seed = v.cast<std::uint64_t>();  // exact: a seed above 2^53 is not a double
      break;
    case OptionType::Switch:
      if (!py::isinstance<py::bool_>(v)) throw py::value_error(name + ": expected True or False");
      o.*f.on = v.cast<bool>();
      break;
    case OptionType::Choice:
      if (!py::isinstance<py::str>(v)) throw py::value_error(name + ": expected " + f.expected);
      try {
        f.set_text(o, v.cast<std::string>());
      } catch (const std::invalid_argument&) {
        throw py::value_error(name + ": expected " + f.expected + ", got '" + v.cast<std::string>() + "'");
      }
      break;
  }
}

}  // namespace

py::object to_python(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null: return py::none();
    case nlohmann::json::value_t::boolean: return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer: return py::int_(j.get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned: return py::int_(j.get<std::uint64_t>());
    case nlohmann::json::value_t::number_float: return py::float_(j.get<double>());
    case nlohmann::json::value_t::string: return py::str(j.get<std::string>());
    case nlohmann::json::value_t::array: {
      py::list l;
      for (const auto& v : j) l.append(to_python(v));
      return l;
    }
    case nlohmann::json::value_t::object: {
      py::dict d;
      for (const auto& [k, v] : j.items()) d[py::str(k)] = to_python(v);
      return d;
    }
    default: return py::none();
  }
}

SimulationOptions take_options(py::dict& kwargs, SimulationOptions o) {
  // --legacy-physics: the old physics first (setting a recorded protocol aside, as the
  // commands do), so that the options given with it still win.
  if (kwargs.contains("legacy_physics")) {
    const py::object v = kwargs["legacy_physics"];
    if (!py::isinstance<py::bool_>(v)) throw py::value_error("legacy_physics: expected True or False");
    if (v.cast<bool>()) {
      o = default_simulation_options();
      apply_legacy_physics(o);
    }
    PyDict_DelItemString(kwargs.ptr(), "legacy_physics");
  }
  for (const OptionField& f : option_fields()) {
    if (!settable(f)) continue;
    for (const std::string& name : {python_name(f), f.key}) {
      if (!kwargs.contains(name)) continue;
      set_field(f, name, kwargs[py::str(name)], o);
      PyDict_DelItemString(kwargs.ptr(), name.c_str());
    }
  }
  if (const std::string e = check_options(o); !e.empty()) throw py::value_error(e);
  return o;
}

void refuse_unknown(const py::dict& kwargs, const std::string& function) {
  for (const auto& item : kwargs)
    throw py::type_error(function + "() got an unexpected keyword argument '" + item.first.cast<std::string>() +
                         "' (adam.option_names() lists the simulation options)");
}

Protocol recorded_protocol(const Robot& robot, bool ignore) {
  Protocol p;
  if (ignore) return p;
  if (const std::optional<RecordedProtocol> r = read_protocol(robot.text, robot.name)) {
    p.options = r->simulation;
    // As the commands do: a file scored by its task's default fitness keeps the default for
    // the task the options given now make (a target given turns distance into progress).
    p.fitness = r->fitness == default_fitness(r->simulation) ? std::string() : r->fitness;
    p.line = r->line;
  }
  return p;
}

const FitnessFunction& fitness_of(const std::string& name, const SimulationOptions& o) {
  const std::string n = name.empty() ? default_fitness(o) : name;
  try {
    const FitnessFunction& f = find_fitness(n);
    if (n == "progress" && !(o.target_distance_m > 0))
      throw py::value_error("fitness 'progress' needs targets: give target=DISTANCE");
    return f;
  } catch (const std::invalid_argument& e) {
    throw py::value_error(std::string("fitness: ") + e.what());
  }
}

void SearchCallback::operator()(const std::function<void()>& body) {
  py::gil_scoped_acquire gil;
  try {
    body();
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
  } catch (py::error_already_set& e) {
    if (!m_failure) m_failure.emplace(std::move(e));
    m_stop = true;
  }
}

bool SearchCallback::interrupted() {
  if (!m_failure) return false;
  if (m_failure->matches(PyExc_KeyboardInterrupt)) return true;
  py::error_already_set e = std::move(*m_failure);
  m_failure.reset();
  throw e;  // the callback's own error
}

void bind_options(py::module_& m) {
  m.def("option_names", [] {
    std::vector<std::string> names;
    for (const OptionField& f : option_fields())
      if (settable(f)) names.push_back(python_name(f));
    return names;
  }, "The simulation options every call takes as keywords, by their command-line names (dt, trials, ...).");
  m.def("default_options", [] {
    return to_python(nlohmann::json::parse(simulation_options_to_json(default_simulation_options())));
  }, "Every simulation option's default, by its settings.json key (dt_s, trials, ...).");
}

}  // namespace adam::python
