// The engine's dynamics against analytic answers computed here (Chung & Ooi 2011 style tests).
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <set>

#include "engine/integrator.h"
#include "engine/scene.h"
#include "engine/timestep.h"
#include "experiments/collide.h"
#include "geometry/ellipsoid_contact.h"
#include "host/plugin_library.h"

using namespace hertzmorph;

namespace {

const host::PluginLibrary& library() {
  static const host::PluginLibrary loaded(HERTZMORPH_TEST_PLUGIN_PATH);
  return loaded;
}

Material elastic(double young, double poisson, double density, double friction = 0.0) {
  Material m;
  m.young_modulus = young;
  m.poisson_ratio = poisson;
  m.density = density;
  m.friction = friction;
  m.normal_damping_ratio = 0.0;
  m.shear_damping_ratio = 0.0;
  return m;
}

struct HertzImpact {
  double overlap, force, duration;
};

// Classical Hertz impact: delta_max = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5),
// F_max = (4/3) E* sqrt(R*) delta_max^1.5, t_c = 2.868 (m*^2 / (R* E*^2 v))^(1/5).
HertzImpact hertz_impact(double m_star, double e_star, double r_star, double v) {
  const double overlap = std::pow(15.0 * m_star * v * v / (16.0 * e_star * std::sqrt(r_star)), 0.4);
  return {overlap, 4.0 / 3.0 * e_star * std::sqrt(r_star) * std::pow(overlap, 1.5),
          2.868 * std::pow(m_star * m_star / (r_star * e_star * e_star * v), 0.2)};
}

}  // namespace

TEST_CASE("head-on elastic impact of two spheres matches Hertz within 1 % (glass, limestone)") {
  const host::ModelPtr prototype = library().create_instance();
  struct Case {
    const char* name;
    Material material;
  };
  // Chung & Ooi test 1: R = 10 mm, 10 m/s each (20 m/s relative).
  for (const Case& c : {Case{"glass", elastic(48e9, 0.20, 2800)}, Case{"limestone", elastic(20e9, 0.25, 2500)}}) {
    for (Convention convention : {Convention::hertz, Convention::paper}) {
      INFO(c.name << " " << convention_name(convention));
      experiments::CollideConfig config;
      config.a = ShapeParameters{1.0, 1.0, 0.02};
      config.b = ShapeParameters{1.0, 1.0, 0.02};
      config.speed = 20.0;
      config.material = c.material;
      config.convention = convention;
      const auto r = experiments::run_collide(*prototype, config);
      const double radius = 0.01, mass = c.material.density * 4.0 / 3.0 * kPi * radius * radius * radius;
      const double e_star = c.material.young_modulus / (2.0 * (1.0 - c.material.poisson_ratio * c.material.poisson_ratio));
      // hertz: R* = R/2 (classical); paper: Eq 15 uses R_m = R directly.
      const double r_star = convention == Convention::hertz ? radius / 2.0 : radius;
      const HertzImpact h = hertz_impact(mass / 2.0, e_star, r_star, 20.0);
      CHECK(r.max_overlap == Approx(h.overlap).epsilon(0.01));
      CHECK(r.max_normal_force == Approx(h.force).epsilon(0.01));
      CHECK(r.contact_duration == Approx(h.duration).epsilon(0.01));
      CHECK(r.restitution_normal == Approx(1.0).epsilon(1e-3));
    }
  }
}

TEST_CASE("sphere on a rigid wall matches Hertz within 1 % (aluminium and magnesium alloys)") {
  const host::ModelPtr prototype = library().create_instance();
  // Chung & Ooi test 2: R = 0.1 m at 0.2 m/s; the wall is rigid: E* = E / (1 - nu^2), R* = R, m* = m.
  for (const Material& material : {elastic(70e9, 0.30, 2699), elastic(40e9, 0.35, 1800)}) {
    experiments::CollideConfig config;
    config.a = ShapeParameters{1.0, 1.0, 0.2};
    config.b.reset();  // a wall
    config.wall_young_modulus = 1e30;  // rigid
    config.speed = 0.2;
    config.material = material;
    config.convention = Convention::hertz;
    const auto r = experiments::run_collide(*prototype, config);
    const double radius = 0.1, mass = material.density * 4.0 / 3.0 * kPi * radius * radius * radius;
    const HertzImpact h =
        hertz_impact(mass, material.young_modulus / (1.0 - material.poisson_ratio * material.poisson_ratio), radius, 0.2);
    INFO("E = " << material.young_modulus);
    CHECK(r.max_overlap == Approx(h.overlap).epsilon(0.01));
    CHECK(r.max_normal_force == Approx(h.force).epsilon(0.01));
    CHECK(r.contact_duration == Approx(h.duration).epsilon(0.01));
  }
}

