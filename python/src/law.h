// The article's law as Python functions (module.cpp binds them): each a pure function of numbers,
// in SI units, from include/hertzmorph (the plugin's own equations) and the harness's two-particle
// theory. Declared here, defined in law.cpp.
#pragma once

#include <pybind11/pybind11.h>

#include <initializer_list>
#include <string>

#include "hertzmorph/force_law.h"

namespace hertzmorph::python {

void bind_law(pybind11::module_& m);

// The bindings' checks of a named choice (InputError, so ValueError in Python, naming the parameter,
// the value and the valid values): a convention by name, and one of `valid`.
Convention convention_of(const std::string& name);
void require_choice(const char* parameter, const std::string& value, std::initializer_list<const char*> valid);

}  // namespace hertzmorph::python
