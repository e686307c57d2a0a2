// Ellipsoid-ellipsoid narrow phase (Perram-Wertheim) against exact geometry.
#include <catch2/catch.hpp>
#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "geometry/ellipsoid_contact.h"

using namespace hertzmorph;
using namespace hertzmorph::geometry;

TEST_CASE("two spheres: gap, normal and contact point are exact") {
  EllipsoidPose a{{0.0, 0.0, 0.0}, Eigen::Matrix3d::Identity(), {1.0, 1.0, 1.0}};
  EllipsoidPose b{{1.5, 2.0, 0.0}, Eigen::Matrix3d::Identity(), {2.0, 2.0, 2.0}};  // distance 2.5
  const EllipsoidContact c = ellipsoid_contact(a, b);
  REQUIRE(c.status == ContactStatus::ok);
  CHECK(c.gap == Approx(-0.5));
  CHECK(c.normal.x() == Approx(0.6));
  CHECK(c.normal.y() == Approx(0.8));
  // Surface points: A's at 1.0 along n, B's at 2.5 - 2.0 = 0.5 along n; midpoint at 0.75 n.
  CHECK((c.contact_point - 0.75 * c.normal).norm() < 1e-12);
  CHECK((c.surface_point_a_body - c.normal).norm() < 1e-12);
  CHECK((c.surface_point_b_body + 2.0 * c.normal).norm() < 1e-12);
}

TEST_CASE("prolate spheroids tip to tip: overlap exact to round-off") {
  const SemiAxes axes{2.5e-3, 2.5e-3, 5e-3};
  EllipsoidPose lower{{0, 0, 0}, Eigen::Matrix3d::Identity(), axes};
  EllipsoidPose upper{{0, 0, 2 * 5e-3 - 5e-6}, Eigen::Matrix3d::Identity(), axes};
  const EllipsoidContact c = ellipsoid_contact(lower, upper);
  REQUIRE(c.status == ContactStatus::ok);
  CHECK(-c.gap == Approx(5e-6).epsilon(1e-10));
  CHECK(c.normal.z() == Approx(1.0));
  CHECK(c.surface_point_a_body.z() == Approx(5e-3));
  CHECK(c.surface_point_b_body.z() == Approx(-5e-3));
  // Separated by 1 um: a positive gap of 1 um.
  upper.position.z() = 1e-2 + 1e-6;
  CHECK(ellipsoid_contact(lower, upper).gap == Approx(1e-6).epsilon(1e-9));
}

TEST_CASE("prolate spheroids side by side and crossed: the equator geometry") {
  const SemiAxes axes{1.0, 1.0, 3.0};
  EllipsoidPose a{{0, 0, 0}, Eigen::Matrix3d::Identity(), axes};
  // Side by side, parallel axes, centres 1.99 apart along x: overlap 0.01 at the equators.
  EllipsoidPose b{{1.99, 0, 0}, Eigen::Matrix3d::Identity(), axes};
  EllipsoidContact c = ellipsoid_contact(a, b);
  REQUIRE(c.status == ContactStatus::ok);
  CHECK(-c.gap == Approx(0.01).epsilon(1e-9));
  CHECK(c.normal.x() == Approx(1.0));
  // Crossed: b turned 90 degrees about x (its long axis along y); still touching at the equators.
  b.rotation = Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  c = ellipsoid_contact(a, b);
  REQUIRE(c.status == ContactStatus::ok);
  CHECK(-c.gap == Approx(0.01).epsilon(1e-9));
  // A's surface point is (1, 0, 0) in its frame; B's is (-1, 0, 0) in its own.
  CHECK((c.surface_point_a_body - Eigen::Vector3d(1, 0, 0)).norm() < 1e-6);
  CHECK((c.surface_point_b_body - Eigen::Vector3d(-1, 0, 0)).norm() < 1e-6);
}

