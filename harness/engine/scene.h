// A DEM scene: bodies, walls, and their contacts, each contact a model instance of the loaded
// plugin with PFC's lifecycle (clone + copy on creation, validate, forceDisplacementLaw while
// active, deletion when the bodies part). The scene does not know which model is loaded.
//
// One step (velocity Verlet):  kick(dt/2); drift(dt); move walls; forces; servo walls; kick(dt/2).
// With a periodic cell (Scene::cell):  kick(dt/2); drift(dt); the cell and the centres mapped by
// 1 + rate dt (engine/periodic_cell.h); forces (the bodies wrapped into the cell first); kick(dt/2).
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include "engine/bodies.h"
#include "engine/broad_phase.h"
#include "engine/contact_table.h"
#include "engine/periodic_cell.h"
#include "engine/walls.h"
#include "geometry/clump.h"
#include "hertzmorph/contact_model_mechanical.h"
#include "hertzmorph/force_law.h"
#include "host/plugin_library.h"
#include "hertzmorph/material.h"

namespace hertzmorph::engine {

struct SceneSettings {
  Eigen::Vector3d gravity = Eigen::Vector3d::Zero();  // m/s^2
  double local_damping = 0.0;       // Cundall's local damping coefficient, [0, 1); off by default
  bool energy_tracking = false;
  double detection_margin = 0.05;   // a contact exists while gap < this x the smaller shortest semi-axis
  // Pebble contacts of multi-pebble clumps exist while gap < this x the smaller pebble radius. An
  // exact pair's margin carries the narrow phase's warm start; a pebble contact has nothing to warm
  // start, and a contact in the margin but not touching is inactive (zero force, its shear history
  // reset), so this margin is only the hysteresis against creating and deleting a contact at every
  // touch. Small by default: at 0.05 nine in ten pebble contacts were inactive (docs/engine.md).
  // One-pebble clumps (spheres) keep detection_margin, their bits those of exact spheres.
  double pebble_margin = 0.005;
  double overlap_limit = 0.1;       // stop when an overlap exceeds this x the smaller shortest semi-axis
  // Clumps: true hands the model each pebble's curvature (PFC's default); false (the article's
  // way) the ellipsoid's curvature where the pebble's normal meets the ellipsoid.
  bool pebble_curvature = false;
  // Threads for contact detection and force evaluation (OpenMP); 0: automatic (every core, at most
  // one per engine::kBodiesPerThread bodies). Forces are always summed in the contact order, so
  // results do not depend on the thread count.
  int threads = 1;
  // Specialised kernels where the scene allows them (spheres, no friction, no damping, ...); false
  // runs the general ones everywhere (for benchmarks; results are bitwise identical).
  bool specialise = true;
  // Clump pairs test only the pebbles of b within reach of each pebble of a along b's pebble line
  // (geometry::PebbleAxis), not all N_a x N_b pairs. Exact: the same contacts in the same order,
  // bit-identical to testing all pairs (false: test all; for the test that says so).
  bool cull_pebbles = true;
  // Body pairs found apart by their bounding spheres or by the separating axis along the line of
  // centres are not tested again until the two bodies (and the cell) could have moved enough to
  // come within the detection margin (Scene::pair_skip_limit_). Exact: bit-identical to testing
  // every pair every step (false: test every step; for the test that says so).
  bool skip_separated = true;
  // The path of the contact law (engine/contact_table.h): the plugin's batch law where it has one,
  // else PFC's per-contact calls; bit-identical results.
  ContactKernel kernel = kDefaultKernel;
};

// One active contact as the analysis sees it (Scene::contact_samples), global axes.
struct ContactSample {
  std::int32_t a = -1;     // body of end 1; -1 for a wall contact
  std::int32_t b = -1;     // body of end 2
  std::int32_t wall = -1;  // the wall of a body-wall contact, else -1
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // unit, from end 1 to end 2
  Eigen::Vector3d point = Eigen::Vector3d::Zero();   // contact point, m
  Eigen::Vector3d force = Eigen::Vector3d::Zero();   // N, on end 2 (repulsion: along +normal)
  double normal_force = 0.0;      // N, force . normal (compressive > 0)
  double shear_force = 0.0;       // N, |force - normal_force normal|
  double overlap = 0.0;           // m, -gap
  double effective_radius = 0.0;  // m, the model's R_m (Eq 13; 0 if the model has no such property)
  // m: the branch vector, for the Love-Weber stress sum branch (x) force: a pair's from end 1's
  // centre to end 2's (in a periodic cell, to end 2's image nearest end 1); a wall contact's from
  // the contact point to the body's centre.
  Eigen::Vector3d branch = Eigen::Vector3d::Zero();
};

class Scene {
 public:
  Scene(const plugin::ContactModelMechanical& prototype, const Material& material, Convention convention);

