// Ellipsoid geometry: Eq 5, volume, inertia, Wadell sphericity, normals and curvatures.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include <Eigen/LU>

#include "hertzmorph/appendix_a.h"
#include "hertzmorph/ellipsoid.h"

using namespace hertzmorph;

namespace {
struct HandAxes {
  const char* name;
  ShapeParameters shape;
  double a, b, c;  // mm, by hand: c = D_e / (2 S^(1/3)), a = Omega c, b = (S/Omega) c
};
// Hand values: e.g. P3: S^(1/3) = 0.25^(1/3) = 0.629961, c = 3.15 / 0.629961 = 5.000313 mm,
// a = b = 0.5 c = 2.500157 mm. P2: 0.44^(1/3) = 0.760590, c = 3.15 / 0.760590 = 4.141519 mm,
// a = 0.67 c = 2.774818 mm, b = 0.656716 c = 2.719804 mm (a > b: paper-notes §3).
const HandAxes kParticles[] = {
    {"P1", {1.00, 1.00, 6.30e-3}, 3.150000, 3.150000, 3.150000},
    {"P2", {0.67, 0.44, 6.30e-3}, 2.774818, 2.719804, 4.141519},
    {"P3", {0.50, 0.25, 6.30e-3}, 2.500157, 2.500157, 5.000313},
    {"P4", {0.40, 0.16, 6.30e-3}, 2.320940, 2.320940, 5.802350},
    {"P5", {0.33, 0.11, 6.30e-3}, 2.169503, 2.191417, 6.574252},
    {"S1", {0.50, 0.25, 3.78e-3}, 1.500094, 1.500094, 3.000188},
    {"S2", {0.50, 0.25, 5.04e-3}, 2.000125, 2.000125, 4.000251},
    {"S3", {0.50, 0.25, 6.30e-3}, 2.500157, 2.500157, 5.000313},
    {"S4", {0.50, 0.25, 7.56e-3}, 3.000188, 3.000188, 6.000376},
    {"S5", {0.50, 0.25, 8.82e-3}, 3.500219, 3.500219, 7.000439},
};
}  // namespace

TEST_CASE("Eq 5 semi-axes and Eq 4 volume for the ten particles of the article") {
  for (const HandAxes& p : kParticles) {
    INFO(p.name);
    const SemiAxes axes = semi_axes_eq5(p.shape);
    CHECK(axes.a * 1e3 == Approx(p.a).epsilon(2e-6));
    CHECK(axes.b * 1e3 == Approx(p.b).epsilon(2e-6));
    CHECK(axes.c * 1e3 == Approx(p.c).epsilon(2e-6));
    // Eq 4: V = pi D_e^3 / 6, and the definitions Omega = a/c, S = ab/c^2 hold exactly.
    const double d = p.shape.equivalent_diameter;
    CHECK(volume(axes) == Approx(kPi * d * d * d / 6.0).epsilon(1e-13));
    CHECK(axes.a / axes.c == Approx(p.shape.aspect_ratio).epsilon(1e-14));
    CHECK(axes.a * axes.b / (axes.c * axes.c) == Approx(p.shape.sphericity_index).epsilon(1e-14));
  }
}

TEST_CASE("Eq 5 rejects bad shape parameters, naming them") {
  CHECK_THROWS_WITH(semi_axes_eq5({1.5, 0.25, 0.0063}), Catch::Contains("aspect_ratio = 1.5") && Catch::Contains("(0, 1]"));
  CHECK_THROWS_WITH(semi_axes_eq5({0.5, 0.0, 0.0063}), Catch::Contains("sphericity = 0") && Catch::Contains("(0, 1]"));
  CHECK_THROWS_WITH(semi_axes_eq5({0.5, 0.25, -1.0}), Catch::Contains("equivalent_diameter = -1"));
  CHECK_THROWS_WITH(semi_axes_eq5({std::nan(""), 0.25, 0.0063}), Catch::Contains("not a finite number"));
  CHECK_THROWS_AS(semi_axes_eq5({0.5, 0.25, INFINITY}), InputError);
}

TEST_CASE("mass and principal inertia of a solid ellipsoid") {
  const SemiAxes axes{1.0, 2.0, 3.0};
  const double m = mass(axes, 1000.0);
  CHECK(m == Approx(1000.0 * 4.0 / 3.0 * kPi * 6.0));  // 25132.74 kg
  const Eigen::Vector3d inertia = principal_inertia(axes, 5.0);
  CHECK(inertia.x() == Approx(5.0 * (4.0 + 9.0) / 5.0));
  CHECK(inertia.y() == Approx(5.0 * (1.0 + 9.0) / 5.0));
  CHECK(inertia.z() == Approx(5.0 * (1.0 + 4.0) / 5.0));
}

