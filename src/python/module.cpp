// The Python module adam._adam (docs/python.md): robots, check and export here; the
// simulation, problems and the environment in their own files (bindings.hpp).
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <Eigen/Geometry>

#include "adam/export.hpp"
#include "adam/placement.hpp"
#include "adam/reports.hpp"
#include "adam/sim_model.hpp"
#include "adam/validation.hpp"
#include "bindings.hpp"

namespace adam::python {
namespace {

// The module's exception classes, made once at import (never freed: they live as long as
// the interpreter).
PyObject* g_script_error = nullptr;
PyObject* g_validation_error = nullptr;

/// Raises `type` with the CLI's message and the error's place as attributes.
void raise_located(PyObject* type, const LocatedError& e) {
  const SourceLocation& loc = e.location();
  py::object err = py::reinterpret_borrow<py::object>(type)(py::str(e.what()));
  err.attr("file") = loc.file;
  err.attr("line") = loc.known() ? py::object(py::int_(loc.line)) : py::object(py::none());
  err.attr("column") = loc.known() ? py::object(py::int_(loc.column)) : py::object(py::none());
  err.attr("message") = e.message();
  PyErr_SetObject(type, err.ptr());
}

}  // namespace

Robot parse_robot_text(const std::string& text, const std::string& name) {
  Robot r;
  r.name = name;
  r.text = text;
  r.script = parse_script(text, name);
  r.spec = expand(*r.script);
  return r;
}

namespace {

Robot load(const std::string& path) {
  // read_script_file's refusals (missing, too large) are ParseErrors naming the file.
  return parse_robot_text(read_script_file(path, ScriptLimits{}.max_file_bytes), path);
}

std::string format(const Robot& r, bool expanded) {
  return expanded || !r.script ? write_robot(r.spec) : write_script(*r.script);
}

py::dict check(const Robot& r, double cube_size, double cube_mass, double tolerance, bool sweep, int sweep_samples) {
  if (!(cube_size > 0) || !(cube_mass > 0)) throw py::value_error("cube_size and cube_mass: expected > 0");
  if (!(tolerance >= 0)) throw py::value_error("tolerance: expected >= 0, got " + std::to_string(tolerance));
  if (sweep_samples < 2 || sweep_samples > 1000) throw py::value_error("sweep_samples: expected 2..1000");
  const CheckOptions o{cube_size, cube_mass, tolerance, sweep, sweep_samples};
  RobotCheck c;
  {
    py::gil_scoped_release release;
    c = check_robot(r.spec, o);
  }
  const ScriptSpec script = r.script ? *r.script : ScriptSpec{};
  return to_python(check_json(r.name, script, r.spec, c));
}

/// Every cube's centre and rotation as placed: (2 * modules) x 7, x y z qw qx qy qz; cube k
/// of module i is row 2 i + k.
py::array_t<double> cube_poses(const Robot& r, double cube_size) {
  if (!(cube_size > 0)) throw py::value_error("cube_size: expected > 0");
  PlacementOptions po;
  po.cube_size_m = cube_size;
  const Placement pl = place(r.spec, po);
  py::array_t<double> out({static_cast<py::ssize_t>(pl.cubes.size()), py::ssize_t{7}});
  auto a = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < pl.cubes.size(); ++i) {
    const Pose& p = pl.cubes[i];
    const Eigen::Quaterniond q(p.rotation);
    const double row[7] = {p.position.x(), p.position.y(), p.position.z(), q.w(), q.x(), q.y(), q.z()};
    for (int k = 0; k < 7; ++k) a(static_cast<py::ssize_t>(i), k) = row[k];
  }
  return out;
}

std::string export_robot(const Robot& r, const std::string& fmt, py::kwargs kwargs) {
  py::dict rest(kwargs);
  const SimulationOptions opt = take_options(rest, default_simulation_options());
  refuse_unknown(rest, "export");
  if (fmt != "urdf" && fmt != "mjcf") throw py::value_error("format: expected 'urdf' or 'mjcf', got '" + fmt + "'");
  PlacementOptions po;
  po.cube_size_m = opt.cube_size_m;
  const Placement placement = place(r.spec, po);
  throw_if_invalid(r.spec, validate(placement));  // an intersecting robot is no robot (adam.ValidationError)
  const SimModel model = compile(r.spec, placement, opt);
  const std::string stem = r.name.substr(r.name.find_last_of('/') + 1);
  const std::string name = stem.substr(0, stem.rfind(".adam") == std::string::npos ? stem.size() : stem.rfind(".adam"));
  return fmt == "mjcf" ? mjcf(model, opt, name, nullptr, &r.spec) : urdf(model, name);
}

}  // namespace

