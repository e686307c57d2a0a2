// The periodic cell (engine/periodic_cell.h) in the scene with the real plugin: contacts across
// faces equal interior ones, bodies re-enter at the other face with their contacts' history, the
// broad phase lists every pair by minimum image, checkpoints continue bit for bit, the Love-Weber
// stress of a compressed lattice, the homogeneous strain rate, and the refusals of bad cells.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <set>
#include <utility>

#include "analysis/micromechanics.h"
#include "engine/periodic_cell.h"
#include "engine/scene.h"
#include "host/plugin_library.h"

using namespace hertzmorph;
using engine::PeriodicCell;

namespace {

const plugin::ContactModelMechanical& prototype() {
  static const host::PluginLibrary lib(HERTZMORPH_TEST_PLUGIN_PATH);
  static const host::ModelPtr model = lib.create_checked_instance();
  return *model;
}

constexpr double kRadius = 1e-3;  // m, the spheres'
const ShapeParameters kSphere{1.0, 1.0, 2.0 * kRadius};
const ShapeParameters kEllipsoid{0.67, 0.44, 2.0 * kRadius};  // P2's shape at D_e = 2 mm

PeriodicCell cube(double length, const Eigen::Vector3d& rate = Eigen::Vector3d::Zero()) {
  PeriodicCell cell;
  cell.lengths = Eigen::Vector3d::Constant(length);
  cell.strain_rate = rate;
  return cell;
}

// The one contact's force of a two-body scene after initialise (forces at t = 0) and `steps` steps.
Eigen::Vector3d pair_force(const PeriodicCell* cell, const ShapeParameters& shape, const Eigen::Vector3d& xa,
                           const Eigen::Vector3d& xb, const Eigen::Quaterniond& q, int steps) {
  engine::Scene scene(prototype(), Material{}, Convention::paper);
  if (cell != nullptr) scene.cell = *cell;
  scene.bodies.add(shape, 2500.0, xa, q);
  scene.bodies.add(shape, 2500.0, xb, q);
  scene.bodies.velocity[1] = Eigen::Vector3d(-0.01, 0.02, 0.005);
  scene.initialise(1e-7);
  for (int k = 0; k < steps; ++k) scene.step(1e-7);
  const std::vector<engine::ContactSample> samples = scene.contact_samples();
  INFO("a at " << xa.transpose() << ", b at " << xb.transpose() << ", cell " << (cell != nullptr));
  REQUIRE(samples.size() == 1);
  return samples.front().force;
}

}  // namespace

TEST_CASE("periodic cell: wrap, minimum image, volume, deformation") {
  const PeriodicCell cell = [] {
    PeriodicCell c;
    c.lengths = Eigen::Vector3d(2.0, 4.0, 8.0);
    c.strain_rate = Eigen::Vector3d(0.5, -0.25, 0.0);
    return c;
  }();
  CHECK(cell.volume() == 64.0);
  CHECK(cell.length_rate() == Eigen::Vector3d(1.0, -1.0, 0.0));
  // -0.5 = 1.5 - 1 x 2; 9 = 1 + 2 x 4; 3 stays.
  const engine::WrappedPosition w = engine::wrap(cell, Eigen::Vector3d(-0.5, 9.0, 3.0));
  CHECK(w.position == Eigen::Vector3d(1.5, 1.0, 3.0));
  CHECK(w.shift == Eigen::Vector3i(-1, 2, 0));
  // The rounding of -1e-20 + 2 is 2 itself: taken to 0, never to L.
  const engine::WrappedPosition tiny = engine::wrap(cell, Eigen::Vector3d(-1e-20, 0.0, 8.0));
  CHECK(tiny.position.x() == 0.0);
  CHECK(tiny.position.z() == 0.0);
  CHECK(tiny.shift.z() == 1);
  // (1.5, -3, 4): x beyond L/2 = 1 -> -0.5; y beyond 2 -> 1; z = L/2 stays (|d| <= L/2).
  CHECK(engine::minimum_image(cell, Eigen::Vector3d(1.5, -3.0, 4.0)) == Eigen::Vector3d(-0.5, 1.0, 4.0));
  CHECK(engine::image_shift(cell, Eigen::Vector3d(1.5, -3.0, 4.0)) == Eigen::Vector3i(-1, 1, 0));
  PeriodicCell d = cell;
  d.deform(0.1);  // L o (1 + rate dt) = (2 x 1.05, 4 x 0.975, 8)
  CHECK(d.lengths == Eigen::Vector3d(2.0 * 1.05, 4.0 * 0.975, 8.0));
  d.strain_rate.x() = -20.0;
  CHECK_THROWS_WITH(d.deform(0.1), Catch::Contains("periodic cell strain rate x x dt = -2") &&
                                       Catch::Contains("valid range is (-1, inf)"));
}

