// fix ID group hertzmorph/wall px py pz nx ny nz [friction MU] [young_modulus E] [poisson_ratio NU]
//                                                [velocity vx vy vz]
// A plane through (px, py, pz) with unit normal n pointing into the domain, moving at a prescribed
// velocity; frictionless by default; the bodies' own elastic constants unless given (a very large
// E makes it rigid). The ellipsoid-plane contact in closed form (the harness's
// ellipsoid_wall_contact), the law as for pairs, the history in fix hertzmorph/history. Its global
// vector: f_ID[1..3] the force ON the wall, N, and f_ID[4] the number of active contacts, summed
// over all ranks; its scalar f_ID the strain energy of its contacts, J (`fix_modify ID energy yes`
// adds it to pe). A restart file keeps where a moving wall was: the same fix command (same ID,
// same point) after read_restart continues from there; a wall given at another point is taken as
// given, with a WARNING. Its contacts' history is keyed by its ID: wall contacts in the history that
// belong to no hertzmorph/wall (one removed, or given again under another ID) are named by a WARNING
// at set-up and start afresh.
#pragma once

#include <vector>

#include <Eigen/Core>
#include <cstdio>

#include "body_data.h"
#include "lammps_headers.h"

namespace hertzmorph::lmp {

class PairHertzmorph;

class FixHertzmorphWall : public LAMMPS_NS::Fix {
 public:
  FixHertzmorphWall(LAMMPS_NS::LAMMPS* lmp, int narg, char** arg);
  // Makes the per-atom arrays (fix HERTZMORPH_ATOM) when no fix has: here, not in the constructor,
  // which LAMMPS runs inside its add_fix, where a nested add_fix corrupts the fix list (exit 139).
  void post_constructor() override;
  int setmask() override;
  void init() override;
  void setup(int) override;
  void post_integrate() override;
  void post_force(int) override;
  double compute_vector(int n) override { return wall_force_[n]; }
  double compute_scalar() override { return strain_energy_; }
  void write_restart(FILE* fp) override;
  void restart(char* buf) override;
  double history_key() const { return key_; }
  // J, this rank's atoms' contacts with the wall, tallied while the pair tracks energy
  // (PairHertzmorph::tracks_energy): the work dissipated by slip and by the dashpots.
  double strain_energy() const { return strain_energy_; }  // J, of its contacts now (all ranks)
  double slip_dissipated() const { return slip_dissipated_; }
  double dashpot_dissipated() const { return dashpot_dissipated_; }

 private:
  void contacts(bool setup);
  Eigen::Vector3d point_, normal_, velocity_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d given_point_;  // the command's point (a restart compares it with the file's)
  double friction_ = 0.0, young_modulus_ = 0.0, poisson_ratio_ = -1.0;
  double key_ = -1.0;
  std::uint64_t pass_ = 0;
  // The local atoms with an entry of this wall after the last pass (and the atom count then).
  std::vector<int> touched_, touched_next_;
  int touched_nlocal_ = -1;
  double wall_force_[4] = {0.0, 0.0, 0.0, 0.0};  // force on the wall (3), active contacts
  double strain_energy_ = 0.0;                    // J, of its contacts (all ranks)
  double slip_dissipated_ = 0.0, dashpot_dissipated_ = 0.0;
  PairHertzmorph* pair_ = nullptr;
  BodyArrays arrays_;
};

}  // namespace hertzmorph::lmp