TEST_CASE("oblique ellipsoid pair: surface points on the surfaces, normal parallel to both gradients") {
  const SemiAxes sa{1.0, 1.5, 2.5}, sb{0.8, 1.2, 2.0};
  EllipsoidPose a{{0, 0, 0}, Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix(), sa};
  EllipsoidPose b{{0, 0, 0}, Eigen::AngleAxisd(-1.1, Eigen::Vector3d(3, -1, 2).normalized()).toRotationMatrix(), sb};
  const Eigen::Vector3d direction = Eigen::Vector3d(1.6, 1.2, 1.9).normalized();
  // Place B along `direction` so that the overlap is 1e-3 (0.1 % of A's shortest semi-axis).
  double near = 2.0, far = 6.0;
  for (int i = 0; i < 80; ++i) {
    const double mid = 0.5 * (near + far);
    b.position = mid * direction;
    (ellipsoid_contact(a, b).gap < -1e-3 ? near : far) = mid;
  }
  b.position = near * direction;
  const EllipsoidContact c = ellipsoid_contact(a, b);
  REQUIRE(c.status == ContactStatus::ok);
  CHECK(c.gap == Approx(-1e-3).epsilon(1e-6));
  CHECK(implicit_surface(sa, c.surface_point_a_body) == Approx(0.0).margin(1e-12));
  CHECK(implicit_surface(sb, c.surface_point_b_body) == Approx(0.0).margin(1e-12));
  // The outward normal of A at its point is n and B's is -n, to the method's O(overlap) error.
  const Eigen::Vector3d na = a.rotation * outward_normal(sa, c.surface_point_a_body);
  const Eigen::Vector3d nb = b.rotation * outward_normal(sb, c.surface_point_b_body);
  CHECK(na.dot(c.normal) > 1.0 - 1e-5);
  CHECK(nb.dot(-c.normal) > 1.0 - 1e-5);
  // Safeguarded Newton from lambda = 1/2 converges in a handful of steps; a warm start at once.
  CHECK(c.iterations <= 6);
  CHECK(ellipsoid_contact(a, b, c.lambda).iterations <= 2);
  // Far apart: a positive gap, never NaN.
  b.position = 20.0 * direction;
  const EllipsoidContact apart = ellipsoid_contact(a, b);
  CHECK(apart.status != ContactStatus::not_converged);
  if (apart.status == ContactStatus::ok) CHECK(apart.gap > 10.0);
}

TEST_CASE("narrow phase: aspect ratio 0.2, random orientations, overlaps 0.1 % and 3 % of the minor axis") {
  const SemiAxes axes = semi_axes_eq5({0.2, 0.04, 0.0063});  // a = b = 0.2 c
  std::mt19937 random(5);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int checked = 0;
  for (int i = 0; i < 200; ++i) {
    auto turn = [&] {
      return Eigen::AngleAxisd(kPi * unit(random), Eigen::Vector3d(unit(random), unit(random), unit(random)).normalized())
          .toRotationMatrix();
    };
    EllipsoidPose a{{0, 0, 0}, turn(), axes}, b{{0, 0, 0}, turn(), axes};
    const Eigen::Vector3d direction = Eigen::Vector3d(unit(random), unit(random), unit(random)).normalized();
    const double target = (i % 2 == 0 ? 1e-3 : 3e-2) * axes.a;
    double near = 0.0, far = 2.5 * axes.c;
    for (int k = 0; k < 70; ++k) {
      b.position = 0.5 * (near + far) * direction;
      const EllipsoidContact c = ellipsoid_contact(a, b);
      REQUIRE(c.status != ContactStatus::not_converged);
      (c.status == ContactStatus::ok && c.gap < -target ? near : far) = 0.5 * (near + far);
    }
    b.position = near * direction;
    const EllipsoidContact c = ellipsoid_contact(a, b);
    REQUIRE(c.status == ContactStatus::ok);
    CHECK(std::isfinite(c.gap));
    CHECK(c.iterations <= 12);
    CHECK(implicit_surface(axes, c.surface_point_a_body) == Approx(0.0).margin(1e-10));
    CHECK(implicit_surface(axes, c.surface_point_b_body) == Approx(0.0).margin(1e-10));
    // The normal is that of A's surface at its point; B's normal is close to opposite (exactly so
    // as the overlap vanishes; here within the method's O(overlap/radius) error).
    const Eigen::Vector3d na = a.rotation * outward_normal(axes, c.surface_point_a_body);
    const Eigen::Vector3d nb = b.rotation * outward_normal(axes, c.surface_point_b_body);
    CHECK(na.dot(c.normal) > (i % 2 == 0 ? 1.0 - 1e-4 : 0.98));
    CHECK(nb.dot(-c.normal) > (i % 2 == 0 ? 1.0 - 1e-4 : 0.98));
    ++checked;
  }
  CHECK(checked == 200);
}