TEST_CASE("periodic cell: broad phase lists every pair within reach by minimum image") {
  // 400 bodies of radius 0.3-0.5 at random in a 9 x 7 x 8 cell; the list against all pairs by the
  // same predicate |min_image(x_b - x_a)|^2 < (r_a + r_b + skin)^2, then after moves through the
  // faces and a change of the cell's lengths, every pair whose bounding spheres overlap is listed.
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  PeriodicCell cell;
  cell.lengths = Eigen::Vector3d(9.0, 7.0, 8.0);
  std::vector<Eigen::Vector3d> x(400);
  std::vector<double> r(400);
  for (std::size_t i = 0; i < x.size(); ++i) {
    x[i] = Eigen::Vector3d(unit(random), unit(random), unit(random)).cwiseProduct(cell.lengths);
    r[i] = 0.3 + 0.2 * unit(random);
  }
  engine::BroadPhase broad(0.2);
  broad.update(x, r, cell);
  std::vector<engine::BodyPair> expected;
  for (std::uint32_t a = 0; a < x.size(); ++a)
    for (std::uint32_t b = a + 1; b < x.size(); ++b) {
      const double reach = r[a] + r[b] + 0.2;
      if (engine::minimum_image(cell, x[b] - x[a]).squaredNorm() < reach * reach) expected.push_back({a, b});
    }
  CHECK(broad.pairs() == expected);
  std::size_t across = 0;
  for (const engine::BodyPair& p : expected) across += (x[p.b] - x[p.a]).cwiseAbs().maxCoeff() > 3.5;
  CHECK(across > 20);  // many of them across faces
  // Small moves (each < 0.05) that take bodies through faces, and the cell 1 % shorter along x.
  for (std::size_t i = 0; i < x.size(); ++i) {
    x[i] += 0.05 * Eigen::Vector3d(unit(random) - 0.5, unit(random) - 0.5, unit(random) - 0.5);
    x[i] = engine::wrap(cell, x[i]).position;
  }
  cell.lengths.x() *= 0.99;
  for (Eigen::Vector3d& p : x) p.x() = engine::wrap(cell, Eigen::Vector3d(p.x() * 0.99, p.y(), p.z())).position.x();
  broad.update(x, r, cell);
  const std::set<std::pair<std::uint32_t, std::uint32_t>> listed = [&] {
    std::set<std::pair<std::uint32_t, std::uint32_t>> s;
    for (const engine::BodyPair& p : broad.pairs()) s.insert({p.a, p.b});
    return s;
  }();
  for (std::uint32_t a = 0; a < x.size(); ++a)
    for (std::uint32_t b = a + 1; b < x.size(); ++b)
      if (engine::minimum_image(cell, x[b] - x[a]).norm() < r[a] + r[b]) CHECK(listed.count({a, b}) == 1);
}

