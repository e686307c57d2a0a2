#include "experiments/triaxial_run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <limits>
#include <utility>

#include "analysis/micromechanics.h"
#include "analysis/porosity.h"
#include "engine/parallel.h"
#include "engine/timestep.h"
#include "hertzmorph/input_error.h"
#include "hertzmorph/run_error.h"
#include "io/atomic_file.h"
#include "io/checkpoint.h"

namespace hertzmorph::experiments::triaxial_detail {

Eigen::Vector3d box_size(const engine::Scene& scene) {
  if (scene.cell) return scene.cell->lengths;
  return {scene.walls[kXMax].point.x() - scene.walls[kXMin].point.x(),
          scene.walls[kYMax].point.y() - scene.walls[kYMin].point.y(),
          scene.walls[kZMax].point.z() - scene.walls[kZMin].point.z()};
}

void update_wall_areas(engine::Scene& scene) {
  if (scene.cell) return;  // no walls
  const Eigen::Vector3d box = box_size(scene);
  scene.walls[kXMin].servo.area = scene.walls[kXMax].servo.area = box.y() * box.z();
  scene.walls[kYMin].servo.area = scene.walls[kYMax].servo.area = box.x() * box.z();
  scene.walls[kZMin].servo.area = scene.walls[kZMax].servo.area = box.x() * box.y();
}

CellStress cell_stress(const engine::Scene& scene) {
  std::vector<engine::ContactSample> samples;
  return cell_stress(scene, samples);
}

CellStress cell_stress(const engine::Scene& scene, std::vector<engine::ContactSample>& samples) {
  CellStress out;
  const double volume = scene.cell->volume();
  scene.contact_samples(samples);
  out.stress = analysis::love_weber_stress(samples, volume);
  for (const engine::ContactSample& c : samples) {
    if (!(c.overlap > 0.0 && c.normal_force > 0.0)) continue;
    const double k = 1.5 * c.normal_force / c.overlap;  // Hertz: F ~ overlap^(3/2)
    out.stiffness += k * c.branch.cwiseProduct(c.normal).cwiseAbs2();
  }
  out.stiffness /= volume;
  return out;
}

Eigen::Vector3d wall_stresses(const engine::Scene& scene) {
  if (scene.cell) return cell_stress(scene).stress.diagonal();
  return {0.5 * (engine::wall_stress(scene.walls[kXMin]) + engine::wall_stress(scene.walls[kXMax])),
          0.5 * (engine::wall_stress(scene.walls[kYMin]) + engine::wall_stress(scene.walls[kYMax])),
          0.5 * (engine::wall_stress(scene.walls[kZMin]) + engine::wall_stress(scene.walls[kZMax]))};
}

std::optional<double> interior_porosity(const engine::Scene& scene, double solid_volume) {
  const Eigen::Vector3d box = box_size(scene);
  if (scene.cell) return 1.0 - solid_volume / box.prod();
  double reach = 0.0, finest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < scene.bodies.size(); ++i) {
    reach = std::max(reach, scene.bodies.bounding_radius[i]);
    finest = std::min(finest, scene.bodies.axes[i].shortest());
  }
  const Eigen::Vector3d low(scene.walls[kXMin].point.x(), scene.walls[kYMin].point.y(), scene.walls[kZMin].point.z());
  const Eigen::Vector3d margin = Eigen::Vector3d::Constant(2.0 * reach);
  if (scene.bodies.size() == 0 || !((box.array() > 2.0 * margin.array()).all())) return std::nullopt;
  return analysis::sampled_porosity(scene.bodies, low + margin, low + box - margin, 0.25 * finest).porosity;
}

