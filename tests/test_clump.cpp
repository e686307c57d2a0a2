// Bubble-packed clumps: the generator against closed forms, and the two-particle test with clumps.
#include <catch2/catch.hpp>
#include <Eigen/Geometry>
#include <cmath>

#include "experiments/collide.h"
#include "experiments/twoparticle.h"
#include "geometry/clump.h"
#include "host/plugin_library.h"

using namespace hertzmorph;

TEST_CASE("inscribed radius on the long axis against a brute-force distance to the surface") {
  const SemiAxes axes{1.0, 1.4, 3.0};
  for (double t : {0.0, 0.8, 1.9, 2.5, 2.9}) {
    // Brute force: the nearest of 400 x 400 surface points to (0, 0, t).
    double nearest = INFINITY;
    for (int i = 0; i <= 400; ++i)
      for (int j = 0; j < 400; ++j)
        nearest = std::min(nearest, (surface_point(axes, kPi * i / 400.0, 2 * kPi * j / 400.0) -
                                     Eigen::Vector3d(0, 0, t)).norm());
    INFO("t = " << t);
    CHECK(geometry::inscribed_radius_on_axis(axes, 2, t) == Approx(nearest).epsilon(1e-4));
  }
  // Closed forms for a spheroid a = b = 2.5, c = 5: a sqrt(1 - t^2/(c^2 - a^2)) for |t| <= c - a^2/c,
  // c - |t| beyond.
  const SemiAxes p3{2.5, 2.5, 5.0};
  CHECK(geometry::inscribed_radius_on_axis(p3, 2, 0.0) == Approx(2.5));
  CHECK(geometry::inscribed_radius_on_axis(p3, 2, 2.0) == Approx(2.5 * std::sqrt(1.0 - 4.0 / 18.75)));
  CHECK(geometry::inscribed_radius_on_axis(p3, 2, 4.5) == Approx(0.5));
}

TEST_CASE("bubble pack: end pebbles match the tips, error falls with the number of pebbles") {
  const SemiAxes p3{2.5e-3, 2.5e-3, 5e-3};
  const geometry::ClumpTemplate five = geometry::bubble_pack(p3, 5);
  REQUIRE(five.pebbles.size() == 5);
  // End pebble: radius a^2/c = 1.25 mm (the tip's radius of curvature), centre at c - a^2/c = 3.75 mm.
  CHECK(five.pebbles.back().radius == Approx(1.25e-3));
  CHECK(five.pebbles.back().centre.z() == Approx(3.75e-3));
  CHECK(five.pebbles[2].radius == Approx(2.5e-3));  // the middle one touches the equator
  for (const geometry::Pebble& p : five.pebbles) {  // every pebble inside the ellipsoid: 400 points on it
    for (int i = 0; i <= 20; ++i)
      for (int j = 0; j < 20; ++j) {
        const Eigen::Vector3d q = p.centre + p.radius * Eigen::Vector3d(std::sin(kPi * i / 20) * std::cos(2 * kPi * j / 20),
                                                                        std::sin(kPi * i / 20) * std::sin(2 * kPi * j / 20),
                                                                        std::cos(kPi * i / 20));
        CHECK(implicit_surface(p3, q) <= 1e-12);
      }
  }
  double previous = INFINITY;
  for (int n : {3, 5, 9, 17, 33}) {
    const double error = geometry::bubble_pack(p3, n).surface_error_max;
    CHECK(error < previous);
    previous = error;
  }
  const geometry::ClumpTemplate fine = geometry::bubble_pack_to_error(p3, 0.01);
  CHECK(fine.surface_error_max <= 0.01);
  CHECK(geometry::bubble_pack(p3, static_cast<int>(fine.pebbles.size()) - 1).surface_error_max > 0.01);
}

