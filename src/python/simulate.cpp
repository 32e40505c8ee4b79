// adam.simulate and adam.fidelity (docs/python.md): the evaluation `adam simulate` makes,
// with its report as a dict and trial 0's trajectory as one NumPy array.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "adam/fidelity.hpp"
#include "adam/reports.hpp"
#include "bindings.hpp"

namespace adam::python {
namespace {

/// What adam.simulate returns.
struct SimulationRun {
  py::dict report;                 ///< `adam simulate --json`'s object
  double score = 0;
  std::vector<double> trials;      ///< each trial's score
  bool valid = false;
  std::string reason;
  std::uint64_t state_hash = 0;
  std::vector<std::uint64_t> trial_hashes;  ///< each trial's own state hash
  py::dict audit;                  ///< the energy audit and the guards' figures
  py::object trajectory = py::none();  ///< frames x bodies x 7 (record=True)
  py::object times = py::none();       ///< [frames] s
  py::object body_cubes = py::none();  ///< [bodies] the cubes (2 * module + k) of each body
  py::object cube_local = py::none();  ///< [cubes] x 7: each cube's pose in its body
  py::object terrain = py::none();     ///< the trial's ground (None: flat at z = 0)
};

/// The trajectory's poses in one array (frames x bodies x 7), filled in place: one
/// allocation, no Python object per frame.
py::array_t<double> poses_array(const Trajectory& t) {
  const auto frames = static_cast<py::ssize_t>(t.frames.size());
  const auto bodies = static_cast<py::ssize_t>(t.body_cubes.size());
  py::array_t<double> out({frames, bodies, py::ssize_t{7}});
  double* dst = out.mutable_data();
  for (const auto& frame : t.frames)
    for (const auto& pose : frame) dst = std::copy(pose.begin(), pose.end(), dst);
  return out;
}

SimulationRun simulate_robot(const Robot& robot, bool record, double rate, const std::string& fitness_name,
                             bool ignore_protocol, py::kwargs kwargs) {
  py::dict rest(kwargs);
  const Protocol p = recorded_protocol(robot, ignore_protocol);
  SimulationOptions opt = take_options(rest, p.options);
  refuse_unknown(rest, "simulate");
  if (record && !(rate > 0)) throw py::value_error("rate: expected > 0 frames per second");
  const FitnessFunction& f = fitness_of(fitness_name.empty() ? p.fitness : fitness_name, opt);
  opt.audit = true;  // as adam simulate: the ground's work is part of the report
  require_valid(robot, opt.cube_size_m);
  Trajectory traj;
  SimResult r;
  {
    py::gil_scoped_release release;
    r = record ? simulate_recorded(robot.spec, opt, rate, traj) : simulate(robot.spec, opt);
  }
  const ScoredResult sc = score_result(f, r);
  SimulationRun out;
  const nlohmann::json report = simulation_json(robot.name, robot.spec, opt, r, sc, p.line);
  out.report = to_python(report);
  out.score = sc.score;
  out.trials = sc.trial_scores;
  out.valid = r.valid;
  out.reason = r.reason;
  out.state_hash = r.state_hash;
  for (const SimResult& t : r.trials) out.trial_hashes.push_back(t.state_hash);
  for (const char* k : {"energy_j", "motor_work_j", "ground_work_j", "unexplained_work_j", "max_penetration_m",
                        "airborne_fraction", "max_body_speed_mps", "max_excess_energy_j", "engine_warnings"})
    out.audit[k] = to_python(report.at(k));
  if (record) {
    out.trajectory = poses_array(traj);
    out.times = py::array_t<double>(static_cast<py::ssize_t>(traj.times_s.size()), traj.times_s.data());
    out.body_cubes = py::cast(traj.body_cubes);
    py::array_t<double> local({static_cast<py::ssize_t>(traj.cube_local.size()), py::ssize_t{7}});
    double* dst = local.mutable_data();
    for (const auto& pose : traj.cube_local) dst = std::copy(pose.begin(), pose.end(), dst);
    out.cube_local = local;
    if (traj.terrain_samples > 0) {
      const auto n = static_cast<py::ssize_t>(traj.terrain_samples);
      py::dict t;
      t["samples"] = traj.terrain_samples;
      t["spacing_m"] = traj.terrain_spacing_m;  // the grid is centred on the origin
      t["z"] = py::array_t<double>({n, n}, traj.terrain_z.data());  // [iy, ix]
      out.terrain = t;
    }
  }
  return out;
}

py::dict fidelity_of(const Robot& robot, int trials, int protocol_trials, int threads, const std::string& fitness_name,
                     bool ignore_protocol, py::kwargs kwargs) {
  py::dict rest(kwargs);
  const Protocol p = recorded_protocol(robot, ignore_protocol);
  SimulationOptions base = p.options;
  if (protocol_trials > 0) base.trials = protocol_trials;
  const SimulationOptions opt = take_options(rest, base);
  refuse_unknown(rest, "fidelity");
  if (trials < 1 || trials > 1000) throw py::value_error("trials (held-out per variant): expected 1..1000");
  if (threads < 0) throw py::value_error("threads: expected >= 0 (0: one per core)");
  const FitnessFunction& f = fitness_of(fitness_name.empty() ? p.fitness : fitness_name, opt);
  require_valid(robot, opt.cube_size_m);
  FidelityReport rep;
  {
    py::gil_scoped_release release;
    rep = check_fidelity(robot.spec, opt, trials, threads, {}, fidelity_score(f));
  }
  return to_python(fidelity_report_json(robot.name, rep, opt, f, trials, p.line));
}

}  // namespace

void bind_simulate(py::module_& m) {
  py::class_<SimulationRun>(m, "SimulationResult", "What adam.simulate returns (docs/python.md).")
      .def_readonly("score", &SimulationRun::score, "the evaluation's score: the statistic of the trials' scores")
      .def_readonly("trials", &SimulationRun::trials, "each trial's score")
      .def_readonly("valid", &SimulationRun::valid)
      .def_readonly("reason", &SimulationRun::reason, "why the run is invalid (empty when valid)")
      .def_readonly("state_hash", &SimulationRun::state_hash, "FNV-1a of every trial's final state: equal runs, equal hash")
      .def_readonly("trial_hashes", &SimulationRun::trial_hashes, "each trial's final state hash")
      .def_readonly("audit", &SimulationRun::audit, "energy audit and guard figures (as in report)")
      .def_readonly("report", &SimulationRun::report, "the dict `adam simulate --json` prints")
      .def_readonly("trajectory", &SimulationRun::trajectory,
                    "record=True: trial 0's body poses, frames x bodies x 7 (x y z qw qx qy qz)")
      .def_readonly("times", &SimulationRun::times, "record=True: each frame's time (s)")
      .def_readonly("body_cubes", &SimulationRun::body_cubes, "record=True: the cubes (2 * module + k) of each body")
      .def_readonly("cube_local", &SimulationRun::cube_local,
                    "record=True: each cube's pose in its body, (2 * modules, 7): world = body pose * local")
      .def_readonly("terrain", &SimulationRun::terrain,
                    "record=True on a terrain: {samples, spacing_m, z[iy, ix]}, the grid centred on the origin; "
                    "None on flat ground")
      .def("__repr__", [](const SimulationRun& r) {
        return "<adam.SimulationResult score " + std::to_string(r.score) + (r.valid ? "" : " INVALID: " + r.reason) + ">";
      });
  m.def("simulate", &simulate_robot, py::arg("robot"), py::arg("record") = false, py::arg("rate") = 30.0,
        py::arg("fitness") = "", py::arg("ignore_protocol") = false,
        "Evaluates a robot as `adam simulate` does (settle, the protocol's trials, the statistic); simulation "
        "options as keywords by their command-line names (dt=, trials=, trial_seed=, engine=, terrain=, target=, ...).");
  m.def("fidelity", &fidelity_of, py::arg("robot"), py::arg("trials") = 8, py::arg("protocol_trials") = 0,
        py::arg("threads") = 0, py::arg("fitness") = "", py::arg("ignore_protocol") = false,
        "The dict `adam fidelity --json` prints: held-out trials (trials= per variant) at dt, dt/2, dt/4, the "
        "exact solver and MuJoCo, the energy audit and the verdict. protocol_trials= is the protocol's K.");
}

}  // namespace adam::python
