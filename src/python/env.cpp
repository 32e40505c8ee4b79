// The engine of adam.Env (docs/python.md): adam::Episode (adam/episode.hpp), one control
// period per step; the Gymnasium-style class around it is Python (adam/env.py).
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "adam/episode.hpp"
#include "adam/sim_model.hpp"
#include "bindings.hpp"

namespace adam::python {
namespace {

py::array_t<double> array_of(const std::vector<double>& v) {
  return py::array_t<double>(static_cast<py::ssize_t>(v.size()), v.data());
}

/// An Episode of a robot with the options of its protocol and the keywords (as simulate).
class PyEpisode {
 public:
  PyEpisode(const Robot& robot, bool ignore_protocol, const py::kwargs& kwargs)
      : m_episode(robot.spec, options_of(robot, ignore_protocol, kwargs)) {
    require_valid(robot, m_episode.options().cube_size_m);
  }

  py::array_t<double> reset(std::uint64_t trial_seed, int trial) {
    if (trial < 0) throw py::value_error("trial: expected >= 0");
    Observation o;
    {
      py::gil_scoped_release release;
      o = m_episode.reset(trial_seed, trial);
    }
    return array_of(o);
  }

  py::tuple step(const py::array_t<double, py::array::c_style | py::array::forcecast>& action) {
    if (action.ndim() != 1) throw py::value_error("action: expected shape (" + std::to_string(m_episode.action_size()) + ",)");
    const std::vector<double> a(action.data(), action.data() + action.shape(0));
    StepResult r;
    {
      py::gil_scoped_release release;
      r = m_episode.step(a);
    }
    py::dict info;
    info["valid"] = r.info.valid;
    info["reason"] = r.info.reason;
    info["time_s"] = r.info.time_s;
    info["fitness"] = r.info.fitness;
    return py::make_tuple(array_of(r.observation), r.reward, r.terminated, r.truncated, info);
  }

  const Episode& episode() const { return m_episode; }
  std::uint64_t default_seed() const { return m_episode.options().trial_seed; }
  double time_s() const { return m_episode.options().time_s; }
  double control_hz() const { return m_episode.options().control_hz; }
  std::uint64_t state_hash() const { return m_episode.result().state_hash; }
  /// The robot's own open-loop targets at measured time t: its sine gait as a policy.
  py::array_t<double> open_loop_action(double t_s) const {
    std::vector<double> a;
    for (const SimJoint& j : m_episode.model().joints)
      if (j.kind == JointKind::Powered) a.push_back(j.target_rad(t_s));
    return array_of(a);
  }
  std::vector<std::string> action_names() const {
    std::vector<std::string> out;
    for (const SimJoint& j : m_episode.model().joints)
      if (j.kind == JointKind::Powered) out.push_back(j.name);
    return out;
  }

 private:
  static SimulationOptions options_of(const Robot& robot, bool ignore, const py::kwargs& kwargs) {
    py::dict rest(kwargs);
    const SimulationOptions o = take_options(rest, recorded_protocol(robot, ignore).options);
    refuse_unknown(rest, "Env");
    return o;
  }

  Episode m_episode;
};

}  // namespace

void bind_env(py::module_& m) {
  py::class_<PyEpisode>(m, "_Episode", "adam::Episode: what adam.Env steps (docs/python.md).")
      .def(py::init<const Robot&, bool, const py::kwargs&>(), py::arg("robot"), py::arg("ignore_protocol") = false)
      .def("reset", &PyEpisode::reset, py::arg("trial_seed"), py::arg("trial"))
      .def("step", &PyEpisode::step, py::arg("action"))
      .def_property_readonly("action_low", [](const PyEpisode& e) { return array_of(e.episode().action_low()); })
      .def_property_readonly("action_high", [](const PyEpisode& e) { return array_of(e.episode().action_high()); })
      .def_property_readonly("action_names", &PyEpisode::action_names)
      .def("open_loop_action", &PyEpisode::open_loop_action, py::arg("t"))
      .def_property_readonly("observation_low", [](const PyEpisode& e) { return array_of(e.episode().observation_low()); })
      .def_property_readonly("observation_high", [](const PyEpisode& e) { return array_of(e.episode().observation_high()); })
      .def_property_readonly("observation_names", [](const PyEpisode& e) { return e.episode().observation_names(); })
      .def_property_readonly("trial_seed", &PyEpisode::default_seed)
      .def_property_readonly("time_s", &PyEpisode::time_s)
      .def_property_readonly("control_hz", &PyEpisode::control_hz)
      .def_property_readonly("state_hash", &PyEpisode::state_hash);
}

}  // namespace adam::python
