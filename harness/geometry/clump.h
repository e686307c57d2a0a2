// Clumped ellipsoids, as the article built them in PFC: an ellipsoid filled with overlapping
// spheres ("pebbles"). Mass and inertia stay those of the true ellipsoid.
//
// Generator (a medial-axis bubble pack): N pebbles centred on the longest axis, evenly spaced on
// [-z_max, z_max], each the largest sphere inscribed in the ellipsoid at its centre (closed form
// below), with z_max = L - r_tip where r_tip = min(p, q)^2 / L is the smallest radius of curvature
// at the tip: the end pebbles then reach the tips exactly and match the tips' sharper curvature.
// One pebble: the centred sphere of the shortest semi-axis; a sphere always gets that one pebble. Exact for spheroids' medial axis;
// for a triaxial ellipsoid the axis chain is an approximation (its medial set is a sheet).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "hertzmorph/ellipsoid.h"

namespace hertzmorph::geometry {

struct Pebble {
  Eigen::Vector3d centre;  // body frame, m
  double radius;           // m
};

struct ClumpTemplate {
  SemiAxes axes{0.0, 0.0, 0.0};
  int spheres_requested = 0;  // what bubble_pack was asked for; a sphere gets one pebble whatever it is
  std::vector<Pebble> pebbles;
  // Distance from the ellipsoid's surface in to the clump's surface, over 4,096 surface points,
  // relative to the equivalent radius (abc)^(1/3).
  double surface_error_max = 0.0;
  double surface_error_mean = 0.0;
  // The sharpest ridge between neighbouring pebbles (ridge_angle of each consecutive pair), degrees:
  // 180 is a smooth surface (one pebble, or each inside its neighbour), 0 pebbles that do not touch.
  double ridge_angle_min = 180.0;
};

// The angle of the ridge where two overlapping pebbles' surfaces meet, degrees: 180 minus the angle
// between their outward normals on the intersection circle, cos(normals) = (r1^2 + r2^2 - d^2) /
// (2 r1 r2) for centres d apart. 180: no ridge (one sphere inside the other); 0: they do not touch.
// The smoothness PFC's bubble pack controls with its `distance` parameter (an angle in degrees, 0 to
// 180, larger is smoother: Taghavi 2011), read here as this ridge angle.
double ridge_angle(const Pebble& first, const Pebble& second);

// A clump's pebbles as a sorted line, for culling pebble pairs (Scene::clump_pair): when every
// pebble centre lies on one body axis in ascending order (bubble_pack's do), a pebble of another
// clump at coordinate s along that axis can only touch the pebbles with |t_j - s| <= its reach,
// a contiguous range found by bisection, instead of all N of them.
struct PebbleAxis {
  int axis = -1;                     // the body axis the centres lie on; -1: not a line (test all)
  std::vector<double> coordinate;    // m, each pebble's centre along it, ascending (pebble order)
  double radius_max = 0.0;           // m, the largest pebble
};
PebbleAxis pebble_axis(const ClumpTemplate& clump);

// Radius of the largest sphere inside the ellipsoid centred at t along body axis `axis` (0, 1, 2):
// the distance to the surface, minimised in the two principal planes that contain the axis.
double inscribed_radius_on_axis(const SemiAxes& axes, int axis, double t);

ClumpTemplate bubble_pack(const SemiAxes& axes, int spheres);

// The point where the ray from `inside` (body frame, inside the ellipsoid) along unit `direction`
// leaves the surface: the ellipsoid's surface point "at" a pebble's contact (the article's way of
// giving a clump the ellipsoid's curvature).
Eigen::Vector3d surface_point_along(const SemiAxes& axes, const Eigen::Vector3d& inside, const Eigen::Vector3d& direction);

// The body-frame surface point handed to the contact model for a pebble touching along unit
// `outward` (body frame, from the pebble's centre toward the other end): on the pebble itself when
// the pebbles' own curvature is used (`pebble_curvature`), else the clumped ellipsoid's surface point
// along the same ray (surface_point_along). The one choice of the clump-pair, clump-wall and
// two-particle pebble contacts.
inline Eigen::Vector3d pebble_surface_point(const SemiAxes& axes, const Pebble& pebble, const Eigen::Vector3d& outward,
                                            bool pebble_curvature) {
  if (pebble_curvature) return pebble.centre + pebble.radius * outward;
  return surface_point_along(axes, pebble.centre, outward);
}

// The fewest pebbles (up to max_spheres) whose ridge_angle_min is at least angle (degrees, in
// (0, 180)): the pebble count of a bubble pack of that smoothness. Depends on the shape only, not on
// the size (the ridge angle is scale-free). At least 2 (one pebble has no ridge, and no ends); a sphere: 1.
int pebbles_for_ridge_angle(const SemiAxes& axes, double angle, int max_spheres = 400);

// The fewest pebbles (up to max_spheres) whose surface_error_max is at most target.
ClumpTemplate bubble_pack_to_error(const SemiAxes& axes, double target, int max_spheres = 200);

}  // namespace hertzmorph::geometry