void TriaxialRun::generate() {
  double mean_volume = 0.0, mean_diameter = 0.0, total_fraction = 0.0;
  for (const ParticleKind& k : config_.kinds) {
    mean_volume += k.number_fraction * volume(semi_axes_eq5(k.shape));
    mean_diameter += k.number_fraction * k.shape.equivalent_diameter;
    total_fraction += k.number_fraction;
  }
  mean_volume /= total_fraction;
  mean_diameter /= total_fraction;
  const std::size_t count = triaxial_particle_count(config_);
  const double solid = static_cast<double>(count) * mean_volume;
  const double side = std::cbrt(solid / config_.initial_solid_fraction);
  RandomPackConfig pack;
  pack.kinds = config_.kinds;
  pack.count = count;
  pack.box_min = Eigen::Vector3d::Zero();
  pack.box_max = Eigen::Vector3d::Constant(side);
  pack.density = config_.material.density;
  pack.seed = config_.seed;
  kind_of_ = random_pack(scene_.bodies, pack);
  // Kinds with a material of their own: one scene material each, which their bodies refer to (a
  // contact takes its two ends' materials).
  std::vector<std::uint32_t> kind_material(config_.kinds.size(), 0);
  for (std::size_t k = 0; k < config_.kinds.size(); ++k)
    if (config_.kinds[k].material) kind_material[k] = scene_.add_material(*config_.kinds[k].material);
  for (std::size_t i = 0; i < scene_.bodies.size(); ++i) scene_.bodies.material[i] = kind_material[kind_of_[i]];
  if (config_.clump_spheres > 0)
    for (std::size_t i = 0; i < scene_.bodies.size(); ++i) scene_.make_clump(i, config_.clump_spheres);
  double solid_volume = 0.0;
  for (std::size_t i = 0; i < scene_.bodies.size(); ++i) solid_volume += volume(scene_.bodies.axes[i]);

  // The periodic boundary: the same sample in a periodic cell of the box's size (the box is at the
  // origin already), no walls. The walls: six frictionless servo walls on the box's faces.
  if (config_.boundary == TriaxialBoundary::periodic) {
    engine::PeriodicCell cell;
    cell.lengths = Eigen::Vector3d::Constant(side);
    scene_.cell = cell;
  }
  for (int w = 0; w < (scene_.cell ? 0 : 6); ++w) {
    engine::Wall wall;
    wall.normal = wall_normal(w);
    wall.point = (w % 2 == 0) ? Eigen::Vector3d::Zero() : Eigen::Vector3d::Constant(side);
    wall.friction = 0.0;  // frictionless walls
    wall.servo.gain = config_.servo_gain;
    scene_.walls.push_back(wall);
  }

  // Timestep: the smallest of the kinds' Rayleigh estimates with the off-centre factor.
  double dt = config_.timestep;
  if (dt <= 0.0) {
    dt = std::numeric_limits<double>::infinity();
    for (const ParticleKind& k : config_.kinds)
      dt = std::min(dt, engine::estimate_timestep(semi_axes_eq5(k.shape), k.material ? *k.material : config_.material,
                                                  config_.timestep_safety)
                            .recommended());
  }
  driver_.timestep = dt;
  driver_.solid_volume = solid_volume;
  driver_.mean_diameter = mean_diameter;
  driver_.box_initial = side;
  driver_.porosity_initial = 1.0 - solid_volume / std::pow(side, 3);
  scene_.settings.detection_margin = 0.05;
  scene_.settings.threads = engine::resolve_threads(config_.threads);
  scene_.settings.kernel = config_.kernel;
  scene_.set_particle_friction(config_.generation_friction);
  begin_stage(kCompaction);
  scene_.initialise(dt);
  if (scene_.cell) update_cell_servo();  // the first step's rates
  record_row();
}

