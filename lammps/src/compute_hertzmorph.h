// compute ID group hertzmorph/body: per-atom array, 7 columns: the orientation quaternion w, x, y, z
//   (body -> world) and the semi-axes a, b, c (m, along body x, y, z; Eq 5). For dump custom:
//   OVITO reads them as Orientation.W/X/Y/Z and Aspherical Shape.X/Y/Z (docs/lammps.md). Its
//   global scalar is the group's rotational kinetic energy, sum of omega . L / 2 (J).
// compute ID all hertzmorph/contacts: local array, one row per active particle-particle contact of
//   the last force computation, 17 columns: tag 1, tag 2 (tag 1 < tag 2), contact point x y z (m),
//   normal x y z (from 1 to 2), force on 2 x y z (N), Hertz force F_H, normal dashpot force,
//   |elastic shear force|, |shear dashpot force| (N), overlap (m), effective radius R_m (m). Its
//   global scalar is the number of active particle-particle contacts (all ranks).
#pragma once

#include <vector>

#include "body_data.h"
#include "lammps_headers.h"

namespace hertzmorph::lmp {

class ComputeHertzmorphBody : public LAMMPS_NS::Compute {
 public:
  ComputeHertzmorphBody(LAMMPS_NS::LAMMPS* lmp, int narg, char** arg);
  ~ComputeHertzmorphBody() override;
  void init() override;
  void compute_peratom() override;
  double compute_scalar() override;
  double memory_usage() override;

 private:
  int nmax_ = 0;
  double** values_ = nullptr;
  BodyArrays arrays_;
};

// compute ID all hertzmorph/energy: global vector of 3, summed over all ranks, J: [1] the elastic
//   strain energy stored in the contacts now (particle-particle and with every fix hertzmorph/wall),
//   [2] the work dissipated by slip and [3] by the normal and shear dashpots, both since the start of
//   the first run with this compute defined (the pair tracks energies only then; not kept in restart
//   files). Frictional and viscous losses, e.g. against the drop of kinetic energy in a settling bed.
class ComputeHertzmorphEnergy : public LAMMPS_NS::Compute {
 public:
  ComputeHertzmorphEnergy(LAMMPS_NS::LAMMPS* lmp, int narg, char** arg);
  void init() override;
  void compute_vector() override;

 private:
  double values_[3] = {0.0, 0.0, 0.0};
};

class ComputeHertzmorphContacts : public LAMMPS_NS::Compute {
 public:
  ComputeHertzmorphContacts(LAMMPS_NS::LAMMPS* lmp, int narg, char** arg);
  ~ComputeHertzmorphContacts() override;
  void init() override;
  void compute_local() override;
  double compute_scalar() override;
  double memory_usage() override;

 private:
  int rows_ = 0;
  double** values_ = nullptr;
};

}  // namespace hertzmorph::lmp
