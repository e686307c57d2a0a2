// The Python module hertzmorph's compiled part, _hertzmorph (python/hertzmorph/__init__.py imports
// it). InputError is std::invalid_argument, which pybind11 raises as ValueError with its message.
#include <pybind11/pybind11.h>

#include "experiments.h"
#include "hertzmorph/run_error.h"
#include "law.h"
#include "scene.h"
#include "triaxial.h"
#include "version.h"

PYBIND11_MODULE(_hertzmorph, m) {
  m.doc() = "hertzmorph: shape-aware Hertz-Mindlin contact mechanics of ellipsoids (docs/python.md)";
  m.attr("__version__") = hertzmorph::kVersion;
  hertzmorph::python::bind_law(m);
  hertzmorph::python::bind_experiments(m);
  hertzmorph::python::bind_triaxial(m);
  hertzmorph::python::bind_scene(m);
  // A run that broke (hertzmorph::RunError: an unstable scene, a step past the overlap limit ...) is
  // hertzmorph.RunError, a RuntimeError, with the diagnosis; the plugin's errors (host::PluginError)
  // are RuntimeError (pybind11's default).
  pybind11::register_exception<hertzmorph::RunError>(m, "RunError", PyExc_RuntimeError);
}
