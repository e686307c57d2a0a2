// Flat walls (infinite planes) with a prescribed velocity, and the closed-form
// ellipsoid-plane contact.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "geometry/ellipsoid_contact.h"

namespace hertzmorph::engine {

struct Wall {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();      // a point on the plane, m
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();     // unit, pointing into the domain
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();    // m/s, prescribed
  double friction = 0.0;                                 // wall contacts are frictionless by default
  double young_modulus = 0.0;  // Pa; 0: the particles' material (a very large value: a rigid wall)
  double poisson_ratio = -1.0; // < 0: the particles' material
  // Summed over the wall's contacts each step:
  Eigen::Vector3d force = Eigen::Vector3d::Zero();       // N, force ON the wall
  double normal_stiffness = 0.0;                         // N/m, sum of k_n
};

// Closed form: the ellipsoid's point deepest along -normal is x - M n / sqrt(n^T M n),
// M = R diag(a^2, b^2, c^2) R^T; the gap is its height above the plane. The contact normal points
// from the wall (end 1) to the body (end 2), i.e. along the wall normal.
struct WallContact {
  double gap = 0.0;                                        // m, < 0 overlap
  Eigen::Vector3d contact_point = Eigen::Vector3d::Zero();  // midway between plane and body point
  Eigen::Vector3d surface_point_body = Eigen::Vector3d::Zero();  // on the body, body frame
};

WallContact ellipsoid_wall_contact(const geometry::EllipsoidPose& body, const Wall& wall);

}  // namespace hertzmorph::engine
