// hertzmorph-lmp: LAMMPS (Debian's liblammps) with the hertzmorph styles registered, then an
// ordinary input script: hertzmorph-lmp -in FILE [any LAMMPS command-line switch]. docs/lammps.md.
// The styles stay registered across `clear` (style_registry.h).
#include <mpi.h>

#include <cstdio>
#include <exception>

#include "lammps_headers.h"
#include "style_registry.h"

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int status = 0;
  try {
    auto* lmp = new LAMMPS_NS::LAMMPS(argc, argv, MPI_COMM_WORLD);
    // The constructor's post_create registered them (style_registry.cpp); should a library call it
    // past this executable's definition, register them here, and `clear` then loses them.
    if (hertzmorph::lmp::registrations() == 0) hertzmorph::lmp::register_styles(lmp);
    lmp->input->file();
    delete lmp;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hertzmorph-lmp: %s\n", e.what());
    status = 1;
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  MPI_Finalize();
  return status;
}
