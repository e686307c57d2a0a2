// The exact Hertz solution for two curved bodies (Johnson, Contact Mechanics, 1985, §4.2): the
// `elliptic` convention, beyond the article. Pure functions, SI units.
//
// The gap between the undeformed surfaces near the contact is h = A x^2 + B y^2 (A <= B), with
// 2A, 2B the eigenvalues of the relative curvature: the sum of the two bodies' curvature tensors
// projected on the common tangent plane (so the relative orientation of their principal
// directions counts, unlike Eq 13). The contact ellipse has semi-axes a >= b, eccentricity
// e^2 = m = 1 - b^2/a^2, fixed by the curvature ratio alone:
//   B/A = I2(m) / I1(m),  I1 = (K - E)/m = R_D(0, 1-m, 1)/3,  I2 = (E/(1-m) - K)/m = R_D(0, 1, 1-m)/3
// (K, E complete elliptic integrals, R_D Carlson's; these forms have no cancellation at m -> 0).
// Then, for an overlap delta (Johnson's Eqs 4.38-4.39 solved for delta):
//   a^2 = delta I1 / (K A),  b = a sqrt(1 - m),  p0 = E* delta / (K b),  P = (2/3) pi a b p0
//       = (2 pi / 3) E* delta a / K.
// For a circle (A = B) this is (4/3) E* sqrt(R_e) delta^1.5 with R_e = 1/(2 sqrt(A B)).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "hertzmorph/carlson.h"
#include "hertzmorph/ellipsoid.h"

namespace hertzmorph::elliptic {

struct EllipseIntegrals {
  double k;   // K(m), first kind
  double i1;  // (K - E)/m
  double i2;  // (E/(1-m) - K)/m
};

inline EllipseIntegrals integrals(double m) {
  return {carlson::rf(0.0, 1.0 - m, 1.0), carlson::rd(0.0, 1.0 - m, 1.0) / 3.0, carlson::rd(0.0, 1.0, 1.0 - m) / 3.0};
}

// The contact ellipse's m = e^2 for a curvature ratio B/A >= 1. guess: a previous m (warm start)
// or a negative number for the Brewe-Hamrock estimate a/b = 1.0339 (B/A)^0.636.
inline double eccentricity_squared(double ratio, double guess = -1.0) {
  if (!(ratio > 1.0 + 1e-12)) return 0.0;
  if (!(guess > 0.0 && guess < 1.0)) {
    const double aspect = 1.0339 * std::pow(ratio, 0.636);  // a/b
    guess = std::max(1e-8, 1.0 - 1.0 / (aspect * aspect));
  }
  // Secant on f(m) = log(I2/I1) - log(B/A) (increasing in m), safeguarded by a bracket in (0, 1).
  const double target = std::log(ratio);
  auto residual = [&](double m) {
    const EllipseIntegrals v = integrals(m);
    return std::log(v.i2 / v.i1) - target;
  };
  double low = 0.0, high = 1.0;
  double previous = guess * (1.0 - 1e-4), f_previous = residual(previous);
  double m = guess;
  for (int iteration = 0; iteration < 100; ++iteration) {
    const double f = residual(m);
    if (std::abs(f) < 1e-14) break;
    (f > 0.0 ? high : low) = m;
    double next = f != f_previous ? m - f * (m - previous) / (f - f_previous) : 0.5 * (low + high);
    if (!(next > low && next < high)) next = 0.5 * (low + high);
    previous = m;
    f_previous = f;
    m = next;
    if (high - low < 1e-15) break;
  }
  return m;
}

struct EllipticContact {
  double force = 0.0;                // N, normal force P
  double semi_major = 0.0;           // m, contact ellipse a
  double semi_minor = 0.0;           // m, contact ellipse b
  double eccentricity_squared = 0.0; // m
  double equivalent_radius = 0.0;    // m, R_e = 1/(2 sqrt(A B))
};

// A, B: half the eigenvalues of the relative curvature (1/m), 0 < A <= B; overlap delta > 0.
inline EllipticContact hertz_force(double effective_modulus, double curvature_a, double curvature_b, double overlap,
                                   double guess = -1.0) {
  EllipticContact c;
  c.equivalent_radius = 1.0 / (2.0 * std::sqrt(curvature_a * curvature_b));
  c.eccentricity_squared = eccentricity_squared(curvature_b / curvature_a, guess);
  if (!(overlap > 0.0)) return c;
  const EllipseIntegrals v = integrals(c.eccentricity_squared);
  c.semi_major = std::sqrt(overlap * v.i1 / (v.k * curvature_a));
  c.semi_minor = c.semi_major * std::sqrt(1.0 - c.eccentricity_squared);
  c.force = 2.0 * kPi / 3.0 * effective_modulus * overlap * c.semi_major / v.k;
  return c;
}

// Johnson's ellipticity factor: P_exact / P(R_e) at equal overlap, for a ratio B/A.
inline double ellipticity_factor(double ratio) {
  const double m = eccentricity_squared(ratio);
  const EllipseIntegrals v = integrals(m);
  return kPi / (2.0 * v.k) * std::sqrt(2.0 * v.i1 * std::sqrt(ratio) / v.k);
}

// An ellipsoid's curvature tensor (second fundamental form, convex > 0) at surface point p, in a
// tangent basis (s, t), all in the body frame: [u^T Q v] / |Q p|, Q = diag(1/a^2, 1/b^2, 1/c^2).
inline Eigen::Matrix2d curvature_tensor(const SemiAxes& axes, const Eigen::Vector3d& p, const Eigen::Vector3d& s,
                                        const Eigen::Vector3d& t) {
  const Eigen::Vector3d q(1.0 / (axes.a * axes.a), 1.0 / (axes.b * axes.b), 1.0 / (axes.c * axes.c));
  const double gradient = p.cwiseProduct(q).norm();
  const double ss = s.cwiseProduct(q).dot(s), st = s.cwiseProduct(q).dot(t), tt = t.cwiseProduct(q).dot(t);
  Eigen::Matrix2d c;
  c << ss, st, st, tt;
  return c / gradient;
}

// Half the eigenvalues of a symmetric 2x2 relative curvature: (A, B) with A <= B.
inline Eigen::Vector2d half_principal(const Eigen::Matrix2d& relative) {
  const double mean = 0.5 * (relative(0, 0) + relative(1, 1));
  const double half_difference = 0.5 * (relative(0, 0) - relative(1, 1));
  const double radius = std::sqrt(half_difference * half_difference + relative(0, 1) * relative(0, 1));
  return {0.5 * (mean - radius), 0.5 * (mean + radius)};
}

}  // namespace hertzmorph::elliptic