// Restitution of the Hertz law with the dashpot of Eqs 17-19, from the 1-D equation of motion
// m* d2(delta)/dt2 = -F_H(delta) - 2 beta sqrt(m* k_n(delta)) d(delta)/dt (hertz convention:
// F_H = (4/3) E* sqrt(R*) delta^1.5, k_n = 2 E* sqrt(R* delta)), integrated here with RK4 in
// 200,000 steps over the contact, independently of the engine.
static double restitution_reference(double beta, double m_star, double e_star, double r_star, double v) {
  auto acceleration = [&](double delta, double rate) {
    if (delta <= 0.0) return 0.0;
    const double force = 4.0 / 3.0 * e_star * std::sqrt(r_star) * std::pow(delta, 1.5);
    const double k_n = 2.0 * e_star * std::sqrt(r_star * delta);
    return -(force + 2.0 * beta * std::sqrt(m_star * k_n) * rate) / m_star;
  };
  const double t_c = 2.868 * std::pow(m_star * m_star / (r_star * e_star * e_star * v), 0.2);
  const double h = t_c / 200000.0;
  double delta = 0.0, rate = v;
  for (int i = 0; i < 2000000; ++i) {
    const double k1x = rate, k1v = acceleration(delta, rate);
    const double k2x = rate + 0.5 * h * k1v, k2v = acceleration(delta + 0.5 * h * k1x, rate + 0.5 * h * k1v);
    const double k3x = rate + 0.5 * h * k2v, k3v = acceleration(delta + 0.5 * h * k2x, rate + 0.5 * h * k2v);
    const double k4x = rate + h * k3v, k4v = acceleration(delta + h * k3x, rate + h * k3v);
    const double next_delta = delta + h / 6.0 * (k1x + 2 * k2x + 2 * k3x + k4x);
    const double next_rate = rate + h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
    if (next_delta <= 0.0 && i > 10) return -next_rate / v;
    delta = next_delta;
    rate = next_rate;
  }
  return NAN;
}

TEST_CASE("restitution against the damping ratio matches the equation of motion within 1 %") {
  const host::ModelPtr prototype = library().create_instance();
  // R = 2.5 mm spheres (Chung & Ooi test 3), Table 1 elasticity, 3.9 m/s.
  const double radius = 2.5e-3, speed = 3.9;
  double previous = 1.0;
  for (double beta : {0.05, 0.2, 0.5}) {
    Material material = elastic(1e10, 0.3, 2500);
    material.normal_damping_ratio = beta;
    experiments::CollideConfig config;
    config.a = ShapeParameters{1.0, 1.0, 2.0 * radius};
    config.b = config.a;
    config.speed = speed;
    config.material = material;
    config.convention = Convention::hertz;
    const auto r = experiments::run_collide(*prototype, config);
    const double mass = 2500.0 * 4.0 / 3.0 * kPi * radius * radius * radius;
    const double reference = restitution_reference(beta, mass / 2.0, 1e10 / (2.0 * 0.91), radius / 2.0, speed);
    INFO("beta " << beta << " e " << r.restitution_normal << " reference " << reference);
    CHECK(r.restitution_normal == Approx(reference).epsilon(0.01));
    CHECK(r.restitution_normal < previous);
    previous = r.restitution_normal;
    // The dashpot's dissipation accounts for the lost kinetic energy.
    CHECK(r.energy_initial - r.energy_final == Approx(r.energy_dashpot).epsilon(0.01));
    // Hertz with this dashpot: e does not depend on the impact speed.
    config.speed = speed / 4.0;
    CHECK(experiments::run_collide(*prototype, config).restitution_normal == Approx(r.restitution_normal).epsilon(0.01));
  }
}

