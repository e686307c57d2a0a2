// A LAMMPS data file (atom_style sphere) of a scene's bodies, so that a peer code can run the very
// same configuration: stock LAMMPS's granular styles (bench/peers/, spheres only) or the project's
// own front end, hertzmorph-lmp (lammps/, ellipsoids).
#pragma once

#include <Eigen/Core>
#include <string>

#include "engine/bodies.h"

namespace hertzmorph::io {

enum class LammpsFlavour {
  // Stock LAMMPS (pair_style granular): spheres only; Atoms and Velocities sections.
  granular,
  // hertzmorph-lmp (docs/lammps.md): any exact ellipsoids. The Atoms section's diameter is the
  // equivalent diameter D_e (so LAMMPS's sphere mass pi rho D_e^3 / 6 is the ellipsoid's), and a
  // section `Hertzmorph` holds each body's shape, orientation and angular momentum:
  //   id Omega S qw qx qy qz Lx Ly Lz     (quaternion body -> world, L in world axes, kg m^2/s)
  // read with
  //   fix HERTZMORPH_ATOM all property/atom d2_hm_shape 2 d2_hm_quat 4 d2_hm_angmom 3 ghost yes
  //   read_data FILE fix HERTZMORPH_ATOM NULL Hertzmorph
  hertzmorph,
};

// Columns of Atoms: id type diameter density x y z (SI units, LAMMPS `units si`; the type is the
// body's material index + 1); Velocities (id v omega) follow when any body moves. Throws
// InputError for a body the flavour cannot carry: not a sphere (granular); a clump or a body with
// fixed degrees of freedom (hertzmorph).
std::string lammps_data(const engine::Bodies& bodies, const Eigen::Vector3d& box_min, const Eigen::Vector3d& box_max,
                        const std::string& title, LammpsFlavour flavour = LammpsFlavour::granular);

}  // namespace hertzmorph::io
