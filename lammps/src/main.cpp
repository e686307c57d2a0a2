// hertzmorph-lmp: LAMMPS (Debian's liblammps) with the hertzmorph styles registered, then an
// ordinary input script: hertzmorph-lmp -in FILE [any LAMMPS command-line switch]. docs/lammps.md.
#include <mpi.h>

#include <cstdio>
#include <exception>

#include "compute_hertzmorph.h"
#include "fix_hertzmorph_history.h"
#include "fix_hertzmorph_nve.h"
#include "fix_hertzmorph_wall.h"
#include "lammps_headers.h"
#include "pair_hertzmorph.h"

namespace {

template <typename T>
LAMMPS_NS::Fix* make_fix(LAMMPS_NS::LAMMPS* lmp, int narg, char** arg) {
  return new T(lmp, narg, arg);
}
template <typename T>
LAMMPS_NS::Compute* make_compute(LAMMPS_NS::LAMMPS* lmp, int narg, char** arg) {
  return new T(lmp, narg, arg);
}

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int status = 0;
  try {
    auto* lmp = new LAMMPS_NS::LAMMPS(argc, argv, MPI_COMM_WORLD);
    using namespace hertzmorph::lmp;
    (*lmp->force->pair_map)["hertzmorph"] = &PairHertzmorph::creator;
    (*lmp->modify->fix_map)["hertzmorph/nve"] = &make_fix<FixHertzmorphNVE>;
    (*lmp->modify->fix_map)["hertzmorph/wall"] = &make_fix<FixHertzmorphWall>;
    (*lmp->modify->fix_map)["hertzmorph/history"] = &make_fix<FixHertzmorphHistory>;
    (*lmp->modify->compute_map)["hertzmorph/body"] = &make_compute<ComputeHertzmorphBody>;
    (*lmp->modify->compute_map)["hertzmorph/contacts"] = &make_compute<ComputeHertzmorphContacts>;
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
