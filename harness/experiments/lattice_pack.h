// A dense, confined pack for benchmarks and tests: bodies of one shape on a lattice whose spacing
// is the body's extent along each axis shrunk by `squeeze`, so that neighbours touch with a small
// overlap, jittered in position and orientation from a seeded generator, inside six walls placed
// at the lattice's faces. Deterministic for a given seed.
#pragma once

#include <cstdint>

#include "engine/scene.h"

namespace hertzmorph::experiments {

struct LatticePackConfig {
  ShapeParameters shape{1.0, 1.0, 0.0063};
  int count = 1000;           // bodies (rounded to the nearest lattice n x n x n with n^3 >= count, then cut)
  double squeeze = 2e-3;      // relative overlap of neighbours along the lattice axes
  double jitter_angle = 0.05; // rad, random turn of each body about a random axis
  double jitter_position = 1e-4;  // relative to the spacing
  std::uint64_t seed = 1;
};

// Adds the bodies and the walls to the scene (which must be empty).
void build_lattice_pack(engine::Scene& scene, const LatticePackConfig& config);

}  // namespace hertzmorph::experiments