TEST_CASE("periodic cell: a pair across faces has the interior pair's force") {
  // L = 2^-6 m and positions in multiples of 2^-14 m: the image x_b + k L and the separation are
  // exact, so the pair sees the same relative geometry. Spheres of radius 1 mm at separation
  // d = (29, 12, 8) x 2^-14 m, |d| = 1.9768 mm: an overlap of 23 um.
  const double length = 0.015625, unit = 1.0 / 16384.0;
  const PeriodicCell cell = cube(length);
  const Eigen::Vector3d d = Eigen::Vector3d(29.0, 12.0, 8.0) * unit;
  const Eigen::Vector3d centre = Eigen::Vector3d::Constant(0.5 * length);
  const Eigen::Vector3d corner = Eigen::Vector3d::Constant(length - 4.0 * unit);  // a near (L, L, L)
  const Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  for (int steps : {0, 10}) {
    const Eigen::Vector3d open = pair_force(nullptr, kSphere, centre, centre + d, q, steps);
    const Eigen::Vector3d interior = pair_force(&cell, kSphere, centre, centre + d, q, steps);
    // b across all three faces: a + d - L on each axis.
    const Eigen::Vector3d across = pair_force(&cell, kSphere, corner, corner + d - Eigen::Vector3d::Constant(length), q, steps);
    // and in the other order (a is the body near 0, b's image at b - L).
    const Eigen::Vector3d swapped =
        pair_force(&cell, kSphere, corner + d - Eigen::Vector3d::Constant(length), corner, q, steps);
    INFO("steps " << steps);
    CHECK(open.norm() > 1.0);
    CHECK((interior - open).norm() <= 1e-12 * open.norm());
    CHECK((across - interior).norm() <= 1e-12 * interior.norm());
    // The force on end 2 is opposite (after steps the moving body is the other one: only at t = 0).
    if (steps == 0) CHECK((swapped + across).norm() <= 1e-12 * interior.norm());
    // At t = 0 (positions as placed, exact images) the same bits; after steps the drift rounds
    // differently near L than near L/2 (measured: 1e-15 relative).
    if (steps == 0) CHECK((open == interior && across == interior && swapped == -across));
  }
  // Ellipsoids (P2's shape), turned, tip to tip along the turned long axis across the x face.
  const Eigen::Quaterniond turned(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1.0, 2.0, 0.5).normalized()));
  const SemiAxes axes = semi_axes_eq5(kEllipsoid);
  const Eigen::Vector3d tip_to_tip = turned * Eigen::Vector3d(0.0, 0.0, 2.0 * axes.c * 0.995);
  const double tx = tip_to_tip.x();
  const Eigen::Vector3d a_near_face(tx > 0.0 ? length - 0.3 * tx : -0.3 * tx, 0.4 * length, 0.6 * length);
  const Eigen::Vector3d shift(tx > 0.0 ? -length : length, 0.0, 0.0);
  for (int steps : {0, 10}) {
    const Eigen::Vector3d interior = pair_force(&cell, kEllipsoid, centre, centre + tip_to_tip, turned, steps);
    const Eigen::Vector3d across = pair_force(&cell, kEllipsoid, a_near_face, a_near_face + tip_to_tip + shift, turned, steps);
    INFO("ellipsoids, steps " << steps);
    CHECK(interior.norm() > 0.01);
    CHECK((across - interior).norm() <= 1e-12 * interior.norm());  // measured: 4e-14, 5e-14
  }
}