TEST_CASE("oblique frictional impact on a wall in gross sliding: tangential restitution and rebound spin") {
  const host::ModelPtr prototype = library().create_instance();
  // Chung & Ooi test 6: aluminium oxide sphere R = 2.5 mm at 3.9 m/s, mu = 0.092, e = 1 (no damping).
  // Gross sliding when tan(theta) >= 3.5 mu (1 + e) = 0.644: then e_t = 1 - mu (1 + e) / tan(theta)
  // and omega R = 2.5 mu (1 + e) v_n, from the impulse mu J_n with J_n = (1 + e) m v_n.
  const double radius = 2.5e-3, speed = 3.9, mu = 0.092;
  auto impact = [&](double degrees, double damping) {
    experiments::CollideConfig config;
    config.a = ShapeParameters{1.0, 1.0, 2.0 * radius};
    config.b.reset();
    config.speed = speed;
    config.angle = degrees;
    config.material = elastic(380e9, 0.23, 4000, mu);
    config.material.normal_damping_ratio = damping;
    config.material.shear_damping_ratio = damping;
    config.convention = Convention::hertz;
    return experiments::run_collide(*prototype, config);
  };
  for (double degrees : {45.0, 60.0, 75.0}) {
    const auto r = impact(degrees, 0.0);
    const double theta = degrees * kPi / 180.0;
    INFO("angle " << degrees);
    CHECK(r.restitution_normal == Approx(1.0).epsilon(2e-3));
    CHECK(r.restitution_tangential == Approx(1.0 - mu * 2.0 / std::tan(theta)).epsilon(0.01));
    CHECK(r.rebound_angular_velocity_a.y() == Approx(2.5 * mu * 2.0 * speed * std::cos(theta) / radius).epsilon(0.01));
    CHECK(r.energy_initial - r.energy_final == Approx(r.energy_slip).epsilon(0.02));
  }
  // With contact damping the same impulse argument holds with the measured e_n: the shear dashpot
  // is off while sliding, so the tangential impulse stays mu J_n (a dashpot on top of the Coulomb
  // force would spin the sphere beyond this limit).
  for (double degrees : {60.0, 80.0}) {
    const auto r = impact(degrees, 0.1);
    const double theta = degrees * kPi / 180.0, e = r.restitution_normal;
    INFO("damped, angle " << degrees << ", e_n " << e);
    CHECK(e < 0.95);
    CHECK(r.restitution_tangential == Approx(1.0 - mu * (1.0 + e) / std::tan(theta)).epsilon(0.01));
    CHECK(r.rebound_angular_velocity_a.y() == Approx(2.5 * mu * (1.0 + e) * speed * std::cos(theta) / radius).epsilon(0.01));
  }
}

TEST_CASE("torque-free asymmetric top: |L| conserved to 1e-8, energy bounded without drift") {
  engine::Bodies bodies;
  const std::size_t i = bodies.add({0.4, 0.3, 0.01}, 2500.0, Eigen::Vector3d::Zero());  // a = 0.4c, b = 0.75c
  REQUIRE(bodies.inertia[i].x() != bodies.inertia[i].y());
  // Near the intermediate axis (unstable): the body tumbles.
  bodies.set_angular_velocity(i, Eigen::Vector3d(0.05, 20.0, 0.05));
  const Eigen::Vector3d l0 = bodies.angular_momentum[i];
  const double e0 = bodies.kinetic_energy(i);
  const double dt = 1e-4;
  double max_error = 0.0, early = 0.0, late = 0.0;
  const int steps = 50000;  // 5 s, several flips
  for (int k = 0; k < steps; ++k) {
    engine::kick(bodies, 0.5 * dt);
    engine::drift(bodies, dt);
    engine::kick(bodies, 0.5 * dt);
    const double error = bodies.kinetic_energy(i) / e0 - 1.0;
    max_error = std::max(max_error, std::abs(error));
    if (k < steps / 10) early += error / (steps / 10);
    if (k >= steps - steps / 10) late += error / (steps / 10);
  }
  // L recomputed from the state (R I R^T omega) equals the initial one.
  const Eigen::Vector3d omega = bodies.angular_velocity(i);
  const Eigen::Matrix3d r = bodies.rotation(i);
  const Eigen::Vector3d l = r * bodies.inertia[i].asDiagonal() * r.transpose() * omega;
  CHECK((l - l0).norm() / l0.norm() < 1e-8);
  CHECK(max_error < 1e-3);
  CHECK(std::abs(late - early) < 0.1 * max_error + 1e-12);
  CHECK(std::abs(bodies.orientation[i].norm() - 1.0) < 1e-12);
}

