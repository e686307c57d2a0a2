// The fast kernel (engine/contact_kernel.h) against the reference kernels: the same physics to
// rounding, its own bits on any thread count, its states continued only under it.
//
// What "to rounding" means here, measured: one law step from the same state agrees to 1e-12 of the
// force (the history is turned in global axes instead of carried in local ones: a few ulps per
// turn); a 64-body pack stepped 400 times keeps positions within 1e-12 of the diameter and
// velocities within 1e-9 of the largest (the bound the pebble-margin test uses for a reordered sum).
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

#include "engine/contact_table.h"
#include "engine/scene.h"
#include "experiments/triaxial.h"
#include "io/checkpoint.h"
#include "pack_scene.h"
#include "scratch_directory.h"
#include "host/contact_axes.h"
#include "host/plugin_library.h"

using namespace hertzmorph;

namespace {

const host::PluginLibrary& library() {
  static const host::PluginLibrary lib(HERTZMORPH_TEST_PLUGIN_PATH);
  return lib;
}

constexpr double kDiameter = 0.0063;  // m, every body here

// The 64-body pack (pack_scene.h) of `shape`; `steps` steps of 2e-7 s on `kernel`.
struct Pack {
  ShapeParameters shape{0.5, 0.25, kDiameter};
  engine::ContactKernel kernel = engine::ContactKernel::fast;
  int threads = 1;
  int clump_spheres = 0;
  int steps = 400;
};

void build(engine::Scene& scene, const Pack& p) {
  testing::build_pack_scene(scene, p.shape, p.clump_spheres);
  scene.settings.threads = p.threads;
  scene.settings.kernel = p.kernel;
}

nlohmann::json run(const Pack& p) {
  const host::ModelPtr prototype = library().create_checked_instance();
  engine::Scene scene(*prototype, Material{}, Convention::paper);
  build(scene, p);
  scene.initialise(2e-7);
  for (int k = 0; k < p.steps; ++k) scene.step(2e-7);
  REQUIRE(scene.active_contacts() > 50);
  REQUIRE(scene.kernel() == p.kernel);
  return scene.save_state();
}

double largest_difference(const nlohmann::json& a, const nlohmann::json& b) {
  double worst = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t k = 0; k < 3; ++k) worst = std::max(worst, std::abs(a[i][k].get<double>() - b[i][k].get<double>()));
  return worst;
}
double largest(const nlohmann::json& a) {
  double worst = 0.0;
  for (const auto& v : a)
    for (std::size_t k = 0; k < 3; ++k) worst = std::max(worst, std::abs(v[k].get<double>()));
  return worst;
}

}  // namespace

TEST_CASE("fast kernel: the thread count does not change a single bit (ellipsoids, spheres, clumps)") {
  for (const Pack base : {Pack{}, Pack{{1.0, 1.0, kDiameter}}, Pack{{0.5, 0.25, kDiameter}, engine::ContactKernel::fast, 1, 5}}) {
    INFO("shape (" << base.shape.aspect_ratio << ", " << base.shape.sphericity_index << "), clump " << base.clump_spheres);
    Pack two = base, three = base;
    two.threads = 2;
    three.threads = 3;
    const std::string one = run(base).dump();
    CHECK(run(two).dump() == one);
    CHECK(run(three).dump() == one);
  }
}

