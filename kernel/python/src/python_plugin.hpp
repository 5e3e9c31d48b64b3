#pragma once
// Plugins written in Python: a Python class adapted to the kernel's ProcessNode interface and
// registered in the PluginRegistry as an in-process plugin. The GIL is taken only inside the
// calls into Python (configure, io, skip_reason, run); the kernel runs without it.
#include <pybind11/pybind11.h>

#include <string>

#include "plugin_registry.hpp"

namespace tribosim::python {

namespace py = pybind11;

// A Python exception as one line: "Type: message (file:line in function)" of the innermost frame.
std::string describe_python_error(py::error_already_set& error);

// Rethrows a Python exception as the kernel's exception: tribosim.ParameterError and
// tribosim.InputError keep their key, anything else becomes std::runtime_error prefixed by `what`.
[[noreturn]] void rethrow_python_error(py::error_already_set& error, const std::string& what);

// The Python exception classes tribosim.InputError / ParameterError (set by the module).
void set_error_types(py::handle input_error, py::handle parameter_error);

// The in-process plugin for `cls` (a Python class; see tribosim/_plugins.py for what it has).
// `schema`: a list of dicts {name, type, unit, description, default, minimum, maximum,
// exclusive_minimum, choices}. Throws InputError for a kind that has no Python adapter.
kernel::InProcessPlugin python_plugin(const std::string& name, py::object cls, const std::string& version,
                                      const std::string& summary, const py::list& schema);

// The binding of the objects a Python plugin sees: Grid, Material, Body, Scene, Context.
void bind_plugin_types(py::module_& module);

}  // namespace tribosim::python
