#include "engine/scene.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <fmt/format.h>

#include "engine/integrator.h"
#include "engine/parallel.h"
#include "geometry/closed_forms.h"
#include "geometry/ellipsoid_contact.h"
#include "hertzmorph/rotation.h"
#include "host/contact_axes.h"

namespace hertzmorph::engine {
namespace {

// A body's index must fit a contact key.
static_assert(kMaxWalls < kKeyWallBase, "walls count down from the top of end 1's key bits");

// Seconds since `start`, and start moved to now.
double lap(std::chrono::steady_clock::time_point& start) {
  const auto now = std::chrono::steady_clock::now();
  const double seconds = std::chrono::duration<double>(now - start).count();
  start = now;
  return seconds;
}

}  // namespace

Scene::Scene(const plugin::ContactModelMechanical& prototype, const Material& material, Convention convention)
    : materials_{material}, convention_(convention), table_(prototype, convention) {}

std::size_t Scene::active_contacts() const {
  return static_cast<std::size_t>(std::count_if(table_.records().begin(), table_.records().end(), [](const ContactRecord& c) { return c.active; }));
}

double Scene::kinetic_energy() const {
  double sum = 0.0;
  for (std::size_t i = 0; i < bodies.size(); ++i) sum += bodies.kinetic_energy(i);
  return sum;
}

double Scene::dashpot_energy() const { return table_.dashpot_energy(); }
double Scene::slip_energy() const { return table_.slip_energy(); }
double Scene::strain_energy() const { return table_.strain_energy(); }

std::uint32_t Scene::add_material(const Material& material) {
  materials_.push_back(material);
  return static_cast<std::uint32_t>(materials_.size() - 1);
}

void Scene::begin_cycles() { table_.begin_cycles(); }

double Scene::critical_timestep() const {
  const std::size_t n = bodies.size();
  // Normal and tangential modes: stiffness sums and the worst off-centre factors per body.
  std::vector<double> normal(n, 0.0), shear(n, 0.0), normal_factor(n, 1.0), shear_factor(n, 1.0);
  auto factor = [&](std::size_t i, const Eigen::Vector3d& arm, const Eigen::Vector3d& direction) {
    const Eigen::Vector3d lever = bodies.orientation[i].conjugate() * arm.cross(direction);
    return 1.0 + bodies.mass[i] * lever.cwiseProduct(lever).cwiseQuotient(bodies.inertia[i]).sum();
  };
  // centre: body i's (in a periodic cell, end 2's image nearest end 1, where the contact point is).
  auto add = [&](std::size_t i, const Eigen::Vector3d& centre, const ContactRecord& c,
                 const plugin::EffectiveStiffness& k) {
    const Eigen::Vector3d arm = c.contact_point - centre;
    normal[i] += k.normal;
    shear[i] += k.shear;
    const plugin::LocalAxes axes = table_.axes(c);  // the fast kernel's: a frame of the plane
    normal_factor[i] = std::max(normal_factor[i], factor(i, arm, axes.normal));
    shear_factor[i] = std::max({shear_factor[i], factor(i, arm, axes.shear_s), factor(i, arm, axes.shear_t)});
  };
  for (const ContactRecord& c : table_.records()) {
    if (!c.active) continue;
    const plugin::EffectiveStiffness k = table_.timestep_stiffness(c);
    add(c.b, c.wall < 0 ? image_of(c.b, c.a) : bodies.position[c.b], c, k);
    if (c.wall < 0) add(c.a, bodies.position[c.a], c, k);
  }
  double critical = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    if (normal[i] > 0.0) critical = std::min(critical, std::sqrt(2.0 * bodies.mass[i] / (normal_factor[i] * normal[i])));
    if (shear[i] > 0.0) critical = std::min(critical, std::sqrt(2.0 * bodies.mass[i] / (shear_factor[i] * shear[i])));
  }
  return critical;
}

