// The force law, Eqs 13-26, against hand calculations in both conventions.
#include <catch2/catch.hpp>
#include <cmath>

#include <Eigen/LU>

#include "hertzmorph/elliptic_hertz.h"
#include "hertzmorph/force_law.h"
#include "hertzmorph/material.h"

using namespace hertzmorph;

// Table 1 material, the same for both ends.
const ElasticMaterial kTable1{1.0e10, 0.3};

TEST_CASE("Eq 13: R_m from the two ends' principal curvatures") {
  // Two equal spheres R = 2 mm: 1/R_m = (1/4)(4/R) -> R_m = R (PFC's R-bar, paper-notes §1).
  CHECK(effective_radius_eq13(2.0 / 2e-3, 2.0 / 2e-3) == Approx(2e-3));
  // Sphere R = 2 mm on a flat wall: R_m = 2R.
  CHECK(effective_radius_eq13(2.0 / 2e-3, 0.0) == Approx(4e-3));
  // Spheres of 1 and 3 mm: R_m = 2 R1 R2 / (R1 + R2) = 1.5 mm.
  CHECK(effective_radius_eq13(2.0 / 1e-3, 2.0 / 3e-3) == Approx(1.5e-3));
  // P3 tips, a = 2.500157 mm, c = 5.000313 mm: kappa = c/a^2 twice per end, R_m = a^2/c = 1.250078 mm.
  const double a = 2.500157e-3, c = 5.000313e-3;
  CHECK(effective_radius_eq13(2 * c / (a * a), 2 * c / (a * a)) == Approx(1.250078e-3).epsilon(1e-6));
}

TEST_CASE("Eq 14 and Eq 22 for one and for two materials") {
  // One material: E_e = E / (2 (1 - nu^2)) = 1e10 / 1.82 = 5.4945055e9 Pa.
  CHECK(effective_young_modulus_eq14(kTable1, kTable1) == Approx(5.4945055e9).epsilon(1e-7));
  // Steel (210 GPa, 0.3) on glass (70 GPa, 0.22): 1/E_e = 0.91/210e9 + 0.9516/70e9
  //   = 4.33333e-12 + 1.35943e-11 = 1.79276e-11 -> E_e = 5.57799e10 Pa.
  const ElasticMaterial steel{210e9, 0.3}, glass{70e9, 0.22};
  CHECK(effective_young_modulus_eq14(steel, glass) == Approx(5.57799e10).epsilon(1e-5));
  // G = E / (2 (1 + nu)): steel 80.769e9, glass 28.689e9; G_e = mean = 54.729e9; nu_e = 0.26.
  const EffectiveShear shear = effective_shear_eq22(steel, glass);
  CHECK(shear.shear_modulus == Approx(54.729e9).epsilon(1e-4));
  CHECK(shear.poisson_ratio == Approx(0.26));
}

