// A LAMMPS data file (atom_style sphere) of a scene's bodies, so that a peer code can run the very
// same configuration (bench/peers/). Spheres only: LAMMPS granular pair styles have no ellipsoids.
#pragma once

#include <Eigen/Core>
#include <string>

#include "engine/bodies.h"

namespace hertzmorph::io {

// Columns: id type diameter density x y z (SI units, LAMMPS `units si`); velocities follow when any
// body moves. Throws InputError when a body is not a sphere.
std::string lammps_data(const engine::Bodies& bodies, const Eigen::Vector3d& box_min, const Eigen::Vector3d& box_max,
                        const std::string& title);

}  // namespace hertzmorph::io
