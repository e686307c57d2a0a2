// The hertzmorph styles in a LAMMPS instance, and kept there across `clear`.
//
// LAMMPS keeps its style maps in Force and Modify, which `clear` deletes and builds again from the
// styles compiled into the library: registered styles are gone after it (Debian's 20220106 has no
// `plugin` command to load them again). Every construction of those objects, the first and each
// `clear`'s, ends in LAMMPS::post_create(), which the library calls through its procedure linkage
// table; hertzmorph-lmp defines that function (post_create_hook.cpp): it runs the library's own, then
// registers the styles into the new maps. So `clear` keeps pair_style hertzmorph and the fixes and
// computes, in multi-stage decks and loops alike.
#pragma once

namespace LAMMPS_NS {
class LAMMPS;
}

namespace hertzmorph::lmp {

// pair_style hertzmorph, fix hertzmorph/nve, hertzmorph/wall, hertzmorph/history, compute
// hertzmorph/body, hertzmorph/contacts into the instance's current style maps.
void register_styles(LAMMPS_NS::LAMMPS* lmp);

// How many times post_create registered them in this process (the first construction and each
// `clear`): 0 means the interposition did not take, and main registers them itself.
int registrations();
void count_registration();  // post_create_hook.cpp, after it registered them

}  // namespace hertzmorph::lmp
