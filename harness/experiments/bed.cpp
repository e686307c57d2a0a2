#include "experiments/bed.h"


#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <random>
#include <sstream>

#include "engine/clock.h"
#include "experiments/bench_suite.h"
#include "experiments/random_pack.h"
#include "hertzmorph/input_error.h"
#include "io/atomic_file.h"
#include "io/checkpoint.h"
#include "io/progress.h"
#include "version.h"

namespace hertzmorph::experiments {

const ConfigFields& bed_config_fields() {
  static const ConfigFields fields = {{"particles", closed_closed(1.0, 1e6)}, {"box_width", positive("m")},
                                      {"timestep", open_closed(0.0, 1e-3, "s")},  {"steps", closed_closed(1.0, 1e9)},
                                      {"repeat", closed_closed(1.0, 100.0)},      {"threads", closed_closed(0.0, 256.0, "(0: automatic, every core for beds of 256 bodies per core)")}};
  return fields;
}

namespace {
constexpr std::uint64_t kSettleSteps = 20000;  // at most, at 1 g after the fall
}  // namespace

WorkEstimate bed_work(const BedConfig& c, std::uint64_t steps, int repeat, bool export_after) {
  WorkEstimate w;
  w.bodies = static_cast<double>(c.particles);
  w.steps = static_cast<double>(c.max_settle_steps + kSettleSteps) +
            static_cast<double>(steps) * (static_cast<double>(repeat) + (export_after ? 1.0 : 0.0));
  return w;
}

void check_bed_work(const BedConfig& c, std::uint64_t steps, int repeat, bool export_after, bool exceed_budget) {
  const WorkEstimate w = bed_work(c, steps, repeat, export_after);
  if (exceed_budget || w.body_steps() <= kMaxTotalBodySteps) return;
  const double build = static_cast<double>(c.max_settle_steps + kSettleSteps);
  const double fit = std::floor((kMaxTotalBodySteps / w.bodies - build) / (repeat + (export_after ? 1.0 : 0.0)));
  throw ConfigFieldError(
      "particles", w.bodies,
      fmt::format(": the bench would take about {} body-steps (a build of at most {} steps, then {} timed run{} of {} "
                  "steps), beyond the budget of {} (docs/reliability.md); {}, fewer @{{repeat}} or fewer bodies; or "
                  "give @{{exceed_budget}} to run it anyway",
                  format_amount(w.body_steps()), format_amount(build), repeat + (export_after ? 1 : 0), repeat + (export_after ? 1 : 0) == 1 ? "" : "s", format_amount(static_cast<double>(steps)),
                  format_amount(kMaxTotalBodySteps),
                  fit >= 1.0 ? fmt::format("at most {} @{{steps}} fit", format_amount(fit)) : std::string("no step count fits")));
}

namespace {

constexpr int kBedAlgorithm = 2;  // bump when build_bed changes what it builds
constexpr double kGravity = 9.81;  // m/s^2

using engine::seconds_since;

// Steps in chunks until the unbalanced-force ratio is below `ratio`. After `cap` steps it fails
// (`required`) or returns. The progress of such a stage is not known in advance: it is shown as the
// larger of the step budget used and the way the ratio has come down (in decades, from its first
// value to the target), never going back.
std::uint64_t settle(engine::Scene& scene, double dt, double ratio, std::uint64_t cap, const char* stage,
                     bool required, io::Progress& progress) {
  constexpr std::uint64_t kChunk = 1000;
  std::uint64_t steps = 0;
  double first = 0.0, shown = 0.0;
  const std::string name = fmt::format("bed {}", stage);
  progress.update(name, 0.0, "stepping");
  while (true) {
    for (std::uint64_t k = 0; k < kChunk; ++k) scene.step(dt);
    steps += kChunk;
    const double unbalanced = scene.unbalanced_force_ratio();
    if (first == 0.0 && unbalanced > 0.0) first = unbalanced;
    double fraction = static_cast<double>(steps) / static_cast<double>(cap);
    if (first > ratio && unbalanced > 0.0)
      fraction = std::max(fraction, std::log(first / unbalanced) / std::log(first / ratio));
    shown = std::max(shown, std::min(fraction, 0.99));
    progress.update(name, shown, fmt::format("{} steps, unbalanced-force ratio {:.2g} (target {:.2g})", steps,
                                             unbalanced, ratio));
    if (scene.active_contacts() > 0 && unbalanced < ratio) return steps;
    if (steps >= cap && !required) return steps;
    if (steps >= cap)
      throw engine::EngineError(fmt::format(
          "bed: the {} stage did not settle in {} steps (unbalanced-force ratio {:.3g}, needed below {:.3g}); "
          "raise max_settle_steps or lower the timestep",
          stage, steps, unbalanced, ratio));
  }
}

}  // namespace

nlohmann::json bed_key(const BedConfig& c, const Material& material, const std::string& model_name) {
  return {{"algorithm", kBedAlgorithm},
          {"version", kVersion},
          {"model", model_name},
          {"shape", {{"aspect_ratio", c.shape.aspect_ratio}, {"sphericity", c.shape.sphericity_index},
                     {"equivalent_diameter", c.shape.equivalent_diameter}}},
          {"particles", c.particles},
          {"box_width", c.box_width},
          {"timestep", c.timestep},
          {"seed", c.seed},
          {"convention", std::string(convention_name(c.convention))},
          {"material", material_json(material)}};
}

BedBuildReport build_bed(engine::Scene& scene, const BedConfig& c) {
  const ConfigFields& fields = bed_config_fields();
  require_field(fields, "particles", static_cast<double>(c.particles));
  require_field(fields, "box_width", c.box_width);
  require_field(fields, "timestep", c.timestep);
  if (scene.bodies.size() != 0 || !scene.walls.empty()) throw engine::EngineError("bed: the scene must be empty");
  const auto start = std::chrono::steady_clock::now();
  io::Progress progress(c.progress);
  progress.update("bed set-up", 0.0, fmt::format("{} bodies; the settled bed is cached for later runs", c.particles));
  const SemiAxes axes = semi_axes_eq5(c.shape);
  const double spacing = 1.05 * 2.0 * axes.longest();
  const int per_row = static_cast<int>(std::floor(c.box_width / spacing));
  if (per_row < 1)
    throw InputError(fmt::format("box_width = {} m is smaller than one body's spacing {:.4g} m (1.05 x its bounding "
                                 "diameter); valid range is [{:.4g}, inf) m for this shape",
                                 format_number(c.box_width), spacing, spacing));
  // The lattice is centred on the floor; the leftover width is shared by both sides.
  const double margin = 0.5 * (c.box_width - per_row * spacing);
  std::mt19937_64 random(c.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  // Odd layers sit over the hollows of the even ones (a body-centred stacking), so that the bodies
  // fall into the hollows instead of onto each other's tops.
  std::size_t placed = 0;
  for (int layer = 0; placed < c.particles; ++layer) {
    const bool offset = layer % 2 == 1 && per_row >= 2;
    const int row = offset ? per_row - 1 : per_row;
    for (int j = 0; j < row && placed < c.particles; ++j)
      for (int i = 0; i < row && placed < c.particles; ++i, ++placed) {
        const double shift_x = 0.02 * (2.0 * unit(random) - 1.0), shift_y = 0.02 * (2.0 * unit(random) - 1.0);
        const double start = offset ? 1.0 : 0.5;
        const Eigen::Vector3d centre(margin + (i + start + shift_x) * spacing, margin + (j + start + shift_y) * spacing,
                                     (0.5 + 0.75 * layer) * spacing);
        const double u1 = unit(random), u2 = unit(random), u3 = unit(random);
        scene.bodies.add(c.shape, scene.material().density, centre, uniform_rotation(u1, u2, u3));
      }
  }
  // Floor and four side walls, normals inward, with the particles' material and friction.
  auto wall = [&](const Eigen::Vector3d& point, const Eigen::Vector3d& normal) {
    engine::Wall w;
    w.point = point;
    w.normal = normal;
    w.friction = scene.material().friction;
    scene.walls.push_back(w);
  };
  wall(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ());
  wall(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX());
  wall(Eigen::Vector3d(c.box_width, 0.0, 0.0), -Eigen::Vector3d::UnitX());
  wall(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitY());
  wall(Eigen::Vector3d(0.0, c.box_width, 0.0), -Eigen::Vector3d::UnitY());

  BedBuildReport report;
  scene.settings.gravity = Eigen::Vector3d(0.0, 0.0, -10.0 * kGravity);
  scene.settings.local_damping = 0.5;
  scene.initialise(c.timestep);
  report.fall_steps = settle(scene, c.timestep, 0.02, c.max_settle_steps, "fall", true, progress);
  scene.settings.gravity = Eigen::Vector3d(0.0, 0.0, -kGravity);
  scene.settings.local_damping = 0.7;
  // Spheres without rolling resistance keep rolling slowly in the hollows, so this stage is capped.
  report.settle_steps = settle(scene, c.timestep, 1e-3, kSettleSteps, "settle", false, progress);
  progress.update("bed settle", 1.0, "done");
  progress.finish();
  for (std::size_t i = 0; i < scene.bodies.size(); ++i) {
    scene.bodies.velocity[i].setZero();
    scene.bodies.angular_momentum[i].setZero();
    report.height = std::max(report.height, scene.bodies.position[i].z() + scene.bodies.bounding_radius[i]);
  }
  scene.settings.local_damping = 0.0;
  report.unbalanced_force_ratio = scene.unbalanced_force_ratio();
  report.seconds = seconds_since(start);
  return report;
}

nlohmann::json cached_bed_state(const plugin::ContactModelMechanical& prototype, const Material& material,
                                const BedConfig& config, const std::string& cache_directory, bool& built,
                                BedBuildReport& report) {
  const nlohmann::json key = bed_key(config, material, prototype.getName());
  const std::string path = fmt::format("{}/bed-{}-{}-{:016x}.hmc", cache_directory, config.shape_name, config.particles,
                                       io::fnv1a64(key.dump()));
  built = false;
  if (std::filesystem::exists(path)) {
    try {
      nlohmann::json cached = io::read_checkpoint(path);
      if (cached.at("key") == key) {
        report = {cached.at("report").at("fall_steps"), cached.at("report").at("settle_steps"),
                  cached.at("report").at("unbalanced_force_ratio"), cached.at("report").at("height"),
                  cached.at("report").at("seconds")};
        return std::move(cached.at("scene"));
      }
    } catch (const std::exception&) {
      // A damaged or foreign cache file is rebuilt and replaced.
    }
  }
  // Built on a reference kernel, whatever kernel is timed: every kernel is timed from the same bed.
  engine::Scene scene(prototype, material, config.convention);
  scene.settings.kernel = engine::ContactKernel::batch;
  report = build_bed(scene, config);
  nlohmann::json state = scene.save_state();
  io::ensure_directory(cache_directory);
  io::write_checkpoint(path, {{"key", key},
                              {"report",
                               {{"fall_steps", report.fall_steps},
                                {"settle_steps", report.settle_steps},
                                {"unbalanced_force_ratio", report.unbalanced_force_ratio},
                                {"height", report.height},
                                {"seconds", report.seconds}}},
                              {"scene", state}});
  built = true;
  return state;
}

void restore_bed(engine::Scene& scene, const nlohmann::json& state) {
  scene.settings.kernel = engine::ContactKernel::batch;
  scene.restore_state(state);
}

BedTiming time_bed(const plugin::ContactModelMechanical& prototype, const Material& material,
                   const BedConfig& config, const nlohmann::json& state, std::uint64_t steps, int repeat,
                   const engine::SceneSettings& settings) {
  require_field(bed_config_fields(), "steps", static_cast<double>(steps));
  require_field(bed_config_fields(), "repeat", repeat);
  BedTiming t;
  std::vector<engine::Scene::StageSeconds> stages;  // per repetition, with the threads' busy times
  for (int r = 0; r < repeat; ++r) {
    engine::Scene scene(prototype, material, config.convention);
    restore_bed(scene, state);  // on the bed's kernel; then settings below choose the one timed
    const Eigen::Vector3d gravity = scene.settings.gravity;
    scene.settings = settings;
    scene.settings.gravity = gravity;
    scene.settings.local_damping = 0.0;
    scene.initialise(config.timestep);
    scene.reset_stage_seconds();
    scene.measure_thread_times(true);
    const std::uint64_t updates_before = scene.contact_table().contact_updates();
    const auto start = std::chrono::steady_clock::now();
    for (std::uint64_t k = 0; k < steps; ++k) scene.step(config.timestep);
    t.seconds.push_back(seconds_since(start));
    stages.push_back(scene.stage_seconds());
    t.contact_updates = scene.contact_table().contact_updates() - updates_before;
    if (r + 1 == repeat) {
      t.particles = scene.bodies.size();
      for (const engine::ContactRecord& c : scene.contacts()) {
        if (!c.active) continue;
        ++t.contacts;
        ++(c.wall >= 0 ? t.wall_contacts : t.body_contacts);
      }
      t.neighbour_list_rebuilds = scene.neighbour_list_rebuilds();
      for (std::size_t i = 0; i < scene.bodies.size(); ++i)
        t.max_speed = std::max(t.max_speed, scene.bodies.velocity[i].norm());
    }
  }
  t.median_seconds = median(t.seconds);
  // Each stage's median over the repetitions; the threads' busy times of the repetition whose wall
  // time is nearest the median.
  auto stage_median = [&](double engine::Scene::StageSeconds::*stage) {
    std::vector<double> values;
    for (const engine::Scene::StageSeconds& s : stages) values.push_back(s.*stage);
    return median(values);
  };
  std::size_t nearest = 0;
  for (std::size_t r = 1; r < t.seconds.size(); ++r)
    if (std::abs(t.seconds[r] - t.median_seconds) < std::abs(t.seconds[nearest] - t.median_seconds)) nearest = r;
  t.stage_seconds = stages[nearest];
  t.stage_seconds.detect = stage_median(&engine::Scene::StageSeconds::detect);
  t.stage_seconds.update = stage_median(&engine::Scene::StageSeconds::update);
  t.stage_seconds.accumulate = stage_median(&engine::Scene::StageSeconds::accumulate);
  t.stage_seconds.integrate = stage_median(&engine::Scene::StageSeconds::integrate);
  t.particle_steps_per_second = static_cast<double>(t.particles) * static_cast<double>(steps) / t.median_seconds;
  return t;
}

}  // namespace hertzmorph::experiments