TEST_CASE("extreme size ratio: the relative lambda tolerance keeps the small body's surface point exact") {
  // A 1 um sphere on a 1 m x 1 m x 5 cm plate-like ellipsoid, overlapping 1e-8 m at a point off the
  // plate's pole: lambda* is ~1e-12, where an absolute tolerance of 1e-7 stopped one Newton step
  // early (the fuzzer's seed tiny_sphere_on_plate_lambda_5e-13). Relative to lambda, 1e-7 (the
  // front's knee) gives the same contact as 1e-15.
  const SemiAxes plate{1.0, 1.0, 0.05}, tiny{1e-6, 1e-6, 1e-6};
  EllipsoidPose a{{0, 0, 0}, Eigen::Matrix3d::Identity(), plate};
  // The plate's surface point above (0.3, 0.2): z = 0.05 sqrt(1 - 0.09 - 0.04); its outward normal
  // is along (x/a^2, y/b^2, z/c^2).
  const double z = 0.05 * std::sqrt(1.0 - 0.09 - 0.04);
  const Eigen::Vector3d surface(0.3, 0.2, z);
  const Eigen::Vector3d outward = Eigen::Vector3d(0.3, 0.2, z / 0.0025).normalized();
  EllipsoidPose b{surface + (1e-6 - 1e-8) * outward, Eigen::Matrix3d::Identity(), tiny};
  const EllipsoidContact fine = ellipsoid_contact(a, b, 0.5, 1e-15);
  const EllipsoidContact knee = ellipsoid_contact(a, b, 0.5, 1e-7);
  REQUIRE(fine.status == ContactStatus::ok);
  REQUIRE(knee.status == ContactStatus::ok);
  CHECK(1.0 - fine.lambda < 1e-4);  // near the end of (0, 1): an absolute 1e-7 is 0.5 % of 1 - lambda here
  CHECK(std::abs(implicit_surface(tiny, knee.surface_point_b_body)) <= 1e-6);
  CHECK(std::abs(implicit_surface(plate, knee.surface_point_a_body)) <= 1e-9);
  // Overlap 1e-8 m: the sphere's curvature dominates, so the measured overlap is 1e-8 to O(r/R).
  CHECK(fine.gap == Approx(-1e-8).epsilon(1e-3));
  CHECK(knee.gap == Approx(fine.gap).epsilon(1e-6));
  CHECK((knee.normal - fine.normal).norm() < 1e-9);
}

