// The Python module `adam` (docs/python.md): what its files share. Each binds one part of
// the toolkit (robots, simulation, problems, the environment, evolution) onto the module
// that module.cpp defines; the Python package src/python/adam/ re-exports it.
#pragma once

#include <pybind11/pybind11.h>

#include <atomic>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "adam/fitness.hpp"
#include "adam/robot_spec.hpp"
#include "adam/script.hpp"
#include "adam/simulation.hpp"

namespace adam::python {

namespace py = pybind11;

/// A robot as Python holds it: the script it was parsed from (its body parts, for check's
/// count and for format()), the expanded robot, its name in messages, and its text (the
/// protocol comment a file records is read from it).
struct Robot {
  std::string name = "<robot>";
  std::optional<ScriptSpec> script;  ///< none for a robot made by the toolkit (Problem.robot(x))
  RobotSpec spec;
  std::string text;
};

/// parse_script and expand of `text`, named `name` in messages (adam.parse).
Robot parse_robot_text(const std::string& text, const std::string& name);

/// A JSON value as the Python object json.loads would give (dict, list, str, int, float, bool, None).
py::object to_python(const nlohmann::json& j);

/// The simulation options of a call's keyword arguments, on top of `base`: each option by the
/// name of its command-line flag (dt, trials, trial_seed, engine, terrain, target, ...) or by
/// its settings.json key (dt_s, target_distance_m, ...); see option_names(); and
/// legacy_physics=True (the old physics under the others, as --legacy-physics). Every keyword
/// used is removed from `kwargs`, so that what is left is unknown. Throws py::value_error
/// naming the option for a value of the wrong type or outside its range.
SimulationOptions take_options(py::dict& kwargs, SimulationOptions base);
/// Throws py::type_error naming the first keyword left in `kwargs` (with `function`).
void refuse_unknown(const py::dict& kwargs, const std::string& function);
/// The options `robot`'s file records (its `// protocol:` comment) with `fitness` set to
/// its fitness, else the defaults; std::nullopt line when it records none or `ignore`.
struct Protocol {
  SimulationOptions options = default_simulation_options();
  std::string fitness;  ///< empty: the task's default (progress with a target, else distance)
  std::optional<int> line;
};
Protocol recorded_protocol(const Robot& robot, bool ignore);
/// The fitness function of `name` (empty: the task's default); py::value_error for an unknown name.
const FitnessFunction& fitness_of(const std::string& name, const SimulationOptions& options);
/// Throws adam.ValidationError (check's message) when `robot` is invalid.
void require_valid(const Robot& robot, double cube_size_m);

/// Python called from a search that runs with the GIL released (adam.optimize, adam.evolve):
/// each call takes the GIL, runs the body, then checks for Ctrl-C; an exception of either
/// stops the search (stop(): it ends after the step in progress) and is kept for after it.
class SearchCallback {
 public:
  void operator()(const std::function<void()>& body);
  const std::atomic<bool>* stop() const { return &m_stop; }
  /// After the search, with the GIL held: true when Ctrl-C (a KeyboardInterrupt) stopped it;
  /// throws any other exception the body raised.
  bool interrupted();

 private:
  std::atomic<bool> m_stop{false};
  std::optional<py::error_already_set> m_failure;
};

void bind_options(py::module_& m);
void bind_robot(py::module_& m);
void bind_simulate(py::module_& m);
void bind_problem(py::module_& m);
void bind_env(py::module_& m);
void bind_search(py::module_& m);

}  // namespace adam::python
