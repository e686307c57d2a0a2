// Porosity of a region of an assembly, by sampling: the share of a regular grid of points in the
// region that lies in no body. A walled sample's whole-box porosity counts the loose layers along
// its flat walls (a particle cannot fill the space between its curved surface and a plane); the
// porosity of an interior region one particle length away from every wall does not (issue 13).
//
// Bodies are their ellipsoids (a clump counts as the ellipsoid it represents, as the whole-box
// porosity does: 1 - sum of ellipsoid volumes / box volume). A point inside two overlapping bodies
// counts once, so the sampled solid is the union; at the overlaps of a jammed packing (1e-3 of a
// diameter) the difference from the sum of volumes is far below the sampling error.
#pragma once

#include <Eigen/Core>

#include "engine/bodies.h"

namespace hertzmorph::analysis {

struct SampledPorosity {
  double porosity = 0.0;    // 1 - (points inside a body) / points
  std::size_t points = 0;   // sample points in the region
  double spacing = 0.0;     // m, the grid's spacing along each axis
};

// The porosity of the axis-aligned region [low, high] of the bodies' ellipsoids. The points are the
// centres of a grid of cells of about `spacing` per side (the count per axis rounded up, at least
// one). Exact for any region a body does not cut; for a body cut by the region's faces, the part
// inside. Requires low < high on every axis and spacing > 0 (std::invalid_argument otherwise).
// Costs about 27 bins' bodies per point: linear in the points and the bodies.
SampledPorosity sampled_porosity(const engine::Bodies& bodies, const Eigen::Vector3d& low, const Eigen::Vector3d& high,
                                 double spacing);

}  // namespace hertzmorph::analysis
