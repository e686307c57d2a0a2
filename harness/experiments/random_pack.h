// Random loose packing for sample generation: bodies of given kinds at random positions and
// orientations in a box, none overlapping (random sequential addition, exact ellipsoid test),
// every body wholly inside the box. Deterministic for a given seed (std::mt19937_64, whose
// output the standard fixes, and our own mapping to doubles).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <optional>

#include "engine/bodies.h"
#include "io/inputs.h"

namespace hertzmorph::experiments {

struct ParticleKind {
  std::string name;
  ShapeParameters shape{1.0, 1.0, 0.0063};
  double number_fraction = 1.0;  // of the bodies; the fractions of a mix sum to 1
  // The kind's own material (elastic constants, density, damping; a mix file's "material"), else the
  // run's. Friction is always the run's: the triaxial stages set it.
  std::optional<Material> material;
};

struct RandomPackConfig {
  std::vector<ParticleKind> kinds;
  std::size_t count = 500;
  Eigen::Vector3d box_min = Eigen::Vector3d::Zero();  // m
  Eigen::Vector3d box_max = Eigen::Vector3d::Zero();  // m
  double density = 2500.0;                             // kg/m^3, for kinds without their own material
  std::uint64_t seed = 1;
  // Bodies keep this relative clearance: their shapes scaled by (1 + clearance) must not overlap.
  double clearance = 0.01;
  std::size_t max_attempts = 2000;  // per body, then the box is reported too small
};

// How many bodies of each kind (largest remainder, in the order of `kinds`); sums to count.
std::vector<std::size_t> kind_counts(const std::vector<ParticleKind>& kinds, std::size_t count);

// Adds the bodies to `bodies` (the largest kinds placed first) and returns each body's kind index.
// Throws hertzmorph::InputError when a body cannot be placed (the box is too small for the count).
std::vector<std::size_t> random_pack(engine::Bodies& bodies, const RandomPackConfig& config);

// A uniformly random rotation from three uniform numbers in [0, 1) (Shoemake 1992).
Eigen::Quaterniond uniform_rotation(double u1, double u2, double u3);

}  // namespace hertzmorph::experiments