void TriaxialRun::restore(const Json& checkpoint) {
  driver_ = checkpoint.at("driver").get<DriverState>();
  check_restored_timestep(config_, driver_.timestep, "checkpoint driver.timestep");
  scene_.restore_state(checkpoint.at("scene"));
  scene_.settings.threads = engine::resolve_threads(config_.threads);
  scene_.settings.kernel = config_.kernel;
  if (config_.boundary == TriaxialBoundary::periodic) {
    // The periodic boundary: a cell and no walls (the cell's own checks are restore_state's).
    if (!scene_.cell || !scene_.walls.empty())
      throw InputError(fmt::format("checkpoint scene state: {} and {} walls; a periodic triaxial run has a periodic "
                                   "cell and no walls", scene_.cell ? "a periodic cell" : "no periodic cell",
                                   scene_.walls.size()));
  } else if (scene_.cell) {
    throw InputError("checkpoint scene state: a periodic cell; a triaxial run with walls has none");
  }
  // The driver's walls: exactly six, +x, -x, +y, -y, +z, -z in that order (WallIndex), as generate() made them.
  if (!scene_.cell && scene_.walls.size() != 6)
    throw InputError(fmt::format("checkpoint scene state: {} walls; a triaxial run has six (+x, -x, +y, -y, +z, -z)",
                                 scene_.walls.size()));
  for (int w = 0; w < static_cast<int>(scene_.walls.size()); ++w)
    if (scene_.walls[w].normal != wall_normal(w))
      throw InputError(fmt::format("checkpoint scene state: walls[{}] has the normal ({}, {}, {}); the triaxial run's "
                                   "walls are +x, -x, +y, -y, +z, -z in that order",
                                   w, scene_.walls[w].normal.x(), scene_.walls[w].normal.y(), scene_.walls[w].normal.z()));
  // The restored bodies, as strictly as generated ones: positive finite semi-axes and mass, finite
  // poses and velocities; and the driver's stage must fit the scene's step count.
  const engine::Bodies& b = scene_.bodies;
  for (std::size_t i = 0; i < b.size(); ++i) {
    const SemiAxes& a = b.axes[i];
    const bool axes_ok = std::isfinite(a.a) && std::isfinite(a.b) && std::isfinite(a.c) && a.a > 0.0 && a.b > 0.0 && a.c > 0.0;
    if (!axes_ok || !(std::isfinite(b.mass[i]) && b.mass[i] > 0.0) || !b.position[i].allFinite() ||
        !b.velocity[i].allFinite() || !b.angular_momentum[i].allFinite())
      throw InputError(fmt::format("checkpoint scene state: body {} has semi-axes ({}, {}, {}) m, mass {} kg or a "
                                   "non-finite position or velocity; semi-axes and mass must be finite and > 0",
                                   i, a.a, a.b, a.c, b.mass[i]));
  }
  if (driver_.stage_steps > scene_.steps())
    throw InputError(fmt::format("checkpoint: the stage has {} steps but the scene only {}", driver_.stage_steps,
                                 scene_.steps()));
}

// Walls for each stage: servo on all six (preparation) or on the four lateral ones (shearing).
void TriaxialRun::begin_stage(int stage) {
  scene_.begin_cycles();  // PFC validates every contact at the start of a run of cycles
  driver_.stage = stage;
  driver_.stage_steps = 0;
  const double dt = driver_.timestep;
  update_wall_areas(scene_);
  if (stage == kCompaction || stage == kIsotropic) {
    scene_.settings.local_damping = config_.preparation_local_damping;
    // A wall may cross a tenth of the loose box in 10,000 steps.
    const double max_speed = 0.1 * driver_.box_initial / (1.0e4 * dt);
    for (engine::Wall& w : scene_.walls) {
      w.servo.enabled = true;
      w.servo.target_stress = config_.confining_pressure;
      w.servo.max_speed = max_speed;
    }
    if (stage == kIsotropic) scene_.set_particle_friction(config_.material.friction);
  } else if (stage == kShearing) {
    scene_.settings.local_damping = config_.shearing_local_damping;
    const Eigen::Vector3d box = box_size(scene_);
    driver_.height0 = box.z();
    driver_.volume0 = box.prod();
    const double rho = config_.material.density, p = config_.confining_pressure;
    const double rate = config_.loading == LoadingControl::inertial_number
                            ? config_.loading_value / (driver_.mean_diameter * std::sqrt(rho / p))  // I = rate d sqrt(rho/p)
                        : config_.loading == LoadingControl::strain_rate ? config_.loading_value
                                                                         : config_.loading_value / driver_.height0;
    driver_.closing_speed = rate * driver_.height0;
    if (!scene_.cell) {
      for (int w = kXMin; w <= kYMax; ++w) scene_.walls[w].servo.max_speed = std::max(10.0 * driver_.closing_speed, 1e-3);
    }
    for (int w : {kZMin, kZMax}) {
      if (scene_.cell) break;  // the cell's axial rate is set each step (update_cell_servo)
      scene_.walls[w].servo.enabled = false;
      scene_.walls[w].velocity = 0.5 * driver_.closing_speed * scene_.walls[w].normal;
    }
    driver_.next_output = 0.0;
    driver_.next_snapshot = 0;
  }
  // The cell's rates for the stage's first step (the axial one at the loading speed while shearing).
  if (scene_.cell && stage != kCompaction) update_cell_servo();
}