TEST_CASE("PFC Hertz's rule for two materials' shear modulus and Poisson ratio, beside Eq 22") {
  // Table 1 (10 GPa, 0.3: G_1 = 1e10 / 2.6 = 3.846154e9) on 200 GPa, 0.25 (G_2 = 2e11 / 2.5 = 8e10).
  const ElasticMaterial rock{1e10, 0.3}, steel{2e11, 0.25};
  // E* = 1 / (0.7 / 7.692308e9 + 0.75 / 1.6e11) = 1 / (9.1e-11 + 4.6875e-12) = 1.0450686e10 Pa
  // g  = 1 / (1.7 / 3.846154e9 + 1.75 / 8e10)   = 1 / (4.42e-10 + 2.1875e-11) = 2.1557532e9 Pa
  // nu = (4 g - E*) / (2 g - E*) = (8.6230127e9 - 1.0450686e10) / (4.3115063e9 - 1.0450686e10)
  //    = -1.8276731e9 / -6.1391795e9 = 0.29770642;  G = 2 g (2 - nu) = 4.3115063e9 * 1.7022936 = 7.3394495e9 Pa
  const EffectiveShear pfc = effective_shear_pfc_hertz(rock, steel);
  CHECK(pfc.poisson_ratio == Approx(0.29770642).epsilon(1e-7));
  CHECK(pfc.shear_modulus == Approx(7.3394495e9).epsilon(1e-7));
  // Its normal part G / (1 - nu) is Eq 14's E_e: 7.3394495e9 / 0.70229358 = 1.0450686e10.
  CHECK(pfc.shear_modulus / (1.0 - pfc.poisson_ratio) == Approx(effective_young_modulus_eq14(rock, steel)).epsilon(1e-12));
  // Eq 22's arithmetic means for the same pair: G_e = (3.846154e9 + 8e10) / 2 = 4.1923077e10, nu_e = 0.275,
  // 5.7 times PFC's G.
  const EffectiveShear mean = effective_shear_eq22(rock, steel);
  CHECK(mean.shear_modulus == Approx(4.1923077e10).epsilon(1e-7));
  // One material: both rules give G and nu back.
  const EffectiveShear same = effective_shear_pfc_hertz(rock, rock);
  CHECK(same.shear_modulus == Approx(3.846154e9).epsilon(1e-6));
  CHECK(same.poisson_ratio == Approx(0.3).epsilon(1e-12));
  // Equal Poisson ratios: G is the harmonic mean 2 G_1 G_2 / (G_1 + G_2); 3.8 and 80 GPa give 7.255 GPa.
  const ElasticMaterial soft{3.8e9 * 2.6, 0.3}, hard{80e9 * 2.6, 0.3};
  CHECK(effective_shear_pfc_hertz(soft, hard).shear_modulus == Approx(2.0 * 3.8e9 * 80e9 / 83.8e9).epsilon(1e-12));
}

TEST_CASE("Eq 15 Hertz normal force, both conventions") {
  const double e_e = 5.4945055e9, r_m = 1.25e-3, overlap = 5e-6;
  // paper: (4/3) E_e sqrt(R_m) delta^1.5 = 7.326007e9 * 0.0353553 * 1.118034e-8 = 2.895859 N
  CHECK(hertz_normal_force_eq15(Convention::paper, e_e, r_m, overlap) == Approx(2.895859).epsilon(1e-6));
  // hertz: R* = R_m/2 -> divided by sqrt(2): 2.047681 N
  CHECK(hertz_normal_force_eq15(Convention::hertz, e_e, r_m, overlap) == Approx(2.047681).epsilon(1e-6));
  CHECK(hertz_normal_force_eq15(Convention::paper, e_e, r_m, -1e-9) == 0.0);
  CHECK(hertz_normal_force_eq15(Convention::hertz, e_e, r_m, 0.0) == 0.0);
}

TEST_CASE("Eq 18: k_n = dF/d(delta) under hertz; 1/sqrt(2) of it under paper") {
  const double e_e = 5.4945055e9, r_m = 1.25e-3;
  // Hand: E_e sqrt(2 R_m delta) = 5.4945055e9 * sqrt(1.25e-8) = 5.4945055e9 * 1.118034e-4 = 614304.4 N/m
  CHECK(normal_stiffness_eq18(e_e, r_m, 5e-6) == Approx(614304.4).epsilon(1e-6));
  for (double overlap : {1e-7, 5e-6, 3e-5}) {
    const double h = overlap * 1e-5;
    const double k_n = normal_stiffness_eq18(e_e, r_m, overlap);
    auto slope = [&](Convention c) {
      return (hertz_normal_force_eq15(c, e_e, r_m, overlap + h) - hertz_normal_force_eq15(c, e_e, r_m, overlap - h)) /
             (2 * h);
    };
    CHECK(k_n == Approx(slope(Convention::hertz)).epsilon(1e-8));
    CHECK(k_n == Approx(slope(Convention::paper) / std::sqrt(2.0)).epsilon(1e-8));
  }
}