TEST_CASE("free rotation matches Euler's equations integrated independently (RK4)") {
  // A body spinning mostly about its major axis (stable), with wobble; body-frame angular momentum
  // L_b = I omega_b obeys dL_b/dt = L_b x (I^-1 L_b). Compare after 0.5 s.
  engine::Bodies bodies;
  const std::size_t i = bodies.add({0.4, 0.3, 0.01}, 2500.0, Eigen::Vector3d::Zero());
  const Eigen::Vector3d inertia = bodies.inertia[i];
  const Eigen::Vector3d omega0(0.5, 0.8, 15.0);  // body frame = world frame at t = 0
  bodies.set_angular_velocity(i, omega0);
  Eigen::Vector3d l_body = inertia.cwiseProduct(omega0);
  auto rate = [&](const Eigen::Vector3d& l) { return Eigen::Vector3d(l.cross(l.cwiseQuotient(inertia))); };
  const double h = 1e-6;
  for (int k = 0; k < 500000; ++k) {
    const Eigen::Vector3d k1 = rate(l_body), k2 = rate(l_body + 0.5 * h * k1), k3 = rate(l_body + 0.5 * h * k2),
                          k4 = rate(l_body + h * k3);
    l_body += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  const double dt = 1e-4;
  for (int k = 0; k < 5000; ++k) {
    engine::kick(bodies, 0.5 * dt);
    engine::drift(bodies, dt);
    engine::kick(bodies, 0.5 * dt);
  }
  const Eigen::Vector3d engine_body = bodies.orientation[i].conjugate() * bodies.angular_momentum[i];
  INFO("engine " << engine_body.transpose() << ", Euler/RK4 " << l_body.transpose());
  CHECK((engine_body - l_body).norm() < 1e-4 * l_body.norm());
  CHECK(std::abs(bodies.orientation[i].norm() - 1.0) < 1e-12);
}

TEST_CASE("elastic frictionless ellipsoid impact conserves momentum to round-off; energy as measured") {
  const host::ModelPtr prototype = library().create_instance();
  experiments::CollideConfig config;
  config.a = ShapeParameters{0.5, 0.25, 0.0063};
  config.b = ShapeParameters{0.4, 0.16, 0.0063};
  config.rotation_a = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitY()));
  config.rotation_b = Eigen::Quaterniond(Eigen::AngleAxisd(1.2, Eigen::Vector3d(1, 0.3, 0).normalized()));
  config.spin_a = Eigen::Vector3d(20.0, -5.0, 3.0);
  config.speed = 2.0;
  config.angle = 25.0;
  config.material = elastic(1e10, 0.3, 2500);
  const auto coarse = experiments::run_collide(*prototype, config);
  const double p_scale = coarse.momentum_initial.norm();
  CHECK((coarse.momentum_final - coarse.momentum_initial).norm() < 1e-12 * p_scale);
  const double l_scale = coarse.angular_momentum_initial.norm() + p_scale * 0.01;
  CHECK((coarse.angular_momentum_final - coarse.angular_momentum_initial).norm() < 1e-12 * l_scale);
  // Energy: the article's law takes R_m from the curvature at the current contact point, so for
  // turning ellipsoids F = K(R_m) delta^1.5 has no potential and the impact does not conserve
  // energy even as dt -> 0 (docs/engine.md). The time-discretisation part is what must vanish.
  const double error_coarse = coarse.energy_final / coarse.energy_initial - 1.0;
  config.timestep = coarse.timestep / 4.0;
  const auto fine = experiments::run_collide(*prototype, config);
  const double error_fine = fine.energy_final / fine.energy_initial - 1.0;
  INFO("energy error " << error_coarse << " at dt " << coarse.timestep << ", " << error_fine << " at dt/4");
  CHECK(std::abs(error_coarse) < 1e-3);
  CHECK(std::abs(error_coarse - error_fine) < 1e-5);  // measured 1.5e-6: 0.3 % of the total

  // With the bodies aligned (tip on tip, head on) R_m stays that of the tips: energy converges with dt.
  experiments::CollideConfig aligned;
  aligned.a = config.a;
  aligned.b = config.b;
  aligned.speed = 2.0;
  aligned.material = config.material;
  const auto aligned_coarse = experiments::run_collide(*prototype, aligned);
  aligned.timestep = aligned_coarse.timestep / 4.0;
  const auto aligned_fine = experiments::run_collide(*prototype, aligned);
  const double aligned_error_coarse = std::abs(aligned_coarse.energy_final / aligned_coarse.energy_initial - 1.0);
  const double aligned_error_fine = std::abs(aligned_fine.energy_final / aligned_fine.energy_initial - 1.0);
  INFO("aligned: " << aligned_error_coarse << " at dt, " << aligned_error_fine << " at dt/4");
  CHECK(aligned_error_coarse < 1e-5);
  CHECK(aligned_error_fine < aligned_error_coarse / 4.0);
}