TEST_CASE("fast kernel: the unbalanced-force ratio is its definition, on one thread and on two") {
  // (mean |F| over the free bodies) / (mean |F| over the contacts that pushed in the last pass), from
  // the bodies' forces (no local damping here: what the kick used) and the contacts' own forces.
  double ratio_one = 0.0;
  for (const int threads : {1, 2}) {
    INFO(threads << " threads");
    Pack p;
    p.threads = threads;
    const host::ModelPtr prototype = library().create_checked_instance();
    engine::Scene scene(*prototype, Material{}, Convention::paper);
    build(scene, p);
    REQUIRE(scene.settings.local_damping == 0.0);
    scene.bodies.fixity[3] = engine::kFixAll;  // one held body: not among the free ones
    scene.initialise(2e-7);
    for (int k = 0; k < p.steps; ++k) scene.step(2e-7);
    // Asked for before anything else settles the deferred sums (save_state does too).
    const double ratio = scene.unbalanced_force_ratio();
    const std::uint64_t pass = scene.save_state().at("passes").get<std::uint64_t>();
    double bodies_sum = 0.0, contacts_sum = 0.0;
    std::size_t free_bodies = 0, contacts = 0;
    for (std::size_t i = 0; i < scene.bodies.size(); ++i) {
      if (scene.bodies.fixity[i] != 0) continue;
      bodies_sum += scene.bodies.force[i].norm();
      ++free_bodies;
    }
    for (const engine::ContactRecord& c : scene.contact_table().records()) {
      if (!c.active || c.seen != pass) continue;
      contacts_sum += c.force.norm();
      ++contacts;
    }
    REQUIRE(free_bodies == scene.bodies.size() - 1);
    REQUIRE(contacts > 50);
    const double by_hand = (bodies_sum / static_cast<double>(free_bodies)) / (contacts_sum / static_cast<double>(contacts));
    REQUIRE(by_hand > 1e-3);  // a pack still moving: the ratio is no trivial 0
    CHECK(std::abs(ratio - by_hand) <= 1e-12 * by_hand);
    CHECK(scene.unbalanced_force_ratio() == ratio);  // asked again: the same
    if (threads == 1) ratio_one = ratio;
    CHECK(ratio == ratio_one);  // and the same bits on both
  }
}

TEST_CASE("fast kernel against the reference: the same motion to rounding over 400 steps of a pack") {
  for (const Pack fast : {Pack{}, Pack{{1.0, 1.0, kDiameter}}, Pack{{0.5, 0.25, kDiameter}, engine::ContactKernel::fast, 1, 5}}) {
    INFO("shape (" << fast.shape.aspect_ratio << ", " << fast.shape.sphericity_index << "), clump " << fast.clump_spheres);
    Pack reference = fast;
    reference.kernel = engine::ContactKernel::batch;
    const nlohmann::json a = run(fast), b = run(reference);
    const auto& bodies_a = a.at("bodies");
    const auto& bodies_b = b.at("bodies");
    CHECK(a.at("contacts").size() == b.at("contacts").size());
    CHECK(largest_difference(bodies_a.at("position"), bodies_b.at("position")) <= 1e-12 * kDiameter);
    const double speed = largest(bodies_b.at("velocity"));
    REQUIRE(speed > 1e-3);
    CHECK(largest_difference(bodies_a.at("velocity"), bodies_b.at("velocity")) <= 1e-9 * speed);
    // The states differ: the kernels are not the same arithmetic (else this test would prove nothing).
    CHECK(a.at("bodies").at("velocity") != b.at("bodies").at("velocity"));
  }
}