TEST_CASE("Eq 18 effective mass, Eqs 17 and 19 normal dashpot") {
  CHECK(effective_mass_eq18(2.0, 3.0) == Approx(1.2));
  CHECK(effective_mass_eq18(INFINITY, 3.0) == 3.0);
  // C_n = 2 * 0.02 * sqrt(1.6e-4 kg * 614304.4 N/m) = 0.04 * sqrt(98.2887) = 0.04 * 9.91407 = 0.396563 N s/m
  CHECK(dashpot_coefficient_eq17(0.02, 1.6e-4, 614304.4) == Approx(0.396563).epsilon(1e-5));
  // F_d^n at 1 m/s approach = 0.396563 N; opposite sign when opening.
  CHECK(normal_dashpot_force_eq19(0.02, 1.6e-4, 614304.4, 1.0) == Approx(0.396563).epsilon(1e-5));
  CHECK(normal_dashpot_force_eq19(0.02, 1.6e-4, 614304.4, -2.0) == Approx(-0.793126).epsilon(1e-5));
  CHECK(normal_dashpot_force_eq19(0.0, 1.6e-4, 614304.4, 1.0) == 0.0);
}

TEST_CASE("Eq 21 Mindlin-Deresiewicz shear stiffness") {
  // G = 1e10 / 2.6 = 3.846154e9 Pa; G^(2/3) = 2.454809e6 (check: 2.454809e6^1.5 = 3.846154e9).
  // [3 (0.7) R_m F]^(1/3) with R_m = 1.25e-3, F = 2.895820: (7.601528e-3)^(1/3) = 0.1966227.
  // k_s = 2 * 2.454809e6 / 1.7 * 0.1966227 = 567848 N/m.
  const double g = 1.0e10 / 2.6;
  CHECK(shear_stiffness_eq21(g, 0.3, 1.25e-3, 2.895820) == Approx(567848).epsilon(2e-6));
  CHECK(shear_stiffness_eq21(g, 0.3, 1.25e-3, 0.0) == 0.0);
  // For identical materials under the hertz convention Eq 21 is Mindlin's 8 G* a, with
  // G* = G / (2 (2 - nu)) and a = sqrt(R* delta), R* = R_m / 2, F = (4/3) E* sqrt(R*) delta^1.5.
  const double e_e = 1.0e10 / (2 * (1 - 0.09)), r_m = 2e-3, overlap = 4e-6;
  const double f = hertz_normal_force_eq15(Convention::hertz, e_e, r_m, overlap);
  const double mindlin = 8.0 * g / (2.0 * (2.0 - 0.3)) * std::sqrt(0.5 * r_m * overlap);
  CHECK(shear_stiffness_eq21(g, 0.3, r_m, f) == Approx(mindlin).epsilon(1e-12));
}

TEST_CASE("Eqs 20 and 23: incremental shear force and the Coulomb cap") {
  const double k_s = 5e5, friction = 0.3, f_n = 3.0;  // cap = 0.9 N
  // One increment of 1e-7 m along s: F_s = -k_s du = -0.05 N (opposes end 2's motion).
  ShearUpdate u = shear_force_eq23({0.0, 0.0}, {1e-7, 0.0}, k_s, friction, f_n);
  CHECK(u.force.x() == Approx(-0.05));
  CHECK(u.force.y() == 0.0);
  CHECK_FALSE(u.slipping);
  // One more increment of 2e-6 m along t from there: trial (-0.05, -1.0), |trial| = 1.00125 > 0.9:
  // scaled to the cap along the trial direction.
  u = shear_force_eq23(u.force, {0.0, 2e-6}, k_s, friction, f_n);
  CHECK(u.slipping);
  CHECK(u.force.norm() == Approx(0.9));
  CHECK(u.force.x() / u.force.y() == Approx(0.05));
  // Total form, Eq 23: k_s delta_s below the cap, mu F_n above.
  CHECK(shear_force_total_eq23(k_s, 1e-6, friction, f_n) == Approx(0.5));
  CHECK(shear_force_total_eq23(k_s, 1e-5, friction, f_n) == Approx(0.9));
  // Frictionless: no shear force at all.
  CHECK(shear_force_eq23({0.0, 0.0}, {1e-7, 0.0}, k_s, 0.0, f_n).force.norm() == 0.0);
}