TEST_CASE("Carlson integrals against Carlson's published values") {
  CHECK(carlson::rf(1.0, 2.0, 0.0) == Approx(1.3110287771461).epsilon(1e-12));
  CHECK(carlson::rf(2.0, 3.0, 4.0) == Approx(0.58408284167715).epsilon(1e-12));
  CHECK(carlson::rd(0.0, 2.0, 1.0) == Approx(1.7972103521034).epsilon(1e-12));
  CHECK(carlson::rd(2.0, 3.0, 4.0) == Approx(0.16510527294261).epsilon(1e-12));
  CHECK(carlson::rg(0.0, 16.0, 16.0) == Approx(3.1415926535898).epsilon(1e-12));
  CHECK(carlson::rg(2.0, 3.0, 4.0) == Approx(1.7255030280692).epsilon(1e-12));
}

TEST_CASE("surface area and Wadell sphericity against the spheroid closed forms") {
  // Sphere: A = 4 pi R^2, Wadell sphericity 1.
  CHECK(surface_area({2.0, 2.0, 2.0}) == Approx(16.0 * kPi));
  CHECK(wadell_sphericity({2.0, 2.0, 2.0}) == Approx(1.0).epsilon(1e-14));
  // Prolate spheroid a = b = 2.5, c = 5: e = sqrt(1 - a^2/c^2) = 0.8660254,
  // A = 2 pi a^2 (1 + c/(a e) asin e) = 2 pi 6.25 (1 + 2.3094011 * 1.0471976) = 134.2258.
  const double e = std::sqrt(0.75);
  const double prolate = 2.0 * kPi * 6.25 * (1.0 + 5.0 / (2.5 * e) * std::asin(e));
  CHECK(surface_area({2.5, 2.5, 5.0}) == Approx(prolate).epsilon(1e-12));
  CHECK(prolate == Approx(134.2402).epsilon(1e-6));
  // P3's Wadell sphericity is about 0.93, not the index S = 0.25 (paper-notes §2).
  CHECK(wadell_sphericity(semi_axes_eq5({0.5, 0.25, 0.0063})) == Approx(0.9289).epsilon(2e-4));
  // Oblate spheroid a = b = 2, c = 1: A = 2 pi a^2 + pi c^2/e ln((1+e)/(1-e)), e = sqrt(1 - c^2/a^2).
  const double eo = std::sqrt(0.75);
  const double oblate = 2.0 * kPi * 4.0 + kPi / eo * std::log((1.0 + eo) / (1.0 - eo));
  CHECK(surface_area({2.0, 2.0, 1.0}) == Approx(oblate).epsilon(1e-12));
}

TEST_CASE("principal curvatures at the tips and on the equator, closed forms") {
  const SemiAxes axes{1.0, 2.0, 3.0};
  // Tip (0, 0, c): c/a^2 and c/b^2.
  auto tip = principal_curvatures(axes, {0.0, 0.0, 3.0});
  CHECK(tip.major == Approx(3.0));
  CHECK(tip.minor == Approx(0.75));
  // Equator point (a, 0, 0): a/b^2 and a/c^2.
  auto side = principal_curvatures(axes, {1.0, 0.0, 0.0});
  CHECK(side.major == Approx(0.25));
  CHECK(side.minor == Approx(1.0 / 9.0));
  // (0, b, 0): b/a^2 and b/c^2.
  auto middle = principal_curvatures(axes, {0.0, 2.0, 0.0});
  CHECK(middle.major == Approx(2.0));
  CHECK(middle.minor == Approx(2.0 / 9.0));
  // Prolate spheroid a = b = 2.5, c = 5: on the equator 1/a around it, a/c^2 along the meridian.
  auto equator = principal_curvatures({2.5, 2.5, 5.0}, {2.5 * std::cos(0.7), 2.5 * std::sin(0.7), 0.0});
  CHECK(equator.major == Approx(1.0 / 2.5));
  CHECK(equator.minor == Approx(2.5 / 25.0));
  // Sphere: 1/R everywhere (an umbilic: H^2 - K rounds to about 0).
  auto sphere = principal_curvatures({2.0, 2.0, 2.0}, surface_point({2.0, 2.0, 2.0}, 1.1, 0.3));
  CHECK(sphere.major == Approx(0.5));
  CHECK(sphere.minor == Approx(0.5));
  // Flat walls.
  CHECK(flat_wall_curvatures().sum() == 0.0);
}