TEST_CASE("the two surface points lie one gap apart along the normal, at equal sizes and three decades apart") {
  // Property of the geometry, whatever the method: A's point + gap * n is B's point (the gap is
  // measured along the common normal), both on their surfaces, the contact point their midpoint.
  // B's point comes from G z = r rather than from x0 itself, so it holds to cond(G) x round-off.
  std::mt19937 random(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (const double ratio : {1.0, 1e3}) {
    double worst = 0.0;
    int checked = 0;
    for (int i = 0; i < 400; ++i) {
      const auto pose = [&](double size) {
        const SemiAxes axes{size * (0.2 + std::abs(unit(random))), size * (0.2 + std::abs(unit(random))),
                            size * (0.2 + 3.0 * std::abs(unit(random)))};
        const Eigen::Matrix3d turn =
            Eigen::AngleAxisd(kPi * unit(random), Eigen::Vector3d(unit(random), unit(random), unit(random)).normalized())
                .toRotationMatrix();
        return EllipsoidPose{Eigen::Vector3d::Zero(), turn, axes};
      };
      const EllipsoidPose a = pose(1e-3);
      EllipsoidPose b = pose(1e-3 * ratio);
      const double size = std::min({a.axes.a, a.axes.b, a.axes.c});
      // B along a random direction, at the distance where they overlap by 0.1 % of A's smallest axis.
      const Eigen::Vector3d direction = Eigen::Vector3d(unit(random), unit(random), unit(random)).normalized();
      double near = 0.0, far = a.axes.longest() + b.axes.longest();
      for (int k = 0; k < 80; ++k) {
        b.position = 0.5 * (near + far) * direction;
        const EllipsoidContact c = ellipsoid_contact(a, b);
        (c.status == ContactStatus::ok && c.gap < -1e-3 * size ? near : far) = 0.5 * (near + far);
      }
      b.position = near * direction;
      const EllipsoidContact c = ellipsoid_contact(a, b);
      REQUIRE(c.status == ContactStatus::ok);
      const Eigen::Vector3d pa = a.position + a.rotation * c.surface_point_a_body;
      const Eigen::Vector3d pb = b.position + b.rotation * c.surface_point_b_body;
      worst = std::max(worst, (pb - pa - c.gap * c.normal).norm() / size);
      CHECK((c.contact_point - 0.5 * (pa + pb)).norm() <= 1e-8 * size);
      CHECK(std::abs(implicit_surface(a.axes, c.surface_point_a_body)) <= 1e-12);
      CHECK(std::abs(implicit_surface(b.axes, c.surface_point_b_body)) <= 1e-12);
      CHECK(c.gap == Approx(-1e-3 * size).epsilon(1e-6));
      ++checked;
    }
    CHECK(checked == 400);
    CHECK(worst <= (ratio == 1.0 ? 1e-11 : 1e-8));
  }
}

TEST_CASE("a converged contact is the same at the default tolerance and at 1e-15") {
  // The default exit takes z at the final lambda to first order in the last Newton step (no second
  // inverse); a tighter tolerance takes one more full step. The two agree to round-off.
  const SemiAxes axes = semi_axes_eq5({0.5, 0.25, 0.0063});
  std::mt19937 random(13);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int i = 0; i < 500; ++i) {
    const auto turn = [&] {
      return Eigen::AngleAxisd(kPi * unit(random), Eigen::Vector3d(unit(random), unit(random), unit(random)).normalized())
          .toRotationMatrix();
    };
    const EllipsoidPose a{{0, 0, 0}, turn(), axes};
    const EllipsoidPose b{Eigen::Vector3d(unit(random), unit(random), unit(random)).normalized() * 1.8 * axes.a, turn(), axes};
    const EllipsoidContact usual = ellipsoid_contact(a, b), tight = ellipsoid_contact(a, b, 0.5, 1e-15);
    REQUIRE(usual.status == tight.status);
    if (usual.status != ContactStatus::ok) continue;
    CHECK(std::abs(usual.gap - tight.gap) <= 1e-12 * axes.c);
    CHECK((usual.normal - tight.normal).norm() <= 1e-12);
    CHECK((usual.contact_point - tight.contact_point).norm() <= 1e-12 * axes.c);
  }
}

