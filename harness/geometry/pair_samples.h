// Random overlapping ellipsoid pairs for narrow-phase benchmarks (bench_engine, harness bench suite):
// both bodies turned by seeded random rotations, B placed along a random direction by bisection on
// the distance so that the narrow phase's gap is -overlap.
#pragma once

#include <cstdint>
#include <vector>

#include "geometry/ellipsoid_contact.h"

namespace hertzmorph::geometry {

struct PairSamples {
  std::vector<EllipsoidPose> a, b;
  std::vector<double> lambda;  // each pair's converged maximiser (a warm start)
};

PairSamples random_overlapping_pairs(const ShapeParameters& shape, int count, double overlap, std::uint64_t seed);

}  // namespace hertzmorph::geometry