TEST_CASE("ridge angle between pebbles, and the pebble count of a bubble pack of that smoothness") {
  // Two equal pebbles of radius r: centres r apart meet where the normals are 60 degrees apart
  // (an equilateral triangle), a ridge of 120; r sqrt(2) apart, 90 apart: a ridge of 90; 2r apart
  // they only touch (0); one inside the other, no ridge (180).
  const geometry::Pebble unit{Eigen::Vector3d::Zero(), 1.0};
  CHECK(geometry::ridge_angle(unit, {Eigen::Vector3d(0, 0, 1.0), 1.0}) == Approx(120.0));
  CHECK(geometry::ridge_angle(unit, {Eigen::Vector3d(0, std::sqrt(2.0), 0), 1.0}) == Approx(90.0));
  CHECK(geometry::ridge_angle(unit, {Eigen::Vector3d(2.5, 0, 0), 1.0}) == 0.0);
  CHECK(geometry::ridge_angle(unit, {Eigen::Vector3d(0.1, 0, 0), 0.5}) == 180.0);
  // P3 (a = b, c = 2a; take a = 1): tip radius a^2/c = 0.5, pebbles on [-1.5, 1.5]. The sharpest
  // ridge is between the end pebble (z 1.5, r 0.5) and its neighbour at z = 1.5 - 3/(N - 1), whose
  // inscribed radius is r^2 = 1 - z*^2/4 + (z* - z)^2 with z* = 4z/3.
  //   N = 7: z = 1.0, r^2 = 1 - 4/9 + 1/9 = 2/3; cos = (0.25 + 2/3 - 0.25)/(2 0.5 0.8165) = 0.8165:
  //          normals 35.26 degrees apart, ridge 144.74.
  //   N = 8: z = 1.07143, r^2 = 0.617347; cos = (0.25 + 0.617347 - 0.183673)/0.785714 = 0.870130:
  //          29.53 apart, ridge 150.47.
  const SemiAxes p3{1.0, 1.0, 2.0};
  CHECK(geometry::bubble_pack(p3, 7).ridge_angle_min == Approx(144.74).margin(0.01));
  CHECK(geometry::bubble_pack(p3, 8).ridge_angle_min == Approx(150.47).margin(0.01));
  CHECK(geometry::pebbles_for_ridge_angle(p3, 150.0) == 8);
  CHECK(geometry::pebbles_for_ridge_angle({3e-3, 3e-3, 6e-3}, 150.0) == 8);  // scale-free
  CHECK(geometry::pebbles_for_ridge_angle({3e-3, 3e-3, 3e-3}, 179.0) == 1);  // a sphere
  CHECK(geometry::bubble_pack(p3, 1).ridge_angle_min == 180.0);
  CHECK_THROWS_WITH(geometry::pebbles_for_ridge_angle(p3, 180.0), Catch::Contains("clump ridge angle"));
  CHECK_THROWS_WITH(geometry::pebbles_for_ridge_angle(p3, 179.9, 40), Catch::Contains("not reached with 40 pebbles"));
}

TEST_CASE("bubble pack of a sphere: one pebble, the sphere itself, however many are asked for") {
  // The medial axis of a sphere of radius R is its centre, so every pebble would be the sphere
  // itself: 20 coincident pebbles would make 400 pebble contacts (400 times the force) per pair.
  const SemiAxes sphere{3.15e-3, 3.15e-3, 3.15e-3};
  for (int asked : {1, 2, 20}) {
    const geometry::ClumpTemplate clump = geometry::bubble_pack(sphere, asked);
    INFO("asked for " << asked);
    CHECK(clump.spheres_requested == asked);
    REQUIRE(clump.pebbles.size() == 1);
    CHECK(clump.pebbles[0].radius == 3.15e-3);
    CHECK(clump.pebbles[0].centre.norm() == 0.0);
    CHECK(clump.surface_error_max < 1e-12);
  }
  // A spheroid only slightly prolate keeps its N pebbles (its medial axis is a segment).
  CHECK(geometry::bubble_pack({3.0e-3, 3.0e-3, 3.3e-3}, 5).pebbles.size() == 5);
}

TEST_CASE("a pebble contact's surface point: on the pebble, or on the ellipsoid along the same ray") {
  // P3-like prolate spheroid, semi-axes 2.5 x 2.5 x 5 mm; a pebble at z = 2 mm of radius 1.5 mm.
  const SemiAxes axes{2.5e-3, 2.5e-3, 5.0e-3};
  const geometry::Pebble pebble{Eigen::Vector3d(0.0, 0.0, 2.0e-3), 1.5e-3};
  // Along +x: the pebble's own point is its centre + r x = (1.5, 0, 2) mm. The ellipsoid's point
  // on the ray (t, 0, 2 mm): t^2 / 2.5^2 + 2^2 / 5^2 = 1, t = 2.5 sqrt(1 - 0.16) = 2.2913 mm.
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX();
  const Eigen::Vector3d on_pebble = geometry::pebble_surface_point(axes, pebble, x, true);
  CHECK(on_pebble.x() == Approx(1.5e-3).epsilon(1e-14));
  CHECK(on_pebble.y() == 0.0);
  CHECK(on_pebble.z() == Approx(2.0e-3).epsilon(1e-14));
  const Eigen::Vector3d on_ellipsoid = geometry::pebble_surface_point(axes, pebble, x, false);
  CHECK(on_ellipsoid.x() == Approx(2.5e-3 * std::sqrt(0.84)).epsilon(1e-12));
  CHECK(on_ellipsoid.y() == Approx(0.0).margin(1e-15));
  CHECK(on_ellipsoid.z() == Approx(2.0e-3).epsilon(1e-12));
  // Along +z the ray leaves through the tip, (0, 0, 5) mm; the pebble's point is at z = 3.5 mm.
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  CHECK(geometry::pebble_surface_point(axes, pebble, z, false).z() == Approx(5.0e-3).epsilon(1e-12));
  CHECK(geometry::pebble_surface_point(axes, pebble, z, true).z() == Approx(3.5e-3).epsilon(1e-14));
}