TEST_CASE("periodic cell: bodies re-enter at the other face; contacts across faces keep their history") {
  // A gas of 27 free spheres (R = 1 mm) at up to 3 m/s in an 8 mm cube for 20,000 steps of 2e-7 s
  // (up to 12 mm each): every body stays in [0, L) on every axis, bodies wrap, pairs collide across
  // faces, and the total momentum (of the fluctuations; no strain rate) is conserved.
  const double length = 8e-3;
  engine::Scene gas(prototype(), Material{}, Convention::paper);
  gas.cell = cube(length);
  for (int i = 0; i < 27; ++i) {
    const Eigen::Vector3d site((i % 3 + 0.5) * length / 3.0, (i / 3 % 3 + 0.5) * length / 3.0, (i / 9 + 0.5) * length / 3.0);
    gas.bodies.add(kSphere, 2500.0, site);
    gas.bodies.velocity[i] = 3.0 * Eigen::Vector3d(std::sin(1.0 + i), std::cos(2.0 + 3.0 * i), std::sin(0.5 * i + 0.3));
  }
  Eigen::Vector3d momentum0 = Eigen::Vector3d::Zero();
  for (int i = 0; i < 27; ++i) momentum0 += gas.bodies.mass[i] * gas.bodies.velocity[i];
  gas.initialise(2e-7);
  std::size_t wraps = 0, contacts_across = 0;
  bool inside = true;
  for (int k = 0; k < 20000; ++k) {
    const std::vector<Eigen::Vector3d> before = gas.bodies.position;
    gas.step(2e-7);
    for (int i = 0; i < 27; ++i) {
      const Eigen::Vector3d& x = gas.bodies.position[i];
      inside = inside && (x.array() >= 0.0).all() && (x.array() < length).all();
      wraps += ((x - before[i]).cwiseAbs().array() > 0.5 * length).count();
    }
    for (const engine::ContactSample& c : gas.contact_samples())
      contacts_across += (gas.bodies.position[c.b] - gas.bodies.position[c.a]).cwiseAbs().maxCoeff() > 0.5 * length;
  }
  CHECK(inside);
  CHECK(wraps > 20);
  CHECK(contacts_across > 0);
  Eigen::Vector3d momentum = Eigen::Vector3d::Zero();
  for (int i = 0; i < 27; ++i) momentum += gas.bodies.mass[i] * gas.bodies.velocity[i];
  CHECK((momentum - momentum0).norm() <= 1e-10 * 27.0 * gas.bodies.mass[0] * 3.0);

  // Two held spheres pressed along x (overlap 20 um), b slid along z at 1 cm/s for 100 steps of
  // 1e-6 s (1 um of shear: |F_s| ~ k_s 1 um ~ 0.9 N, below mu F_n ~ 4 N: it sticks), then both
  // carried at (3, 1.7, 1.1) m/s through the faces for 6,000 steps (18 mm: the x face twice). The one
  // contact and its shear force stay as they were, also while a and b are on opposite faces.
  engine::Scene pair(prototype(), Material{}, Convention::paper);
  pair.cell = cube(length);
  const Eigen::Vector3d carry(3.0, 1.7, 1.1);
  pair.bodies.add(kSphere, 2500.0, Eigen::Vector3d(5e-3, 4e-3, 4e-3));
  pair.bodies.add(kSphere, 2500.0, Eigen::Vector3d(5e-3 + 2.0 * kRadius - 20e-6, 4e-3, 4e-3));
  pair.bodies.fix(0, engine::kFixAll, carry);
  pair.bodies.fix(1, engine::kFixAll, carry + Eigen::Vector3d(0.0, 0.0, 0.01));
  pair.initialise(1e-6);
  for (int k = 0; k < 100; ++k) pair.step(1e-6);
  pair.bodies.fix(1, engine::kFixAll, carry);
  pair.step(1e-6);
  const engine::ContactSample held = pair.contact_samples().at(0);
  CHECK(held.shear_force > 0.3);
  CHECK(held.shear_force < 0.3 * held.normal_force);
  std::size_t straddling = 0;
  for (int k = 0; k < 6000; ++k) {
    pair.step(1e-6);
    REQUIRE(pair.contacts().size() == 1);
    const engine::ContactSample now = pair.contact_samples().at(0);
    straddling += std::abs(pair.bodies.position[1].x() - pair.bodies.position[0].x()) > 0.5 * length;
    REQUIRE(std::abs(now.shear_force - held.shear_force) <= 1e-9 * held.shear_force);
    REQUIRE(std::abs(now.normal_force - held.normal_force) <= 1e-9 * held.normal_force);
  }
  CHECK(straddling > 0);
}