  Bodies bodies;
  std::vector<Wall> walls;
  SceneSettings settings;
  // Clump templates (geometry/clump.h); a body is a clump when bodies.clump[i] indexes one. Mass
  // and inertia stay those of the body's true ellipsoid.
  std::vector<geometry::ClumpTemplate> clumps;
  // Makes body i a clump of `spheres` pebbles (a template per shape and count, shared).
  void make_clump(std::size_t i, int spheres);
  // A periodic cell (engine/periodic_cell.h), off by default; with it off the scene is as it was,
  // bit for bit. With it on, in every direction:
  //  - positions are wrapped into [0, L) at the start of each force computation (a body leaving
  //    at one face re-enters at the other); contact points stay near end 1 (may lie outside);
  //  - a pair's geometry (narrow phase, contact point, lever arms, relative velocity) uses end 2's
  //    image nearest end 1, x_b + k o L with k = image_shift(x_b - x_a), recomputed each force
  //    computation rather than stored: a contact lives only while its pair is within reach,
  //    |x_b + k L - x_a| < r_a + r_b + margin, less than half of every length (the broad phase
  //    refuses a shorter cell), so the nearest image is unique and continuous in time: k changes
  //    only when a body wraps, and then x_b + k o L stays where it was;
  //  - each step maps centres and lengths by 1 + rate dt; velocities are fluctuations about the
  //    homogeneous field rate o x, so a contact's relative velocity is
  //      v_b + w_b x (p - x_b') - v_a - w_a x (p - x_a) + rate o (x_b' - x_a),  x_b' = x_b + k o L,
  //    i.e. b's image moves at its total velocity plus k o Ldot; kinetic_energy() is the fluctuations';
  //  - walls are refused (InputError): a periodic scene has none; held bodies move with the cell too.
  std::optional<PeriodicCell> cell;

  // Forces at the current positions (call once before the first step; steps keep them current).
  void initialise(double dt);
  void step(double dt);
  // The start of a run of cycles (PFC's `cycle N`): every contact's model is validated before its
  // next law call. Experiments call it at the start of each stage and after a restore.
  void begin_cycles();

  // Materials: index 0 is the scene's own (the constructor's); bodies refer to them by index
  // (Bodies::material). A contact takes E, nu of each end, the smaller friction of the two (PFC's
  // inheritance) and the mean of their damping ratios.
  std::uint32_t add_material(const Material& material);
  const std::vector<Material>& materials() const { return materials_; }
  static constexpr double kAxesReplacementCosine = ContactTable::kAxesReplacementCosine;

