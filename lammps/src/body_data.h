// Each body's per-atom data in LAMMPS (atom_style sphere plus three custom arrays):
//   diameter (atom_style sphere)  D_e, the equivalent diameter (Eq 4); `set density` then gives the
//                                 ellipsoid's mass pi rho D_e^3 / 6 exactly
//   d2_hm_shape[1], [2]           aspect ratio Omega (Eq 2) and sphericity index S (Eq 3)
//   d2_hm_quat[1..4]              orientation w, x, y, z (body -> world; normalised at setup)
//   d2_hm_angmom[1..3]            angular momentum in world axes, kg m^2/s
// The arrays come from `fix HERTZMORPH_ATOM all property/atom d2_hm_shape 2 d2_hm_quat 4
// d2_hm_angmom 3 ghost yes` (given before read_data to read them from a data file, or made by
// pair_style hertzmorph when absent).
#pragma once

#include <Eigen/Geometry>
#include <string>

#include "lammps_headers.h"

namespace hertzmorph::lmp {

inline constexpr const char* kAtomFixId = "HERTZMORPH_ATOM";
inline constexpr const char* kAtomFixCommand =
    "HERTZMORPH_ATOM all property/atom d2_hm_shape 2 d2_hm_quat 4 d2_hm_angmom 3 ghost yes";

struct BodyArrays {
  double** shape = nullptr;   // [i][0] Omega, [i][1] S
  double** quat = nullptr;    // [i][0..3] w, x, y, z
  double** angmom = nullptr;  // [i][0..2]
};

// Creates the arrays if no fix made them; `who` names the style asking, for messages.
inline void ensure_body_arrays(LAMMPS_NS::LAMMPS* lmp) {
  int flag = 0, cols = 0;
  if (lmp->atom->find_custom("hm_shape", flag, cols) < 0) lmp->modify->add_fix(std::string(kAtomFixCommand));
}

inline BodyArrays body_arrays(LAMMPS_NS::LAMMPS* lmp, const std::string& who) {
  BodyArrays b;
  LAMMPS_NS::Atom* atom = lmp->atom;
  const struct {
    const char* name;
    int columns;
    double*** slot;
  } wanted[] = {{"hm_shape", 2, &b.shape}, {"hm_quat", 4, &b.quat}, {"hm_angmom", 3, &b.angmom}};
  for (const auto& w : wanted) {
    int flag = 0, cols = 0;
    const int index = atom->find_custom(w.name, flag, cols);
    if (index < 0 || flag != 1 || cols != w.columns)
      lmp->error->all(FLERR, who + " needs the per-atom array d2_" + w.name + " with " + std::to_string(w.columns) +
                                 " columns; add `fix " + kAtomFixCommand + "` before read_data or create_atoms");
    *w.slot = atom->darray[index];
  }
  return b;
}

inline Eigen::Quaterniond quaternion(const double* q) { return Eigen::Quaterniond(q[0], q[1], q[2], q[3]); }
inline void store(double* q, const Eigen::Quaterniond& value) {
  q[0] = value.w();
  q[1] = value.x();
  q[2] = value.y();
  q[3] = value.z();
}

}  // namespace hertzmorph::lmp
