// Threads, specialised kernels and the contact-law path (the plugin's batch law or PFC's
// per-contact calls) change how the work is done, never the result: a scene stepped on 1, 2 or 3
// threads, with the specialised kernels switched off, or on either path, ends in the same state bit for bit
// (the whole saved state: positions, orientations, momenta, every contact's frame and its model's
// history, written as shortest round-trip doubles). Also a settled bed for `harness bench bed`.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <unistd.h>

#include "engine/parallel.h"
#include "engine/scene.h"
#include "experiments/bed.h"
#include "host/plugin_library.h"
#include "pack_scene.h"

using namespace hertzmorph;

namespace {

const host::PluginLibrary& library() {
  static const host::PluginLibrary lib(HERTZMORPH_TEST_PLUGIN_PATH);
  return lib;
}

// A confined, jittered lattice of 64 bodies under gravity, Table 1 material (friction, dashpots),
// the walls frictional, stepped 400 times at 2e-7 s from a start with random velocities and spins.
// The prototype is the checked one, as the harness runs it: it carries the plugin's batch law.
struct Run {
  int threads = 1;
  bool specialise = true;
  Convention convention = Convention::paper;
  engine::ContactKernel kernel = engine::ContactKernel::batch;
  int clump_spheres = 0;   // > 0: every body a clump of this many pebbles
  bool pebble_curvature = false;
  bool cull_pebbles = true;
  bool skip_separated = true;
  double pebble_margin = engine::SceneSettings{}.pebble_margin;
  int steps = 400;
  bool measure_thread_times = false;
  engine::Scene::StageSeconds* stage_seconds = nullptr;  // set: the run's stage times copied here
  double overlap_limit = engine::SceneSettings{}.overlap_limit;
  std::string* diagnosis = nullptr;  // set: an EngineError's message is kept here and the run ends
};
nlohmann::json run_state(const ShapeParameters& shape, const Run& r) {
  const host::ModelPtr prototype = library().create_checked_instance();
  engine::Scene scene(*prototype, Material{}, r.convention);
  testing::build_pack_scene(scene, shape, r.clump_spheres);
  scene.settings.threads = r.threads;
  scene.settings.specialise = r.specialise;
  scene.settings.kernel = r.kernel;
  scene.settings.pebble_curvature = r.pebble_curvature;
  scene.settings.cull_pebbles = r.cull_pebbles;
  scene.settings.skip_separated = r.skip_separated;
  scene.settings.pebble_margin = r.pebble_margin;
  scene.measure_thread_times(r.measure_thread_times);
  scene.settings.overlap_limit = r.overlap_limit;
  try {
    scene.initialise(2e-7);
    for (int k = 0; k < r.steps; ++k) scene.step(2e-7);
  } catch (const engine::EngineError& error) {
    if (r.diagnosis == nullptr) throw;
    *r.diagnosis = error.what();
    return {};
  }
  if (r.stage_seconds != nullptr) *r.stage_seconds = scene.stage_seconds();
  REQUIRE(scene.active_contacts() > 50);  // the comparison covers many contacts
  // The path asked for is the path taken (the batch law runs every convention but elliptic).
  const bool batch = r.kernel == engine::ContactKernel::batch && r.convention != Convention::elliptic;
  REQUIRE(scene.kernel() == (batch ? engine::ContactKernel::batch : engine::ContactKernel::pfc));
  return scene.save_state();
}
std::string run(const ShapeParameters& shape, const Run& r) { return run_state(shape, r).dump(); }

std::string run(const ShapeParameters& shape, int threads, bool specialise, Convention convention = Convention::paper) {
  Run r;
  r.threads = threads;
  r.specialise = specialise;
  r.convention = convention;
  return run(shape, r);
}

std::string run(const ShapeParameters& shape, engine::ContactKernel kernel, Convention convention = Convention::paper,
                int threads = 1) {
  Run r;
  r.kernel = kernel;
  r.convention = convention;
  r.threads = threads;
  return run(shape, r);
}

}  // namespace

