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

void Scene::stage_contact(ContactRecord& c, double gap, const Eigen::Vector3d& normal, const Eigen::Vector3d& point,
                          const Eigen::Vector3d* surface_a, const Eigen::Vector3d& surface_b, double pebble_radius_a,
                          double pebble_radius_b, double mass_share) {
  c.seen = passes_ + 1;
  const std::size_t b = c.b;
  ContactGeometry& g = table_.staging(static_cast<std::size_t>(&c - table_.records().data()), gap, point);
  ContactMotion& motion = g.motion;
  motion.normal = normal;
  // The pair's mean spin about the normal twists the shear axes (PFC's second turn of the frame).
  const Eigen::Vector3d spin = c.wall >= 0 ? omega_[b] : Eigen::Vector3d(0.5 * (omega_[b] + omega_[c.a]));
  // Relative velocity of end 2's material point at the contact against end 1's (in a periodic cell
  // end 2's image nearest end 1, and the homogeneous field's part below).
  const Eigen::Vector3d centre_b = c.wall < 0 ? image_of(c.b, c.a) : bodies.position[b];
  Eigen::Vector3d relative = bodies.velocity[b] + omega_[b].cross(point - centre_b);
  // A body held in all six degrees of freedom counts as infinitely heavy, like a wall.
  const auto inertial_mass = [&](std::size_t i) {
    return bodies.fixity[i] == kFixAll ? std::numeric_limits<double>::infinity() : bodies.mass[i];
  };
  double effective_mass = inertial_mass(b);
  if (c.wall >= 0) {
    relative -= walls[c.wall].velocity;
  } else {
    const std::size_t a = c.a;
    relative -= bodies.velocity[a] + omega_[a].cross(point - bodies.position[a]);
    // The cell's field rate o x at the two centres: rate o (x_b' - x_a) = rate o (x_b - x_a) + k o Ldot.
    if (cell) relative += cell->strain_rate.cwiseProduct(centre_b - bodies.position[a]);
    effective_mass = effective_mass_eq18(inertial_mass(a), inertial_mass(b));
  }
  if (std::isinf(effective_mass)) effective_mass = bodies.mass[b];  // two held bodies: any finite value
  motion.effective_mass = effective_mass * mass_share;  // clumps: the pair's m* shared among its pebble contacts
  if (!initialising_) {  // forces at t = 0: nothing has moved yet
    motion.relative_velocity = relative;
    motion.spin = spin;
  }
  // Shear axes in the body frames only for a model that uses the curvature's orientation.
  const bool shear_axes = convention_ == Convention::elliptic || !settings.specialise;
  if (c.wall < 0) {
    g.has_end_1 = true;
    g.end_1.axes = &bodies.axes[c.a];
    if (surface_a != nullptr) {
      g.end_1.point_body = *surface_a;
      g.has_point_1 = true;
    }
    g.end_1.rotation = shear_axes ? &rotation_[c.a] : nullptr;
    g.end_1.pebble_radius = pebble_radius_a;
  }
  g.end_2.axes = &bodies.axes[b];
  if (!spheres_only_) {
    g.end_2.point_body = surface_b;
    g.has_point_2 = true;
  }
  g.end_2.rotation = shear_axes ? &rotation_[b] : nullptr;
  g.end_2.pebble_radius = pebble_radius_b;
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

void Scene::prepare_cell() {
  check_periodic_cell(*cell);
  if (!walls.empty())
    throw InputError(fmt::format("the scene has {} walls and a periodic cell; walls are not supported with a "
                                 "periodic cell (valid: 0 walls)", walls.size()));
  for (Eigen::Vector3d& x : bodies.position) {
    if (!x.allFinite()) continue;  // the broad phase names the body
    x = wrap(*cell, x).position;
  }
}

void Scene::compute_forces(double dt) {
  auto clock = std::chrono::steady_clock::now();
  const std::size_t n = bodies.size();
  const int threads = threads_for(settings.threads, bodies.size());
  // The detect stage's loops (caches, pairs, walls) report their threads' busy times here.
  std::optional<ThreadBusyScope> busy;
  busy.emplace(measure_thread_times_ ? &stage_seconds_.detect_busy : nullptr, threads);
  if (cell) prepare_cell();
  rotation_.resize(n);
  omega_.resize(n);
  spheres_only_ = settings.specialise && convention_ != Convention::elliptic;
  for (std::size_t i = 0; i < n && spheres_only_; ++i)
    spheres_only_ = bodies.axes[i].is_sphere() && bodies.clump[i] < 0;
  // Skipping separated pairs: the bodies' travel (see scene.h), advanced from the last step's
  // positions and rotation matrices, or started afresh (every pair tested this step).
  // A change of the detection margin (reach_ below) restarts it too: the skips' cell caps hold it.
  const bool track = settings.skip_separated && !spheres_only_;
  const bool margin_changed = reach_.size() != n || reach_margin_ != settings.detection_margin;
  const bool advance = track && travel_valid_ && travel_.size() == n && !margin_changed;
  if (!track) {
    if (travel_valid_ || !travel_.empty()) {  // once, when tracking stops: nothing per step
      travel_.clear();
      travel_position_.clear();
      pair_skip_limit_.clear();
    }
    travel_valid_ = false;
  } else if (!advance) {
    travel_.assign(n, 0.0);
    travel_position_ = bodies.position;
    cell_travel_ = 0.0;
    travel_lengths_ = cell ? cell->lengths : Eigen::Vector3d::Zero();
    pair_skip_limit_.clear();  // body_pairs refills it with -inf: test every pair
    travel_valid_ = true;
  } else if (cell) {
    cell_travel_ += (cell->lengths - travel_lengths_).norm();
    travel_lengths_ = cell->lengths;
  }
  // Spheres only: no rotation matrix is used (no body-frame points, no curvature, no half-widths).
  parallel_for(n, threads, [&](std::size_t i) {
    if (!spheres_only_) {
      const Eigen::Matrix3d rotation = bodies.rotation(i);
      if (advance) advance_travel(i, rotation);
      rotation_[i] = rotation;
    }
    omega_[i] = bodies.angular_velocity(i);
    bodies.force[i] = bodies.mass[i] * settings.gravity;
    bodies.torque[i].setZero();
  });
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
  body_pairs();
  wall_contacts();
  stage_seconds_.detect += lap(clock);
  busy.reset();
  busy.emplace(measure_thread_times_ ? &stage_seconds_.update_busy : nullptr, threads);
  if (table_.kernel() == ContactKernel::fast) {  // each contact's share in its own pass (fast_kernel.cpp)
    resize_shares();
    table_.update_staged(dt, settings.energy_tracking, steps_ + 1, threads, [&](std::size_t i) { share_of(i, dt); },
                         assign_record_owners(threads));
  } else {
    table_.update_staged(dt, settings.energy_tracking, steps_ + 1, threads);
    prepare_shares(dt, threads);
  }
  stage_seconds_.update += lap(clock);
  busy.reset();
  accumulate(threads);
  remove_stale();
  ++passes_;
  body_force_sum_ = 0.0;
  free_bodies_ = 0;
  for (std::size_t i = 0; i < n; ++i) {  // in body order; the norms taken by accumulate
    body_force_sum_ += body_force_norm_[i];  // + 0.0 for a fixed body: the same bits
    free_bodies_ += bodies.fixity[i] == 0 ? 1 : 0;
  }
  // Cundall's local damping: each force component reduced by alpha |F| against the velocity.
  if (settings.local_damping > 0.0) {
    parallel_for(n, threads, [&](std::size_t i) {
      const Eigen::Vector3d& omega = omega_[i];
      for (int k = 0; k < 3; ++k) {
        bodies.force[i][k] -= settings.local_damping * std::abs(bodies.force[i][k]) *
                              (bodies.velocity[i][k] > 0.0 ? 1.0 : bodies.velocity[i][k] < 0.0 ? -1.0 : 0.0);
        bodies.torque[i][k] -= settings.local_damping * std::abs(bodies.torque[i][k]) *
                               (omega[k] > 0.0 ? 1.0 : omega[k] < 0.0 ? -1.0 : 0.0);
      }
    });
  }
  stage_seconds_.accumulate += lap(clock);
}

// Body pairs: the Verlet list of the broad phase (rebuilt only when something moved more than half
// the skin), then bounding spheres, a separating axis, and the exact narrow phase. Pairs that have a
// contact are updated in parallel (each pair owns its contact); new contacts are created after, on
// one thread, in pair order; clump pairs run on one thread.
void Scene::body_pairs() {
  const int threads = static_cast<int>(fresh_pairs_.size());
  if (cell)
    broad_phase_.update(bodies.position, reach_, *cell);
  else
    broad_phase_.update(bodies.position, reach_);
  const std::vector<BodyPair>& pairs = broad_phase_.pairs();
  if (pair_contact_list_ != broad_phase_.rebuilds()) {  // a new list: map its pairs to contacts once
    pair_contact_list_ = broad_phase_.rebuilds();
    pair_contact_.assign(pairs.size(), -1);
    for (ContactRecord& c : table_.records()) c.pair_slot = -1;
    for (std::size_t p = 0; p < pairs.size(); ++p) {
      const std::int64_t found = table_.index_of(pair_key(pairs[p].a, pairs[p].b));
      if (found < 0) continue;
      pair_contact_[p] = static_cast<std::int32_t>(found);
      table_.records()[found].pair_slot = static_cast<std::int32_t>(p);
    }
    pair_skip_limit_.clear();
  }
  if (table_.kernel() == ContactKernel::fast && steps_ % kContactOrderInterval == 0)
    order_contacts();
  const bool skipping = travel_valid_;
  if (skipping && pair_skip_limit_.size() != pairs.size())
    pair_skip_limit_.assign(pairs.size(), -std::numeric_limits<double>::infinity());
  skipped_per_thread_.assign(static_cast<std::size_t>(threads), SkipCount{});
  // A pair found apart with a lower bound `clearance` of its bodies' distance: skipped until the
  // bodies could have travelled that far (scene.h, pair_skip_limit_).
  const auto skip_until_near = [&](std::size_t p, std::uint32_t a, std::uint32_t b, const Eigen::Vector3d& r,
                                   double clearance, double margin) {
    double horizon = clearance;
    if (cell) horizon = std::min(horizon, margin + (0.5 * cell->lengths.minCoeff() - r.cwiseAbs().maxCoeff()) / 1.5);
    pair_skip_limit_[p] = travel_[a] + travel_[b] + cell_travel_ + horizon;
  };
  for (auto& list : fresh_pairs_) list.clear();
  bool any_clump = false;
  for (std::size_t i = 0; i < bodies.size() && !any_clump; ++i) any_clump = bodies.clump[i] >= 0;
  balance_pair_blocks(threads);
  parallel_for_blocks(pair_block_, threads, [&](std::size_t p) {
    const std::uint32_t a = pairs[p].a, b = pairs[p].b;
    if (any_clump && (bodies.clump[a] >= 0 || bodies.clump[b] >= 0)) return;
    const double margin = detection_margin(std::min(bodies.axes[a].shortest(), bodies.axes[b].shortest()));
    const double bounding = bodies.bounding_radius[a] + bodies.bounding_radius[b];
    // Still too far to have come within the margin since found apart (the guard: round-off).
    if (skipping && travel_[a] + travel_[b] + cell_travel_ < pair_skip_limit_[p] - margin - 1e-6 * bounding) {
      ++skipped_per_thread_[static_cast<std::size_t>(thread_index())].count;
      return;
    }
    const double reach = bounding + margin;
    const Eigen::Vector3d centre_b = image_of(b, a);  // b itself without a periodic cell
    const Eigen::Vector3d r = centre_b - bodies.position[a];
    if (r.squaredNorm() > reach * reach) {
      if (skipping) skip_until_near(p, a, b, r, r.norm() - bounding, margin);
      return;
    }
    const bool spheres = bodies.axes[a].is_sphere() && bodies.axes[b].is_sphere();
    const std::int32_t existing = pair_contact_[p];  // this pair's contact, or -1
    // Separating-axis test along the line of centres: if the two bodies' extents along it do not
    // reach each other (plus the margin), they are apart; cheaper than the narrow phase. Not for a
    // pair that touched at its last update, which almost always still does: the narrow phase finds
    // what the test would (its gap is never below the true distance, which the test bounds from
    // below), so the result is the same either way (P3 bed, one thread: 1.506 s against 1.593 s with
    // the test, medians of 5 alternating rounds).
    if (!spheres && (existing < 0 || !table_.records()[static_cast<std::size_t>(existing)].active)) {
      const double distance = r.norm();
      const Eigen::Vector3d d = r / distance;
      const double extents = half_width(bodies.axes[a], rotation_[a].transpose() * d) +
                             half_width(bodies.axes[b], rotation_[b].transpose() * d);
      if (distance > extents + margin) {
        if (skipping) skip_until_near(p, a, b, r, distance - extents, margin);
        return;
      }
    }
    const geometry::EllipsoidContact g =
        spheres ? geometry::sphere_contact(bodies.position[a], bodies.axes[a].a, centre_b, bodies.axes[b].a)
                : geometry::ellipsoid_contact({bodies.position[a], rotation_[a], bodies.axes[a]},
                                              {centre_b, rotation_[b], bodies.axes[b]},
                                              existing >= 0 ? table_.records()[existing].lambda : 0.5);
    if (g.status == geometry::ContactStatus::not_converged)
      throw EngineError(fmt::format("step {}: narrow phase did not converge for bodies {} and {}", steps_ + 1, a, b));
    if (g.status != geometry::ContactStatus::ok || g.gap >= margin) {
      // Apart. Perram-Wertheim's S at any lambda is at most mu^2, mu the scale about their centres
      // at which the two would touch; and mu E contains E + (mu - 1) a_min (unit ball) for an
      // ellipsoid E with shortest semi-axis a_min, so (sqrt(S) - 1)(a_min,A + a_min,B) bounds their
      // distance from below (scene.h, pair_skip_limit_).
      if (skipping && !spheres && g.contact_function > 1.0)
        skip_until_near(p, a, b, r,
                        (std::sqrt(g.contact_function) - 1.0) * (bodies.axes[a].shortest() + bodies.axes[b].shortest()),
                        margin);
      return;
    }
    if (existing < 0) {
      fresh_pairs_[thread_index()].push_back({p, g});
      return;
    }
    pair_update(table_.records()[existing], g);
  });
  for (const SkipCount& skips : skipped_per_thread_) skipped_pair_tests_ += skips.count;
  // New contacts in pair order, whichever thread found them.
  std::vector<FreshPair>& fresh_pairs = fresh_pairs_.front();
  for (std::size_t t = 1; t < fresh_pairs_.size(); ++t)
    fresh_pairs.insert(fresh_pairs.end(), fresh_pairs_[t].begin(), fresh_pairs_[t].end());
  std::sort(fresh_pairs.begin(), fresh_pairs.end(), [](const FreshPair& x, const FreshPair& y) { return x.pair < y.pair; });
  for (const FreshPair& fresh : fresh_pairs) {
      const std::uint32_t a = pairs[fresh.pair].a, b = pairs[fresh.pair].b;
      ContactRecord& created = find_or_create(pair_key(a, b), a, b, -1, fresh.geometry.normal);
      pair_contact_[fresh.pair] = static_cast<std::int32_t>(&created - table_.records().data());
      created.pair_slot = static_cast<std::int32_t>(fresh.pair);
      pair_update(created, fresh.geometry);
    }
  if (any_clump)
    for (const BodyPair& pair : pairs)
      if (bodies.clump[pair.a] >= 0 || bodies.clump[pair.b] >= 0) clump_pair(pair.a, pair.b);
}

// The fast kernel's records sorted by key: the body pairs in the order of the pair list (sorted by
// (a, b) too), which the detect stage visits in that order, each thread its block; then the wall
// contacts. On a schedule of steps (Scene::kContactOrderInterval), not at the pair list's rebuilds:
// the order then depends only on the state and the step count, so a resumed run sums its forces in
// the same order as an uninterrupted one. Between sorts new contacts are appended in pair order.
void Scene::order_contacts() {
  std::vector<ContactRecord>& records = table_.records();
  std::vector<std::uint32_t> order(records.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<std::uint32_t>(i);
  std::vector<std::uint64_t> keys(records.size());
  for (std::size_t i = 0; i < records.size(); ++i) keys[i] = key_of(records[i]);
  if (std::is_sorted(keys.begin(), keys.end())) return;
  std::sort(order.begin(), order.end(), [&](std::uint32_t x, std::uint32_t y) { return keys[x] < keys[y]; });
  table_.permute(order);
  for (std::size_t i = 0; i < records.size(); ++i) {
    const ContactRecord& c = records[i];
    if (c.pair_slot >= 0) pair_contact_[static_cast<std::size_t>(c.pair_slot)] = static_cast<std::int32_t>(i);
    if (c.wall_slot >= 0) wall_contact_[static_cast<std::size_t>(c.wall_slot)] = static_cast<std::int32_t>(i);
  }
}

// One exact pair's contact from its narrow-phase result.
void Scene::pair_update(ContactRecord& c, const geometry::EllipsoidContact& g) {
  c.lambda = g.lambda;
  if (spheres_only_) {
    stage_contact(c, g.gap, g.normal, g.contact_point, nullptr, Eigen::Vector3d::Zero());
    return;
  }
  // Body-frame surface points: the model needs them for the curvature of a non-spherical end.
  const Eigen::Vector3d sa = bodies.axes[c.a].is_sphere() ? Eigen::Vector3d(rotation_[c.a].transpose() * (bodies.axes[c.a].a * g.normal))
                                                          : g.surface_point_a_body;
  const Eigen::Vector3d sb = bodies.axes[c.b].is_sphere() ? Eigen::Vector3d(rotation_[c.b].transpose() * (-bodies.axes[c.b].a * g.normal))
                                                          : g.surface_point_b_body;
  stage_contact(c, g.gap, g.normal, g.contact_point, &sa, sb);
}

// Body-wall contacts, closed form; in parallel over bodies (each body owns its wall contacts).
void Scene::wall_contacts() {
  const int threads = static_cast<int>(fresh_walls_.size());
  for (auto& list : fresh_walls_) list.clear();
  if (walls.empty()) return;
  const std::int32_t wall_count = static_cast<std::int32_t>(walls.size());
  if (wall_contact_.size() != bodies.size() * walls.size() || wall_contact_walls_ != walls.size()) {
    wall_contact_walls_ = walls.size();
    wall_contact_.assign(bodies.size() * walls.size(), -1);
    for (std::size_t i = 0; i < table_.records().size(); ++i) {
      ContactRecord& c = table_.records()[i];
      c.wall_slot = -1;
      if (c.wall < 0 || c.pebble_b >= 0) continue;
      c.wall_slot = static_cast<std::int32_t>(c.b * walls.size() + static_cast<std::size_t>(c.wall));
      wall_contact_[c.wall_slot] = static_cast<std::int32_t>(i);
    }
  }
  parallel_for(bodies.size(), threads, [&](std::size_t i) {
    const std::uint32_t b = static_cast<std::uint32_t>(i);
    if (bodies.clump[b] >= 0) return;  // below, on one thread
    for (std::int32_t w = 0; w < wall_count; ++w) {
      const Wall& wall = walls[w];
      const double margin = detection_margin(bodies.axes[b].shortest());
      const double height = (bodies.position[b] - wall.point).dot(wall.normal);
      if (height > bodies.bounding_radius[b] + margin) continue;
      geometry::PlaneContact g;
      if (bodies.axes[b].is_sphere()) {
        const double radius = bodies.axes[b].a;
        g = geometry::sphere_plane_contact(bodies.position[b], radius, wall.plane());
        if (!spheres_only_) g.surface_point_body = rotation_[b].transpose() * (-radius * wall.normal);
      } else {
        g = geometry::ellipsoid_plane_contact({bodies.position[b], rotation_[b], bodies.axes[b]}, wall.plane());
      }
      if (g.gap >= margin) continue;
      const std::int32_t found = wall_contact_[b * walls.size() + static_cast<std::size_t>(w)];
      if (found < 0) {
        fresh_walls_[thread_index()].push_back({b, w, g});
        continue;
      }
      stage_contact(table_.records()[found], g.gap, wall.normal, g.contact_point, nullptr, g.surface_point_body);
    }
  });
  // New wall contacts in (body, wall) order, whichever thread found them.
  std::vector<FreshWall>& fresh_walls = fresh_walls_.front();
  for (std::size_t t = 1; t < fresh_walls_.size(); ++t)
    fresh_walls.insert(fresh_walls.end(), fresh_walls_[t].begin(), fresh_walls_[t].end());
  std::sort(fresh_walls.begin(), fresh_walls.end(), [](const FreshWall& x, const FreshWall& y) {
    return x.body != y.body ? x.body < y.body : x.wall < y.wall;
  });
  for (const FreshWall& fresh : fresh_walls) {
      ContactRecord& c = find_or_create(wall_key(fresh.wall, fresh.body), fresh.body, fresh.body, fresh.wall,
                                        walls[fresh.wall].normal);
      c.wall_slot = static_cast<std::int32_t>(fresh.body * walls.size() + static_cast<std::size_t>(fresh.wall));
      wall_contact_[c.wall_slot] = static_cast<std::int32_t>(&c - table_.records().data());
      stage_contact(c, fresh.geometry.gap, walls[fresh.wall].normal, fresh.geometry.contact_point, nullptr,
                    fresh.geometry.surface_point_body);
    }
  for (std::uint32_t b = 0; b < bodies.size(); ++b) {
    if (bodies.clump[b] < 0) continue;
    for (std::int32_t w = 0; w < wall_count; ++w) {
      const double margin = detection_margin(bodies.axes[b].shortest());
      if ((bodies.position[b] - walls[w].point).dot(walls[w].normal) > bodies.bounding_radius[b] + margin) continue;
      clump_wall(b, w);
    }
  }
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
  }
  auto clock = std::chrono::steady_clock::now();
  std::vector<double>* const integrate_busy = measure_thread_times_ ? &stage_seconds_.integrate_busy : nullptr;
  {
    const ThreadBusyScope busy(integrate_busy, threads);
    // kick(dt/2), drift(dt) and, with a cell, the homogeneous deformation (lengths and centres by
    // 1 + rate dt; wrapped in compute_forces), each body through all three in one loop.
    const Eigen::Vector3d factor = cell ? cell->step_factor(dt) : Eigen::Vector3d::Ones();
    const bool deform = cell.has_value();
    parallel_for(bodies.size(), threads, [&](std::size_t i) {
      kick_body(bodies, i, 0.5 * dt);
      drift_body(bodies, i, dt);
      if (deform) bodies.position[i] = bodies.position[i].cwiseProduct(factor);
    });
    if (cell) cell->lengths = deformed.lengths;
  }
  for (Wall& wall : walls) wall.point += wall.velocity * dt;
  stage_seconds_.integrate += lap(clock);
  compute_forces(dt);
  clock = std::chrono::steady_clock::now();
  for (Wall& wall : walls) update_servo(wall, dt);
  const ThreadBusyScope busy(integrate_busy, threads);
  time_ += dt;
  ++steps_;
  parallel_for(bodies.size(), threads, [&](std::size_t i) {  // kick(dt/2), then the check
    kick_body(bodies, i, 0.5 * dt);
    if (!bodies.velocity[i].allFinite() || !bodies.angular_momentum[i].allFinite())
      throw EngineError(fmt::format("step {}: body {} has a non-finite velocity", steps_, i));
  });
  stage_seconds_.integrate += lap(clock);
}

}  // namespace hertzmorph::engine
