#include "style_registry.h"

#include "compute_hertzmorph.h"
#include "fix_hertzmorph_history.h"
#include "fix_hertzmorph_nve.h"
#include "fix_hertzmorph_wall.h"
#include "lammps_headers.h"
#include "pair_hertzmorph.h"

namespace hertzmorph::lmp {
namespace {

int registered = 0;

template <typename T>
LAMMPS_NS::Fix* make_fix(LAMMPS_NS::LAMMPS* lmp, int narg, char** arg) {
  return new T(lmp, narg, arg);
}
template <typename T>
LAMMPS_NS::Compute* make_compute(LAMMPS_NS::LAMMPS* lmp, int narg, char** arg) {
  return new T(lmp, narg, arg);
}

}  // namespace

void register_styles(LAMMPS_NS::LAMMPS* lmp) {
  (*lmp->force->pair_map)["hertzmorph"] = &PairHertzmorph::creator;
  (*lmp->modify->fix_map)["hertzmorph/nve"] = &make_fix<FixHertzmorphNVE>;
  (*lmp->modify->fix_map)["hertzmorph/wall"] = &make_fix<FixHertzmorphWall>;
  (*lmp->modify->fix_map)["hertzmorph/history"] = &make_fix<FixHertzmorphHistory>;
  (*lmp->modify->compute_map)["hertzmorph/body"] = &make_compute<ComputeHertzmorphBody>;
  (*lmp->modify->compute_map)["hertzmorph/contacts"] = &make_compute<ComputeHertzmorphContacts>;
  (*lmp->modify->compute_map)["hertzmorph/energy"] = &make_compute<ComputeHertzmorphEnergy>;
}

int registrations() { return registered; }
void count_registration() { ++registered; }

}  // namespace hertzmorph::lmp