void TriaxialRun::end_stage(const std::string& ended_by) {
  const TriaxialHistoryRow row = measure_history_row(scene_, driver_, 0.0);
  driver_.stages.push_back({kStageNames[driver_.stage], ended_by, driver_.stage_steps, scene_.unbalanced_force_ratio(),
                            row.porosity, row.mean_stress, interior_porosity(scene_, driver_.solid_volume)});
  if (driver_.rows.empty() || driver_.rows.back().step != row.step) driver_.rows.push_back(row);
}

bool TriaxialRun::preparation_done(std::string& why) {
  if (driver_.stage_steps % kCheckEvery != 0) return false;
  if (driver_.stage_steps >= stage_cap(config_)) {
    why = "cap";
    return true;
  }
  if (driver_.stage_steps < kMinStageSteps) return false;
  if (driver_.stage == kCompaction) {
    const double porosity = 1.0 - driver_.solid_volume / box_size(scene_).prod();
    if (porosity <= config_.target_porosity) {
      why = "porosity";
      return true;
    }
  }
  if (scene_.unbalanced_force_ratio() >= config_.equilibrium_ratio) return false;
  if (scene_.cell) {  // every axis of the cell's stress within the tolerance
    const Eigen::Vector3d stress = cell_stress(scene_).stress.diagonal();
    for (int k = 0; k < 3; ++k)
      if (std::abs(stress[k] / config_.confining_pressure - 1.0) > kWallTolerance) return false;
  }
  for (const engine::Wall& w : scene_.walls)
    if (std::abs(engine::wall_elastic_stress(w) / config_.confining_pressure - 1.0) > kWallTolerance) return false;
  why = "equilibrium";
  return true;
}

void TriaxialRun::stop_meaningless(const std::string& diagnosis) {
  progress_.finish();
  // What the run did is kept for the diagnosis (history.csv beside run.json), no summary; and no
  // checkpoint, which --resume would run into the same stop.
  io::write_file_atomically(path("history.csv"), history_csv(driver_.rows, provenance(config_)));
  std::error_code ignored;
  std::filesystem::remove(path("checkpoint.hmc"), ignored);
  throw RunError(diagnosis + fmt::format(". The run stops: {} keeps what it wrote (run.json, history.csv), no "
                                         "summary.json (--overwrite starts it again)",
                                         config_.out_dir));
}

void TriaxialRun::check_confinement_reached() {
  const StageRecord& stage = driver_.stages.back();
  const double error = stage.mean_stress / config_.confining_pressure - 1.0;
  if (!config_.check_confinement || std::abs(error) <= kConfinementTolerance) return;
  stop_meaningless(fmt::format(
      "triaxial: the sample did not reach the confining pressure: the isotropic stage ended by {} after {} steps at a mean "
      "stress of {:.4g} kPa, {:+.1f} % from the confining {:.4g} kPa (the bound is {:.0f} %), with unbalanced-force ratio "
      "{:.3g}; shearing it would give numbers that mean nothing. More preparation steps (--max-stage-steps), more "
      "particles, or a confining pressure this sample can carry may reach it; --accept-unconfined finishes the run "
      "anyway, with warnings",
      stage.ended_by == "cap" ? "its step cap" : stage.ended_by, stage.steps, stage.mean_stress / 1e3, 100.0 * error,
      config_.confining_pressure / 1e3, 100.0 * kConfinementTolerance, stage.unbalanced_force_ratio));
}

void TriaxialRun::check_servo_error() {
  if (!config_.check_confinement || driver_.lateral_error_max <= kServoErrorBound) return;
  stop_meaningless(fmt::format(
      "triaxial: the lateral stress strayed {:.3g} % from the confining {:.4g} kPa while shearing (the servo's bound is "
      "{:.0f} %): the sample was not held at its confining pressure and its q, p and M mean nothing. A slower loading "
      "(--inertial-number), more particles or more preparation (--max-stage-steps) may hold it; --accept-unconfined "
      "writes the results anyway, with warnings",
      100.0 * driver_.lateral_error_max, config_.confining_pressure / 1e3, 100.0 * kServoErrorBound));
}