ContactRecord& Scene::find_or_create(std::uint64_t key, std::uint32_t a, std::uint32_t b, std::int32_t wall,
                                     const Eigen::Vector3d& normal, std::int32_t pebble_a, std::int32_t pebble_b) {
  if (ContactRecord* found = table_.find(key)) return *found;
  // Each end's material (PFC's inheritance from the pieces): a wall's own elastic constants where it
  // has them, else the body's; friction the smaller of the ends' (a wall's own friction for a wall
  // contact); damping ratios the mean of the ends'.
  if (bodies.material[b] >= materials_.size() || (wall < 0 && bodies.material[a] >= materials_.size()))
    throw EngineError(fmt::format("body {} refers to material {}, but the scene has {} materials",
                                  bodies.material[b] >= materials_.size() ? b : a,
                                  std::max(bodies.material[a], bodies.material[b]), materials_.size()));
  const Material& material_2 = materials_[bodies.material[b]];
  const Material& material_1 = wall >= 0 ? material_2 : materials_[bodies.material[a]];
  const bool own_wall_material = wall >= 0 && walls[wall].young_modulus > 0.0;
  ContactProperties p;
  p.young_modulus_1 = own_wall_material ? walls[wall].young_modulus : material_1.young_modulus;
  p.young_modulus_2 = material_2.young_modulus;
  p.poisson_ratio_1 = wall >= 0 && walls[wall].poisson_ratio >= 0.0 ? walls[wall].poisson_ratio : material_1.poisson_ratio;
  p.poisson_ratio_2 = material_2.poisson_ratio;
  p.friction = wall >= 0 ? walls[wall].friction : std::min(material_1.friction, material_2.friction);
  p.normal_damping_ratio = 0.5 * (material_1.normal_damping_ratio + material_2.normal_damping_ratio);
  p.shear_damping_ratio = 0.5 * (material_1.shear_damping_ratio + material_2.shear_damping_ratio);
  // Shapes go to the model (it computes the curvature at the body-frame point), except for the
  // pebbles of clumps in pebble_curvature mode, whose curvature the host hands over.
  const bool pebbles = settings.pebble_curvature && (pebble_a >= 0 || pebble_b >= 0);
  if (wall < 0 && !pebbles) p.shape_1 = &bodies.shape[a];
  if (!pebbles) p.shape_2 = &bodies.shape[b];
  ContactRecord& c = table_.create(key, a, b, wall, pebble_a, pebble_b, p, normal);
  c.seen = passes_;
  return c;
}

void Scene::advance_travel(std::size_t i, const Eigen::Matrix3d& rotation) {
  Eigen::Vector3d moved = bodies.position[i] - travel_position_[i];
  if (cell) moved = minimum_image(*cell, moved);  // a body wrapped across a face moved little
  travel_[i] += moved.norm() + bodies.bounding_radius[i] * (rotation - rotation_[i]).norm();
  travel_position_[i] = bodies.position[i];
}

void Scene::remove_stale() { table_.remove_stale(passes_, pair_contact_, wall_contact_); }

void Scene::rebuild_lookup() {
  table_.rebuild_lookup();
  pair_contact_.clear();
  pair_contact_list_ = ~std::uint64_t(0);
  wall_contact_.clear();
  reach_margin_ = -1.0;
  reach_.clear();
  broad_phase_.invalidate();
  travel_valid_ = false;
}

// A periodic cell's checks (its lengths and rates; no walls), before anything moves.
void Scene::check_cell(const PeriodicCell& checked) const {
  check_periodic_cell(checked);
  if (!walls.empty())
    throw InputError(fmt::format("the scene has {} walls and a periodic cell; walls are not supported with a "
                                 "periodic cell (valid: 0 walls)", walls.size()));
}

