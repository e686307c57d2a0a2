// The 64-body scene that the thread, kernel and path tests step: a squeezed, jittered lattice of one
// shape (experiments/lattice_pack.h) under gravity, Table 1 material, frictional walls, energies
// tracked, and random-looking (fixed) velocities and spins; optionally every body a clump.
#pragma once

#include <cmath>

#include "engine/scene.h"
#include "experiments/lattice_pack.h"

namespace hertzmorph::testing {

inline void build_pack_scene(engine::Scene& scene, const ShapeParameters& shape, int clump_spheres = 0) {
  experiments::LatticePackConfig config;
  config.shape = shape;
  config.count = 64;
  config.squeeze = 3e-3;
  config.jitter_angle = 0.2;
  experiments::build_lattice_pack(scene, config);
  for (engine::Wall& wall : scene.walls) wall.friction = 0.3;
  scene.settings.gravity = Eigen::Vector3d(0.0, 0.0, -9.81);
  scene.settings.energy_tracking = true;
  if (clump_spheres > 0)
    for (std::size_t i = 0; i < scene.bodies.size(); ++i) scene.make_clump(i, clump_spheres);
  for (std::size_t i = 0; i < scene.bodies.size(); ++i) {
    const double s = std::sin(1.0 + static_cast<double>(i)), c = std::cos(2.0 + 3.0 * static_cast<double>(i));
    scene.bodies.velocity[i] = Eigen::Vector3d(0.02 * s, -0.02 * c, 0.01 * s * c);
    scene.bodies.set_angular_velocity(i, Eigen::Vector3d(5.0 * c, 3.0 * s, -4.0 * s * c));
  }
}

}  // namespace hertzmorph::testing