TEST_CASE("an ellipsoid dropped on a wall comes to rest lying flat, the wall carrying its weight") {
  const host::ModelPtr prototype = library().create_instance();
  Material material = elastic(1e8, 0.3, 2500, 0.3);  // soft, for a quick test
  material.normal_damping_ratio = 0.5;
  material.shear_damping_ratio = 0.5;
  engine::Scene scene(*prototype, material, Convention::paper);
  scene.settings.gravity = Eigen::Vector3d(0.0, 0.0, -9.81);
  scene.settings.local_damping = 0.3;
  engine::Wall floor;
  floor.friction = 0.3;
  scene.walls.push_back(floor);
  const ShapeParameters p3{0.5, 0.25, 0.0063};
  const SemiAxes axes = semi_axes_eq5(p3);
  // Long axis tilted 30 degrees from the vertical, lowest point 0.2 mm above the wall.
  const Eigen::Quaterniond tilt(Eigen::AngleAxisd(kPi / 6.0, Eigen::Vector3d::UnitY()));
  const Eigen::Vector3d n_body = tilt.conjugate() * Eigen::Vector3d::UnitZ();
  const double half_height = std::sqrt(std::pow(axes.a * n_body.x(), 2) + std::pow(axes.b * n_body.y(), 2) +
                                       std::pow(axes.c * n_body.z(), 2));
  const std::size_t body = scene.bodies.add(p3, material.density, Eigen::Vector3d(0, 0, half_height + 2e-4), tilt);
  const double dt = 0.2 * engine::estimate_timestep(axes, material).critical;
  scene.initialise(dt);
  while (scene.time() < 1.0) scene.step(dt);
  const Eigen::Vector3d long_axis = scene.bodies.rotation(body).col(2);
  const double weight = scene.bodies.mass[body] * 9.81;
  INFO("long axis " << long_axis.transpose() << ", wall force " << scene.walls[0].force.transpose() << ", weight " << weight);
  CHECK(std::abs(long_axis.z()) < 1e-3);                       // lying flat
  CHECK(-scene.walls[0].force.z() == Approx(weight).epsilon(1e-3));  // the force ON the wall is -m g z
  CHECK(scene.kinetic_energy() < 1e-6 * weight * axes.a);  // at rest: a millionth of m g a
  // Resting on its side: the centre is a = 2.500 mm above the wall (less the static overlap).
  CHECK(scene.bodies.position[body].z() == Approx(axes.a).epsilon(1e-3));
}

TEST_CASE("critical timestep: Rayleigh estimate and the off-centre reduction of elongated bodies") {
  // Rayleigh: pi R sqrt(rho/G) / (0.1631 nu + 0.8766); R = 2.5 mm, Table 1:
  // G = 3.846154e9 Pa, sqrt(2500 / 3.846154e9) = 8.062258e-4 s/m, denominator 0.92553:
  // 3.1415927 * 2.5e-3 * 8.062258e-4 / 0.92553 = 6.8416e-6 s.
  CHECK(engine::rayleigh_timestep(2.5e-3, Material{}) == Approx(6.8416e-6).epsilon(1e-4));
  // Sphere: no reduction (r x n = 0 everywhere).
  CHECK(engine::off_centre_mass_factor({1.0, 1.0, 1.0}) == Approx(1.0).margin(1e-12));
  // Solid prolate spheroids: sqrt of the factor is 1.41, 1.73, 2.02 at aspect 2, 3, 5 (methods.md).
  CHECK(std::sqrt(engine::off_centre_mass_factor({1.0, 1.0, 2.0})) == Approx(1.41).epsilon(0.01));
  CHECK(std::sqrt(engine::off_centre_mass_factor({1.0, 1.0, 3.0})) == Approx(1.73).epsilon(0.01));
  CHECK(std::sqrt(engine::off_centre_mass_factor({1.0, 1.0, 5.0})) == Approx(2.02).epsilon(0.01));
}

TEST_CASE("stability sweep: the contact-based critical timestep against the largest stable one") {
  // Five spheres (D = 10 mm, E = 1e8 Pa, no damping) stacked on a wall under gravity, released
  // touching: undamped oscillation, bounded while dt is stable, growing past it.
  const host::ModelPtr prototype = library().create_instance();
  // Friction on (walls too) and a small sideways velocity per sphere: the tangential modes, which
  // rotational inertia makes faster than the normal one, are excited as well.
  const Material material = elastic(1e8, 0.3, 2500, 0.3);
  auto make_scene = [&]() {
    auto scene = std::make_unique<engine::Scene>(*prototype, material, Convention::hertz);
    scene->settings.gravity = Eigen::Vector3d(0, 0, -9.81);
    engine::Wall floor;
    floor.friction = 0.3;
    scene->walls.push_back(floor);
    for (int k = 0; k < 5; ++k) {
      const std::size_t i = scene->bodies.add({1.0, 1.0, 0.01}, material.density, Eigen::Vector3d(0, 0, 0.005 + 0.01 * k));
      scene->bodies.velocity[i] = Eigen::Vector3d(1e-4 * (k % 2 == 0 ? 1 : -1), 0, 0);
    }
    return scene;
  };
  // The estimate, taken once the stack is compressed under its weight.
  auto reference = make_scene();
  const double settle_dt = 1e-6;
  reference->initialise(settle_dt);
  double estimate = INFINITY;
  for (int k = 0; k < 20000; ++k) {
    reference->step(settle_dt);
    estimate = std::min(estimate, reference->critical_timestep());
  }
  REQUIRE(std::isfinite(estimate));
  auto stable = [&](double dt, std::string& diagnosis) {
    auto scene = make_scene();
    try {
      scene->initialise(dt);
      while (scene->time() < 0.02) scene->step(dt);
    } catch (const engine::EngineError& error) {
      diagnosis = error.what();
      return false;
    }
    return true;
  };
  double largest = 0.0;
  std::string diagnosis;
  for (double multiple : {0.5, 0.8, 1.0, 1.2, 1.5, 2.0, 3.0, 5.0}) {
    std::string message;
    if (stable(multiple * estimate, message)) largest = multiple;
    else if (diagnosis.empty()) diagnosis = message;
  }
  INFO("estimate " << estimate << " s; largest stable multiple " << largest << "; first diagnosis: " << diagnosis);
  CHECK(largest >= 1.0);  // the estimate is safe
  CHECK(largest <= 3.0);  // and not wildly conservative
  // Past it the run stops with a diagnosis naming the step, the contact and what grew, never NaN.
  CHECK_THAT(diagnosis, Catch::Contains("step") && Catch::Contains("overlap") && Catch::Contains("exceeds"));
}