TEST_CASE("closed-form curvatures equal Appendix A (Eqs A14, A16) at random points off the equator") {
  std::mt19937 random(20261213);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const SemiAxes shapes[] = {{1.0, 2.0, 3.0}, {2.5, 2.5, 5.0}, {2.774818, 2.719804, 4.141519}, {0.3, 1.0, 1.2}};
  int compared = 0;
  for (const SemiAxes& axes : shapes) {
    for (int i = 0; i < 200; ++i) {
      const double polar = std::acos(1.0 - 2.0 * unit(random));  // uniform over the sphere's directions
      const double azimuth = 2.0 * kPi * unit(random);
      const Eigen::Vector3d p = surface_point(axes, polar, azimuth);
      const auto reference = appendix_a::principal_curvatures(axes, p.x(), p.y());
      if (std::abs(p.z()) < 1e-3 * axes.c || !reference) continue;  // Appendix A is undefined at z = 0
      const PrincipalCurvatures closed = principal_curvatures(axes, p);
      CHECK(closed.major == Approx(reference->major).epsilon(1e-8));
      CHECK(closed.minor == Approx(reference->minor).epsilon(1e-8));
      ++compared;
    }
  }
  CHECK(compared > 700);
}

TEST_CASE("Appendix A is undefined on the equator, the closed form is not") {
  const SemiAxes axes{2.5, 2.5, 5.0};
  CHECK_FALSE(appendix_a::principal_curvatures(axes, 2.5, 0.0).has_value());
  const auto k = principal_curvatures(axes, {2.5, 0.0, 0.0});
  CHECK(std::isfinite(k.major));
  CHECK(std::isfinite(k.minor));
}

// Curvature from finite differences of the unit normal field along the surface: the shape operator
// dN = -S dX on a parametrisation X(u, v), independent of both formulas above.
TEST_CASE("closed-form curvatures agree with finite differences of the normal, equator included") {
  const SemiAxes axes{1.0, 1.7, 3.2};
  const double step = 1e-5;
  for (double polar : {0.3, 1.0, kPi / 2.0, 2.2}) {
    for (double azimuth : {0.2, 1.3, 2.9}) {
      auto position = [&](double u, double v) { return surface_point(axes, u, v); };
      auto normal = [&](double u, double v) { return outward_normal(axes, position(u, v)); };
      const Eigen::Vector3d xu = (position(polar + step, azimuth) - position(polar - step, azimuth)) / (2 * step);
      const Eigen::Vector3d xv = (position(polar, azimuth + step) - position(polar, azimuth - step)) / (2 * step);
      const Eigen::Vector3d nu = (normal(polar + step, azimuth) - normal(polar - step, azimuth)) / (2 * step);
      const Eigen::Vector3d nv = (normal(polar, azimuth + step) - normal(polar, azimuth - step)) / (2 * step);
      // First and second fundamental forms; second with the outward normal: L = Xu . Nu etc.
      Eigen::Matrix2d first, second;
      first << xu.dot(xu), xu.dot(xv), xu.dot(xv), xv.dot(xv);
      second << xu.dot(nu), 0.5 * (xu.dot(nv) + xv.dot(nu)), 0.5 * (xu.dot(nv) + xv.dot(nu)), xv.dot(nv);
      const Eigen::Matrix2d shape_operator = first.inverse() * second;
      const double trace = shape_operator.trace(), det = shape_operator.determinant();
      const double root = std::sqrt(std::max(0.0, trace * trace / 4 - det));
      const auto closed = principal_curvatures(axes, position(polar, azimuth));
      INFO("polar " << polar << " azimuth " << azimuth);
      CHECK(closed.major == Approx(trace / 2 + root).epsilon(1e-6));
      CHECK(closed.minor == Approx(trace / 2 - root).epsilon(1e-6));
    }
  }
}

TEST_CASE("outward normal is the normalised gradient") {
  const SemiAxes axes{1.0, 2.0, 3.0};
  const Eigen::Vector3d n = outward_normal(axes, {0.0, 0.0, 3.0});
  CHECK(n.z() == Approx(1.0));
  const Eigen::Vector3d p = surface_point(axes, 0.9, 0.4);
  CHECK(implicit_surface(axes, p) == Approx(0.0).margin(1e-14));
  const Eigen::Vector3d g(p.x() / 1.0, p.y() / 4.0, p.z() / 9.0);
  CHECK((outward_normal(axes, p) - g.normalized()).norm() < 1e-15);
}
