// adam.Env's engine (docs/python.md): bound once the Episode lands in adam_sim.
#include "bindings.hpp"

namespace adam::python {
void bind_env(py::module_&) {}
}  // namespace adam::python