TEST_CASE("the thread count does not change a single bit: P3 ellipsoids") {
  const ShapeParameters p3{0.5, 0.25, 0.0063};
  const std::string one = run(p3, 1, true);
  CHECK(run(p3, 2, true) == one);
  CHECK(run(p3, 3, true) == one);
  if (!engine::parallel_available()) WARN("built without OpenMP: the threaded runs ran serially");
}

TEST_CASE("the thread count does not change a single bit: spheres") {
  const ShapeParameters p1{1.0, 1.0, 0.0063};
  const std::string one = run(p1, 1, true);
  CHECK(run(p1, 2, true) == one);
}

TEST_CASE("the loops' blocks: block_begin and block_owner agree; owned and balanced loops run each item once") {
  // 10 items on 3 threads: q = 3, r = 1, so blocks of 4, 3, 3 (by hand).
  CHECK(engine::block_begin(10, 3, 0) == 0);
  CHECK(engine::block_begin(10, 3, 1) == 4);
  CHECK(engine::block_begin(10, 3, 2) == 7);
  CHECK(engine::block_begin(10, 3, 3) == 10);
  // 2 items on 3 threads: the third thread's block is empty.
  CHECK(engine::block_begin(2, 3, 2) == 2);
  CHECK(engine::block_begin(2, 3, 3) == 2);
  for (std::size_t count : {1u, 2u, 7u, 64u, 1001u})
    for (int threads : {1, 2, 3, 5}) {
      INFO(count << " items, " << threads << " threads");
      for (int t = 0; t < threads; ++t)
        for (std::size_t i = engine::block_begin(count, threads, t); i < engine::block_begin(count, threads, t + 1); ++i)
          REQUIRE(engine::block_owner(i, count, threads) == t);
    }
  // Owned: item i on thread owner[i], every item once.
  const std::size_t n = 1000;
  std::vector<std::uint16_t> owner(n);
  for (std::size_t i = 0; i < n; ++i) owner[i] = static_cast<std::uint16_t>((i / 7) % 2);
  std::vector<int> ran_on(n, -1), runs(n, 0);
  engine::parallel_for_owned(n, 2, owner.data(), [&](std::size_t i) {
    ran_on[i] = engine::thread_index();
    ++runs[i];
  });
  for (std::size_t i = 0; i < n; ++i) {
    REQUIRE(runs[i] == 1);
    if (engine::parallel_available()) REQUIRE(ran_on[i] == owner[i]);
  }
  // Balanced blocks: thread t takes [begin[t], begin[t + 1]) of [5, 905).
  const std::vector<std::size_t> begin{5, 100, 905};
  std::vector<int> block_ran_on(n, -1), block_runs(n, 0);
  engine::parallel_for_blocks(begin, 2, [&](std::size_t i) {
    block_ran_on[i] = engine::thread_index();
    ++block_runs[i];
  });
  for (std::size_t i = 0; i < n; ++i) {
    REQUIRE(block_runs[i] == (i >= 5 && i < 905 ? 1 : 0));
    if (engine::parallel_available() && block_runs[i] == 1) REQUIRE(block_ran_on[i] == (i < 100 ? 0 : 1));
  }
  // The lowest item's error, whichever thread threw it (7 on thread 1, 14 on thread 0).
  CHECK_THROWS_WITH(engine::parallel_for_owned(n, 2, owner.data(),
                                               [&](std::size_t i) {
                                                 if (i == 7 || i == 14) throw std::runtime_error(std::to_string(i));
                                               }),
                    "7");
}

