#include "geometry/clump.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "hertzmorph/input_error.h"

namespace hertzmorph::geometry {
namespace {

double semi_axis(const SemiAxes& axes, int k) { return k == 0 ? axes.a : k == 1 ? axes.b : axes.c; }

// Distance from (0, .., t, ..) on axis L to the ellipse of semi-axes (L, p) in one principal
// plane: minimise p^2 (1 - z^2/L^2) + (z - t)^2 over z; the minimiser z = t L^2/(L^2 - p^2) is
// valid while |z| <= L, i.e. |t| <= L - p^2/L; beyond, the nearest point is the tip: L - |t|.
double plane_distance(double length, double across, double t) {
  // Precondition: length >= across (the pebbles lie on the longest axis). Equal: a circle.
  const double at = std::abs(t);
  if (!(length > across) || at >= length - across * across / length) return length - at;
  const double z = at * length * length / (length * length - across * across);
  return std::sqrt(across * across * (1.0 - z * z / (length * length)) + (z - at) * (z - at));
}

}  // namespace

double inscribed_radius_on_axis(const SemiAxes& axes, int axis, double t) {
  const double length = semi_axis(axes, axis);
  const double p = semi_axis(axes, (axis + 1) % 3), q = semi_axis(axes, (axis + 2) % 3);
  return std::min(plane_distance(length, p, t), plane_distance(length, q, t));
}

ClumpTemplate bubble_pack(const SemiAxes& axes, int spheres) {
  require("spheres", spheres, closed_closed(1.0, 10000.0));
  ClumpTemplate clump;
  clump.axes = axes;
  const std::array<double, 3> lengths = {axes.a, axes.b, axes.c};
  const int axis = static_cast<int>(std::max_element(lengths.begin(), lengths.end()) - lengths.begin());
  const double length = lengths[axis];
  const double p = lengths[(axis + 1) % 3], q = lengths[(axis + 2) % 3];
  const double tip_radius = std::min(p, q) * std::min(p, q) / length;
  const double z_max = length - tip_radius;
  clump.spheres_requested = spheres;
  // A sphere's medial axis is its centre: one pebble, the sphere itself, whatever was asked (N
  // pebbles there would coincide, and two such clumps would touch at N^2 pebble contacts at once).
  if (!(z_max > 1e-9 * length)) spheres = 1;
  for (int k = 0; k < spheres; ++k) {
    const double t = spheres == 1 ? 0.0 : -z_max + 2.0 * z_max * k / (spheres - 1);
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    centre[axis] = t;
    clump.pebbles.push_back({centre, spheres == 1 ? axes.shortest() : inscribed_radius_on_axis(axes, axis, t)});
  }
  // Surface error: from each sampled surface point in to the nearest pebble surface.
  const double scale = std::cbrt(axes.a * axes.b * axes.c);
  double sum = 0.0;
  const int rings = 64, around = 64;
  for (int i = 0; i < rings; ++i) {
    const double polar = std::acos(1.0 - 2.0 * (i + 0.5) / rings);
    for (int j = 0; j < around; ++j) {
      const Eigen::Vector3d point = surface_point(axes, polar, 2.0 * kPi * (j + 0.5) / around);
      double gap = INFINITY;
      for (const Pebble& pebble : clump.pebbles) gap = std::min(gap, (point - pebble.centre).norm() - pebble.radius);
      gap = std::max(0.0, gap);
      clump.surface_error_max = std::max(clump.surface_error_max, gap / scale);
      sum += gap / scale;
    }
  }
  clump.surface_error_mean = sum / (rings * around);
  for (std::size_t k = 1; k < clump.pebbles.size(); ++k)
    clump.ridge_angle_min = std::min(clump.ridge_angle_min, ridge_angle(clump.pebbles[k - 1], clump.pebbles[k]));
  return clump;
}

PebbleAxis pebble_axis(const ClumpTemplate& clump) {
  PebbleAxis line;
  if (clump.pebbles.empty()) return line;
  for (const Pebble& p : clump.pebbles) line.radius_max = std::max(line.radius_max, p.radius);
  for (int axis = 0; axis < 3; ++axis) {
    bool on_axis = true;
    for (std::size_t k = 0; k < clump.pebbles.size() && on_axis; ++k) {
      const Eigen::Vector3d& c = clump.pebbles[k].centre;
      on_axis = c[(axis + 1) % 3] == 0.0 && c[(axis + 2) % 3] == 0.0 &&
                (k == 0 || clump.pebbles[k - 1].centre[axis] <= c[axis]);
    }
    if (!on_axis) continue;
    line.axis = axis;
    for (const Pebble& p : clump.pebbles) line.coordinate.push_back(p.centre[axis]);
    return line;
  }
  return line;  // not a line: every pair is tested
}

Eigen::Vector3d surface_point_along(const SemiAxes& axes, const Eigen::Vector3d& inside, const Eigen::Vector3d& direction) {
  double t = 0.0;
  if (!ray_to_surface(axes, inside, direction, t)) t = 0.0;  // cannot miss from inside; round-off guard
  return inside + t * direction;
}

double ridge_angle(const Pebble& first, const Pebble& second) {
  const double d2 = (second.centre - first.centre).squaredNorm();
  const double r1 = first.radius, r2 = second.radius;
  const double cosine = std::clamp((r1 * r1 + r2 * r2 - d2) / (2.0 * r1 * r2), -1.0, 1.0);
  return 180.0 - std::acos(cosine) * 180.0 / kPi;
}

int pebbles_for_ridge_angle(const SemiAxes& axes, double angle, int max_spheres) {
  require("clump ridge angle", angle, open_open(0.0, 180.0));
  double reached = 0.0;
  // From two: one pebble has no ridge but leaves an elongated body's ends out (a sphere gets one
  // pebble from bubble_pack whatever is asked).
  for (int n = 2; n <= max_spheres; ++n) {
    const ClumpTemplate clump = bubble_pack(axes, n);
    if (clump.ridge_angle_min >= angle) return static_cast<int>(clump.pebbles.size());
    reached = std::max(reached, clump.ridge_angle_min);
  }
  throw InputError("clump ridge angle " + format_number(angle) + " degrees is not reached with " +
                   std::to_string(max_spheres) + " pebbles (reached " + format_number(reached) +
                   " degrees); valid angles are below that");
}

ClumpTemplate bubble_pack_to_error(const SemiAxes& axes, double target, int max_spheres) {
  require("target surface error", target, positive());
  ClumpTemplate best = bubble_pack(axes, 1);
  for (int n = 1; n <= max_spheres; ++n) {
    best = bubble_pack(axes, n);
    if (best.surface_error_max <= target) return best;
  }
  throw InputError("target surface error " + format_number(target) + " is not reached with " +
                   std::to_string(max_spheres) + " spheres (reached " + format_number(best.surface_error_max) +
                   "); valid targets are at least that");
}

}  // namespace hertzmorph::geometry
