// Stock LAMMPS styles that are silently wrong beside pair_style hertzmorph (issue 31, finding 3):
// each treats an atom as a sphere of its radius (D_e / 2), so on an ellipsoid it integrates, walls,
// counts or sums what is not there. Refused at set-up by name with the hertzmorph command to use;
// where the result is right for spheres, only a WARNING that the stock law is not this model.
#include <string>

#include "lammps_headers.h"
#include "pair_hertzmorph.h"

namespace hertzmorph::lmp {
namespace {

struct StockStyle {
  const char* style;
  bool fix;                // a fix (else a compute)
  const char* what;        // what it does with an ellipsoid
  const char* instead;     // the hertzmorph command
  bool wrong_for_spheres;  // a warning for a scene of spheres (else nothing)
};

constexpr StockStyle kStockStyles[] = {
    {"nve/sphere", true, "integrates each atom as a sphere: orientations stay frozen and the spin ignores the shape",
     "fix ID group hertzmorph/nve", false},
    {"nvt/sphere", true, "integrates each atom as a sphere", "fix ID group hertzmorph/nve", false},
    {"nph/sphere", true, "integrates each atom as a sphere", "fix ID group hertzmorph/nve", false},
    {"npt/sphere", true, "integrates each atom as a sphere", "fix ID group hertzmorph/nve", false},
    {"wall/gran", true, "meets each atom as a sphere of radius D_e/2 with LAMMPS's own granular law",
     "fix ID group hertzmorph/wall px py pz nx ny nz ...", true},
    {"wall/gran/region", true, "meets each atom as a sphere of radius D_e/2 with LAMMPS's own granular law",
     "fix ID group hertzmorph/wall (a plane per face)", true},
    {"pour", true, "inserts atoms without a hertzmorph shape, and no type has a default body",
     "pair_coeff T T ... shape OMEGA S D_E for the types it inserts (docs/lammps.md, insertion)", true},
    {"deposit", true, "inserts atoms without a hertzmorph shape, and no type has a default body",
     "pair_coeff T T ... shape OMEGA S D_E for the types it inserts (docs/lammps.md, insertion)", true},
    {"contact/atom", false, "counts overlaps of spheres of radius D_e/2, not contacts of the ellipsoids",
     "compute ID all hertzmorph/contacts (its scalar: the number of contacts)", false},
    {"erotate/sphere", false, "sums the rotational energy with a sphere's moment of inertia",
     "compute ID group hertzmorph/body (its scalar: the rotational kinetic energy)", false},
    {"erotate/sphere/atom", false, "gives each atom a sphere's rotational energy",
     "compute ID group hertzmorph/body", false},
    {"temp/sphere", false, "counts a sphere's rotational energy in the temperature", "compute ID group temp", false},
};

}  // namespace

void PairHertzmorph::check_stock_styles(bool ellipsoids) {
  for (const StockStyle& s : kStockStyles) {
    const int n = s.fix ? modify->nfix : modify->ncompute;
    for (int k = 0; k < n; ++k) {
      const std::string style = s.fix ? modify->fix[k]->style : modify->compute[k]->style;
      const std::string id = s.fix ? modify->fix[k]->id : modify->compute[k]->id;
      if (style != s.style) continue;
      bool defaults = false;  // a type with a default body: what pour and deposit insert gets it
      for (const TypeShape& t : type_shapes_) defaults = defaults || t.set;
      if ((style == "pour" || style == "deposit") && defaults) continue;
      const std::string command = std::string(s.fix ? "fix " : "compute ") + id + " " + style;
      if (ellipsoids)
        error->all(FLERR, "pair_style hertzmorph: " + command + " " + s.what +
                              ", which is wrong for the ellipsoids of this run; use " + s.instead + " instead (docs/lammps.md)");
      else if (s.wrong_for_spheres && comm->me == 0 && style != "pour" && style != "deposit")
        error->warning(FLERR, "pair_style hertzmorph: " + command + " " + s.what + ", not this model; for the same law use " +
                                  s.instead);
    }
  }
}

}  // namespace hertzmorph::lmp