// The lower bound of a separated pair's distance that lets the engine skip it (scene.h,
// pair_skip_limit_): (sqrt(S) - 1)(a_min,A + a_min,B) from the contact function S.
TEST_CASE("separated pairs: (sqrt(S) - 1)(shortest semi-axes) never exceeds their distance") {
  const auto bound = [](const EllipsoidPose& a, const EllipsoidPose& b) {
    const EllipsoidContact c = ellipsoid_contact(a, b);
    REQUIRE(c.status != ContactStatus::not_converged);
    return (std::sqrt(c.contact_function) - 1.0) * (a.axes.shortest() + b.axes.shortest());
  };
  // Spheres of radii 1 and 2, centres 4 apart: S = d^2 / (R_a + R_b)^2, so the bound is the
  // distance itself, 4 - 3 = 1.
  CHECK(bound({{0, 0, 0}, Eigen::Matrix3d::Identity(), {1, 1, 1}}, {{0, 4, 0}, Eigen::Matrix3d::Identity(), {2, 2, 2}}) ==
        Approx(1.0).epsilon(1e-12));
  // Prolate spheroids (1, 1, 2) side by side along x, centres 2.5 apart: distance 0.5, and the
  // bound is exact too (they first touch at their equators, scaled by 2.5 / 2).
  const SemiAxes prolate{1.0, 1.0, 2.0};
  CHECK(bound({{0, 0, 0}, Eigen::Matrix3d::Identity(), prolate}, {{2.5, 0, 0}, Eigen::Matrix3d::Identity(), prolate}) ==
        Approx(0.5).epsilon(1e-12));
  // Tip to tip along z, centres 4.5 apart: distance 0.5; scaled by 4.5 / 4 they touch, so the
  // bound is (4.5 / 4 - 1)(1 + 1) = 0.25, below the distance.
  CHECK(bound({{0, 0, 0}, Eigen::Matrix3d::Identity(), prolate}, {{0, 0, 4.5}, Eigen::Matrix3d::Identity(), prolate}) ==
        Approx(0.25).epsilon(1e-12));
  // Random poses: below the smallest distance between 3,000 surface points of each (which is at
  // least the true distance).
  std::mt19937_64 rng(20261216);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const auto random_rotation = [&] {
    return Eigen::Quaterniond(Eigen::Vector4d(unit(rng), unit(rng), unit(rng), unit(rng)).normalized()).toRotationMatrix();
  };
  const auto surface = [&](const EllipsoidPose& pose) {
    std::vector<Eigen::Vector3d> points;
    for (int i = 0; i < 3000; ++i) {
      Eigen::Vector3d d(unit(rng), unit(rng), unit(rng));
      if (d.squaredNorm() > 1.0 || d.squaredNorm() < 1e-6) { --i; continue; }
      d.normalize();
      points.push_back(pose.position + pose.rotation * Eigen::Vector3d(pose.axes.a * d.x(), pose.axes.b * d.y(), pose.axes.c * d.z()));
    }
    return points;
  };
  for (int trial = 0; trial < 6; ++trial) {
    const EllipsoidPose a{{0, 0, 0}, random_rotation(), {0.5, 1.0, 2.5}};
    const EllipsoidPose b{Eigen::Vector3d(unit(rng), unit(rng), unit(rng)).normalized() * (3.0 + trial), random_rotation(),
                          {0.4, 0.8, 1.6}};
    const std::vector<Eigen::Vector3d> pa = surface(a), pb = surface(b);
    double sampled = std::numeric_limits<double>::infinity();
    for (const Eigen::Vector3d& x : pa)
      for (const Eigen::Vector3d& y : pb) sampled = std::min(sampled, (x - y).squaredNorm());
    sampled = std::sqrt(sampled);
    const double lower = bound(a, b);
    INFO("trial " << trial << ": bound " << lower << ", sampled distance " << sampled);
    if (sampled > 0.2) CHECK(lower > 0.0);  // apart: S > 1
    CHECK(lower <= sampled);
  }
}