double TriaxialRun::inertial_number() const {
  if (driver_.stage != kShearing) return 0.0;
  const double p = std::max(analysis::mean_stress_eq30(wall_stresses(scene_).z(), config_.confining_pressure), 1.0);
  return driver_.closing_speed / box_size(scene_).z() * driver_.mean_diameter * std::sqrt(config_.material.density / p);
}

void TriaxialRun::record_row() { driver_.rows.push_back(measure_history_row(scene_, driver_, inertial_number())); }

Json TriaxialRun::identity() const {
  Json id = triaxial_config_json(config_);
  for (const char* volatile_key : {"out_dir", "checkpoint_interval", "vtu", "plots"}) id.erase(volatile_key);
  if (id.at("plugin").is_object()) id["plugin"].erase("path");
  // The boundary only when periodic: a walls run's identity stays what it was before the key (so
  // its run.json and checkpoints from before issue 13 still match).
  if (config_.boundary == TriaxialBoundary::walls) id.erase("boundary");
  // The confinement check only when turned off, for the same reason (run.json from before it).
  if (config_.check_confinement) id.erase("check_confinement");
  id["bodies"] = scene_.bodies.size();
  return id;
}

void TriaxialRun::write_identity() const {
  const Json id = identity();
  io::write_file_atomically(path("run.json"),
                            Json{{"run_id", fmt::format("{:016x}", io::fnv1a64(id.dump()))}, {"identity", id}}.dump(2) + "\n");
}

TriaxialOutcome TriaxialRun::run(const std::atomic<bool>* interrupt) {
  io::ensure_directory(config_.out_dir);
  const auto session_start = std::chrono::steady_clock::now();
  auto last_checkpoint = session_start;
  const double wall_time_before = driver_.wall_time;
  const double dt = driver_.timestep;
  const std::uint64_t cap = stage_cap(config_);
  TriaxialOutcome outcome;
  outcome.out_dir = config_.out_dir;
  while (driver_.stage != kDone) {
    const auto now = std::chrono::steady_clock::now();
    driver_.wall_time = wall_time_before + std::chrono::duration<double>(now - session_start).count();
    if ((interrupt != nullptr && interrupt->load()) || (config_.stop_at_step > 0 && scene_.steps() == config_.stop_at_step)) {
      progress_.finish();
      write_checkpoint();
      return outcome;  // not completed
    }
    if (config_.checkpoint_interval > 0.0 &&
        std::chrono::duration<double>(now - last_checkpoint).count() > config_.checkpoint_interval) {
      write_checkpoint();
      last_checkpoint = now;
    }
    update_wall_areas(scene_);
    scene_.step(dt);
    ++driver_.stage_steps;
    // The cell's rates for the next step, from this step's forces. Set here, after the step, and
    // saved with the cell in the scene state: a resumed run reads them rather than measuring a
    // restored scene (whose contact samples are not those of the live run before the next force
    // computation: Scene::contact_samples right after restore_state gives other forces).
    if (scene_.cell) {
      step_stress_ = cell_stress(scene_, samples_);  // once per step: the servo and the shearing checks
      update_cell_servo(step_stress_);
    }
    if (driver_.stage == kShearing) {
      after_shearing_step();
      continue;
    }
    std::string why;
    if (driver_.stage_steps % kPreparationRowEvery == 0) record_row();
    if (driver_.stage_steps % kCheckEvery == 0)
      progress_.update(kStageNames[driver_.stage], static_cast<double>(driver_.stage_steps) / static_cast<double>(cap),
                       fmt::format("ratio {:.2e} p {:.4g} kPa", scene_.unbalanced_force_ratio(),
                                   wall_stresses(scene_).mean() / 1e3));
    if (preparation_done(why)) {
      end_stage(why);
      if (driver_.stage == kIsotropic) check_confinement_reached();
      begin_stage(driver_.stage + 1);
    }
  }
  progress_.finish();
  check_servo_error();
  driver_.wall_time = wall_time_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - session_start).count();
  // The summary once (it samples the interior porosity and hashes the whole state): written, then returned.
  outcome.summary = summary();
  write_outputs(outcome.summary);
  std::error_code ignored;
  std::filesystem::remove(path("checkpoint.hmc"), ignored);
  outcome.completed = true;
  return outcome;
}