TEST_CASE("periodic cell: save, restore and continue bit for bit") {
  // 27 turned P2-shaped ellipsoids (D_e = 1.6 mm, 2.1 mm long) 2.2 mm apart in a 6.6 mm cube,
  // compressed at 20 1/s along z and stretched at 5 1/s along x, at up to 5 m/s: 300 steps, save,
  // restore into a new scene, 300 more; equals 600 straight.
  const ShapeParameters shape{0.67, 0.44, 1.6e-3};
  const double dt = 2e-7;
  auto make = [&] {
    auto scene = std::make_unique<engine::Scene>(prototype(), Material{}, Convention::paper);
    scene->cell = cube(6.6e-3, Eigen::Vector3d(5.0, 0.0, -20.0));
    scene->settings.energy_tracking = true;
    for (int i = 0; i < 27; ++i) {
      const Eigen::Vector3d site((i % 3 + 0.5) * 2.2e-3, (i / 3 % 3 + 0.5) * 2.2e-3, (i / 9 + 0.5) * 2.2e-3);
      const Eigen::Quaterniond q(Eigen::AngleAxisd(0.7 * i, Eigen::Vector3d(std::sin(i), 1.0, std::cos(i)).normalized()));
      scene->bodies.add(shape, 2500.0, site, q);
      scene->bodies.velocity[i] = 5.0 * Eigen::Vector3d(std::sin(1.0 + i), std::cos(2.0 + 3.0 * i), std::sin(0.5 * i));
      scene->bodies.set_angular_velocity(i, Eigen::Vector3d(50.0 * std::cos(i), 30.0, -40.0 * std::sin(i)));
    }
    return scene;
  };
  auto straight = make();
  straight->initialise(dt);
  for (int k = 0; k < 600; ++k) straight->step(dt);
  auto first = make();
  first->initialise(dt);
  for (int k = 0; k < 300; ++k) first->step(dt);
  const nlohmann::json saved = first->save_state();
  REQUIRE(saved.contains("cell"));
  engine::Scene resumed(prototype(), Material{}, Convention::paper);
  resumed.restore_state(saved);
  REQUIRE(resumed.cell.has_value());
  for (int k = 0; k < 300; ++k) resumed.step(dt);
  CHECK(straight->contact_table().contact_updates() > 100);  // collisions, across faces too
  CHECK(straight->cell->lengths.z() < 6.6e-3);
  CHECK(resumed.save_state().dump() == straight->save_state().dump());
  // Two threads give the same bits (the periodic pairs, images and sums in contact order as before).
  auto two = make();
  two->settings.threads = 2;
  two->initialise(dt);
  for (int k = 0; k < 600; ++k) two->step(dt);
  CHECK(two->save_state().dump() == straight->save_state().dump());
  // Testing every pair every step (no skipping of separated pairs) gives the same bits too.
  auto every = make();
  every->settings.skip_separated = false;
  every->initialise(dt);
  for (int k = 0; k < 600; ++k) every->step(dt);
  CHECK(every->save_state().dump() == straight->save_state().dump());

  // Without a cell the state has no "cell" and restores without one.
  engine::Scene open(prototype(), Material{}, Convention::paper);
  open.bodies.add(kSphere, 2500.0, Eigen::Vector3d::Zero());
  const nlohmann::json open_state = open.save_state();
  CHECK_FALSE(open_state.contains("cell"));
  resumed.restore_state(open_state);
  CHECK_FALSE(resumed.cell.has_value());

  // A bad cell is refused, naming the field; the scene is unchanged.
  nlohmann::json bad = saved;
  bad["cell"]["lengths"][1] = -6.6e-3;
  CHECK_THROWS_WITH(resumed.restore_state(bad), Catch::Contains("cell.lengths = -0.0066") &&
                                                    Catch::Contains("valid range is (0, inf) m"));
  bad = saved;
  bad["cell"]["strain_rate"] = "fast";
  CHECK_THROWS_WITH(resumed.restore_state(bad), Catch::Contains("cell.strain_rate must be an array of 3"));
  engine::Scene walled(prototype(), Material{}, Convention::paper);
  walled.walls.push_back(engine::Wall{});
  bad = saved;
  bad["walls"] = walled.save_state()["walls"];
  CHECK_THROWS_WITH(resumed.restore_state(bad), Catch::Contains("cell with 1 walls: a periodic scene has none"));
  CHECK_FALSE(resumed.cell.has_value());
}

