// Numerical hostility (issue 5): extreme shapes, sizes six decades apart, overlaps from 1e-12 m to
// 10 % of the minor axis, a timestep 10x the critical one, a wall faster than the skin, and the
// zero-friction and zero-damping limits. Every expectation is a closed form written here or a
// clear diagnosis; never a NaN.
#include <catch2/catch.hpp>
#include <cmath>
#include <set>

#include "engine/scene.h"
#include "experiments/collide.h"
#include "experiments/lattice_pack.h"
#include "geometry/ellipsoid_contact.h"
#include "hertzmorph/ellipsoid.h"
#include "hertzmorph/force_law.h"
#include "host/plugin_library.h"

using namespace hertzmorph;

namespace {

const host::PluginLibrary& library() {
  static const host::PluginLibrary loaded(HERTZMORPH_TEST_PLUGIN_PATH);
  return loaded;
}

Material undamped(double friction = 0.0) {
  Material m;
  m.friction = friction;
  m.normal_damping_ratio = 0.0;
  m.shear_damping_ratio = 0.0;
  return m;
}

}  // namespace

TEST_CASE("extreme shapes: aspect ratio 0.1 and sphericity index 0.01 give finite geometry, contacts and impacts") {
  const ShapeParameters needle{0.1, 0.01, 0.0063};  // a = b = 0.1 c
  const SemiAxes axes = semi_axes_eq5(needle);
  CHECK(axes.a == Approx(0.1 * axes.c));
  CHECK(axes.b == Approx(0.1 * axes.c));
  // Eq 5: the volume is that of the D_e sphere.
  CHECK(volume(axes) == Approx(M_PI / 6.0 * std::pow(0.0063, 3)));
  // Curvatures at the tip (c / a^2) and the side (1/a and a/c^2) in closed form.
  const PrincipalCurvatures tip = principal_curvatures(axes, Eigen::Vector3d(0, 0, axes.c));
  CHECK(tip.major == Approx(axes.c / (axes.a * axes.a)));
  const PrincipalCurvatures side = principal_curvatures(axes, Eigen::Vector3d(axes.a, 0, 0));
  CHECK(std::max(side.major, side.minor) == Approx(1.0 / axes.a));
  CHECK(std::min(side.major, side.minor) == Approx(axes.a / (axes.c * axes.c)));
  // Two needles crossed at right angles, touching side to side with a 1 um overlap along x.
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const auto g = geometry::ellipsoid_contact({Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity(), axes},
                                             {Eigen::Vector3d(2 * axes.a - 1e-6, 0, 0), turn, axes});
  REQUIRE(g.status == geometry::ContactStatus::ok);
  CHECK(g.gap == Approx(-1e-6).epsilon(1e-6));
  CHECK(std::abs(g.normal.x()) == Approx(1.0));
  // A needle thrown onto a wall at 30 degrees, tip first, turning: it bounces, nothing is NaN.
  const host::ModelPtr prototype = library().create_instance();
  experiments::CollideConfig config;
  config.a = needle;
  config.b = std::nullopt;
  config.rotation_a = Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitY()));
  config.angle = 30.0;
  config.material = Material{};
  const auto r = experiments::run_collide(*prototype, config);
  CHECK(std::isfinite(r.restitution_normal));
  CHECK(r.max_overlap > 0.0);
  CHECK(r.max_overlap < 0.1 * axes.a);
  CHECK(r.velocity_a_after.allFinite());
  CHECK(r.rebound_angular_velocity_a.allFinite());
}