void TriaxialRun::update_cell_servo() { update_cell_servo(cell_stress(scene_, samples_)); }

void TriaxialRun::update_cell_servo(const CellStress& m) {
  engine::PeriodicCell& cell = *scene_.cell;
  const double dt = driver_.timestep;
  const bool shearing = driver_.stage == kShearing;
  // The largest rate: what the walls' largest speed (each of two opposite walls) gives the box.
  const double max_rate = shearing ? 2.0 * std::max(10.0 * driver_.closing_speed, 1e-3) / driver_.box_initial
                                   : 2.0 * 0.1 / (1.0e4 * dt);
  for (int k = 0; k < 3; ++k) {
    if (shearing && k == 2) {  // the axial axis closes at the loading speed, as the platens do
      cell.strain_rate[k] = -driver_.closing_speed / cell.lengths[k];
      continue;
    }
    const double error = m.stress(k, k) - config_.confining_pressure;  // > 0: too much stress, expand
    const double rate = m.stiffness[k] > 0.0 ? config_.servo_gain * error / (m.stiffness[k] * dt) : -max_rate;
    cell.strain_rate[k] = std::clamp(rate, -max_rate, max_rate);
  }
}

void TriaxialRun::after_shearing_step() {
  const double strain = axial_strain();
  if (scene_.cell) {
    // The cell: sigma_11 and sigma_22 of the contacts (this step's, measured after it), each against
    // the confining stress.
    const Eigen::Vector3d stress = step_stress_.stress.diagonal();
    for (int k = 0; k < 2; ++k)
      driver_.lateral_error_max =
          std::max(driver_.lateral_error_max, std::abs(stress[k] / config_.confining_pressure - 1.0));
  }
  // Every step: sigma_3 (the mean of the four lateral walls, what enters p and q) and each wall.
  double lateral_sum = 0.0;
  for (int w = kXMin; w <= kYMax && !scene_.cell; ++w) {
    const double stress = engine::wall_stress(scene_.walls[w]);
    lateral_sum += stress;
    driver_.lateral_wall_error_max =
        std::max(driver_.lateral_wall_error_max, std::abs(stress / config_.confining_pressure - 1.0));
  }
  if (!scene_.cell)
    driver_.lateral_error_max =
        std::max(driver_.lateral_error_max, std::abs(0.25 * lateral_sum / config_.confining_pressure - 1.0));
  if (strain >= driver_.next_output || strain >= config_.final_axial_strain) {
    record_row();
    const TriaxialHistoryRow& row = driver_.rows.back();
    driver_.inertial_number_max = std::max(driver_.inertial_number_max, row.inertial_number);
    // Wall against contact stress, where the walls carry load (a gas has none: no ratio).
    // (The cell has no walls: its "wall" columns are the contact stress; summary.json writes null.)
    for (const auto& [wall, contact] : {std::pair{row.sigma1_wall, row.sigma1_contact}, std::pair{row.sigma3_wall, row.sigma3_contact}})
      if (!scene_.cell && wall > 0.01 * config_.confining_pressure)
        driver_.stress_agreement_max = std::max(driver_.stress_agreement_max, std::abs(contact / wall - 1.0));
    driver_.next_output += config_.output_interval;
    progress_.update("shearing", strain / config_.final_axial_strain,
                     fmt::format("strain {:.2f}% q {:.4g} kPa", 100.0 * strain, row.deviatoric_stress / 1e3));
  }
  while (driver_.next_snapshot < kSnapshots &&
         strain >= config_.final_axial_strain * driver_.next_snapshot / (kSnapshots - 1) - 1e-12)
    snapshot(driver_.next_snapshot++);
  if (strain >= config_.final_axial_strain) driver_.stage = kDone;
}

}  // namespace hertzmorph::experiments::triaxial_detail