bool Scene::begin_body_caches(int threads, const PeriodicCell* wrap_into) {
  const std::size_t n = bodies.size();
  rotation_.resize(n);
  omega_.resize(n);
  // The broad phase's tests in the loop, with the radii detect will pass it (reach_ as it stands,
  // unless compute_forces is about to recompute it).
  const bool reach_holds = reach_.size() == n && reach_margin_ == settings.detection_margin;
  drift_limit_ = reach_holds ? broad_phase_.drift_limit(n, wrap_into) : BroadPhase::DriftLimit{};
  drift_per_thread_.assign(static_cast<std::size_t>(std::max(1, threads)), DriftFlag{});
  spheres_only_ = settings.specialise && convention_ != Convention::elliptic;
  for (std::size_t i = 0; i < n && spheres_only_; ++i)
    spheres_only_ = bodies.axes[i].is_sphere() && bodies.clump[i] < 0;
  // Skipping separated pairs: the bodies' travel (see scene.h), advanced from the last step's
  // positions and rotation matrices, or started afresh (every pair tested this step).
  // A change of the detection margin (reach_ below) restarts it too: the skips' cell caps hold it.
  const bool track = tracks_travel();
  const bool margin_changed = reach_.size() != n || reach_margin_ != settings.detection_margin;
  return track && travel_valid_ && travel_.size() == n && !margin_changed;
}

void Scene::body_caches(std::size_t i, bool advance, const PeriodicCell* wrap_into) {
  // Into the cell (a non-finite position is left for the broad phase to name).
  if (wrap_into != nullptr && bodies.position[i].allFinite()) bodies.position[i] = wrap(*wrap_into, bodies.position[i]).position;
  if (drift_limit_.usable && broad_phase_.moved(drift_limit_, i, bodies.position[i], reach_[i], wrap_into))
    drift_per_thread_[static_cast<std::size_t>(thread_index())].moved = true;
  // Spheres only: no rotation matrix is used (no body-frame points, no curvature, no half-widths).
  if (!spheres_only_) {
    const Eigen::Matrix3d rotation = bodies.rotation(i);
    if (advance) advance_travel(i, rotation);
    rotation_[i] = rotation;
  }
  omega_[i] = bodies.angular_velocity(i);
  bodies.force[i] = bodies.mass[i] * settings.gravity;
  bodies.torque[i].setZero();
}

void Scene::end_body_caches(bool advance) {
  const bool track = tracks_travel();
  if (!track) {
    if (travel_valid_ || !travel_.empty()) {  // once, when tracking stops: nothing per step
      travel_.clear();
      travel_position_.clear();
      pair_skip_limit_.clear();
    }
    travel_valid_ = false;
  } else if (!advance) {
    travel_.assign(bodies.size(), 0.0);
    travel_position_ = bodies.position;
    cell_travel_ = 0.0;
    travel_lengths_ = cell ? cell->lengths : Eigen::Vector3d::Zero();
    pair_skip_limit_.clear();  // prepare_pairs refills it with -inf: test every pair
    travel_valid_ = true;
  } else if (cell) {
    cell_travel_ += (cell->lengths - travel_lengths_).norm();
    travel_lengths_ = cell->lengths;
  }
}

