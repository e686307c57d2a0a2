// libhertzmorph_lammps.so: the hertzmorph styles for a LAMMPS instance that a program made itself,
// Python's `lammps` module above all (docs/lammps.md, "Scripting from Python"):
//   from lammps import lammps; import hertzmorph_lammps
//   lmp = lammps(); hertzmorph_lammps.register(lmp)   # hertzmorph_lammps.py calls the function below
// After `clear` they are gone from that instance (its style maps are built again): call register
// again.
#include <exception>

#include "lammps_headers.h"
#include "style_registry.h"

// handle: the instance, as the library interface gives it (lammps.lmp, a void*). 0 on success.
extern "C" __attribute__((visibility("default"))) int hertzmorph_lammps_register(void* handle) {
  if (handle == nullptr) return 1;
  try {
    hertzmorph::lmp::register_styles(static_cast<LAMMPS_NS::LAMMPS*>(handle));
    return 0;
  } catch (const std::exception&) {
    return 2;
  }
}