TEST_CASE("two loops in one team: each item of both once, on the thread its loop names; the first loop's error first") {
  // The first loop: [5, 905) in the blocks [5, 100) and [100, 905); the second: 11 items, in
  // parallel_for's blocks of 6 and 5 (by hand).
  const std::vector<std::size_t> begin{5, 100, 905};
  const std::size_t second_count = 11;
  std::vector<int> first_on(905, -1), first_runs(905, 0), second_on(second_count, -1), second_runs(second_count, 0);
  engine::parallel_for_blocks_then(
      begin, second_count, 2,
      [&](std::size_t i) {
        first_on[i] = engine::thread_index();
        ++first_runs[i];
      },
      [&](std::size_t j) {
        second_on[j] = engine::thread_index();
        ++second_runs[j];
      });
  for (std::size_t i = 0; i < 905; ++i) {
    REQUIRE(first_runs[i] == (i >= 5 ? 1 : 0));
    if (engine::parallel_available() && i >= 5) REQUIRE(first_on[i] == (i < 100 ? 0 : 1));
  }
  for (std::size_t j = 0; j < second_count; ++j) {
    REQUIRE(second_runs[j] == 1);
    if (engine::parallel_available()) REQUIRE(second_on[j] == (j < 6 ? 0 : 1));
  }
  // Errors in both loops: the first loop's lowest (item 700, thread 1) wins over the second's (item
  // 0, thread 0), as when the loops run one after the other; with none in the first, the second's.
  const auto throwing = [&](std::size_t bad_first, int threads) {
    engine::parallel_for_blocks_then(
        begin, second_count, threads,
        [&](std::size_t i) {
          if (i == bad_first) throw std::runtime_error("first " + std::to_string(i));
        },
        [&](std::size_t j) {
          if (j == 0 || j == 8) throw std::runtime_error("second " + std::to_string(j));
        });
  };
  for (const int threads : {1, 2}) {
    INFO(threads << " threads");
    CHECK_THROWS_WITH(throwing(700, threads), "first 700");
    CHECK_THROWS_WITH(throwing(905, threads), "second 0");  // 905: no item of the first loop
  }
}

TEST_CASE("per-thread busy times: a slot per thread, each within its stage's wall time, the bits unchanged") {
  const ShapeParameters p3{0.5, 0.25, 0.0063};
  for (int threads : {1, 2}) {
    INFO(threads << " thread(s)");
    engine::Scene::StageSeconds timed_stages, plain_stages;
    Run timed, plain;
    timed.threads = plain.threads = threads;
    timed.measure_thread_times = true;
    timed.stage_seconds = &timed_stages;
    plain.stage_seconds = &plain_stages;
    CHECK(run(p3, timed) == run(p3, plain));
    // Not measured unless asked for.
    CHECK(plain_stages.detect_busy.empty());
    CHECK(plain_stages.update_busy.empty());
    CHECK(plain_stages.integrate_busy.empty());
    // Each thread's busy time is a sum of intervals inside its stage's, so at most the stage's wall
    // time; every thread takes part in every loop (its share may be empty, its interval is not).
    const std::pair<const std::vector<double>*, double> stages[] = {{&timed_stages.detect_busy, timed_stages.detect},
                                                                    {&timed_stages.update_busy, timed_stages.update},
                                                                    {&timed_stages.integrate_busy, timed_stages.integrate}};
    for (const auto& [busy, wall] : stages) {
      REQUIRE(busy->size() == static_cast<std::size_t>(threads));
      for (std::size_t t = 0; t < busy->size(); ++t) {
        if (t > 0 && !engine::parallel_available()) continue;  // a serial build: thread 0 does it all
        CHECK((*busy)[t] > 0.0);
        CHECK((*busy)[t] <= wall);
      }
    }
  }
}

TEST_CASE("the overlap diagnosis names the same contact on any thread count") {
  // An overlap limit below every touching pair's overlap: the first step stops at the first such
  // contact in contact order, checked in parallel, whatever thread finds one first.
  const ShapeParameters p3{0.5, 0.25, 0.0063};
  auto diagnosis = [&](int threads) {
    std::string message;
    Run r;
    r.threads = threads;
    r.overlap_limit = 1e-12;
    r.diagnosis = &message;
    run_state(p3, r);
    return message;
  };
  const std::string one = diagnosis(1);
  CHECK_THAT(one, Catch::Contains("overlap") && Catch::Contains("exceeds 1e-12 x the shortest semi-axis"));
  CHECK(diagnosis(2) == one);
  CHECK(diagnosis(3) == one);
}

