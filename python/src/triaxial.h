// hertzmorph.triaxial and resume_triaxial from Python (triaxial.cpp): the command line's triaxial
// run, its options and defaults (cli::TriaxialOptions, cli::triaxial_config), with the GIL
// released, progress told to a callback, and Ctrl-C honoured with a checkpoint.
#pragma once

#include <pybind11/pybind11.h>

namespace hertzmorph::python {

void bind_triaxial(pybind11::module_& m);

}  // namespace hertzmorph::python