TEST_CASE("a servo wall brings its stress to the target") {
  // A 10 mm sphere between a fixed floor and a servo-controlled lid, no gravity, damped: the lid
  // presses until the force on it is the target stress times its area (here 2 N over 1e-4 m^2).
  const host::ModelPtr prototype = library().create_instance();
  Material material = elastic(1e9, 0.3, 2500);
  material.normal_damping_ratio = 0.5;
  engine::Scene scene(*prototype, material, Convention::hertz);
  scene.walls.push_back(engine::Wall{});  // floor z = 0
  engine::Wall lid;
  lid.point = Eigen::Vector3d(0, 0, 0.0101);
  lid.normal = -Eigen::Vector3d::UnitZ();
  lid.servo.enabled = true;
  lid.servo.area = 1e-4;
  lid.servo.target_stress = 2e4;  // 2 N
  lid.servo.max_speed = 0.05;
  scene.walls.push_back(lid);
  scene.bodies.add({1.0, 1.0, 0.01}, material.density, Eigen::Vector3d(0, 0, 0.005));
  const double dt = 2e-7;
  scene.initialise(dt);
  while (scene.time() < 0.02) scene.step(dt);
  INFO("lid stress " << engine::wall_stress(scene.walls[1]) << " Pa, floor force " << scene.walls[0].force.transpose());
  CHECK(engine::wall_stress(scene.walls[1]) == Approx(2e4).epsilon(0.01));
  CHECK(-scene.walls[0].force.z() == Approx(2.0).epsilon(0.01));  // the floor carries the same 2 N
  // Hertz (rigid-enough walls of the same material, R* = R = 5 mm for each wall contact):
  // delta = (3 F / (4 E* sqrt(R)))^(2/3), E* = E / (2 (1 - nu^2)); the lid stops at 10 mm - 2 delta.
  const double e_star = 1e9 / (2 * 0.91);
  const double delta = std::pow(3.0 * 2.0 / (4.0 * e_star * std::sqrt(0.005)), 2.0 / 3.0);
  CHECK(scene.walls[1].point.z() == Approx(0.01 - 2.0 * delta).epsilon(1e-4));
}