TEST_CASE("specialised kernels give the general kernels' result bit for bit") {
  // Spheres: no rotation matrices, body-frame points or shear axes; ellipsoids: no shear axes in the
  // body frames (only the elliptic convention reads them).
  const ShapeParameters p1{1.0, 1.0, 0.0063}, p3{0.5, 0.25, 0.0063};
  CHECK(run(p1, 1, false) == run(p1, 1, true));
  CHECK(run(p3, 1, false) == run(p3, 1, true));
  // The elliptic convention keeps the shear axes: still identical.
  CHECK(run(p3, 2, false, Convention::elliptic) == run(p3, 1, true, Convention::elliptic));
}

TEST_CASE("the plugin's batch law and PFC's per-contact calls give the same bits") {
  using engine::ContactKernel;
  const ShapeParameters p1{1.0, 1.0, 0.0063}, p3{0.5, 0.25, 0.0063};
  // Ellipsoids (curvature from the body-frame points), spheres (spheres-only scene), both conventions
  // the batch law runs; friction, dashpots, energies and frictional walls on; two threads too.
  CHECK(run(p3, ContactKernel::batch) == run(p3, ContactKernel::pfc));
  CHECK(run(p3, ContactKernel::batch, Convention::hertz) == run(p3, ContactKernel::pfc, Convention::hertz));
  CHECK(run(p1, ContactKernel::batch) == run(p1, ContactKernel::pfc));
  CHECK(run(p3, ContactKernel::batch, Convention::paper, 2) == run(p3, ContactKernel::pfc, Convention::paper, 1));
  // Clumps: the ellipsoid's curvature where a pebble's normal meets it, or the host's pebble curvature.
  for (const bool pebble_curvature : {false, true}) {
    Run batch, pfc;
    batch.clump_spheres = pfc.clump_spheres = 5;
    batch.pebble_curvature = pfc.pebble_curvature = pebble_curvature;
    pfc.kernel = ContactKernel::pfc;
    CHECK(run(p3, batch) == run(p3, pfc));
  }
}

TEST_CASE("culled pebble pairs give the bits of testing all pebble pairs") {
  // 64 clumps of 20 pebbles (P3), of 7 (P2) and spheres (one pebble whatever is asked), and 2
  // threads: the bounding-sphere test and the pebble line's cut (Scene::clump_pair) leave out only
  // pairs that cannot touch, and the contacts kept are made in the same (pebble, pebble) order.
  const ShapeParameters p3{0.5, 0.25, 0.0063}, p2{0.67, 0.44, 0.0063}, p1{1.0, 1.0, 0.0063};
  for (const auto& [shape, spheres] : {std::pair{p3, 20}, std::pair{p2, 7}, std::pair{p1, 7}}) {
    Run culled, all;
    culled.clump_spheres = all.clump_spheres = spheres;
    all.cull_pebbles = false;
    const std::string expected = run(shape, all);
    CHECK(run(shape, culled) == expected);
    culled.threads = 2;
    CHECK(run(shape, culled) == expected);
  }
}

TEST_CASE("the pebble margin changes which inactive pebble contacts are kept, not the motion") {
  // A pebble contact in the margin is inactive: zero force, its shear history reset (scene.h,
  // pebble_margin). 64 clumps of 20 pebbles (P3), 400 steps, margins of 0.05 and 0.005 of the
  // smaller pebble radius: the same contacts touch at the end, the inactive ones are fewer with the
  // smaller margin, and the bodies move the same up to the rounding of a different contact order
  // (positions within 1e-12 of the 6.3 mm diameter, velocities within 1e-9 of their largest).
  const ShapeParameters p3{0.5, 0.25, 0.0063};
  Run wide, narrow;
  wide.clump_spheres = narrow.clump_spheres = 20;
  wide.pebble_margin = 0.05;
  narrow.pebble_margin = 0.005;
  const nlohmann::json a = run_state(p3, wide), b = run_state(p3, narrow);
  const auto count_active = [](const nlohmann::json& state) {
    return std::count_if(state.at("contacts").begin(), state.at("contacts").end(),
                         [](const nlohmann::json& c) { return c.at("active").get<bool>(); });
  };
  CHECK(count_active(a) == count_active(b));
  CHECK(a.at("contacts").size() > b.at("contacts").size() + 100);
  const auto& xa = a.at("bodies").at("position");
  const auto& xb = b.at("bodies").at("position");
  const auto& va = a.at("bodies").at("velocity");
  const auto& vb = b.at("bodies").at("velocity");
  REQUIRE(xa.size() == 64);
  double position_error = 0.0, velocity_error = 0.0, speed = 0.0;
  for (std::size_t i = 0; i < xa.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      position_error = std::max(position_error, std::abs(xa[i][k].get<double>() - xb[i][k].get<double>()));
      velocity_error = std::max(velocity_error, std::abs(va[i][k].get<double>() - vb[i][k].get<double>()));
      speed = std::max(speed, std::abs(va[i][k].get<double>()));
    }
  CHECK(position_error < 1e-12 * 0.0063);
  CHECK(velocity_error < 1e-9 * speed);
}