TEST_CASE("the law on random contacts: fast within 1e-12 of batch at every step, the history turned in either frame") {
  // 200 P3-P3 contacts, each with its own random normal, stepped 60 times: the normal turns by up to
  // 0.02 rad a step about a random axis, the pair spins about it, end 2 slides at random up to
  // 0.2 m/s (the shear force passes the Coulomb cap and slips, then sticks), the gap stays an
  // overlap of 1-6 um. At step 30 every fifth contact's normal jumps by 70 degrees (PFC's hand-over
  // of axes, kAxesReplacementCosine). Both tables get the same inputs; every step each contact's
  // force agrees to 1e-12 of its magnitude (plus 1e-12 of the mean force, for forces near zero).
  const host::ModelPtr prototype = library().create_checked_instance();
  engine::ContactTable batch(*prototype, Convention::paper, engine::ContactKernel::batch);
  engine::ContactTable fast(*prototype, Convention::paper, engine::ContactKernel::fast);
  REQUIRE(batch.kernel() == engine::ContactKernel::batch);
  REQUIRE(fast.kernel() == engine::ContactKernel::fast);
  const ShapeParameters p3{0.5, 0.25, kDiameter};
  const SemiAxes axes = semi_axes_eq5(p3);
  const Material material;
  engine::ContactProperties properties;
  properties.young_modulus_1 = properties.young_modulus_2 = material.young_modulus;
  properties.poisson_ratio_1 = properties.poisson_ratio_2 = material.poisson_ratio;
  properties.friction = 0.5;
  properties.normal_damping_ratio = properties.shear_damping_ratio = 0.2;
  properties.shape_1 = properties.shape_2 = &p3;

  std::mt19937_64 random(20261224);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  auto random_unit = [&] {
    Eigen::Vector3d v(unit(random), unit(random), unit(random));
    while (v.norm() < 0.1) v = Eigen::Vector3d(unit(random), unit(random), unit(random));
    return Eigen::Vector3d(v.normalized());
  };
  constexpr int kContacts = 200, kSteps = 60;
  constexpr double dt = 1e-7;
  std::vector<Eigen::Vector3d> normal(kContacts), slide(kContacts), turn(kContacts);
  std::vector<double> overlap(kContacts);
  for (int i = 0; i < kContacts; ++i) {
    normal[i] = random_unit();
    slide[i] = 0.2 * Eigen::Vector3d(unit(random), unit(random), unit(random));
    turn[i] = random_unit();
    overlap[i] = 3.5e-6 + 2.5e-6 * unit(random);
    const std::uint64_t key = engine::pair_key(static_cast<std::uint32_t>(2 * i), static_cast<std::uint32_t>(2 * i + 1));
    for (engine::ContactTable* table : {&batch, &fast})
      table->create(key, static_cast<std::uint32_t>(2 * i), static_cast<std::uint32_t>(2 * i + 1), -1, -1, -1,
                    properties, normal[i]);
  }
  double worst = 0.0, mean_force = 0.0;
  int slipping_steps = 0, handovers = 0;
  for (int step = 1; step <= kSteps; ++step) {
    for (int i = 0; i < kContacts; ++i) {
      if (step == 30 && i % 5 == 0)  // about an axis normal to it: the normal turns by the whole angle
        normal[i] = Eigen::AngleAxisd(70.0 * M_PI / 180.0, normal[i].cross(turn[i]).normalized()) * normal[i];
      else
        normal[i] = Eigen::AngleAxisd(0.02 * std::abs(unit(random)), turn[i]) * normal[i];
      normal[i].normalize();
      overlap[i] = std::max(1e-6, overlap[i] + 2e-7 * unit(random));
      engine::ContactGeometry g;
      g.motion.normal = normal[i];
      g.motion.relative_velocity = slide[i] + 0.01 * unit(random) * normal[i];
      g.motion.effective_mass = 6e-5;
      g.motion.spin = 300.0 * unit(random) * normal[i] + 50.0 * random_unit();
      g.has_end_1 = g.has_point_1 = g.has_point_2 = true;
      // The points where each ellipsoid's normal is -n and +n (body frames = global here).
      const Eigen::Vector3d d1 = (axes.a * axes.a * normal[i].x() * Eigen::Vector3d::UnitX() +
                                  axes.b * axes.b * normal[i].y() * Eigen::Vector3d::UnitY() +
                                  axes.c * axes.c * normal[i].z() * Eigen::Vector3d::UnitZ());
      const Eigen::Vector3d point = d1 / std::sqrt(normal[i].dot(d1));
      g.end_1 = {&axes, point, nullptr, 0.0};
      g.end_2 = {&axes, -point, nullptr, 0.0};
      for (engine::ContactTable* table : {&batch, &fast}) table->stage(static_cast<std::size_t>(i), -overlap[i], Eigen::Vector3d::Zero(), g);
    }
    batch.update_staged(dt, true, static_cast<std::uint64_t>(step), 1);
    fast.update_staged(dt, true, static_cast<std::uint64_t>(step), 1);
    double sum = 0.0;
    for (int i = 0; i < kContacts; ++i) sum += batch.records()[i].force.norm();
    mean_force = sum / kContacts;
    for (int i = 0; i < kContacts; ++i) {
      const engine::ContactRecord &b = batch.records()[i], &f = fast.records()[i];
      REQUIRE(b.active);
      REQUIRE(f.active);
      const double difference = (f.force - b.force).norm() / (b.force.norm() + mean_force);
      worst = std::max(worst, difference);
      if (batch.model(b).isSliding()) ++slipping_steps;
    }
  }
  handovers = static_cast<int>(fast.axes_replacements());
  INFO("largest difference " << worst << " of the force");
  CHECK(worst <= 1e-12);
  CHECK(worst > 0.0);  // different arithmetic: the check compares something
  CHECK(handovers == kContacts / 5);
  CHECK(batch.axes_replacements() == fast.axes_replacements());
  CHECK(slipping_steps > kContacts);  // the Coulomb cap was reached (and left) along the way
  CHECK(fast.dashpot_energy() == Approx(batch.dashpot_energy()).epsilon(1e-11));
  CHECK(fast.slip_energy() == Approx(batch.slip_energy()).epsilon(1e-11));
  CHECK(fast.strain_energy() == Approx(batch.strain_energy()).epsilon(1e-11));
}

