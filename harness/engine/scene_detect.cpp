// The detect stage of a step (scene.h): the body pairs of the neighbour list and the body-wall
// contacts, found in one parallel pass (each thread its block of pairs, then its block of bodies),
// each touching pair's geometry and motion staged for the update stage (ContactTable::stage); new
// contacts created after the pass, on one thread, in pair order and then in (body, wall) order.
#include <algorithm>
#include <cmath>
#include <limits>
#include <fmt/format.h>

#include "engine/parallel.h"
#include "engine/scene.h"
#include "geometry/closed_forms.h"
#include "geometry/ellipsoid_contact.h"

namespace hertzmorph::engine {
// The detect stage: the pair list's and the walls' preparations, then one parallel pass in which
// each thread tests its block of body pairs (balanced by weight, balance_pair_blocks) and then its
// block of bodies against the walls, with no barrier between the two (a pair stages only its own
// contact and a body only its own wall contacts); then the new contacts, on one thread, pairs first.
// The same tests, stagings and creations in the same order as two loops one after the other.
void Scene::detect() {
  const int threads = static_cast<int>(fresh_pairs_.size());
  const DetectPass pass = prepare_pairs(threads);
  prepare_walls();
  const std::size_t wall_bodies = walls.empty() ? 0 : bodies.size();
  parallel_for_blocks_then(
      pair_block_, wall_bodies, threads, [&](std::size_t p) { pair_test(p, pass); },
      [&](std::size_t i) { body_walls(static_cast<std::uint32_t>(i)); });
  for (const SkipCount& skips : skipped_per_thread_) skipped_pair_tests_ += skips.count;
  create_fresh_pairs(pass);
  create_fresh_walls();
}

// Body pairs: the Verlet list of the broad phase (rebuilt only when something moved more than half
// the skin), its pairs mapped to their contacts, the fast kernel's contact order, the skip limits
// and the pair blocks.
Scene::DetectPass Scene::prepare_pairs(int threads) {
  // The broad phase's update only where the caches' loop found a body failing its tests (or could
  // not test them): otherwise it would neither rebuild nor refuse.
  bool list_holds = drift_limit_.usable && broad_phase_.valid();
  for (const DriftFlag& flag : drift_per_thread_) list_holds = list_holds && !flag.moved;
  drift_limit_ = BroadPhase::DriftLimit{};  // one pass's
  if (!list_holds) {
    if (cell)
      broad_phase_.update(bodies.position, reach_, *cell);
    else
      broad_phase_.update(bodies.position, reach_);
  }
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
  DetectPass pass;
  pass.skipping = travel_valid_;
  if (pass.skipping && pair_skip_limit_.size() != pairs.size())
    pair_skip_limit_.assign(pairs.size(), -std::numeric_limits<double>::infinity());
  skipped_per_thread_.assign(static_cast<std::size_t>(threads), SkipCount{});
  for (auto& list : fresh_pairs_) list.clear();
  for (std::size_t i = 0; i < bodies.size() && !pass.any_clump; ++i) pass.any_clump = bodies.clump[i] >= 0;
  balance_pair_blocks(threads);
  return pass;
}

// A pair found apart with a lower bound `clearance` of its bodies' distance: skipped until the
// bodies could have travelled that far (scene.h, pair_skip_limit_).
void Scene::skip_until_near(std::size_t p, std::uint32_t a, std::uint32_t b, const Eigen::Vector3d& r,
                            double clearance, double margin) {
  double horizon = clearance;
  if (cell) horizon = std::min(horizon, margin + (0.5 * cell->lengths.minCoeff() - r.cwiseAbs().maxCoeff()) / 1.5);
  pair_skip_limit_[p] = travel_[a] + travel_[b] + cell_travel_ + horizon;
}

// Pair p of the list (not a clump pair): bounding spheres, a separating axis, and the exact narrow
// phase; a touching pair's contact staged, or listed as fresh when it has none yet.
void Scene::pair_test(std::size_t p, const DetectPass& pass) {
  const BodyPair& pair = broad_phase_.pairs()[p];
  const std::uint32_t a = pair.a, b = pair.b;
  if (pass.any_clump && (bodies.clump[a] >= 0 || bodies.clump[b] >= 0)) return;
  const bool skipping = pass.skipping;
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
}

// New pair contacts in pair order, whichever thread found them; then the clump pairs, on one thread.
void Scene::create_fresh_pairs(const DetectPass& pass) {
  const std::vector<BodyPair>& pairs = broad_phase_.pairs();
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
  if (pass.any_clump)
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
  // (A contact that stays inactive needs no surface points either: stage_contact stages its normal.)
  if (spheres_only_ || table_.stays_inactive(static_cast<std::size_t>(&c - table_.records().data()), g.gap)) {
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

// Body-wall contacts, closed form: the (body, wall) -> contact map kept for the walls' count.
void Scene::prepare_walls() {
  for (auto& list : fresh_walls_) list.clear();
  if (walls.empty()) return;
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
}

// Body b (not a clump's) against every wall: each touching wall's contact staged, or listed as fresh.
void Scene::body_walls(std::uint32_t b) {
  if (bodies.clump[b] >= 0) return;  // create_fresh_walls, on one thread
  const std::int32_t wall_count = static_cast<std::int32_t>(walls.size());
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
}

// New wall contacts in (body, wall) order, whichever thread found them; then the clumps' wall
// contacts, on one thread.
void Scene::create_fresh_walls() {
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
  const std::int32_t wall_count = static_cast<std::int32_t>(walls.size());
  for (std::uint32_t b = 0; b < bodies.size() && wall_count > 0; ++b) {
    if (bodies.clump[b] < 0) continue;
    for (std::int32_t w = 0; w < wall_count; ++w) {
      const double margin = detection_margin(bodies.axes[b].shortest());
      if ((bodies.position[b] - walls[w].point).dot(walls[w].normal) > bodies.bounding_radius[b] + margin) continue;
      clump_wall(b, w);
    }
  }
}

void Scene::stage_contact(ContactRecord& c, double gap, const Eigen::Vector3d& normal, const Eigen::Vector3d& point,
                          const Eigen::Vector3d* surface_a, const Eigen::Vector3d& surface_b, double pebble_radius_a,
                          double pebble_radius_b, double mass_share) {
  c.seen = passes_ + 1;
  const std::size_t index = static_cast<std::size_t>(&c - table_.records().data());
  // Fast kernel: a contact that stays inactive needs no motion (ContactTable::stays_inactive).
  if (table_.stays_inactive(index, gap)) {
    table_.stage_idle(index, gap, point, normal);
    return;
  }
  const std::size_t b = c.b;
  ContactGeometry& g = table_.staging(index, gap, point);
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
  // Forces at t = 0: nothing has moved yet.
  motion.relative_velocity = initialising_ ? Eigen::Vector3d::Zero() : relative;
  motion.spin = initialising_ ? Eigen::Vector3d::Zero() : spin;
  // Shear axes in the body frames only for a model that uses the curvature's orientation.
  const bool shear_axes = convention_ == Convention::elliptic || !settings.specialise;
  // Every field of the slot is written (ContactTable::staging does not reset it): a default
  // EndInput where an end has nothing of its own.
  g.has_end_1 = c.wall < 0;
  g.has_point_1 = c.wall < 0 && surface_a != nullptr;
  g.end_1 = EndInput{};
  if (c.wall < 0) {
    g.end_1.axes = &bodies.axes[c.a];
    if (surface_a != nullptr) g.end_1.point_body = *surface_a;
    g.end_1.rotation = shear_axes ? &rotation_[c.a] : nullptr;
    g.end_1.pebble_radius = pebble_radius_a;
  }
  g.end_2.axes = &bodies.axes[b];
  g.end_2.point_body = spheres_only_ ? Eigen::Vector3d::Zero() : surface_b;
  g.has_point_2 = !spheres_only_;
  g.end_2.rotation = shear_axes ? &rotation_[b] : nullptr;
  g.end_2.pebble_radius = pebble_radius_b;
}
}  // namespace hertzmorph::engine
