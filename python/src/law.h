// The article's law as Python functions (module.cpp binds them): each a pure function of numbers,
// in SI units, from include/hertzmorph (the plugin's own equations) and the harness's two-particle
// theory. Declared here, defined in law.cpp.
#pragma once

#include <pybind11/pybind11.h>

namespace hertzmorph::python {

void bind_law(pybind11::module_& m);

}  // namespace hertzmorph::python
