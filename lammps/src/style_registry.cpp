#include "style_registry.h"

#include <dlfcn.h>

#include <cstdio>
#include <cstdlib>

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
}

int registrations() { return registered; }

}  // namespace hertzmorph::lmp

// The library's LAMMPS::post_create (its mangled name), found past this executable's definition.
// Invariant: called only from the library's constructor and Input::clear, after create(), with
// force and modify built.
void LAMMPS_NS::LAMMPS::post_create() {
  using PostCreate = void (*)(LAMMPS_NS::LAMMPS*);
  static const auto library = reinterpret_cast<PostCreate>(::dlsym(RTLD_NEXT, "_ZN9LAMMPS_NS6LAMMPS11post_createEv"));
  if (library == nullptr) {
    std::fprintf(stderr, "hertzmorph-lmp: liblammps has no LAMMPS::post_create to call (%s)\n", ::dlerror());
    std::abort();
  }
  library(this);
  hertzmorph::lmp::register_styles(this);
  ++hertzmorph::lmp::registered;
}
