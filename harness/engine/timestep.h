// Critical timestep estimates (docs/engine.md).
//
//   Rayleigh:  dt_R = pi R sqrt(rho / G) / (0.1631 nu + 0.8766), R the shortest semi-axis;
//   off-centre reduction for elongated bodies: a contact at surface point r with normal n sees
//   the effective mass m / (1 + m (r x n)^T I^-1 (r x n)); the largest such factor over the
//   surface divides dt by its square root;
//   Hertz contact time at impact speed v:  t_H = 2.868 (m*^2 / (R* E*^2 v))^(1/5).
#pragma once

#include <Eigen/Geometry>

#include "hertzmorph/ellipsoid.h"
#include "hertzmorph/material.h"

namespace hertzmorph::engine {

double rayleigh_timestep(double radius, const Material& material);

// max over the surface of 1 + m (r x n)^T I^-1 (r x n), sampled on a 64 x 32 parametric grid.
double off_centre_mass_factor(const SemiAxes& axes);

double hertz_contact_time(double effective_mass, double hertz_radius, double effective_modulus, double speed);

struct TimestepEstimate {
  double rayleigh = 0.0;         // s, of the body with the shortest semi-axis
  double mass_factor = 1.0;      // the off-centre factor of that body (>= 1)
  double critical = 0.0;         // s, rayleigh / sqrt(mass_factor)
  double safety = 0.2;
  double recommended() const { return safety * critical; }
};

TimestepEstimate estimate_timestep(const SemiAxes& axes, const Material& material, double safety = 0.2);

}  // namespace hertzmorph::engine