TEST_CASE("sizes six decades apart: a 1 um sphere on a 1 m sphere follows Hertz") {
  // Classical Hertz (convention hertz, R* = R1 R2 / (R1 + R2)), elastic: the contact duration
  // t = 2.868 (m*^2 / (R* E*^2 v))^(1/5) and the restitution 1.
  const host::ModelPtr prototype = library().create_instance();
  experiments::CollideConfig config;
  config.a = ShapeParameters{1.0, 1.0, 1e-6};
  config.b = ShapeParameters{1.0, 1.0, 1.0};
  config.speed = 1.0;
  config.material = undamped();
  config.convention = Convention::hertz;
  const auto r = experiments::run_collide(*prototype, config);
  const double r1 = 0.5e-6, r2 = 0.5;
  const double m1 = config.material.density * 4.0 / 3.0 * M_PI * r1 * r1 * r1;
  const double m2 = config.material.density * 4.0 / 3.0 * M_PI * r2 * r2 * r2;
  const double m_star = m1 * m2 / (m1 + m2), r_star = r1 * r2 / (r1 + r2);
  const double e_star = config.material.young_modulus / (2.0 * (1.0 - 0.3 * 0.3));
  const double duration = 2.868 * std::pow(m_star * m_star / (r_star * e_star * e_star * 1.0), 0.2);
  CHECK(r.contact_duration == Approx(duration).epsilon(0.01));
  CHECK(r.restitution_normal == Approx(1.0).epsilon(2e-3));
  CHECK(r.velocity_a_after.allFinite());
}

TEST_CASE("overlaps from 1e-12 m to 10 % of the minor axis: narrow phase and Eq 15 hold") {
  const SemiAxes axes = semi_axes_eq5({0.5, 0.25, 0.0063});  // P3
  const host::ModelPtr model = library().create_instance();
  for (const char* name : {"young_modulus_1", "young_modulus_2"}) model->setProperty(model->getPropertyIndex(name), 1e10);
  for (const char* name : {"poisson_ratio_1", "poisson_ratio_2"}) model->setProperty(model->getPropertyIndex(name), 0.3);
  model->setProperty(model->getPropertyIndex("friction"), 0.3);
  for (const std::string k : {"1", "2"}) {
    model->setProperty(model->getPropertyIndex("aspect_ratio_" + k), 0.5);
    model->setProperty(model->getPropertyIndex("sphericity_" + k), 0.25);
    model->setProperty(model->getPropertyIndex("equivalent_diameter_" + k), 0.0063);
  }
  double previous_force = 0.0;
  for (double overlap : {1e-12, 1e-10, 1e-8, 1e-6, 1e-5, 1e-4, 0.1 * axes.shortest()}) {
    INFO("overlap " << overlap);
    // Tip to tip along the long axis (z): the narrow phase measures the overlap.
    const auto g = geometry::ellipsoid_contact({Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity(), axes},
                                               {Eigen::Vector3d(0, 0, 2 * axes.c - overlap), Eigen::Matrix3d::Identity(), axes});
    REQUIRE(g.status == geometry::ContactStatus::ok);
    CHECK(std::abs(g.gap + overlap) <= 1e-6 * overlap + 1e-17);
    // Eq 15 with the tip curvatures: R_m from Eq 13 with k1 = c / a^2, k2 = c / b^2 on each end.
    plugin::ContactState state;
    state.gap = -overlap;
    state.effective_mass = 1e-4;
    for (plugin::EndGeometry* end : {&state.end1, &state.end2}) {
      end->has_surface_point = true;
      end->surface_point_body = Eigen::Vector3d(0, 0, end == &state.end1 ? axes.c : -axes.c);
    }
    model->validate(state, 1e-7);
    model->forceDisplacementLaw(state, 1e-7);
    const double k_sum = 2.0 * (axes.c / (axes.a * axes.a) + axes.c / (axes.b * axes.b));  // both ends
    const double r_m = 2.0 / k_sum * 2.0;  // Eq 13: R_m = 4 / sum of the four curvatures
    const double e_e = 1e10 / (2.0 * (1.0 - 0.09));  // Eq 14
    const double force = 4.0 / 3.0 * e_e * std::sqrt(r_m) * std::pow(overlap, 1.5);  // Eq 15 as printed
    const Eigen::Vector3d f = model->getForce();
    REQUIRE(f.allFinite());
    CHECK(std::abs(f.x()) == Approx(force).epsilon(1e-9));
    CHECK(std::abs(f.x()) > previous_force);
    previous_force = std::abs(f.x());
  }
}