TEST_CASE("periodic cell: Love-Weber stress of a lattice compressed along x") {
  // 27 held spheres (R = 1 mm) on a 3 x 3 x 3 lattice of spacing s_x = 1.99 mm, s_y = s_z = 2.1 mm
  // in a cell of 3 s: only the x neighbours touch, overlap delta = 2R - s_x = 10 um; 27 contacts
  // (each body with its +x neighbour, 9 of them across the x face), each along x.
  // Hertz convention, Table 1: E_e = E / (2 (1 - nu^2)) = 1e10 / 1.82 = 5.4945e9 Pa,
  //   F = (4/3) E_e sqrt(R/2) delta^1.5 = 1.3333 x 5.4945e9 x 0.022361 x 3.1623e-8 = 5.1803 N.
  // sigma_xx = (1/V) sum F s_x = 27 F s_x / (27 s_x s_y s_z) = F / (s_y s_z) = 5.1803 / 4.41e-6
  //          = 1.17467e6 Pa; every other component 0.
  const double sx = 1.99e-3, sy = 2.1e-3, sz = 2.1e-3, delta = 2.0 * kRadius - sx;
  engine::Scene scene(prototype(), Material{}, Convention::hertz);
  PeriodicCell cell;
  cell.lengths = Eigen::Vector3d(3.0 * sx, 3.0 * sy, 3.0 * sz);
  scene.cell = cell;
  for (int i = 0; i < 27; ++i) {
    scene.bodies.add(kSphere, 2500.0, Eigen::Vector3d((i % 3 + 0.5) * sx, (i / 3 % 3 + 0.5) * sy, (i / 9 + 0.5) * sz));
    scene.bodies.fix(i, engine::kFixAll);
  }
  scene.initialise(1e-7);
  const std::vector<engine::ContactSample> samples = scene.contact_samples();
  REQUIRE(samples.size() == 27);
  const Material m;
  const double e_eff = m.young_modulus / (2.0 * (1.0 - m.poisson_ratio * m.poisson_ratio));
  const double force = 4.0 / 3.0 * e_eff * std::sqrt(kRadius / 2.0) * std::pow(delta, 1.5);
  CHECK(force == Approx(5.1803).epsilon(1e-4));
  std::size_t across = 0;
  for (const engine::ContactSample& c : samples) {
    CHECK(c.normal_force == Approx(force).epsilon(1e-9));
    CHECK(std::abs(std::abs(c.branch.x()) - sx) <= 1e-15);  // the branch by minimum image, never 2 s_x
    across += std::abs(scene.bodies.position[c.b].x() - scene.bodies.position[c.a].x()) > 1.5 * sx;
  }
  CHECK(across == 9);
  const Eigen::Matrix3d sigma = analysis::love_weber_stress(samples, scene.cell->volume());
  double expected = 0.0;  // F / (s_y s_z) with the contacts' own forces
  for (const engine::ContactSample& c : samples) expected += c.normal_force * sx;
  expected /= scene.cell->volume();
  CHECK(sigma(0, 0) == Approx(expected).epsilon(1e-12));
  CHECK(sigma(0, 0) == Approx(force / (sy * sz)).epsilon(1e-9));
  CHECK(sigma(0, 0) == Approx(1.17467e6).epsilon(1e-4));
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (i + j > 0) CHECK(std::abs(sigma(i, j)) <= 1e-9 * sigma(0, 0));
}

TEST_CASE("periodic cell: the strain rate deforms the cell and the bodies affinely") {
  // L0 = 8 mm, rate = (-50, 20, 0) 1/s, dt = 1e-5 s, 200 steps: L_x = L0 (1 - 5e-4)^200 =
  // L0 exp(200 ln 0.9995) = L0 exp(-0.1000250) = 8 mm x 0.904815 = 7.23852 mm; L_y = L0 (1 + 2e-4)^200
  // = L0 exp(0.0399960) = 8 mm x 1.040807 = 8.32645 mm; L_z = 8 mm. A free body at rest with no
  // contact at (4, 2, 1) mm follows: (4 x 0.904815, 2 x 1.040807, 1) mm.
  engine::Scene scene(prototype(), Material{}, Convention::paper);
  scene.cell = cube(8e-3, Eigen::Vector3d(-50.0, 20.0, 0.0));
  scene.bodies.add(kSphere, 2500.0, Eigen::Vector3d(4e-3, 2e-3, 1e-3));
  scene.initialise(1e-5);
  for (int k = 0; k < 200; ++k) scene.step(1e-5);
  const double fx = std::pow(1.0 - 5e-4, 200), fy = std::pow(1.0 + 2e-4, 200);
  CHECK(fx == Approx(0.904815).epsilon(1e-6));
  CHECK(fy == Approx(1.040807).epsilon(1e-6));
  CHECK(8e-3 * fx == Approx(7.23852e-3).epsilon(1e-6));
  CHECK(scene.cell->lengths.x() == Approx(8e-3 * fx).epsilon(1e-12));
  CHECK(scene.cell->lengths.y() == Approx(8e-3 * fy).epsilon(1e-12));
  CHECK(scene.cell->lengths.z() == 8e-3);
  CHECK(scene.bodies.position[0].x() == Approx(4e-3 * fx).epsilon(1e-12));
  CHECK(scene.bodies.position[0].y() == Approx(2e-3 * fy).epsilon(1e-12));
  CHECK(scene.bodies.position[0].z() == 1e-3);
  CHECK(scene.bodies.velocity[0].norm() == 0.0);  // the fluctuation stays zero

  // Two held pairs at rest, compressed at 5 1/s along x, one in the interior and one across the
  // x face (b's image at x_b - L): after 200 steps the branch is s0 (1 - 5e-5)^200 = 2.005 mm x
  // 0.9900496 = 1.985050 mm, an overlap of 14.95 um. The relative velocity of both is the field's,
  // rate x branch = -5 x 1.985 mm = -9.9 mm/s (its image's k Ldot for the pair across), so both have
  // the same force, dashpot included.
  engine::Scene pairs(prototype(), Material{}, Convention::paper);
  pairs.cell = cube(8e-3, Eigen::Vector3d(-5.0, 0.0, 0.0));
  const double s0 = 2.005e-3;
  pairs.bodies.add(kSphere, 2500.0, Eigen::Vector3d(3e-3, 2e-3, 4e-3));
  pairs.bodies.add(kSphere, 2500.0, Eigen::Vector3d(3e-3 + s0, 2e-3, 4e-3));
  pairs.bodies.add(kSphere, 2500.0, Eigen::Vector3d(8e-3 - 0.5 * s0, 6e-3, 4e-3));
  pairs.bodies.add(kSphere, 2500.0, Eigen::Vector3d(0.5 * s0, 6e-3, 4e-3));
  for (int i = 0; i < 4; ++i) pairs.bodies.fix(i, engine::kFixAll);
  pairs.initialise(1e-5);
  for (int k = 0; k < 200; ++k) pairs.step(1e-5);
  const std::vector<engine::ContactSample> samples = pairs.contact_samples();
  REQUIRE(samples.size() == 2);
  const double branch = s0 * std::pow(1.0 - 5e-5, 200);
  CHECK(branch == Approx(1.985050e-3).epsilon(1e-6));
  for (const engine::ContactSample& c : samples) {
    CHECK(c.overlap == Approx(2.0 * kRadius - branch).epsilon(1e-9));
    CHECK(std::abs(c.branch.x()) == Approx(branch).epsilon(1e-12));
  }
  CHECK(samples[1].normal_force == Approx(samples[0].normal_force).epsilon(1e-9));
  // The dashpot acts (the field's relative velocity reached the law): the force differs from the
  // same overlap at rest.
  engine::Scene rest(prototype(), Material{}, Convention::paper);
  rest.bodies.add(kSphere, 2500.0, Eigen::Vector3d::Zero());
  rest.bodies.add(kSphere, 2500.0, Eigen::Vector3d(branch, 0.0, 0.0));
  rest.initialise(1e-5);
  const double static_force = rest.contact_samples().at(0).normal_force;
  CHECK(std::abs(samples[0].normal_force - static_force) > 1e-5 * static_force);
}

