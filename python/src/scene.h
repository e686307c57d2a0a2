// hertzmorph.Scene (scene.cpp): the engine's scene from Python: bodies, walls, gravity, step(n) with
// the GIL released and Ctrl-C honoured at a step boundary, its state as numpy arrays, its contacts
// and energies, checkpoints (save_state / restore_state) and VTU output.
#pragma once

#include <pybind11/pybind11.h>

namespace hertzmorph::python {

void bind_scene(pybind11::module_& m);

}  // namespace hertzmorph::python
