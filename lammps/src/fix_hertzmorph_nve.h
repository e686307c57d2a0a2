// fix ID group hertzmorph/nve: velocity Verlet for translation and, for rotation, the harness's
// symplectic splitting of the free rigid body (harness/engine/integrator.cpp, free_rotation: exact
// turns about the principal axes X(h/2) Y(h/2) Z(h) Y(h/2) X(h/2) at constant world angular
// momentum), from d2_hm_quat and d2_hm_angmom; sets omega (world) = R I^-1 R^T L for the pair style
// and for dumps. The principal inertia is the solid ellipsoid's, m (b^2 + c^2) / 5, ...
#pragma once

#include <vector>

#include "body_data.h"
#include "lammps_headers.h"

namespace hertzmorph::lmp {

class FixHertzmorphNVE : public LAMMPS_NS::Fix {
 public:
  FixHertzmorphNVE(LAMMPS_NS::LAMMPS* lmp, int narg, char** arg);
  static LAMMPS_NS::Fix* creator(LAMMPS_NS::LAMMPS* lmp, int narg, char** arg) {
    return new FixHertzmorphNVE(lmp, narg, arg);
  }
  // Makes the per-atom arrays (fix HERTZMORPH_ATOM) when no fix has: here, not in the constructor,
  // which LAMMPS runs inside its add_fix, where a nested add_fix corrupts the fix list (exit 139).
  void post_constructor() override;
  int setmask() override;
  void init() override;
  void setup(int) override;
  void initial_integrate(int) override;
  void final_integrate() override;

 private:
  void update_omega(int i);
  // Atom i's principal inertia, m (b^2 + c^2) / 5 ..., from its shape, diameter and mass; computed
  // again only when one of them differs from the last time at this index.
  const Eigen::Vector3d& inertia_of(int i);
  struct InertiaMemo {
    double aspect_ratio = 0.0, sphericity_index = 0.0, equivalent_diameter = -1.0, mass = -1.0;
    Eigen::Vector3d inertia = Eigen::Vector3d::Zero();
  };
  std::vector<InertiaMemo> inertia_;
  BodyArrays arrays_;
};

}  // namespace hertzmorph::lmp