TEST_CASE("Eqs 25 and 26 shear dashpot, and the closed form printed in Eq 26") {
  const double g = 1.0e10 / 2.6, nu = 0.3, r_m = 1.25e-3, f_n = 2.895820, m = 1.6e-4, beta = 0.02, rate = 0.5;
  const double k_s = shear_stiffness_eq21(g, nu, r_m, f_n);
  // Eq 26's right-hand side: 2 beta G^(1/3) sqrt(2 m*) / sqrt(2 - nu) [3 (1 - nu) R_m F]^(1/6) rate.
  const double printed =
      2 * beta * std::cbrt(g) * std::sqrt(2 * m) / std::sqrt(2 - nu) * std::pow(3 * (1 - nu) * r_m * f_n, 1.0 / 6.0) * rate;
  CHECK(shear_dashpot_force_eq26(beta, m, k_s, rate) == Approx(printed).epsilon(1e-12));
  // Hand: 2 * 0.02 * sqrt(1.6e-4 * 567848) * 0.5 = 0.02 * sqrt(90.8557) = 0.02 * 9.531825 = 0.1906365 N
  CHECK(shear_dashpot_force_eq26(beta, m, k_s, rate) == Approx(0.1906365).epsilon(1e-6));
}

TEST_CASE("strain energies") {
  // Hertz: integral of K delta^1.5 = (2/5) K delta^2.5 = (2/5) F delta.
  CHECK(normal_strain_energy(2.0, 1e-5) == Approx(8e-6));
  CHECK(shear_strain_energy({0.3, 0.4}, 5e5) == Approx(0.25 / 1e6));
}

TEST_CASE("convention names") {
  CHECK(parse_convention("paper") == Convention::paper);
  CHECK(parse_convention("hertz") == Convention::hertz);
  CHECK_FALSE(parse_convention("Hertz").has_value());
  CHECK(std::string(convention_name(Convention::hertz)) == "hertz");
}

// ---- the `elliptic` convention (Johnson, Contact Mechanics §4.2) ----

namespace {
// (K - E)/m and (E/(1-m) - K)/m by the midpoint rule on their integrals
// I1 = int cos^2 / (1 - m sin^2)^1.5, I2 = int sin^2 / (1 - m sin^2)^1.5 over [0, pi/2].
std::pair<double, double> quadrature_integrals(double m) {
  const int n = 200000;
  double i1 = 0.0, i2 = 0.0;
  for (int i = 0; i < n; ++i) {
    const double t = (i + 0.5) * (kPi / 2.0) / n, s = std::sin(t), c = std::cos(t);
    const double w = std::pow(1.0 - m * s * s, -1.5);
    i1 += c * c * w;
    i2 += s * s * w;
  }
  return {i1 * (kPi / 2.0) / n, i2 * (kPi / 2.0) / n};
}
}  // namespace