TEST_CASE("a timestep 10x the critical one stops with a diagnosis, not NaN") {
  const host::ModelPtr prototype = library().create_instance();
  engine::Scene scene(*prototype, undamped(0.3), Convention::paper);
  experiments::LatticePackConfig lattice;
  lattice.shape = {0.5, 0.25, 0.0063};
  lattice.count = 64;
  lattice.squeeze = 3e-3;
  experiments::build_lattice_pack(scene, lattice);
  scene.initialise(1e-7);
  const double critical = scene.critical_timestep();
  REQUIRE(std::isfinite(critical));
  const double dt = 10.0 * critical;
  std::string diagnosis;
  try {
    for (int k = 0; k < 20000; ++k) {
      scene.step(dt);
      for (std::size_t i = 0; i < scene.bodies.size(); ++i) REQUIRE(scene.bodies.position[i].allFinite());
    }
  } catch (const engine::EngineError& e) {
    diagnosis = e.what();
  }
  INFO("critical " << critical << " s");
  CHECK_THAT(diagnosis, Catch::Contains("step") && Catch::Contains("exceeds"));
}

TEST_CASE("a wall faster than the skin: contacts stay those of brute force") {
  // A wall sweeps 60 um per step (more than the broad phase's half skin, 0.1 x the mean radius
  // / 2 = 50 um) into a loose gas of soft spheres: body-wall contacts are found in closed form
  // every step and body pairs through the neighbour list, which must rebuild in time as the
  // pushed bodies move as fast as the wall.
  const host::ModelPtr prototype = library().create_instance();
  Material soft = undamped(0.0);
  soft.young_modulus = 1e8;  // Rayleigh timestep ~3e-5 s: dt = 1e-5 s is stable
  engine::Scene scene(*prototype, soft, Convention::hertz);
  scene.settings.overlap_limit = 0.5;  // a fast piston makes deep overlaps; this test is about bookkeeping
  engine::Wall piston;
  piston.point = Eigen::Vector3d(0, 0, -0.002);
  piston.velocity = Eigen::Vector3d(0, 0, 6.0);  // m/s
  scene.walls.push_back(piston);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k)
        scene.bodies.add({1.0, 1.0, 0.002}, 2500.0, Eigen::Vector3d(0.0022 * i, 0.0022 * j, 0.0011 + 0.0022 * k));
  const double dt = 1e-5;  // 60 um of wall travel per step
  scene.initialise(dt);
  std::size_t checked = 0, seen_pairs = 0;
  for (int step = 0; step < 200; ++step) {
    scene.step(dt);
    std::set<std::pair<std::uint32_t, std::uint32_t>> active;
    for (const auto& c : scene.contacts())
      if (c.active && c.wall < 0) active.insert({c.a, c.b});
    std::set<std::pair<std::uint32_t, std::uint32_t>> overlapping;
    for (std::uint32_t a = 0; a < scene.bodies.size(); ++a)
      for (std::uint32_t b = a + 1; b < scene.bodies.size(); ++b)
        if ((scene.bodies.position[b] - scene.bodies.position[a]).norm() < 0.002) overlapping.insert({a, b});
    CHECK(active == overlapping);
    seen_pairs += overlapping.size();
    ++checked;
  }
  CHECK(checked == 200);
  CHECK(scene.neighbour_list_rebuilds() > 20);
  CHECK(seen_pairs > 0);  // the piston did push the spheres into each other
}

TEST_CASE("zero friction and zero damping: no shear force, restitution 1, energy kept") {
  const host::ModelPtr prototype = library().create_instance();
  experiments::CollideConfig config;
  config.a = ShapeParameters{1.0, 1.0, 0.0063};
  config.b = std::nullopt;
  config.angle = 40.0;
  config.material = undamped(0.0);
  const auto r = experiments::run_collide(*prototype, config);
  // Frictionless: the tangential velocity is untouched and no spin is made; undamped: e = 1.
  const double v_t = std::sin(40.0 * M_PI / 180.0);
  CHECK(r.velocity_a_after.x() == Approx(v_t).epsilon(1e-12));
  CHECK(r.rebound_angular_velocity_a.norm() == Approx(0.0).margin(1e-12));
  CHECK(r.restitution_normal == Approx(1.0).epsilon(1e-3));
  CHECK(r.energy_final == Approx(r.energy_initial).epsilon(1e-3));
  CHECK(r.energy_dashpot == 0.0);
  CHECK(r.energy_slip == 0.0);
}
