// The article's Appendix A, as printed: the surface as a graph z = c sqrt(1 - x^2/a^2 - y^2/b^2)
// (Eq A2), the first and second fundamental coefficients (Eqs A7, A11), the normal curvature in
// the direction theta (Eq A14) and the principal directions (Eq A16).
//
// Defined only where z != 0: the graph's derivatives blow up on the equator (paper-notes §4).
// hertzmorph uses the closed form of ellipsoid.h, valid everywhere; these functions are the
// reference it is tested against. By symmetry the curvature at (x, y, -z) equals that at (x, y, z).
#pragma once

#include <array>
#include <cmath>
#include <optional>

#include "hertzmorph/ellipsoid.h"

namespace hertzmorph::appendix_a {

struct FundamentalForms {
  double E, F, G;  // first fundamental coefficients, Eq A7
  double L, M, N;  // second fundamental coefficients, Eq A11 (inward normal, so convex > 0)
};

// Eq A2 for the height; returns nothing at (or beyond) the equator, where Appendix A is undefined.
inline std::optional<FundamentalForms> fundamental_forms(const SemiAxes& axes, double x, double y) {
  const double a = axes.a, b = axes.b, c = axes.c;
  const double radicand = 1.0 - x * x / (a * a) - y * y / (b * b);
  if (!(radicand > 0.0)) return std::nullopt;
  const double z = c * std::sqrt(radicand);                                     // Eq A2
  const double c4 = c * c * c * c, a2 = a * a, b2 = b * b, a4 = a2 * a2, b4 = b2 * b2, z2 = z * z, z3 = z2 * z;
  FundamentalForms forms{};
  forms.E = c4 * x * x / (a4 * z2) + 1.0;                                       // Eq A7
  forms.F = c4 * x * y / (a2 * b2 * z2);
  forms.G = c4 * y * y / (b4 * z2) + 1.0;
  const double h = std::sqrt(1.0 + c4 * x * x / (a4 * z2) + c4 * y * y / (b4 * z2));  // Eq A11
  forms.L = c4 * (b2 - y * y) / (a2 * b2 * h * z3);
  forms.M = c4 * x * y / (a2 * b2 * h * z3);
  forms.N = c4 * (a2 - x * x) / (a2 * b2 * h * z3);
  return forms;
}

// Eq A14: normal curvature 1/R_c in the tangent direction tan(theta) = dy/dx (Eq A13).
inline double normal_curvature(const FundamentalForms& f, double theta) {
  const double co = std::cos(theta), si = std::sin(theta);
  return (f.L * co * co + 2.0 * f.M * si * co + f.N * si * si) / (f.E * co * co + 2.0 * f.F * si * co + f.G * si * si);
}

// Eq A16: (EM - FL) cos^2 + (EN - GL) sin cos + (FN - GM) sin^2 = 0. Returns the two principal
// angles theta in [-pi/2, pi/2] (for an umbilic point every direction solves it; then 0, pi/2).
inline std::array<double, 2> principal_directions(const FundamentalForms& f) {
  const double p = f.E * f.M - f.F * f.L;  // coefficient of cos^2
  const double q = f.E * f.N - f.G * f.L;  // coefficient of sin cos
  const double r = f.F * f.N - f.G * f.M;  // coefficient of sin^2
  const double scale = std::abs(p) + std::abs(q) + std::abs(r);
  if (scale == 0.0 || ((std::abs(p) + std::abs(r)) <= 1e-14 * scale && std::abs(q) <= 1e-14 * scale))
    return {0.0, kPi / 2.0};
  if (std::abs(r) <= 1e-14 * scale) {
    // r = 0: cos (p cos + q sin) = 0, so theta = pi/2 or tan theta = -p/q.
    return {std::atan(-p / q), kPi / 2.0};
  }
  // r t^2 + q t + p = 0 with t = tan theta.
  const double disc = std::sqrt(std::max(0.0, q * q - 4.0 * r * p));
  const double t1 = (-q + disc) / (2.0 * r), t2 = (-q - disc) / (2.0 * r);
  return {std::atan(t1), std::atan(t2)};
}

// The two principal curvatures by Appendix A (major first), or nothing on the equator.
inline std::optional<PrincipalCurvatures> principal_curvatures(const SemiAxes& axes, double x, double y) {
  const auto forms = fundamental_forms(axes, x, y);
  if (!forms) return std::nullopt;
  const auto angles = principal_directions(*forms);
  const double k1 = normal_curvature(*forms, angles[0]);
  const double k2 = normal_curvature(*forms, angles[1]);
  return PrincipalCurvatures{std::max(k1, k2), std::min(k1, k2)};
}

}  // namespace hertzmorph::appendix_a