TEST_CASE("periodic cell: bad cells are refused, naming the parameter, value and range") {
  auto attempt = [](const PeriodicCell& cell, bool wall = false) {
    engine::Scene scene(prototype(), Material{}, Convention::paper);
    scene.cell = cell;
    scene.bodies.add(kSphere, 2500.0, Eigen::Vector3d(1e-3, 1e-3, 1e-3));
    scene.bodies.add(kSphere, 2500.0, Eigen::Vector3d(3e-3, 1e-3, 1e-3));
    if (wall) scene.walls.push_back(engine::Wall{});
    scene.initialise(1e-7);
  };
  PeriodicCell cell = cube(8e-3);
  cell.lengths.x() = std::nan("");
  CHECK_THROWS_WITH(attempt(cell), Catch::Contains("periodic cell length L_x = nan is not a finite number") &&
                                       Catch::Contains("valid range is (0, inf) m"));
  cell.lengths.x() = -1.0;
  CHECK_THROWS_WITH(attempt(cell), Catch::Contains("periodic cell length L_x = -1 is out of range"));
  cell = cube(8e-3);
  cell.strain_rate.z() = std::numeric_limits<double>::infinity();
  CHECK_THROWS_WITH(attempt(cell), Catch::Contains("periodic cell strain rate z = inf"));
  // Too short: spheres of radius 1 mm have reach 1 + 0.5 x 0.05 x 1 = 1.025 mm, the skin 0.1 x
  // that = 0.1025 mm; the cell must be 2 (2 x 1.025 + 0.1025) = 4.305 mm long on every axis.
  cell = cube(8e-3);
  cell.lengths.y() = 4.3e-3;
  CHECK_THROWS_WITH(attempt(cell), Catch::Contains("periodic cell length L_y = 0.0043 m is shorter") &&
                                       Catch::Contains("valid range is [0.004305"));
  cell.lengths.y() = 4.31e-3;
  CHECK_NOTHROW(attempt(cell));
  CHECK_THROWS_WITH(attempt(cube(8e-3), true), Catch::Contains("walls are not supported with a periodic cell"));
}
