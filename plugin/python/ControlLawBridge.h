#pragma once
// Control laws written in Python (control/PythonController.h, docs/python.md): the soro Python
// module's PythonBridge and the soro.ControlContext class that compute(ctx) receives.
#include <pybind11/pybind11.h>

namespace soro::python {

// Binds soro.ControlContext into `m` and installs the bridge (removed at interpreter exit).
void bindControlLaws(pybind11::module_& m);

}  // namespace soro::python