TEST_CASE("elliptic: the integrals, the eccentricity and Johnson's ellipticity factor") {
  for (double m : {0.1, 0.6, 0.95}) {
    const auto [i1, i2] = quadrature_integrals(m);
    const elliptic::EllipseIntegrals v = elliptic::integrals(m);
    CHECK(v.i1 == Approx(i1).epsilon(1e-9));
    CHECK(v.i2 == Approx(i2).epsilon(1e-9));
    CHECK(elliptic::eccentricity_squared(i2 / i1) == Approx(m).epsilon(1e-9));
  }
  // P_exact / P(R_e) at equal overlap: 1.010, 1.025, 1.054, 1.099, 1.184, 1.313 for
  // B/A = 2, 3, 5, 9, 20, 50 (shared/notes/methods.md, from Johnson's Fig 4.8 / exact solution).
  const std::pair<double, double> table[] = {{2, 1.010}, {3, 1.025}, {5, 1.054}, {9, 1.099}, {20, 1.184}, {50, 1.313}};
  for (const auto& [ratio, factor] : table) CHECK(elliptic::ellipticity_factor(ratio) == Approx(factor).epsilon(6e-4));
  CHECK(elliptic::ellipticity_factor(1.0) == Approx(1.0).epsilon(1e-14));
}

TEST_CASE("elliptic: a circular contact is classical Hertz; an elliptical one follows Johnson") {
  const double e_star = 5.4945055e9, overlap = 5e-6;
  // A = B = 1/(2R*): (4/3) E* sqrt(R*) delta^1.5 with R* = 1 mm.
  const elliptic::EllipticContact circle = elliptic::hertz_force(e_star, 500.0, 500.0, overlap);
  CHECK(circle.force == Approx(4.0 / 3.0 * e_star * std::sqrt(1e-3) * std::pow(overlap, 1.5)).epsilon(1e-12));
  CHECK(circle.semi_major == Approx(std::sqrt(1e-3 * overlap)).epsilon(1e-12));  // a = sqrt(R delta)
  // A = 100, B = 400 (1/m): R_e = 1/(2 sqrt(AB)) = 2.5 mm; the force is the R_e force times the
  // factor for B/A = 4, and the contact ellipse satisfies Johnson's delta = p0 b K / E*.
  const elliptic::EllipticContact ellipse = elliptic::hertz_force(e_star, 100.0, 400.0, overlap);
  CHECK(ellipse.equivalent_radius == Approx(2.5e-3));
  CHECK(ellipse.force == Approx(4.0 / 3.0 * e_star * std::sqrt(2.5e-3) * std::pow(overlap, 1.5) *
                                elliptic::ellipticity_factor(4.0)).epsilon(1e-10));
  const double p0 = 3.0 * ellipse.force / (2.0 * kPi * ellipse.semi_major * ellipse.semi_minor);
  const double k = elliptic::integrals(ellipse.eccentricity_squared).k;
  CHECK(p0 * ellipse.semi_minor * k / e_star == Approx(overlap).epsilon(1e-10));
  // The major axis lies along the direction of smaller relative curvature: a > b.
  CHECK(ellipse.semi_major > ellipse.semi_minor);
}

TEST_CASE("elliptic: the curvature tensor of an ellipsoid and its principal values") {
  const SemiAxes axes{1.0, 2.0, 3.0};
  // At the tip (0, 0, c) in axes x, y: diag(c/a^2, c/b^2) = diag(3, 0.75).
  const Eigen::Matrix2d tip = elliptic::curvature_tensor(axes, {0, 0, 3}, {1, 0, 0}, {0, 1, 0});
  CHECK(tip(0, 0) == Approx(3.0));
  CHECK(tip(1, 1) == Approx(0.75));
  CHECK(tip(0, 1) == Approx(0.0).margin(1e-15));
  // Turned 45 degrees in the tangent plane: trace and determinant unchanged.
  const double r = std::sqrt(0.5);
  const Eigen::Matrix2d turned = elliptic::curvature_tensor(axes, {0, 0, 3}, {r, r, 0}, {-r, r, 0});
  CHECK(turned.trace() == Approx(3.75));
  CHECK(turned.determinant() == Approx(2.25));
  const Eigen::Vector2d ab = elliptic::half_principal(turned);
  CHECK(ab.x() == Approx(0.375));
  CHECK(ab.y() == Approx(1.5));
}
