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
#include <algorithm>
#include <cmath>
#include <string>

#include "hertzmorph/input_error.h"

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

// Atom i's orientation normalised in place, or an ERROR naming the style, the atom, the value and
// what is valid: zero (never set: atom_style sphere's custom array starts at 0), not finite, or a
// norm so far from 1 (outside [1e-3, 1e3]) that it is no orientation (a norm of 1e-320 is not "0").
// The norm is computed scaled by the largest component, so no square underflows or overflows.
inline void normalise_orientation(LAMMPS_NS::LAMMPS* lmp, double* q, int i, const std::string& who) {
  const std::string value = "d2_hm_quat = (" + format_number(q[0]) + ", " + format_number(q[1]) + ", " +
                            format_number(q[2]) + ", " + format_number(q[3]) + ")";
  const std::string atom = who + ": atom " + std::to_string(lmp->atom->tag[i]) + ": ";
  double largest = 0.0;
  for (int k = 0; k < 4; ++k) {
    if (!std::isfinite(q[k])) lmp->error->one(FLERR, atom + value + " is not finite; valid is a unit quaternion (w, x, y, z)");
    largest = std::max(largest, std::abs(q[k]));
  }
  if (largest == 0.0)
    lmp->error->one(FLERR, atom + value + " was never set; give every atom an orientation (w, x, y, z), e.g. "
                                          "`set group all d2_hm_quat[1] 1.0` for the identity, or the d2_hm_quat "
                                          "columns of read_data");
  double sum = 0.0;
  for (int k = 0; k < 4; ++k) sum += (q[k] / largest) * (q[k] / largest);
  const double norm = largest * std::sqrt(sum);
  if (!(norm >= 1e-3 && norm <= 1e3))
    lmp->error->one(FLERR, atom + value + " has norm " + format_number(norm) +
                               ": not an orientation; valid is a unit quaternion (w, x, y, z); norms in [0.001, 1000] "
                               "are normalised at set-up");
  for (int k = 0; k < 4; ++k) q[k] /= norm;
}

inline Eigen::Quaterniond quaternion(const double* q) { return Eigen::Quaterniond(q[0], q[1], q[2], q[3]); }
inline void store(double* q, const Eigen::Quaterniond& value) {
  q[0] = value.w();
  q[1] = value.x();
  q[2] = value.y();
  q[3] = value.z();
}

}  // namespace hertzmorph::lmp