  double time() const { return time_; }
  std::uint64_t steps() const { return steps_; }
  const std::vector<ContactRecord>& contacts() const { return table_.records(); }
  std::size_t active_contacts() const;
  double kinetic_energy() const;
  // Accumulated over every contact, including deleted ones (needs energy_tracking).
  double dashpot_energy() const;
  double slip_energy() const;
  double strain_energy() const;  // stored in the current contacts
  std::uint64_t neighbour_list_rebuilds() const { return broad_phase_.rebuilds(); }
  // Pair tests left out so far because the pair was known to be apart (settings.skip_separated).
  std::uint64_t skipped_pair_tests() const { return skipped_pair_tests_; }
  // Wall-clock seconds spent in each stage of the steps so far (bench bed reports them).
  struct StageSeconds {
    double detect = 0.0;      // broad and narrow phase, staging (bodies and walls); the caches
                              // too at initialise (in a step they are the integration's)
    double update = 0.0;      // the contact table (frames, the plugin's law, results), the overlap
                              // check and each contact's share of the sums
    double accumulate = 0.0;  // the shares summed into bodies and walls, local damping, the last kick, stale contacts
    double integrate = 0.0;   // the first kick, drift, the bodies' caches, walls and their servos
    // Each thread's busy seconds in the parallel loops of a stage (slot t: thread t; engine/parallel.h,
    // thread_busy_sink), while measure_thread_times(true); empty otherwise. A stage's wall time less
    // the largest of its threads' is its serial part and the waits at the loops' ends. (The
    // accumulate stage's per-body pass is not measured.)
    std::vector<double> detect_busy, update_busy, integrate_busy;
  };
  const StageSeconds& stage_seconds() const { return stage_seconds_; }
  void reset_stage_seconds() { stage_seconds_ = {}; }
  // Per-thread busy times in stage_seconds() from the next step on (off by default: two clock
  // reads per thread and loop, which a two-body step would notice).
  void measure_thread_times(bool on) { measure_thread_times_ = on; }
  // Contacts whose axes were replaced (normal jumps past kAxesReplacementCosine) so far.
  std::uint64_t axes_replacements() const { return table_.axes_replacements(); }
  // The contact-law path in use (settings.kernel where the plugin allows it), and the table.
  ContactKernel kernel() const { return table_.kernel(); }
  // settings.kernel, and the contacts' state moved into its layout, now (rather than at the next
  // force computation): to hand one state to another kernel on purpose (a reference kernel's into
  // the fast one's, where save_state then writes a fast state). Exact but for the fast kernel's
  // frames: its shear history in global axes is the reference's local one turned out of its axes.
  void select_kernel(ContactKernel kernel) {
    settings.kernel = kernel;
    table_.select_kernel(kernel);
  }
  const ContactTable& contact_table() const { return table_; }
  // The critical timestep of the current contacts, from the plugin's effective (timestep)
  // stiffness: min over bodies and over the normal and tangential modes of sqrt(2 m_i / (f sum k_i)),
  // with f = 1 + m (r x d)^T I^-1 (r x d) the worst off-centre factor of its contacts for direction
  // d = the normal (normal mode) or a shear axis (tangential mode; 3.5 for a sphere). sqrt(2 m / k) is exact for the
  // highest mode of a chain of equal bodies and for an equal pair, and conservative (by sqrt 2) for a
  // body on a wall. Infinity when nothing touches.
  double critical_timestep() const;
  const Material& material() const { return materials_.front(); }
  // Every active contact, in the scene's contact order.
  std::vector<ContactSample> contact_samples() const;
  // The same into `samples` (cleared first), whose storage a caller that measures every step reuses.
  void contact_samples(std::vector<ContactSample>& samples) const;
  // PFC's mean unbalanced-force ratio of the last force computation: the mean over free bodies of
  // |sum of forces| (contacts + gravity, before local damping) over the mean |force| of the active
  // contacts. 0 when nothing touches.
  double unbalanced_force_ratio() const;
  // Friction of the body-body contacts from now on (every material's): the existing contacts' models
  // and the new ones.
  void set_particle_friction(double friction);
  // The whole dynamic state (bodies, walls, contacts with their models' archives, time, counters,
  // the periodic cell's lengths and strain rate when there is one) as JSON; restore_state on a scene made with the same model, material and convention continues
  // the run bit for bit. Doubles are written shortest-round-trip, so they read back exactly.
  // restore_state checks a state as strictly as a new scene is built (every value's type and
  // range, each body's shape, indices within the scene, no repeated contact) and refuses one with
  // hertzmorph::InputError naming the field; a refused state leaves the scene unchanged.
  nlohmann::json save_state() const;
  void restore_state(const nlohmann::json& state);
  Convention convention() const { return convention_; }

