// The experiments as Python calls (module.cpp binds them): the same configuration and the same JSON
// as the command line's, the plugin loaded at run time as the harness loads it.
#pragma once

#include <pybind11/pybind11.h>

namespace hertzmorph::python {

void bind_experiments(pybind11::module_& m);

}  // namespace hertzmorph::python