TEST_CASE("skipping separated pairs gives the bits of testing every pair every step") {
  // 64 jittered, spinning ellipsoids (P3 and P2 shapes) between frictional walls, 1,000
  // steps: pairs come apart and together again; a skipped pair must be one the narrow phase would
  // have found apart (scene.h, pair_skip_limit_). On one and two threads.
  const ShapeParameters p3{0.5, 0.25, 0.0063}, p2{0.67, 0.44, 0.0063};
  for (const ShapeParameters& shape : {p3, p2}) {
    Run skipping, every;
    skipping.steps = every.steps = 1000;
    every.skip_separated = false;
    const std::string expected = run(shape, every);
    CHECK(run(shape, skipping) == expected);
    skipping.threads = 2;
    CHECK(run(shape, skipping) == expected);
  }
}

namespace {

// Two bodies, one fast: its state after `steps` steps of dt, and how many pair tests were skipped.
struct PairRun {
  std::string state;
  std::uint64_t skipped = 0;
  std::size_t peak_contacts = 0;
};
PairRun pair_run(const ShapeParameters& shape_a, const Eigen::Vector3d& velocity_a, const Eigen::Vector3d& spin_a,
                 const ShapeParameters& shape_b, const Eigen::Vector3d& centre_b, double dt, int steps, bool skip) {
  const host::ModelPtr prototype = library().create_checked_instance();
  engine::Scene scene(*prototype, Material{}, Convention::paper);
  scene.settings.skip_separated = skip;
  scene.bodies.add(shape_a, 2500.0, Eigen::Vector3d::Zero());
  scene.bodies.add(shape_b, 2500.0, centre_b);
  scene.bodies.velocity[0] = velocity_a;
  scene.bodies.set_angular_velocity(0, spin_a);
  scene.initialise(dt);
  PairRun out;
  for (int k = 0; k < steps; ++k) {
    scene.step(dt);
    out.peak_contacts = std::max(out.peak_contacts, scene.active_contacts());
  }
  out.state = scene.save_state().dump();
  out.skipped = scene.skipped_pair_tests();
  return out;
}

}  // namespace

TEST_CASE("skipping separated pairs: a fast approach and a spinning tip are caught in time") {
  // A P3 body (semi-axes 2.5, 2.5, 5 mm; long axis z) 1 mm from a P3 neighbour's side along x, coming
  // at 5 m/s: 1,750 of the 2,000 steps of 1e-7 s before they meet can be skipped (the gap less the
  // 125 um margin, at 0.5 um a step). A travel bound even a few times too small would skip past the
  // first touch: the states would differ (or the overlap limit would stop the run).
  const ShapeParameters p3{0.5, 0.25, 0.0063}, sphere{1.0, 1.0, 0.004};
  const SemiAxes p3_axes = semi_axes_eq5(p3);
  const Eigen::Vector3d side(2.0 * p3_axes.a + 1e-3, 0.0, 0.0);
  const PairRun skipped = pair_run(p3, Eigen::Vector3d(5.0, 0.0, 0.0), Eigen::Vector3d::Zero(), p3, side, 1e-7, 3000, true);
  const PairRun every = pair_run(p3, Eigen::Vector3d(5.0, 0.0, 0.0), Eigen::Vector3d::Zero(), p3, side, 1e-7, 3000, false);
  CHECK(skipped.peak_contacts == 1);  // they met
  CHECK(skipped.skipped > 1000);
  CHECK(every.skipped == 0);
  CHECK(skipped.state == every.state);
  // The P3 body spinning at 300 1/s about y, at rest otherwise: its 5 mm tip sweeps through x, where a
  // 2 mm sphere sits 40 um inside its reach (at x = 5 mm + 2 mm - 40 um). Only the rotation brings
  // the tip there (1.5 m/s): the travel bound's rotation term must end the skip in time.
  const Eigen::Vector3d beside(p3_axes.c + 2e-3 - 40e-6, 0.0, 0.0);
  const PairRun spun = pair_run(p3, Eigen::Vector3d::Zero(), Eigen::Vector3d(0.0, 300.0, 0.0), sphere, beside, 1e-6, 6000, true);
  const PairRun spun_every = pair_run(p3, Eigen::Vector3d::Zero(), Eigen::Vector3d(0.0, 300.0, 0.0), sphere, beside, 1e-6, 6000, false);
  CHECK(spun.peak_contacts == 1);
  CHECK(spun.skipped > 100);
  CHECK(spun.state == spun_every.state);
}