 private:
  // in_step: called by step(), whose kick-drift loop refreshed the bodies' caches (body_caches); the
  // step's last kick(dt/2) too, body by body as its sums are done (accumulate).
  void compute_forces(double dt, bool in_step = false);
  // A periodic cell's checks: its lengths and strain rates, and no walls (InputError).
  void check_cell(const PeriodicCell& checked) const;
  // The per-body caches of a force computation, body by body: begin_body_caches first (spheres_only_,
  // the caches' sizes; whether travel_ advances this pass), then body_caches(i) for every body (with
  // a cell its wrap into `wrap_into`, the rotation matrix, travel_, omega, the force and torque reset
  // to gravity's), then end_body_caches (travel_ restarted, or the cell's travel added).
  // `threads`: the loop's; `wrap_into`: the cell body_caches wraps into (nullptr: none).
  bool begin_body_caches(int threads, const PeriodicCell* wrap_into);
  bool tracks_travel() const { return settings.skip_separated && !spheres_only_; }  // skipping separated pairs
  void body_caches(std::size_t i, bool advance, const PeriodicCell* wrap_into);
  void end_body_caches(bool advance);
  // Body b's centre as seen from body a: itself without a cell, else its image nearest a.
  Eigen::Vector3d image_of(std::uint32_t b, std::uint32_t a) const {
    if (!cell) return bodies.position[b];
    const Eigen::Vector3i shift = image_shift(*cell, bodies.position[b] - bodies.position[a]);
    return shift.isZero() ? bodies.position[b] : Eigen::Vector3d(bodies.position[b] + image_offset(*cell, shift));
  }
  // Detect (scene_detect.cpp): each stage_* hands a contact's geometry and motion to the table
  // (ContactTable::stage).
  void detect();
  struct DetectPass {
    bool skipping = false;   // separated pairs are skipped (travel_ is valid)
    bool any_clump = false;  // some body is a clump's (its pairs run on one thread)
  };
  DetectPass prepare_pairs(int threads);
  void pair_test(std::size_t p, const DetectPass& pass);  // pair p of the list, not a clump pair
  void skip_until_near(std::size_t p, std::uint32_t a, std::uint32_t b, const Eigen::Vector3d& r, double clearance,
                       double margin);
  void create_fresh_pairs(const DetectPass& pass);
  void prepare_walls();
  void body_walls(std::uint32_t b);  // body b (not a clump's) against every wall
  void create_fresh_walls();
  void pair_update(ContactRecord& c, const geometry::EllipsoidContact& g);
  // The fast kernel's records sorted by key, every kContactOrderInterval steps (scene.cpp).
  void order_contacts();
  static constexpr std::uint64_t kContactOrderInterval = 100;
  // In parallel over the contacts (each writes only its own share): stops (EngineError) at the first
  // contact of this pass, in contact order, whose overlap is beyond settings.overlap_limit, and
  // computes each contact's share of the sums (shares_).
  void prepare_shares(double dt, int threads);
  void share_of(std::size_t i, double dt);  // contact i's part of prepare_shares
  // One thread only: contact i's share added into its bodies, its wall and the unbalanced-force
  // sums at once, as accumulate would add it (then called with added = true).
  void add_share(std::size_t i, double dt);
  // Whether contact c adds to the sums this pass (updated and active); EngineError past the overlap limit.
  bool share_applies(const ContactRecord& c, double dt) const;
  void resize_shares();                     // shares_ and its two arrays, one per contact
  // Sums the shares of the contacts updated in this pass into bodies and walls, in contact order:
  // each body's on the thread of its body (its own contacts in contact order), the walls' and the
  // unbalanced-force sum on one thread; the same additions in the same order on any thread count.
  // Then, in the same per-body pass, each body's local damping and, with last_half_step > 0 (the
  // end of a step), its last kick and the check that its velocities are finite (EngineError).
  // added: the contacts' shares were added already (add_share); only the per-body pass runs.
  void accumulate(int threads, double last_half_step, bool added = false);
  // The contact of that key, or a new one with the properties its ends give it (PFC's inheritance).
  ContactRecord& find_or_create(std::uint64_t key, std::uint32_t a, std::uint32_t b, std::int32_t wall,
                                const Eigen::Vector3d& normal, std::int32_t pebble_a = -1, std::int32_t pebble_b = -1);
  // The contact's motion from the bodies, staged for the table's update. pebble_radius_a/b > 0: the
  // host hands that pebble's curvature 1/r (pebble_curvature mode).
  void stage_contact(ContactRecord& c, double gap, const Eigen::Vector3d& normal, const Eigen::Vector3d& point,
                     const Eigen::Vector3d* surface_a, const Eigen::Vector3d& surface_b, double pebble_radius_a = 0.0,
                     double pebble_radius_b = 0.0, double mass_share = 1.0);
  // A pair's detection margin: the relative one for the smaller shortest semi-axis, at least the
  // model's activity distance (a contact must exist before its model becomes active).
  double detection_margin(double shortest) const {
    return std::max(settings.detection_margin * shortest, table_.activity_distance());
  }
  // A pebble pair's margin: pebble_margin for the smaller pebble radius, at least the model's activity
  // distance; detection_margin when both pebbles are whole bodies (one-pebble clumps).
  double pebble_detection_margin(double radius, bool whole_bodies) const {
    return whole_bodies ? detection_margin(radius) : std::max(settings.pebble_margin * radius, table_.activity_distance());
  }
  void clump_pair(std::uint32_t a, std::uint32_t b);
  void clump_wall(std::uint32_t b, std::int32_t w);
  void remove_stale();
  // After a restore: the key -> contact map from contacts_, and every cache marked stale.
  void rebuild_lookup();

