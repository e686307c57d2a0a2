// The sample-scale measures that issue 13 added: the sampled porosity of a region, and the
// critical-state window with its slopes. Every expected value is a hand calculation written here.
#include <catch2/catch.hpp>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "analysis/critical_state.h"
#include "analysis/porosity.h"
#include "engine/bodies.h"

using namespace hertzmorph;

namespace {


ShapeParameters sphere(double diameter) { return {1.0, 1.0, diameter}; }

}  // namespace

TEST_CASE("sampled porosity: a sphere wholly inside the region, and one cut in half by a face") {
  engine::Bodies bodies;
  bodies.add(sphere(0.01), 2650.0, {0.0, 0.0, 0.0});  // radius 5 mm
  // The cube [-10, 10] mm holds the whole sphere: solid (4/3) pi r^3 = 5.236e-7 of 8e-6 m^3.
  const double whole = 1.0 - (4.0 / 3.0) * M_PI * std::pow(0.005, 3) / std::pow(0.02, 3);  // 0.93455
  const auto inside = analysis::sampled_porosity(bodies, {-0.01, -0.01, -0.01}, {0.01, 0.01, 0.01}, 2.5e-4);
  CHECK(inside.points == 80u * 80u * 80u);
  CHECK(inside.spacing == Approx(2.5e-4));
  CHECK(inside.porosity == Approx(whole).margin(1e-3));
  // The half cube [0, 10] x [-10, 10]^2 mm holds half the sphere: 1 - 2.618e-7 / 4e-6 = 0.93455 too.
  const auto half = analysis::sampled_porosity(bodies, {0.0, -0.01, -0.01}, {0.01, 0.01, 0.01}, 2.5e-4);
  CHECK(half.porosity == Approx(whole).margin(1e-3));
  // A region the sphere does not reach is all void.
  CHECK(analysis::sampled_porosity(bodies, {0.006, 0.006, 0.006}, {0.01, 0.01, 0.01}, 1e-4).porosity == 1.0);
}

TEST_CASE("sampled porosity: a rotated ellipsoid counts its own volume, and two bodies add") {
  engine::Bodies bodies;
  // P3 at 6.3 mm: semi-axes (a, b, c) with abc = (D_e / 2)^3, whatever the orientation.
  const ShapeParameters p3{0.5, 0.25, 0.0063};
  bodies.add(p3, 2650.0, {0.0, 0.0, 0.0}, Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized())));
  bodies.add(sphere(0.004), 2650.0, {0.012, 0.0, 0.0});
  const double solid = (4.0 / 3.0) * M_PI * (std::pow(0.00315, 3) + std::pow(0.002, 3));  // 1.3093e-7 + 3.351e-8 m^3
  const double volume = 0.04 * 0.03 * 0.03;                                                // [-0.015, 0.025] x [-0.015, 0.015]^2
  const auto sampled = analysis::sampled_porosity(bodies, {-0.015, -0.015, -0.015}, {0.025, 0.015, 0.015}, 2e-4);
  CHECK(sampled.porosity == Approx(1.0 - solid / volume).margin(5e-4));  // 1 - 1.6444e-7 / 3.6e-5 = 0.99543
}

TEST_CASE("sampled porosity refuses an empty region or a spacing that is not positive") {
  engine::Bodies bodies;
  CHECK_THROWS_AS(analysis::sampled_porosity(bodies, {0, 0, 0}, {1, 0, 1}, 0.1), std::invalid_argument);
  CHECK_THROWS_AS(analysis::sampled_porosity(bodies, {0, 0, 0}, {1, 1, 1}, 0.0), std::invalid_argument);
  CHECK_THROWS_AS(analysis::sampled_porosity(bodies, {0, 0, 0}, {1, 1, 1}, std::nan("")), std::invalid_argument);
  CHECK(analysis::sampled_porosity(bodies, {0, 0, 0}, {1, 1, 1}, 0.5).porosity == 1.0);  // no bodies
}

TEST_CASE("least-squares slope: a line exactly, and the mean slope of a line with alternating noise") {
  CHECK(analysis::least_squares_slope({0.0, 1.0, 2.0, 3.0}, {1.0, 3.0, 5.0, 7.0}) == Approx(2.0));
  // y = 0.5 x + (-1)^i 0.1 at x = 0..3, x - mean = (-1.5, -0.5, 0.5, 1.5): sxx = 5, and
  // sxy = 0.5 sxx + 0.1 (-1.5 + 0.5 + 0.5 - 1.5) = 2.5 - 0.2 = 2.3.
  CHECK(analysis::least_squares_slope({0.0, 1.0, 2.0, 3.0}, {0.1, 0.4, 1.1, 1.4}) == Approx(2.3 / 5.0));
  CHECK(analysis::least_squares_slope({1.0}, {2.0}) == 0.0);
  CHECK(analysis::least_squares_slope({1.0, 1.0}, {2.0, 3.0}) == 0.0);
  CHECK_THROWS_AS(analysis::least_squares_slope({1.0, 2.0}, {2.0}), std::invalid_argument);
}

TEST_CASE("critical-state window: the last 5 % to 25 %, the last fifth beyond, and the levelled test") {
  // Rows every 1 % to 50 %: q/p = 0.8 flat, eps_v = -0.2 eps_a (still dilating) up to 40 %, then constant.
  std::vector<double> axial, ratio, volume;
  for (int i = 0; i <= 50; ++i) {
    const double e = 0.01 * i;
    axial.push_back(e);
    ratio.push_back(0.8);
    volume.push_back(-0.2 * std::min(e, 0.4));
  }
  const auto w50 = analysis::critical_state_window(axial, ratio, volume, 0.5);
  CHECK(w50.begin == Approx(0.4));  // a fifth of 50 %
  CHECK(w50.end == 0.5);
  CHECK(w50.rows == 11u);           // 40 %, 41 %, ..., 50 %
  CHECK(w50.stress_ratio_mean == Approx(0.8));
  CHECK(w50.stress_ratio_slope == Approx(0.0).margin(1e-12));
  CHECK(w50.volumetric_strain_slope == Approx(0.0).margin(1e-12));
  CHECK(w50.levelled);
  // The same history read to 25 %: the window 20-25 %, still dilating at 0.2 > 0.05: not levelled.
  std::vector<double> a25(axial.begin(), axial.begin() + 26), r25(ratio.begin(), ratio.begin() + 26),
      v25(volume.begin(), volume.begin() + 26);
  const auto w25 = analysis::critical_state_window(a25, r25, v25, 0.25);
  CHECK(w25.begin == Approx(0.20));
  CHECK(w25.rows == 6u);
  CHECK(w25.volumetric_strain_slope == Approx(-0.2));
  CHECK_FALSE(w25.levelled);
  // Softening: q/p falling 1.0 per unit strain from 1.2 over 40-50 % drifts 0.1 > 5 % of its mean 0.75.
  std::vector<double> soft;
  for (double e : axial) soft.push_back(1.2 - e);
  const auto ws = analysis::critical_state_window(axial, soft, volume, 0.5);
  CHECK(ws.stress_ratio_slope == Approx(-1.0));
  CHECK(ws.stress_ratio_mean == Approx(0.75));
  CHECK_FALSE(ws.levelled);
  // A short run (3 %): the window starts at 0.
  CHECK(analysis::critical_state_window({0.0, 0.01, 0.02, 0.03}, {0.1, 0.2, 0.3, 0.4}, {0, 0, 0, 0}, 0.03).begin == 0.0);
}