TEST_CASE("fast kernel: a saved state continues bit for bit, and only under the fast kernel") {
  const host::ModelPtr prototype = library().create_checked_instance();
  Pack p;
  p.steps = 150;
  engine::Scene scene(*prototype, Material{}, Convention::paper);
  build(scene, p);
  scene.initialise(2e-7);
  for (int k = 0; k < p.steps; ++k) scene.step(2e-7);
  const nlohmann::json state = scene.save_state();
  REQUIRE(state.at("kernel").at("name") == "fast");
  for (int k = 0; k < 100; ++k) scene.step(2e-7);

  engine::Scene resumed(*prototype, Material{}, Convention::paper);
  resumed.settings.kernel = engine::ContactKernel::fast;
  resumed.restore_state(state);
  for (int k = 0; k < 100; ++k) resumed.step(2e-7);
  CHECK(resumed.save_state().dump() == scene.save_state().dump());

  // Under a reference kernel: refused by name, the scene unchanged.
  engine::Scene reference(*prototype, Material{}, Convention::paper);
  reference.settings.kernel = engine::ContactKernel::batch;
  const std::string before = reference.save_state().dump();
  try {
    reference.restore_state(state);
    FAIL("a fast state restored under the batch kernel");
  } catch (const InputError& e) {
    CHECK_THAT(e.what(), Catch::Contains("written under kernel fast") && Catch::Contains("this run's kernel is batch"));
  }
  CHECK(reference.save_state().dump() == before);
  // And the other way: a reference state under the fast kernel.
  Pack on_pfc = p;
  on_pfc.kernel = engine::ContactKernel::pfc;
  build(reference, on_pfc);
  reference.initialise(2e-7);
  const nlohmann::json reference_state = reference.save_state();
  CHECK_FALSE(reference_state.contains("kernel"));
  engine::Scene fast(*prototype, Material{}, Convention::paper);
  fast.settings.kernel = engine::ContactKernel::fast;
  CHECK_THROWS_WITH(fast.restore_state(reference_state),
                    Catch::Contains("written under kernel pfc or batch") && Catch::Contains("this run's kernel is fast"));
  // A state of another fast kernel version: refused naming both versions.
  nlohmann::json other = state;
  other["kernel"]["version"] = engine::kFastKernelVersion + 1;
  CHECK_THROWS_WITH(fast.restore_state(other), Catch::Contains("fast kernel version 2") &&
                                                   Catch::Contains("this build's fast kernel is version 1"));
}

TEST_CASE("fast kernel: handed a reference state on purpose, it continues the same motion to rounding") {
  // Scene::select_kernel: the reference kernel's local shear history turned out of its axes.
  const host::ModelPtr prototype = library().create_checked_instance();
  Pack p;
  p.kernel = engine::ContactKernel::batch;
  p.steps = 200;
  engine::Scene a(*prototype, Material{}, Convention::paper), b(*prototype, Material{}, Convention::paper);
  build(a, p);
  a.initialise(2e-7);
  for (int k = 0; k < p.steps; ++k) a.step(2e-7);
  b.settings.kernel = engine::ContactKernel::batch;
  b.restore_state(a.save_state());
  b.select_kernel(engine::ContactKernel::fast);
  REQUIRE(b.kernel() == engine::ContactKernel::fast);
  for (int k = 0; k < 200; ++k) {
    a.step(2e-7);
    b.step(2e-7);
  }
  const nlohmann::json sa = a.save_state(), sb = b.save_state();
  CHECK(largest_difference(sa.at("bodies").at("position"), sb.at("bodies").at("position")) <= 1e-12 * kDiameter);
  CHECK(largest_difference(sa.at("bodies").at("velocity"), sb.at("bodies").at("velocity")) <=
        1e-9 * largest(sa.at("bodies").at("velocity")));
  CHECK(a.dashpot_energy() == Approx(b.dashpot_energy()).epsilon(1e-9));
}

