// The Python module hertzmorph's compiled part, _hertzmorph (python/hertzmorph/__init__.py imports
// it). InputError is std::invalid_argument, which pybind11 raises as ValueError with its message.
#include <pybind11/pybind11.h>

#include "experiments.h"
#include "law.h"
#include "triaxial.h"
#include "version.h"

PYBIND11_MODULE(_hertzmorph, m) {
  m.doc() = "hertzmorph: shape-aware Hertz-Mindlin contact mechanics of ellipsoids (docs/python.md)";
  m.attr("__version__") = hertzmorph::kVersion;
  hertzmorph::python::bind_law(m);
  hertzmorph::python::bind_experiments(m);
  hertzmorph::python::bind_triaxial(m);
  // The plugin's errors (host::PluginError) are runtime errors of loading; a run that broke
  // (hertzmorph::RunError) is RuntimeError too, with the diagnosis: pybind11's default for both.
}
