// hertzmorph-lmp's LAMMPS::post_create (style_registry.h): the library's own, then the styles, so
// that they survive `clear`. Only in the executable: a program that loads liblammps itself (Python)
// registers them through python_module.cpp instead.
#include <dlfcn.h>

#include <cstdio>
#include <cstdlib>

#include "lammps_headers.h"
#include "style_registry.h"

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
  hertzmorph::lmp::count_registration();
}