TEST_CASE("contact bookkeeping under many creations, deletions and neighbour-list rebuilds") {
  // 300 spheres (mixed sizes) and P3 ellipsoids with random velocities in a box of six walls:
  // contacts form and break all the time. Every step, the set of active contacts must be exactly
  // the set of overlapping pairs found by brute force, each pair once.
  const host::ModelPtr prototype = library().create_instance();
  engine::Scene scene(*prototype, elastic(1e9, 0.3, 2500, 0.2), Convention::paper);
  std::mt19937 random(3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double box = 0.046;
  for (int d = 0; d < 3; ++d) {
    engine::Wall low, high;
    low.normal = Eigen::Vector3d::Unit(d);
    high.normal = -Eigen::Vector3d::Unit(d);
    high.point = box * Eigen::Vector3d::Unit(d);
    scene.walls.push_back(low);
    scene.walls.push_back(high);
  }
  // On a 7 x 7 x 7 grid of 6.6 mm cells (no initial overlap), random turns, speeds up to 2 m/s.
  for (int i = 0; i < 300; ++i) {
    const ShapeParameters shape = i % 3 == 0 ? ShapeParameters{0.5, 0.25, 0.004} : ShapeParameters{1.0, 1.0, 0.003 + 0.002 * unit(random)};
    const Eigen::Vector3d cell(i % 7 + 0.5, (i / 7) % 7 + 0.5, i / 49 + 0.5);
    const std::size_t k = scene.bodies.add(shape, 2500.0, cell * (box / 7.0),
                                           Eigen::Quaterniond(Eigen::AngleAxisd(6.28 * unit(random), Eigen::Vector3d(unit(random), unit(random), 1).normalized())));
    scene.bodies.velocity[k] = 4.0 * Eigen::Vector3d(unit(random) - 0.5, unit(random) - 0.5, unit(random) - 0.5);
  }
  const double dt = 2e-7;
  scene.initialise(dt);
  int checked_steps = 0, max_contacts = 0;
  std::set<std::pair<int, int>> ever;
  for (int step = 0; step < 8000; ++step) {
    scene.step(dt);
    if (step % 50 != 0) continue;
    std::set<std::pair<int, int>> active;
    for (const engine::ContactRecord& c : scene.contacts()) {
      if (!c.active || c.wall >= 0) continue;
      REQUIRE(c.a < c.b);
      REQUIRE(active.insert({static_cast<int>(c.a), static_cast<int>(c.b)}).second);  // once per pair
    }
    std::set<std::pair<int, int>> overlapping;
    for (std::uint32_t a = 0; a < scene.bodies.size(); ++a)
      for (std::uint32_t b = a + 1; b < scene.bodies.size(); ++b) {
        const double reach = scene.bodies.bounding_radius[a] + scene.bodies.bounding_radius[b];
        if ((scene.bodies.position[b] - scene.bodies.position[a]).squaredNorm() > reach * reach) continue;
        const auto g = geometry::ellipsoid_contact({scene.bodies.position[a], scene.bodies.rotation(a), scene.bodies.axes[a]},
                                                   {scene.bodies.position[b], scene.bodies.rotation(b), scene.bodies.axes[b]});
        if (g.status == geometry::ContactStatus::ok && g.gap <= 0.0) overlapping.insert({static_cast<int>(a), static_cast<int>(b)});
      }
    CHECK(active == overlapping);
    max_contacts = std::max(max_contacts, static_cast<int>(active.size()));
    ever.insert(active.begin(), active.end());
    ++checked_steps;
  }
  INFO("neighbour-list rebuilds " << scene.neighbour_list_rebuilds() << ", most pair contacts at once "
                                  << max_contacts << ", distinct pairs " << ever.size());
  CHECK(checked_steps == 160);
  CHECK(scene.neighbour_list_rebuilds() > 5);
  CHECK(ever.size() > 50);  // contacts came and went many times
}

TEST_CASE("per-axis rotation fixity: held about x and y, free about z") {
  // A P3 body (long axis along world z) under a constant torque (0.3, -0.2, 0.5) mN m with its
  // rotation held about x and y at zero: it turns about z only, omega_z = tau_z t / I_zz with
  // I_zz = m (a^2 + b^2) / 5, and its long axis stays along z.
  engine::Bodies bodies;
  const std::size_t i = bodies.add({0.5, 0.25, 0.0063}, 2500.0, Eigen::Vector3d::Zero());
  bodies.fix(i, engine::kFixRotationX | engine::kFixRotationY);
  const Eigen::Vector3d torque(3e-4, -2e-4, 5e-4);
  const double dt = 1e-5;
  for (int k = 0; k < 1000; ++k) {
    bodies.torque[i] = torque;
    engine::kick(bodies, 0.5 * dt);
    engine::drift(bodies, dt);
    engine::kick(bodies, 0.5 * dt);
  }
  const SemiAxes s = semi_axes_eq5({0.5, 0.25, 0.0063});
  const double i_zz = bodies.mass[i] * (s.a * s.a + s.b * s.b) / 5.0;
  const Eigen::Vector3d omega = bodies.angular_velocity(i);
  CHECK(omega.z() == Approx(5e-4 * 0.01 / i_zz).epsilon(1e-9));
  CHECK(std::abs(omega.x()) < 1e-12);
  CHECK(std::abs(omega.y()) < 1e-12);
  CHECK(bodies.rotation(i).col(2).z() == Approx(1.0).epsilon(1e-12));
  // Turned by the angle integral of omega_z: tau_z t^2 / (2 I_zz), to first order in dt.
  const double angle = 5e-4 * 0.01 * 0.01 / (2.0 * i_zz);
  const Eigen::Vector3d x_axis = bodies.rotation(i).col(0);
  CHECK(std::atan2(x_axis.y(), x_axis.x()) == Approx(std::remainder(angle, 2.0 * kPi)).epsilon(2e-3));
}

// The broad phase's drift tests run body by body in the kick-drift loop, and its update only when a
// body fails them: a body moved by hand between steps, far beyond half the skin, must still be found
// (the list rebuilt), and a non-finite position still refused naming the body. Two spheres of
// R = 10 mm, 50 mm apart; body 1 put at 19.9 mm from body 0: an overlap of 0.1 mm, whose Hertz force
// (hertz convention: R* = R / 2, E* = E / (2 (1 - nu^2))) is (4/3) E* sqrt(R*) delta^1.5.
TEST_CASE("a body moved by hand between steps is found: the broad phase rebuilds") {
  const host::ModelPtr prototype = library().create_instance();
  const Material material = elastic(48e9, 0.20, 2800);
  for (int threads : {1, 2}) {
    INFO("threads " << threads);
    engine::Scene scene(*prototype, material, Convention::hertz);
    scene.settings.threads = threads;
    scene.bodies.add(ShapeParameters{1.0, 1.0, 0.02}, material.density, Eigen::Vector3d(0.0, 0.0, 0.0));
    scene.bodies.add(ShapeParameters{1.0, 1.0, 0.02}, material.density, Eigen::Vector3d(0.05, 0.0, 0.0));
    const double dt = 1e-7;
    scene.initialise(dt);
    scene.step(dt);
    CHECK(scene.active_contacts() == 0);
    scene.bodies.position[1] = Eigen::Vector3d(0.0199, 0.0, 0.0);
    scene.step(dt);
    REQUIRE(scene.active_contacts() == 1);
    const double e_star = 48e9 / (2.0 * (1.0 - 0.2 * 0.2)), r_star = 0.005, overlap = 1e-4;
    const double hertz = 4.0 / 3.0 * e_star * std::sqrt(r_star) * std::pow(overlap, 1.5);
    CHECK(scene.contacts().front().gap == Approx(-overlap).epsilon(1e-9));
    CHECK(scene.contacts().front().force.norm() == Approx(hertz).epsilon(1e-9));
    scene.bodies.position[0].y() = std::nan("");
    CHECK_THROWS_WITH(scene.step(dt), Catch::Contains("body 0") && Catch::Contains("non-finite position"));
  }
}

TEST_CASE("a contact near but apart stays inactive; active from the model's reference gap, on every kernel") {
  // The model's reference gap: a contact is active while gap <= reference_gap, its overlap then
  // reference_gap - gap (the model's checkActivity). Two spheres of 20 mm, held 30 um apart (inside
  // the detection margin, 0.05 x 10 mm, beyond the reference gap of 20 um), then 10 um, then 30 um.
  const Material material = elastic(48e9, 0.20, 2800);
  const double reference_gap = 2e-5, dt = 1e-7;
  const double e_star = 48e9 / (2.0 * (1.0 - 0.2 * 0.2)), r_star = 0.005;
  for (const engine::ContactKernel kernel :
       {engine::ContactKernel::fast, engine::ContactKernel::batch, engine::ContactKernel::pfc}) {
    for (const int threads : {1, 2}) {
      INFO(engine::kernel_name(kernel) << ", threads " << threads);
      const host::ModelPtr prototype = library().create_checked_instance();  // the batch and fast laws too
      prototype->setProperty(prototype->getPropertyIndex("reference_gap"), reference_gap);
      engine::Scene scene(*prototype, material, Convention::hertz);
      scene.settings.threads = threads;
      scene.settings.kernel = kernel;
      scene.bodies.add(ShapeParameters{1.0, 1.0, 0.02}, material.density, Eigen::Vector3d(0.0, 0.0, 0.0));
      scene.bodies.add(ShapeParameters{1.0, 1.0, 0.02}, material.density, Eigen::Vector3d(0.02003, 0.0, 0.0));
      scene.initialise(dt);
      for (int k = 0; k < 3; ++k) scene.step(dt);
      REQUIRE(scene.kernel() == kernel);
      REQUIRE(scene.contacts().size() == 1);
      CHECK(scene.active_contacts() == 0);
      CHECK(scene.contacts().front().gap == Approx(3e-5).epsilon(1e-6));
      CHECK(scene.bodies.force[1].norm() == 0.0);
      // Inside the reference gap, though not touching: Hertz on reference_gap - gap.
      scene.bodies.position[1] = Eigen::Vector3d(0.02001, 0.0, 0.0);
      scene.step(dt);
      REQUIRE(scene.active_contacts() == 1);
      const double gap = scene.contacts().front().gap;
      CHECK(gap == Approx(1e-5).epsilon(1e-6));
      const double hertz = 4.0 / 3.0 * e_star * std::sqrt(r_star) * std::pow(reference_gap - gap, 1.5);
      CHECK(scene.contacts().front().force.norm() == Approx(hertz).epsilon(1e-9));
      CHECK(scene.bodies.force[1].x() == Approx(hertz).epsilon(1e-9));
      // Apart again beyond it: the contact goes inactive and pushes no more.
      scene.bodies.position[1] = Eigen::Vector3d(0.02003, 0.0, 0.0);
      scene.step(dt);
      CHECK(scene.contacts().size() == 1);
      CHECK(scene.active_contacts() == 0);
      CHECK(scene.bodies.force[1].norm() == 0.0);  // (the record keeps its last force: unread while inactive)
    }
  }
}