void require_valid(const Robot& r, double cube_size_m) {
  PlacementOptions po;
  po.cube_size_m = cube_size_m;
  throw_if_invalid(r.spec, validate(place(r.spec, po)));
}

void bind_robot(py::module_& m) {
  g_script_error = PyErr_NewExceptionWithDoc(
      "adam.ScriptError", "A script that does not parse: file, line, column (None when unknown) and message.",
      PyExc_ValueError, nullptr);
  g_validation_error = PyErr_NewExceptionWithDoc(
      "adam.ValidationError", "A robot that cannot be built (two modules intersect): file, line, column and message.",
      PyExc_ValueError, nullptr);
  m.add_object("ScriptError", py::handle(g_script_error));
  m.add_object("ValidationError", py::handle(g_validation_error));
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ParseError& e) {
      raise_located(g_script_error, e);
    } catch (const ValidationError& e) {
      raise_located(g_validation_error, e);
    }
  });

  py::class_<Robot>(m, "Robot", "A robot: a tree of hinge modules, parsed from an Adam script and expanded.")
      .def_property_readonly("name", [](const Robot& r) { return r.name; }, "the name it has in messages (its file)")
      .def_property_readonly("modules", [](const Robot& r) { return r.spec.size(); }, "number of modules")
      .def_property_readonly("controller", [](const Robot& r) { return controller_name(r.spec.controller()); })
      .def("format", &format, py::arg("expanded") = false,
           "The script in canonical form, as `adam fmt` prints it (expanded: body parts copied, as `adam fmt --expand`).")
      .def("cube_poses", &cube_poses, py::arg("cube_size") = 1.0,
           "Every cube as placed: a (2 * modules, 7) array of x y z qw qx qy qz; cube k of module i is row 2 i + k.")
      .def("__repr__", [](const Robot& r) {
        return "<adam.Robot " + r.name + ": " + std::to_string(r.spec.size()) + " modules>";
      });
  m.def("load", &load, py::arg("path"), "Reads and parses a robot script (raises adam.ScriptError).");
  m.def("parse", &parse_robot_text, py::arg("text"), py::arg("name") = "<string>",
        "Parses a robot script from text; `name` names it in messages (raises adam.ScriptError).");
  m.def("check", &check, py::arg("robot"), py::arg("cube_size") = 1.0, py::arg("cube_mass") = 1.0,
        py::arg("tolerance") = 1e-6, py::arg("sweep") = false, py::arg("sweep_samples") = 13,
        "The dict `adam check --json` prints: valid, intersections, descriptors, placement, modules.");
  m.def("export", &export_robot, py::arg("robot"), py::arg("format") = "urdf",
        "The robot as URDF or MJCF text, as `adam export --format` writes it (simulation options as keywords).");
}

}  // namespace adam::python

PYBIND11_MODULE(_adam, m) {
  m.doc() = "Adam: modular robots, simulated in ODE and MuJoCo (docs/python.md).";
  adam::python::bind_options(m);
  adam::python::bind_robot(m);
  adam::python::bind_simulate(m);
  adam::python::bind_problem(m);
  adam::python::bind_env(m);
  adam::python::bind_search(m);
}