namespace {

// history.csv's deviatoric stress q (Pa) by step, of the shearing stage's rows.
std::map<std::uint64_t, double> shearing_q(const std::string& path) {
  std::ifstream in(path);
  std::string line, header;
  std::getline(in, line);  // provenance
  std::getline(in, header);
  std::vector<std::string> names;
  for (std::stringstream h(header); std::getline(h, line, ',');) names.push_back(line);
  const auto column = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(names.begin(), names.end(), name) - names.begin());
  };
  const std::size_t step = column("step"), stage = column("stage"), q = column("deviatoric_stress");
  REQUIRE(q < names.size());
  std::map<std::uint64_t, double> rows;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    for (std::stringstream r(line); std::getline(r, header, ',');) cells.push_back(header);
    if (cells.size() == names.size() && cells[stage] == "shearing") rows[std::stoull(cells[step])] = std::stod(cells[q]);
  }
  return rows;
}

}  // namespace

TEST_CASE("triaxial on the fast kernel: q within 1e-8 of the reference over the first 500 shearing steps") {
  // 200 P3 (Shape3), the periodic cell, prepared on the batch kernel; at the start of shearing the
  // state is handed to the fast kernel (Scene::select_kernel in the checkpoint) and the run resumed
  // on it; against the batch run's own shearing, row by row (a row about every step). Beyond some
  // hundreds of steps rounding grows by the pack's chaos, as between any two arithmetics.
  const host::ModelPtr prototype = library().create_checked_instance();
  experiments::TriaxialConfig config;
  config.sample = "Shape3";
  config.kinds = {{"P3", {0.5, 0.25, kDiameter}, 1.0, std::nullopt}};
  config.particles = 200;
  config.final_axial_strain = 0.0009;
  config.output_interval = 1e-6;
  config.vtu = config.plots = config.progress = false;
  config.checkpoint_interval = 0.0;
  config.check_confinement = false;  // 200 bodies: the servo's bound is not the point here
  config.kernel = engine::ContactKernel::batch;
  config.out_dir = testing::scratch_directory("hertzmorph_test_fast_triaxial_batch");
  const auto reference = experiments::run_triaxial(*prototype, config);
  REQUIRE(reference.completed);
  const std::map<std::uint64_t, double> q_reference = shearing_q(config.out_dir + "/history.csv");
  REQUIRE(q_reference.size() > 500);
  const std::uint64_t start = q_reference.begin()->first - 1;  // the last step before shearing

  config.out_dir = testing::scratch_directory("hertzmorph_test_fast_triaxial_fast");
  config.stop_at_step = start;
  REQUIRE_FALSE(experiments::run_triaxial(*prototype, config).completed);
  const std::string checkpoint = config.out_dir + "/checkpoint.hmc";
  nlohmann::json saved = io::read_checkpoint(checkpoint);
  {
    engine::Scene scene(*prototype, Material{}, Convention::paper);
    scene.settings.kernel = engine::ContactKernel::batch;
    scene.restore_state(saved.at("scene"));
    scene.select_kernel(engine::ContactKernel::fast);
    saved["scene"] = scene.save_state();
  }
  io::write_checkpoint(checkpoint, saved);
  const auto fast = experiments::resume_triaxial(*prototype, config.out_dir, nullptr, 0, false, 1, nullptr,
                                                 engine::ContactKernel::fast);
  REQUIRE(fast.completed);
  CHECK(fast.summary["kernel"] == "fast");
  const std::map<std::uint64_t, double> q_fast = shearing_q(config.out_dir + "/history.csv");
  int compared = 0;
  double worst = 0.0;
  for (const auto& [step, q] : q_reference) {
    if (step > start + 500) break;
    REQUIRE(q_fast.count(step) == 1);
    worst = std::max(worst, std::abs(q_fast.at(step) - q) / std::abs(q));
    ++compared;
  }
  INFO("largest relative difference of q " << worst << " over " << compared << " rows");
  CHECK(compared > 400);
  CHECK(worst <= 1e-8);
}