TEST_CASE("two-particle test with clumps: tips exact; side by side with the pebble's curvature") {
  const host::PluginLibrary library(HERTZMORPH_TEST_PLUGIN_PATH);
  const host::ModelPtr prototype = library.create_instance();
  experiments::TwoParticleConfig config;  // P3, paper
  config.geometry = experiments::TwoParticleGeometry::clump;
  config.spheres = 5;
  for (bool pebble : {false, true}) {
    config.pebble_curvature = pebble;
    // Tip to tip: the end pebbles reach the tips with the tips' radius of curvature a^2/c, so both
    // curvature choices reproduce the exact ellipsoids.
    const auto tip = experiments::run_twoparticle(*prototype, config);
    CHECK(tip.contacts_at_overlap == 1);
    CHECK(tip.max_rel_error < 1e-4);
  }
  // Side by side, parallel: the middle pebbles (radius a) touch at the equators. With the pebble's
  // curvature R_m = a (two spheres of radius a) instead of Eq 13's 2/(1/a + a/c^2) = 4.0003 mm, so
  // F_H is sqrt(a / 4.0003 mm) = 0.7906 of the exact value: -20.9 %. With the ellipsoid's: exact.
  const Eigen::Quaterniond side(Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitY()));
  config.rotation_lower = config.rotation_upper = side;
  config.pebble_curvature = true;
  const auto with_pebble = experiments::run_twoparticle(*prototype, config);
  const SemiAxes s = semi_axes_eq5(config.shape);
  const double exact_r_m = 2.0 / (1.0 / s.a + s.a / (s.c * s.c));
  CHECK(with_pebble.effective_radius_dem == Approx(s.a).epsilon(1e-6));
  CHECK(with_pebble.hertz.dem / with_pebble.hertz.theory == Approx(std::sqrt(s.a / exact_r_m)).epsilon(1e-6));
  config.pebble_curvature = false;
  const auto with_ellipsoid = experiments::run_twoparticle(*prototype, config);
  CHECK(with_ellipsoid.effective_radius_dem == Approx(exact_r_m).epsilon(1e-6));
  CHECK(with_ellipsoid.hertz.rel_error < 1e-6);
  // With an even count no pebble sits at the equator: the clumps never touch there.
  config.spheres = 10;
  CHECK_THROWS_WITH(experiments::run_twoparticle(*prototype, config), Catch::Contains("do not reach the ellipsoids' surface"));
}

TEST_CASE("clumps in the engine: head-on tip impact as the exact ellipsoids; momentum conserved") {
  const host::PluginLibrary library(HERTZMORPH_TEST_PLUGIN_PATH);
  const host::ModelPtr prototype = library.create_instance();
  Material elastic;
  elastic.normal_damping_ratio = elastic.shear_damping_ratio = 0.0;
  elastic.friction = 0.0;
  experiments::CollideConfig config;
  config.a = ShapeParameters{0.5, 0.25, 0.0063};
  config.b = config.a;
  config.speed = 1.0;
  config.material = elastic;
  const auto exact = experiments::run_collide(*prototype, config);
  // Tip on tip, head on: the end pebbles carry the tips' radius of curvature a^2/c, so with either
  // curvature choice the clumps collide exactly like the ellipsoids.
  for (bool pebble : {false, true}) {
    config.clump_spheres = 5;
    config.pebble_curvature = pebble;
    const auto clumped = experiments::run_collide(*prototype, config);
    INFO("pebble curvature " << pebble);
    CHECK(clumped.max_normal_force == Approx(exact.max_normal_force).epsilon(1e-9));
    CHECK(clumped.contact_duration == Approx(exact.contact_duration).epsilon(1e-9));
    CHECK(clumped.restitution_normal == Approx(1.0).epsilon(1e-3));
  }
  // Oblique, turned, friction on: several pebble contacts; momentum still conserved to round-off.
  config.material.friction = 0.3;
  config.rotation_a = Eigen::Quaterniond(Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitY()));
  config.angle = 30.0;
  config.clump_spheres = 9;
  const auto oblique = experiments::run_collide(*prototype, config);
  CHECK((oblique.momentum_final - oblique.momentum_initial).norm() < 1e-12 * oblique.momentum_initial.norm());
  CHECK(oblique.energy_final < oblique.energy_initial);
}

TEST_CASE("clump damping does not grow with the number of pebble contacts") {
  // Table 1 damping (beta = 0.02), tip on tip, head on. The pair's m* is shared among its pebble
  // contacts by stiffness, so a clump with many touching pebbles keeps the ellipsoids' restitution
  // (before the sharing, 301 pebbles gave e_n = 0.81 against 0.944).
  const host::PluginLibrary library(HERTZMORPH_TEST_PLUGIN_PATH);
  const host::ModelPtr prototype = library.create_instance();
  experiments::CollideConfig config;
  config.a = ShapeParameters{0.5, 0.25, 0.0063};
  config.b = config.a;
  const double exact = experiments::run_collide(*prototype, config).restitution_normal;
  config.clump_spheres = 301;
  const auto clumped = experiments::run_collide(*prototype, config);
  INFO("exact e_n " << exact << ", 301 pebbles " << clumped.restitution_normal);
  CHECK(clumped.restitution_normal == Approx(exact).epsilon(0.01));
}