void Scene::compute_forces(double dt, bool in_step) {
  auto clock = std::chrono::steady_clock::now();
  const std::size_t n = bodies.size();
  const int threads = threads_for(settings.threads, bodies.size());
  // The detect stage's loops report their threads' busy times here.
  std::optional<ThreadBusyScope> busy;
  busy.emplace(measure_thread_times_ ? &stage_seconds_.detect_busy : nullptr, threads);
  if (!in_step) {  // a step refreshes the caches in its kick-drift loop (Scene::step)
    if (cell) check_cell(*cell);
    const PeriodicCell* const into = cell ? &*cell : nullptr;
    const bool advance = begin_body_caches(threads, into);
    parallel_for(n, threads, [&](std::size_t i) { body_caches(i, advance, into); });
    end_body_caches(advance);
  }
  contact_sums_pending_ = false;  // a pass starts its sums afresh (the last pass's, if never asked for, go)
  contact_force_sum_ = 0.0;
  forced_contacts_ = 0;
  for (Wall& wall : walls) {
    wall.force.setZero();
    wall.elastic_force.setZero();
    wall.normal_stiffness = 0.0;
  }
  // A pair's detection margin (settings.detection_margin x the smaller shortest semi-axis) is
  // covered by giving each body half its own margin on top of its bounding radius.
  if (reach_.size() != n || reach_margin_ != settings.detection_margin) {
    reach_margin_ = settings.detection_margin;
    reach_.resize(n);
    for (std::size_t i = 0; i < n; ++i)
      reach_[i] = bodies.bounding_radius[i] + 0.5 * detection_margin(bodies.axes[i].shortest());
  }
  if (n >= kKeyWallBase - kMaxWalls || walls.size() > kMaxWalls)
    throw EngineError(fmt::format("the scene has {} bodies and {} walls; at most {} and {}", n, walls.size(),
                                  kKeyWallBase - kMaxWalls - 1, kMaxWalls));
  fresh_pairs_.resize(threads);
  fresh_walls_.resize(threads);
  if (table_.requested_kernel() != settings.kernel) table_.select_kernel(settings.kernel);
  // The three stages: detect (geometry, staged per contact), update (the table: the plugin's law),
  // accumulate (serial, in contact order).
  detect();
  stage_seconds_.detect += lap(clock);
  busy.reset();
  busy.emplace(measure_thread_times_ ? &stage_seconds_.update_busy : nullptr, threads);
  // The fast kernel: each contact's share in its update's pass (fast_kernel.cpp); on one thread,
  // added into the sums there and then, in contact order.
  const bool added = table_.kernel() == ContactKernel::fast && threads <= 1;
  if (added) {
    table_.update_staged(dt, settings.energy_tracking, steps_ + 1, threads, [&](std::size_t i) { add_share(i, dt); });
  } else if (table_.kernel() == ContactKernel::fast) {
    resize_shares();
    table_.update_staged(dt, settings.energy_tracking, steps_ + 1, threads, [&](std::size_t i) { share_of(i, dt); },
                         assign_record_owners(threads));
  } else {
    table_.update_staged(dt, settings.energy_tracking, steps_ + 1, threads);
    prepare_shares(dt, threads);
  }
  stage_seconds_.update += lap(clock);
  busy.reset();
  accumulate(threads, in_step ? 0.5 * dt : 0.0, added);
  remove_stale();
  ++passes_;
  body_sums_pending_ = true;  // the bodies' sums when asked (settle_body_sums)
  stage_seconds_.accumulate += lap(clock);
}

void Scene::initialise(double dt) {
  if (!(dt > 0.0 && std::isfinite(dt))) throw_out_of_range("dt", dt, positive("s"));
  initialising_ = true;
  compute_forces(dt);
  initialising_ = false;
}

void Scene::step(double dt) {
  const int threads = threads_for(settings.threads, bodies.size());
  // The cell after this step, checked before anything moves (InputError for rate dt <= -1).
  PeriodicCell deformed;
  if (cell) {
    check_periodic_cell(*cell);
    deformed = *cell;
    deformed.deform(dt);
    check_cell(deformed);
  }
  auto clock = std::chrono::steady_clock::now();
  {
    const ThreadBusyScope busy(measure_thread_times_ ? &stage_seconds_.integrate_busy : nullptr, threads);
    // kick(dt/2), drift(dt) and, with a cell, the homogeneous deformation (lengths and centres by
    // 1 + rate dt) and the wrap into the deformed cell; then the body's caches for the force
    // computation: each body through all of it in one loop.
    const Eigen::Vector3d factor = cell ? cell->step_factor(dt) : Eigen::Vector3d::Ones();
    const bool deform = cell.has_value();
    const PeriodicCell* const into = cell ? &deformed : nullptr;
    const bool advance = begin_body_caches(threads, into);
    parallel_for(bodies.size(), threads, [&](std::size_t i) {
      kick_body(bodies, i, 0.5 * dt);
      drift_body(bodies, i, dt);
      if (deform) bodies.position[i] = bodies.position[i].cwiseProduct(factor);
      body_caches(i, advance, into);
    });
    if (cell) cell->lengths = deformed.lengths;
    end_body_caches(advance);
  }
  for (Wall& wall : walls) wall.point += wall.velocity * dt;
  stage_seconds_.integrate += lap(clock);
  compute_forces(dt, true);  // with the last kick(dt/2) and the check of every body (accumulate)
  clock = std::chrono::steady_clock::now();
  for (Wall& wall : walls) update_servo(wall, dt);
  time_ += dt;
  ++steps_;
  stage_seconds_.integrate += lap(clock);
}

}  // namespace hertzmorph::engine
