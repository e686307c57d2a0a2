// Ellipsoid geometry from the article's morphology parameters: pure functions, SI units.
//
// Body frame: semi-axis a along x, b along y, c along z, centre at the origin.
// Invariant of every function here: a, b, c > 0 and finite (checked by semi_axes_eq5).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "hertzmorph/carlson.h"
#include "hertzmorph/input_error.h"

namespace hertzmorph {

inline constexpr double kPi = 3.14159265358979323846;

// The article's shape parameters. sphericity_index is S = ab/c^2 of Eq 3 (NOT Wadell's
// sphericity, see wadell_sphericity and docs/model.md).
struct ShapeParameters {
  double aspect_ratio;         // Omega = a/c, Eq 2, in (0, 1]
  double sphericity_index;     // S = ab/c^2, Eq 3, in (0, 1]
  double equivalent_diameter;  // D_e, Eq 4, m, > 0
};

struct SemiAxes {
  double a;  // m, along body x
  double b;  // m, along body y
  double c;  // m, along body z
  double longest() const { return std::max({a, b, c}); }
  double shortest() const { return std::min({a, b, c}); }
  bool is_sphere() const { return a == b && b == c; }
};

inline const Range& aspect_ratio_range() { static const Range r = open_closed(0.0, 1.0); return r; }
inline const Range& sphericity_index_range() { static const Range r = open_closed(0.0, 1.0); return r; }
// 1 nm to 1 km: outside it the semi-axes' squares and the volume leave double's range.
inline const Range& equivalent_diameter_range() { static const Range r = closed_closed(1e-9, 1e3, "m"); return r; }

inline void check_shape(const ShapeParameters& shape) {
  require("aspect_ratio", shape.aspect_ratio, aspect_ratio_range());
  require("sphericity", shape.sphericity_index, sphericity_index_range());
  require("equivalent_diameter", shape.equivalent_diameter, equivalent_diameter_range());
}

// Eq 5: a = Omega (D_e^3 / 8S)^(1/3), b = (S/Omega) (D_e^3 / 8S)^(1/3), c = (D_e^3 / 8S)^(1/3).
// With the article's rounded P2/P5 values a > b can result (paper-notes §3): the ellipsoid is
// still the one Eq 5 defines; only the "a <= b <= c" naming is lost. If S > Omega, b > c.
inline SemiAxes semi_axes_eq5(const ShapeParameters& shape) {
  check_shape(shape);
  const double c = shape.equivalent_diameter / (2.0 * std::cbrt(shape.sphericity_index));  // (D_e^3 / 8S)^(1/3)
  const double a = shape.aspect_ratio * c;
  const double b = shape.sphericity_index / shape.aspect_ratio * c;
  if (shape.aspect_ratio == 1.0 && shape.sphericity_index == 1.0) return {c, c, c};  // exact sphere
  return {a, b, c};
}

// Eq 4: V = (4/3) pi a b c = pi D_e^3 / 6.
inline double volume(const SemiAxes& axes) { return 4.0 / 3.0 * kPi * axes.a * axes.b * axes.c; }

inline double mass(const SemiAxes& axes, double density) { return density * volume(axes); }

// Principal moments of inertia of a solid ellipsoid about its centre, body axes x, y, z.
inline Eigen::Vector3d principal_inertia(const SemiAxes& axes, double body_mass) {
  const double a2 = axes.a * axes.a, b2 = axes.b * axes.b, c2 = axes.c * axes.c;
  return Eigen::Vector3d(b2 + c2, a2 + c2, a2 + b2) * (body_mass / 5.0);
}

// Surface area A = 4 pi a b c R_G(1/a^2, 1/b^2, 1/c^2) (exact for any triaxial ellipsoid).
inline double surface_area(const SemiAxes& axes) {
  if (axes.is_sphere()) return 4.0 * kPi * axes.a * axes.a;
  return 4.0 * kPi * axes.a * axes.b * axes.c *
         carlson::rg(1.0 / (axes.a * axes.a), 1.0 / (axes.b * axes.b), 1.0 / (axes.c * axes.c));
}

// Wadell's true sphericity: area of the equal-volume sphere over the surface area,
// (36 pi V^2)^(1/3) / A. This is the left-hand side of Eq 3; it differs from S = ab/c^2.
inline double wadell_sphericity(const SemiAxes& axes) {
  const double v = volume(axes);
  return std::cbrt(36.0 * kPi * v * v) / surface_area(axes);
}

// The implicit surface F(p) = x^2/a^2 + y^2/b^2 + z^2/c^2 - 1; F(p) = 0 on the surface.
inline double implicit_surface(const SemiAxes& axes, const Eigen::Vector3d& p) {
  return p.x() * p.x() / (axes.a * axes.a) + p.y() * p.y() / (axes.b * axes.b) + p.z() * p.z() / (axes.c * axes.c) -
         1.0;
}

// Outward unit normal at a surface point p (body frame): grad F / |grad F|.
inline Eigen::Vector3d outward_normal(const SemiAxes& axes, const Eigen::Vector3d& p) {
  const Eigen::Vector3d gradient(p.x() / (axes.a * axes.a), p.y() / (axes.b * axes.b), p.z() / (axes.c * axes.c));
  return gradient.normalized();
}

struct PrincipalCurvatures {
  double major;  // 1/m, the larger principal curvature
  double minor;  // 1/m, the smaller principal curvature
  double sum() const { return major + minor; }
};

// Closed-form curvatures of an ellipsoid at a surface point p (body frame), valid everywhere
// (tips, equator, umbilics), from the implicit surface's gradient and Hessian:
//   h = sqrt(x^2/a^4 + y^2/b^4 + z^2/c^4)
//   Gaussian K = 1 / (a^2 b^2 c^2 h^4)
//   mean     H = (a^2 + b^2 + c^2 - |p|^2) / (2 a^2 b^2 c^2 h^3)
//   kappa    = H +- sqrt(H^2 - K)
// These equal the extremes over theta of Appendix A's Eq A14 wherever z != 0.
inline double mean_curvature(const SemiAxes& axes, const Eigen::Vector3d& p) {
  const double a2 = axes.a * axes.a, b2 = axes.b * axes.b, c2 = axes.c * axes.c;
  const double h2 = p.x() * p.x() / (a2 * a2) + p.y() * p.y() / (b2 * b2) + p.z() * p.z() / (c2 * c2);
  const double h = std::sqrt(h2);
  return (a2 + b2 + c2 - p.squaredNorm()) / (2.0 * a2 * b2 * c2 * h2 * h);
}

inline double gaussian_curvature(const SemiAxes& axes, const Eigen::Vector3d& p) {
  const double a2 = axes.a * axes.a, b2 = axes.b * axes.b, c2 = axes.c * axes.c;
  const double h2 = p.x() * p.x() / (a2 * a2) + p.y() * p.y() / (b2 * b2) + p.z() * p.z() / (c2 * c2);
  return 1.0 / (a2 * b2 * c2 * h2 * h2);
}

inline PrincipalCurvatures principal_curvatures(const SemiAxes& axes, const Eigen::Vector3d& p) {
  const double mean = mean_curvature(axes, p);
  const double gauss = gaussian_curvature(axes, p);
  // H^2 - K >= 0 in exact arithmetic; round-off at umbilic points can make it slightly negative.
  const double split = std::sqrt(std::max(0.0, mean * mean - gauss));
  return {mean + split, mean - split};
}

// Point on the surface at parametric angles (polar from +z, azimuth from +x).
inline Eigen::Vector3d surface_point(const SemiAxes& axes, double polar, double azimuth) {
  return {axes.a * std::sin(polar) * std::cos(azimuth), axes.b * std::sin(polar) * std::sin(azimuth),
          axes.c * std::cos(polar)};
}

// Support: the surface point whose outward normal is the unit vector d (body frame),
// M d / sqrt(d^T M d) with M = diag(a^2, b^2, c^2); its distance along d, sqrt(d^T M d), is the
// ellipsoid's half-width along d.
inline double half_width(const SemiAxes& axes, const Eigen::Vector3d& d) {
  return std::sqrt(d.x() * d.x() * axes.a * axes.a + d.y() * d.y() * axes.b * axes.b + d.z() * d.z() * axes.c * axes.c);
}
inline Eigen::Vector3d support_point(const SemiAxes& axes, const Eigen::Vector3d& d) {
  const Eigen::Vector3d scaled(axes.a * axes.a * d.x(), axes.b * axes.b * d.y(), axes.c * axes.c * d.z());
  return scaled / std::sqrt(d.dot(scaled));
}

// Where the line p + t d (body frame) leaves the surface: the larger root t of F(p + t d) = 0,
// in the form free of cancellation. Returns false if the line misses the ellipsoid.
inline bool ray_to_surface(const SemiAxes& axes, const Eigen::Vector3d& p, const Eigen::Vector3d& d, double& t) {
  const Eigen::Vector3d q(1.0 / (axes.a * axes.a), 1.0 / (axes.b * axes.b), 1.0 / (axes.c * axes.c));
  const double alpha = d.cwiseProduct(d).dot(q);
  const double beta = p.cwiseProduct(d).dot(q);
  const double gamma = p.cwiseProduct(p).dot(q) - 1.0;
  const double discriminant = beta * beta - alpha * gamma;
  if (!(discriminant >= 0.0)) return false;
  const double root = std::sqrt(discriminant);
  t = beta > 0.0 ? -gamma / (beta + root) : (root - beta) / alpha;
  return std::isfinite(t);
}

// A flat wall: both principal curvatures are zero.
inline PrincipalCurvatures flat_wall_curvatures() { return {0.0, 0.0}; }

}  // namespace hertzmorph
