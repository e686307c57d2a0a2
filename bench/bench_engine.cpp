// Engine benchmarks: the ellipsoid narrow phase per pair (warm and cold start), and whole
// time steps of dense confined packs (particle-steps per second) for spheres and P3 ellipsoids
// at 1,000, 10,000 and 100,000 bodies, to show the cost per particle-step stays flat in N.
//
//   ./build/bin/bench_engine --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
//
// The pack (experiments/lattice_pack.h): bodies on a lattice whose spacing is their extent shrunk
// by 0.2 %, jittered by 0.05 rad and 1e-4 of the spacing, inside six walls; Table 1 material,
// paper convention. Neighbour pairs along the lattice axes overlap slightly: about three contacts per
// body once the jitter has opened some of them.
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <cstdlib>
#include <random>

#include "engine/scene.h"
#include "engine/timestep.h"
#include "experiments/lattice_pack.h"
#include "geometry/ellipsoid_contact.h"
#include "geometry/pair_samples.h"
#include "host/plugin_library.h"

namespace {

using namespace hertzmorph;

const host::PluginLibrary& library() {
  static const host::PluginLibrary loaded([] {
    const char* env = std::getenv("HERTZMORPH_MODEL");
    return std::string(env != nullptr && env[0] != '\0' ? env : HERTZMORPH_BENCH_PLUGIN_PATH);
  }());
  return loaded;
}

// 1,024 random P3 pairs overlapping by 2.5e-6 m (about 0.1 % of the minor semi-axis).
using PairSet = geometry::PairSamples;
const PairSet& pairs() {
  static const PairSet set = geometry::random_overlapping_pairs({0.5, 0.25, 0.0063}, 1024, 2.5e-6, 7);
  return set;
}

void narrow_phase(benchmark::State& state, bool warm) {
  const PairSet& set = pairs();
  std::size_t i = 0;
  for (auto _ : state) {
    const auto c = geometry::ellipsoid_contact(set.a[i], set.b[i], warm ? set.lambda[i] : 0.5);
    benchmark::DoNotOptimize(c.gap);
    i = (i + 1) & 1023;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK_CAPTURE(narrow_phase, warm, true);
BENCHMARK_CAPTURE(narrow_phase, cold, false);

// One whole step of a two-body scene: two P3 bodies side by side (parallel, overlapping 2.5 um),
// exact ellipsoids (range 0) or clumps of range(0) pebbles: the cost of one body pair per step,
// narrow phase, contact models and integration included. range(1): 1 culls the pebble pairs along
// the pebble line (the default), 0 tests all N^2 of them.
void pair_step(benchmark::State& state) {
  const host::ModelPtr prototype = library().create_instance();
  engine::Scene scene(*prototype, Material{}, Convention::paper);
  const ShapeParameters p3{0.5, 0.25, 0.0063};
  const Eigen::Quaterniond side(Eigen::AngleAxisd(1.5707963267948966, Eigen::Vector3d::UnitY()));
  const SemiAxes axes = semi_axes_eq5(p3);
  scene.bodies.add(p3, 2500.0, Eigen::Vector3d::Zero(), side);
  scene.bodies.add(p3, 2500.0, Eigen::Vector3d(0, 0, 2.0 * axes.a - 2.5e-6), side);
  const int spheres = static_cast<int>(state.range(0));
  scene.settings.cull_pebbles = state.range(1) != 0;
  if (spheres > 0) {
    scene.make_clump(0, spheres);
    scene.make_clump(1, spheres);
  }
  scene.bodies.fix(0, engine::kFixAll);
  scene.bodies.fix(1, engine::kFixAll);  // held in place: a steady contact
  scene.initialise(1e-8);
  for (auto _ : state) scene.step(1e-8);
  state.counters["contacts"] = static_cast<double>(scene.active_contacts());
}
BENCHMARK(pair_step)->Args({0, 1})->ArgsProduct({{5, 11, 21, 41, 101, 301}, {1, 0}});

// A settled lattice pack of range(0) bodies. `checked`: each contact's model behind the plugin
// boundary's checks (host::CheckedModel, what the harness runs) instead of the plugin's own
// object, to measure what the checks cost.
void pack_steps(benchmark::State& state, ShapeParameters shape, bool checked) {
  const host::ModelPtr prototype = checked ? library().create_checked_instance() : library().create_instance();
  engine::Scene scene(*prototype, Material{}, Convention::paper);
  experiments::LatticePackConfig config;
  config.shape = shape;
  config.count = static_cast<int>(state.range(0));
  experiments::build_lattice_pack(scene, config);
  const double dt = engine::estimate_timestep(semi_axes_eq5(shape), Material{}).recommended();
  scene.initialise(dt);
  for (int k = 0; k < 20; ++k) scene.step(dt);  // warm: contacts created, lists built
  for (auto _ : state) scene.step(dt);
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(scene.bodies.size()));
  state.counters["contacts_per_body"] = static_cast<double>(scene.active_contacts()) / scene.bodies.size();
  state.counters["ns_per_particle_step"] = benchmark::Counter(
      static_cast<double>(state.iterations() * scene.bodies.size()),
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK_CAPTURE(pack_steps, spheres, ShapeParameters{1.0, 1.0, 0.0063}, false)
    ->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(pack_steps, ellipsoids_p3, ShapeParameters{0.5, 0.25, 0.0063}, false)
    ->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(pack_steps, spheres_checked, ShapeParameters{1.0, 1.0, 0.0063}, true)
    ->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(pack_steps, ellipsoids_p3_checked, ShapeParameters{0.5, 0.25, 0.0063}, true)
    ->Arg(1000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