TEST_CASE("bench bed: a small bed settles in the box, is cached, and is timed") {
  const host::ModelPtr prototype = library().create_instance();
  experiments::BedConfig config;
  config.shape_name = "P1";
  config.shape = {1.0, 1.0, 0.0063};
  config.particles = 40;
  config.box_width = 0.03;
  const auto cache = std::filesystem::temp_directory_path() / ("hertzmorph_test_bed_" + std::to_string(::getpid()));
  std::filesystem::remove_all(cache);
  bool built = false;
  experiments::BedBuildReport report;
  const nlohmann::json state = experiments::cached_bed_state(*prototype, Material{}, config, cache.string(), built, report);
  CHECK(built);
  // 40 spheres of 6.3 mm on a 30 mm floor: 4 x 4 = 16 per full layer (spacing 1.05 x 6.3 = 6.615
  // mm), 9 in the offset layers: 16 + 9 + 15 = 40 in three layers. Settled, the bed is lower than
  // the three layers' lattice (0.5 + 2 x 0.75 + 0.5 spacings = 16.5 mm) and at least one diameter.
  CHECK(report.height < 0.0165);
  CHECK(report.height > 0.0063);
  engine::Scene scene(*prototype, Material{}, config.convention);
  scene.restore_state(state);
  REQUIRE(scene.bodies.size() == 40);
  for (std::size_t i = 0; i < scene.bodies.size(); ++i) {
    const Eigen::Vector3d& x = scene.bodies.position[i];
    // Inside the walls, within the 10 % overlap the engine allows.
    CHECK(x.x() > 0.9 * 0.00315);
    CHECK(x.x() < 0.03 - 0.9 * 0.00315);
    CHECK(x.y() > 0.9 * 0.00315);
    CHECK(x.y() < 0.03 - 0.9 * 0.00315);
    CHECK(x.z() > 0.9 * 0.00315);
    CHECK(scene.bodies.velocity[i].norm() == 0.0);
  }
  // The second call finds the cache.
  bool built_again = true;
  const nlohmann::json cached = experiments::cached_bed_state(*prototype, Material{}, config, cache.string(),
                                                              built_again, report);
  CHECK_FALSE(built_again);
  CHECK(cached == state);
  engine::SceneSettings settings;
  const experiments::BedTiming t = experiments::time_bed(*prototype, Material{}, config, state, 50, 3, settings);
  CHECK(t.particles == 40);
  CHECK(t.seconds.size() == 3);
  CHECK(t.contacts > 40);  // every body rests on something
  CHECK(t.particle_steps_per_second == Approx(40.0 * 50.0 / t.median_seconds));
  // Left nearly at rest, the bed stays so for 50 steps of 1e-6 s under gravity: far below the
  // 2.5e-3 m/s that a body released in free fall reaches in the 2.5e-4 s of the whole build's last
  // 250 steps.
  CHECK(t.max_speed < 2.5e-3);
  std::filesystem::remove_all(cache);
}