  std::vector<Material> materials_;  // [0]: the scene's own
  Convention convention_;
  ContactTable table_;  // the contacts and their models: the only code that calls the plugin
  BroadPhase broad_phase_;
  // For each pair of the broad phase's list, the index of its (exact-pair) contact in contacts_, or
  // -1: the hot loop finds a pair's contact without hashing. Rebuilt with the list; kept in step with
  // contacts_ on creation and swap-removal (ContactRecord::pair_slot points back).
  std::vector<std::int32_t> pair_contact_;
  std::uint64_t pair_contact_list_ = ~std::uint64_t(0);  // broad_phase_.rebuilds() it was built for
  // For each (body, wall), slot body x walls + wall, the index of its exact body-wall contact or -1:
  // the wall loop finds a contact without hashing. Rebuilt when the bodies or walls change in number
  // or after a restore; kept in step on creation and swap-removal (ContactRecord::wall_slot).
  std::vector<std::int32_t> wall_contact_;
  std::size_t wall_contact_walls_ = 0;  // the wall count wall_contact_ was built for
  std::vector<double> reach_;  // bounding radius + half the detection margin, per body
  // Skipping separated pairs (settings.skip_separated). Invariants:
  // - travel_[i] only grows: it bounds how far any point of body i has moved since tracking began,
  //   the path length of its centre (minimum image across faces) plus its bounding radius times
  //   ||R_new - R_old||_F per step (|R_new p - R_old p| <= ||R_new - R_old||_2 |p|);
  //   cell_travel_ likewise sums |L_new - L_old|, which bounds how far an image moved with the cell.
  // - pair_skip_limit_[p] (per pair of the broad phase's list; -inf: test it) is set when pair p
  //   is found apart by a lower bound g of the bodies' distance (bounding spheres: |r| - r_a - r_b;
  //   the separating axis: |r| - h_a(d) - h_b(d), the projections along d = r/|r|; the narrow
  //   phase: (sqrt(S) - 1)(a_min,a + a_min,b) from Perram-Wertheim's S), to
  //   travel_a + travel_b + cell_travel_ + g. While the sum of travels stays below the limit minus
  //   the detection margin (and a round-off guard), the bodies are more than the margin apart, so
  //   the narrow phase, whose gap is the distance between two surface points and never below the
  //   true distance, would report them apart: the pair is skipped with no bit changed. In a cell,
  //   g is capped so that the pair's nearest image cannot change within the skip.
  // - Reset (every pair tested) on a new list, a restore, a change of body count or of the
  //   detection margin; not kept while the scene holds only spheres (no rotation matrices).
  // - Assumes a body's shape (axes, bounding radius) does not change while the body count stays
  //   (nothing changes them after Bodies::add; reach_ assumes the same).
  // - Exact in results, not in failures: a skipped pair is never handed to the narrow phase, so a
  //   pair far apart whose iteration would not have converged (EngineError) is not reported.
  std::vector<double> travel_;
  std::vector<Eigen::Vector3d> travel_position_;  // each body's centre when travel_ was last advanced
  double cell_travel_ = 0.0;
  Eigen::Vector3d travel_lengths_ = Eigen::Vector3d::Zero();
  bool travel_valid_ = false;
  std::vector<double> pair_skip_limit_;
  // This pass's skips, per thread (no shared counter), each on its own cache line: two counters on
  // one line made every skip a cache miss for the other thread (false sharing).
  struct alignas(64) SkipCount {
    std::uint64_t count = 0;
  };
  std::vector<SkipCount> skipped_per_thread_;
  // The broad phase's drift tests, made body by body in the caches' loop (BroadPhase::moved), so
  // that no serial pass reads every body's position: the limit of this pass (usable only when
  // reach_ is the one detect will use), and per thread whether some body of its block failed them
  // (each on its own cache line). prepare_pairs calls the broad phase's update only then.
  BroadPhase::DriftLimit drift_limit_;
  struct alignas(64) DriftFlag {
    bool moved = false;
  };
  std::vector<DriftFlag> drift_per_thread_;
  std::uint64_t skipped_pair_tests_ = 0;
  // Advances travel_ (rotation_ still holds the last step's matrices); called in compute_forces.
  void advance_travel(std::size_t i, const Eigen::Matrix3d& rotation);
  // Per-step caches, refreshed at the start of compute_forces: rotation matrices and angular velocities.
  std::vector<Eigen::Matrix3d> rotation_;
  struct PebbleCandidate {  // a near pebble pair of two clumps, this step
    std::int32_t i, j;
    std::int64_t existing;  // its contact's index in the table, -1: none yet
    double gap, stiffness;
    Eigen::Vector3d normal, centre_a;
  };
  std::vector<PebbleCandidate> candidates_;  // reused: no allocation once warm
  // Each clump template's pebbles as a line (geometry::PebbleAxis), for culling; index = template.
  // Templates are only appended (make_clump), so the cache is extended when clumps grows.
  std::vector<geometry::PebbleAxis> pebble_axes_;
  std::vector<Eigen::Vector3d> omega_;
  // One contact's share of the body sums this pass, computed in parallel (prepare_shares), added
  // serially (accumulate): everything but the additions, which must keep their order. Index = the
  // contact's in the table; `applies` false: the contact adds nothing this pass.
  struct ContactShare {
    Eigen::Vector3d force;     // N, on end 2 (end 1, a body: minus it)
    Eigen::Vector3d torque_2;  // N m on end 2: lever arm from its centre x force + the model's moment
    Eigen::Vector3d torque_1;  // N m on end 1 (a body-body contact)
    std::uint32_t a, b;        // the contact's ends (its record's), so that the sums read only shares_
    std::int32_t wall;
    bool applies;
  };
  std::vector<ContactShare> shares_;
  // Each share's |force| (N, 0 where the share does not apply) and whether it applies, apart from the
  // shares: the ordered sum of the magnitudes (the unbalanced-force ratio) reads only these.
  std::vector<double> share_magnitude_;
  std::vector<double> body_force_norm_;  // |F| of each free body after accumulate (-0.0: fixed), for the ratio
  std::vector<std::uint8_t> share_applies_;
  // Each body's contacts, for accumulating in parallel by body: body i's are
  // body_contact_entries_[body_contact_start_[i] .. body_contact_start_[i + 1]), each
  // (contact index << 1) | (1 where the body is the contact's end 1), in increasing contact index:
  // the order a serial pass over the contacts adds them in, so that each body's sum, taken on its
  // own thread, has the same bits. The wall contacts in contact order (for the walls' sums). Built
  // again when the table's layout generation or the body count changes (index_body_contacts).
  std::vector<std::uint32_t> body_contact_start_, body_contact_entries_, wall_contact_list_;
  std::uint64_t body_contact_layout_ = ~std::uint64_t{0};
  std::size_t body_contact_bodies_ = 0;
  void index_body_contacts();
  // The fast kernel's update runs each record on the thread that staged it (parallel_for_owned):
  // record_owner_[i] is the thread whose block holds its pair in the pair loop (pair_block_), its
  // body in the wall loop (parallel.h, block_owner), else its own index. Assigned again when the
  // table's layout, the pair list or its blocks, the thread count or the body count changes (the
  // key below); in parallel, two bytes per record.
  std::vector<std::uint16_t> record_owner_;
  struct OwnerKey {
    std::uint64_t layout = ~std::uint64_t{0}, pair_list = 0, pair_blocks = 0;
    int threads = 0;
    std::size_t bodies = 0, pairs = 0;
    bool operator==(const OwnerKey& o) const {
      return layout == o.layout && pair_list == o.pair_list && pair_blocks == o.pair_blocks && threads == o.threads &&
             bodies == o.bodies && pairs == o.pairs;
    }
  } record_owner_key_;
  const std::uint16_t* assign_record_owners(int threads);
  // The pair loop's blocks (parallel_for_blocks): thread t takes pairs [pair_block_[t],
  // pair_block_[t + 1]), bounds that give each thread the same weight, a pair with a contact
  // counting kContactPairWeight and one without 1 (its bounding-sphere test, mostly; on two threads,
  // P1 bed, the weights 1, 4, 8 and 16 gave 0.81, 0.72, 0.72 and 0.72 s, medians of 5 alternating
  // rounds; P3, 1, 8, 16 and 32: 0.87, 0.84, 0.83 and 0.85 s, of 4). Set again
  // when the pair list, the table's layout or the thread count changes (pair_block_key_), each
  // time with a new pair_block_generation_.
  static constexpr std::size_t kContactPairWeight = 8;
  std::vector<std::size_t> pair_block_;
  OwnerKey pair_block_key_;
  std::uint64_t pair_block_generation_ = 0;
  void balance_pair_blocks(int threads);
  // Contacts found this pass that do not exist yet, per thread (joined in thread order = item order).
  struct FreshPair {
    std::size_t pair;
    geometry::EllipsoidContact geometry;
  };
  struct FreshWall {
    std::uint32_t body;
    std::int32_t wall;
    geometry::PlaneContact geometry;
  };
  std::vector<std::vector<FreshPair>> fresh_pairs_;
  std::vector<std::vector<FreshWall>> fresh_walls_;
  bool spheres_only_ = false;  // every body is an exact sphere (set each pass)
  double time_ = 0.0;
  std::uint64_t steps_ = 0;
  std::uint64_t passes_ = 0;      // force computations so far (initialise + steps)
  bool initialising_ = false;     // forces at t = 0: zero increments
  double reach_margin_ = -1.0;    // detection_margin that reach_ was computed with
  // Unbalanced-force bookkeeping of the last force computation.
  StageSeconds stage_seconds_;
  bool measure_thread_times_ = false;
  // The bodies' part and the free bodies, summed when first asked for after a pass (settle_body_sums).
  mutable double body_force_sum_ = 0.0;
  mutable bool body_sums_pending_ = false;
  void settle_body_sums() const;
  // The contacts' part, summed serially over the shares when first asked for after a pass on many
  // threads (settle_contact_sums; a pass on one thread adds it as it goes: add_share).
  mutable double contact_force_sum_ = 0.0;
  mutable std::size_t free_bodies_ = 0;
  mutable std::size_t forced_contacts_ = 0;
  mutable bool contact_sums_pending_ = false;
  void settle_contact_sums() const;
};

}  // namespace hertzmorph::engine
