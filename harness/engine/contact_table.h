// The contacts of a scene, and the only code that talks to the contact-model plugin: creation
// (clone + properties, resolved once by name), the local axes (transport, PFC's twist, replacement
// by propagateStateInformation), validate and forceDisplacementLaw with PFC's lifecycle,
// retirement with its energies, and the models' archives. Pure bookkeeping of the plugin: the
// geometry (what touches, where) and the bodies (velocities, masses) come from the caller.
//
// Invariants: lookup_ maps every record's key to its index; a record's model is never null; a
// record is active exactly when its model's checkActivity(gap) held at its last update; the
// results (force, moments, dashpot, stiffness) are those of that update, in global axes.
#pragma once

#include <cstdint>
#include <functional>
#include <stdexcept>
#include <vector>

#include "engine/batch_store.h"
#include "engine/contact_kernel.h"
#include "engine/key_index.h"
#include "hertzmorph/batch_law.h"
#include "hertzmorph/contact_model_mechanical.h"
#include "hertzmorph/ellipsoid.h"
#include "hertzmorph/force_law.h"
#include "hertzmorph/run_error.h"
#include "host/plugin_library.h"
#include "kernel/fast_contact.h"

namespace hertzmorph::engine {

// A run that cannot go on: the message says which contact or body, which step, what exceeded what.
class EngineError : public RunError {
 public:
  using RunError::RunError;
};

// Cache-line aligned: threads update different contacts at once, and two records sharing a line
// would make every update a cache miss for the other thread (false sharing).
struct alignas(64) ContactRecord {
  std::uint32_t a = 0;  // body index (end 1); unused for a wall contact
  std::uint32_t b = 0;  // body index (end 2)
  std::int32_t wall = -1;  // wall index (end 1) for a body-wall contact, else -1
  std::int32_t pebble_a = -1, pebble_b = -1;  // clumps: the touching pebbles of end 1 and end 2
  std::int32_t pair_slot = -1;  // exact body pairs: its index in the broad phase's pair list, else -1
  std::int32_t wall_slot = -1;  // exact body-wall contacts: its slot in the scene's wall-contact map, else -1
  host::ModelPtr model;
  // The local axes. Under the fast kernel only `normal` is kept (the last update's); its shear axes
  // are not carried, ContactTable::axes gives a frame of the plane.
  plugin::LocalAxes axes;
  double lambda = 0.5;  // Perram-Wertheim warm start
  // This step's geometry once staged (ContactTable::staging), else its last update's.
  double gap = 0.0;                                         // m, < 0: overlap
  Eigen::Vector3d contact_point = Eigen::Vector3d::Zero();  // m, global axes
  bool active = false;
  // PFC's lifecycle: the model is validated (with this step's state) before its next law call when
  // the contact is new, after a property change that asked for it, and at each begin_cycles().
  bool needs_validate = true;
  bool staged = false;         // has this step's geometry (ContactTable::stage), until the update
  bool axes_replaced = false;  // this update handed the contact to a new model on new axes
  // Fast kernel: staged as staying inactive (ContactTable::stays_inactive): its new normal is in
  // `axes`, and its update only clears the flags.
  bool idle = false;
  std::uint64_t seen = 0;  // last pass this contact's pair was near
  // The last update's results in global axes, summed into bodies and walls in contact order.
  Eigen::Vector3d force = Eigen::Vector3d::Zero();     // N, on end 2
  Eigen::Vector3d moment_1 = Eigen::Vector3d::Zero();  // N m, the model's moments beyond the force's lever arm
  Eigen::Vector3d moment_2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d local_force = Eigen::Vector3d::Zero();  // N, the same in local axes (normal, s, t);
                                                          // not kept by the fast kernel: ContactTable::local_force
  double dashpot = 0.0;           // N, the normal dashpot force (wall contacts: the servo leaves it out)
  double normal_stiffness = 0.0;  // N/m, the timestep stiffness (wall contacts: the servo's gain)
};

// Contact keys: end 1 (20 bits; walls count down from the top), end 2 (20 bits), and the two
// pebbles + 1 (12 bits each; 0 = the whole body).
inline constexpr std::uint64_t kKeyBodyBits = 20, kKeyPebbleBits = 12;
inline constexpr std::uint64_t kKeyWallBase = (std::uint64_t(1) << kKeyBodyBits) - 1;
inline constexpr std::size_t kMaxWalls = 64, kMaxPebbles = (std::size_t(1) << kKeyPebbleBits) - 2;
inline constexpr std::size_t kMaxKeyBodies = kKeyWallBase - kMaxWalls - 1;  // bodies a scene holds
inline std::uint64_t pair_key(std::uint32_t a, std::uint32_t b, std::int32_t pa = -1, std::int32_t pb = -1) {
  return (std::uint64_t(a) << (kKeyBodyBits + 2 * kKeyPebbleBits)) | (std::uint64_t(b) << (2 * kKeyPebbleBits)) |
         (std::uint64_t(pa + 1) << kKeyPebbleBits) | std::uint64_t(pb + 1);
}
inline std::uint64_t wall_key(std::int32_t wall, std::uint32_t b, std::int32_t pebble = -1) {
  return pair_key(static_cast<std::uint32_t>(kKeyWallBase - wall), b, -1, pebble);
}
inline std::uint64_t key_of(const ContactRecord& c) {
  return c.wall >= 0 ? wall_key(c.wall, c.b, c.pebble_b) : pair_key(c.a, c.b, c.pebble_a, c.pebble_b);
}

// What a new contact's model is given (PFC's inheritance from its two pieces).
struct ContactProperties {
  double young_modulus_1 = 0.0, young_modulus_2 = 0.0;  // Pa
  double poisson_ratio_1 = 0.0, poisson_ratio_2 = 0.0;
  double friction = 0.0;
  double normal_damping_ratio = 0.0, shear_damping_ratio = 0.0;
  // Each end's shape, from which the model computes its curvature; nullptr: none (a wall, or a
  // pebble whose curvature the host hands over).
  const ShapeParameters* shape_1 = nullptr;
  const ShapeParameters* shape_2 = nullptr;
};

// One end as the law sees it this step (values: staged from the detect stage to the update stage).
struct EndInput {
  const SemiAxes* axes = nullptr;  // the body's semi-axes
  // The contact point on its surface, body frame, where ContactGeometry says the end has one (a
  // sphere in a spheres-only scene has none: no model needs it).
  Eigen::Vector3d point_body = Eigen::Vector3d::Zero();
  const Eigen::Matrix3d* rotation = nullptr;  // the body's rotation when the model needs the shear
                                              // axes in the body frame (`elliptic`), else nullptr
  double pebble_radius = 0.0;                 // > 0: the host hands this pebble's curvature 1/r
};

// The principal curvatures the host hands over for one end (PFC's way; a model with the end's
// shape uses its own): a pebble's 1/r, a sphere's 1/R, an ellipsoid's at the point.
PrincipalCurvatures host_curvatures(const EndInput& in);

// One contact's motion this step, in global axes. (Its gap and point go straight into its record:
// ContactTable::staging.)
struct ContactMotion {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();         // unit, from end 1 to end 2
  Eigen::Vector3d relative_velocity = Eigen::Vector3d::Zero();  // end 2's material point against end 1's, m/s
  double effective_mass = 0.0;                               // kg (Eq 18)
  // rad/s: the pair's mean spin, whose part about the normal twists the shear axes (PFC's second
  // turn of the contact frame); zero: no twist.
  Eigen::Vector3d spin = Eigen::Vector3d::Zero();
};

// What the detect stage hands the update stage for one contact (ContactTable::staging), in three
// cache lines: every slot is written and read back each step (on a bed of 10^5 bodies, from
// memory), so the gap and point go into the record instead. Cache-line aligned for the reason
// ContactRecord is: threads write the slots of contacts that neighbour in the table (a pair's
// contact sits anywhere in it), and slots sharing a line made the detect stage on two threads pass
// lines back and forth.
struct alignas(64) ContactGeometry {
  ContactMotion motion;
  EndInput end_1, end_2;
  bool has_end_1 = false;  // false: end 1 is a wall (no geometry of its own)
  bool has_point_1 = false, has_point_2 = false;  // end_1's, end_2's point_body is set
};
static_assert(sizeof(ContactGeometry) == 192, "ContactGeometry: three cache lines");

class ContactTable {
 public:
  // `kernel`: the path wanted; kernel() says the one used (batch and fast only where the plugin has them).
  ContactTable(const plugin::ContactModelMechanical& prototype, Convention convention,
               ContactKernel kernel = kDefaultKernel);
  ContactKernel kernel() const {
    return fast_law_ != nullptr ? ContactKernel::fast : batch_ != nullptr ? ContactKernel::batch : ContactKernel::pfc;
  }
  ContactKernel requested_kernel() const { return requested_; }
  // Changes the path between updates: the state moves from the models into the arrays or back.
  void select_kernel(ContactKernel kernel);
  // The path a table of this prototype and convention runs when `requested` is asked for.
  static ContactKernel kernel_for(const plugin::ContactModelMechanical& prototype, Convention convention,
                                  ContactKernel requested);

  std::vector<ContactRecord>& records() { return records_; }
  const std::vector<ContactRecord>& records() const { return records_; }
  // Changes whenever a record is created, removed or moved (the ends of records()[i] for every i are
  // then as they were at the same generation): what the scene's per-body contact lists follow.
  std::uint64_t layout_generation() const { return layout_generation_; }
  ContactRecord* find(std::uint64_t key);
  // The index in records() of the contact with that key, -1 if none. Safe from many threads at once
  // while nothing is created or removed.
  std::int64_t index_of(std::uint64_t key) const {
    return lookup_.find(key);
  }
  // A new contact at the end of records(), its model configured and its axes set for `normal`;
  // validated with its first state at its first update (PFC validates at creation).
  ContactRecord& create(std::uint64_t key, std::uint32_t a, std::uint32_t b, std::int32_t wall, std::int32_t pebble_a,
                        std::int32_t pebble_b, const ContactProperties& properties, const Eigen::Vector3d& normal);

  // The update stage's input for contact `index` (records() order): its gap (m, < 0: overlap) and
  // contact point (m, global axes), which go into its record at once, and the rest of its geometry.
  // Safe from many threads at once for different contacts.
  void stage(std::size_t index, double gap, const Eigen::Vector3d& point, const ContactGeometry& geometry) {
    staging(index, gap, point) = geometry;
  }
  // The same, filled in place: contact `index`'s input, not reset (it holds the last step's), every
  // field of it to be written by the caller.
  ContactGeometry& staging(std::size_t index, double gap, const Eigen::Vector3d& point) {
    ContactRecord& c = records_[index];
    c.staged = true;
    c.idle = false;  // (a pass that threw before its update may have left it set)
    c.gap = gap;
    c.contact_point = point;
    return staged_[index];
  }
  // The fast kernel: whether contact `index`, validated, stays inactive at this gap
  // (kernel::stays_inactive), so that the scene stages only its normal (stage_idle) and skips its
  // motion, its inputs and the law.
  bool stays_inactive(std::size_t index, double gap) const {
    const ContactRecord& c = records_[index];
    return fast_law_ != nullptr && !c.needs_validate &&
           kernel::stays_inactive(c.active, gap, store_.sets()[fast_[index].coefficient_set]);
  }
  // Contact `index` staged as staying inactive (stays_inactive): this step's gap, point and normal.
  void stage_idle(std::size_t index, double gap, const Eigen::Vector3d& point, const Eigen::Vector3d& normal) {
    ContactRecord& c = records_[index];
    c.staged = true;
    c.idle = true;
    c.gap = gap;
    c.contact_point = point;
    c.axes.normal = normal;
  }
  // The update stage: every staged contact's axes carried to its new normal and twisted (or
  // replaced past kAxesReplacementCosine, in contact order), validate when due, checkActivity,
  // the law (or the reset of a contact that stopped being active), and an active contact's results
  // read back into its record (global axes); on `threads` threads. Throws EngineError (naming
  // `step`) for a non-finite force, InputError for a state the law refuses.
  // `after` (the fast kernel only): called for every record, staged or not, in the same parallel
  // pass, right after its update (the scene's share of the sums); a throw there counts as the
  // contact's failure (the first in contact order is rethrown). `owner` (the fast kernel only; one
  // per record, or nullptr): record i runs on thread owner[i] (parallel_for_owned), the thread that
  // staged it, else each thread takes a block of the records.
  void update_staged(double dt, bool energy_tracking, std::uint64_t step, int threads,
                     const std::function<void(std::size_t)>& after = {}, const std::uint16_t* owner = nullptr);

  // Deletes the contacts not seen since `pass` whose models agree (isOKToDelete), keeping their
  // energies; pair_contact (the broad phase's pair -> contact index) and wall_contact (the scene's
  // (body, wall) -> contact index) follow the moves.
  void remove_stale(std::uint64_t pass, std::vector<std::int32_t>& pair_contact,
                    std::vector<std::int32_t>& wall_contact);
  // Every model is validated before its next law call (PFC's start of a run of cycles).
  void begin_cycles();
  // The fast kernel only: the records put in the order `order` (new index k holds old order[k], a
  // permutation), with their state and the key lookup; the caller's slot maps follow from the
  // records' pair_slot and wall_slot. Between updates only.
  void permute(const std::vector<std::uint32_t>& order);
  // Friction of every body-body contact's model (validated again where the model asks).
  void set_body_friction(double friction);
  // After records() were replaced (a restore): the key lookup from them, and the batch path's
  // arrays from their models.
  void rebuild_lookup();
  void clear();

  // Energies (J) over the current contacts, the retired ones' dashpot and slip included.
  double dashpot_energy() const;
  double slip_energy() const;
  double strain_energy() const;
  void set_retired_energies(double dashpot, double slip) {
    retired_dashpot_energy_ = dashpot;
    retired_slip_energy_ = slip;
  }
  double retired_dashpot_energy() const { return retired_dashpot_energy_; }
  double retired_slip_energy() const { return retired_slip_energy_; }

  double activity_distance() const { return activity_distance_; }  // m, the model's, at least 0
  std::uint64_t axes_replacements() const { return axes_replacements_; }
  std::uint64_t contact_updates() const { return contact_updates_; }  // staged contacts updated so far
  void set_axes_replacements(std::uint64_t count) { axes_replacements_ = count; }
  // c's local axes: its record's, or under the fast kernel a frame of its contact plane (fast_axes).
  plugin::LocalAxes axes(const ContactRecord& c) const;
  // c's force on end 2 in axes(c) (normal, s, t).
  Eigen::Vector3d local_force(const ContactRecord& c) const;
  // The fast kernel's exact state of contact c that its model's archive rounds (the shear history,
  // global axes), for a checkpoint, and back after rebuild_lookup (a restore). Fast kernel only.
  Eigen::Vector3d fast_shear_force(const ContactRecord& c) const;
  void set_fast_shear_force(const ContactRecord& c, const Eigen::Vector3d& shear_force);
  // c's R_m (Eq 13; 0 if the model has no such property) and timestep stiffness, as of its last update.
  double effective_radius(const ContactRecord& c) const;
  plugin::EffectiveStiffness timestep_stiffness(const ContactRecord& c) const;
  // c's model with its state as of the last update (the batch path writes its arrays' state into
  // it first): for archives and property reads.
  const plugin::ContactModelMechanical& model(const ContactRecord& c) const;
  const plugin::ContactModelMechanical& prototype() const { return prototype_; }
  Convention convention() const { return convention_; }

  // Normal jumps larger than this angle in one step (cosine below it) replace a contact's axes: a new
  // model takes the old one's state by propagateStateInformation (PFC's hand-over), instead of the
  // frame transport, which is meant for small turns.
  static constexpr double kAxesReplacementCosine = kernel::kAxesReplacementCosine;  // 60 degrees

 private:
  struct PropertyIndices {
    unsigned convention, young_1, young_2, poisson_1, poisson_2, friction, normal_damping, shear_damping;
    unsigned aspect_1, sphericity_1, diameter_1, aspect_2, sphericity_2, diameter_2;
    unsigned normal_dashpot_force;  // 0 if the loaded model has no such property
    unsigned effective_radius;      // 0 if the loaded model has no such property
  };
  struct EnergyIndices {  // 1-based by name; 0: the model has no such energy
    unsigned strain = 0, slip = 0, dashpot = 0;
  };
  void retire(ContactRecord& c);
  double energy_sum(double sum, unsigned energy, const double* batch_energy) const;
  void replace_axes(ContactRecord& c, const Eigen::Vector3d& normal);
  std::size_t index(const ContactRecord& c) const { return static_cast<std::size_t>(&c - records_.data()); }
  // The serial part of the update stage, in contact order: the list of staged contacts, hand-overs
  // of axes, validation (the batch path: the coefficient sets).
  void prepare_staged();
  // The per-contact (PFC) update of c after prepare_staged.
  void update_pfc(ContactRecord& c, const ContactGeometry& g, double dt, bool energy_tracking, std::uint64_t step);
  // The batch path's parts: the frame and inputs of contact i, then its results.
  void stage_batch_inputs(std::size_t i, double dt);
  void read_batch_results(std::size_t i, std::uint64_t step);
  void batch_store_model(std::size_t i) const;  // arrays -> model
  void batch_load_model(std::size_t i);         // model -> arrays
  // The fast kernel's parts (engine/fast_kernel.cpp): contact i's whole update; its state into its
  // model (in axes(c)) and back (in the record's axes); its hand-over of axes.
  void update_staged_fast(double dt, bool energy_tracking, std::uint64_t step, int threads,
                          const std::function<void(std::size_t)>& after, const std::uint16_t* owner);
  void update_fast(std::size_t i, double dt, bool energy_tracking, std::uint64_t step);
  void fast_store_model(std::size_t i) const;
  void fast_load_model(std::size_t i);
  void fast_replace_axes(ContactRecord& c, const Eigen::Vector3d& normal);
  const plugin::ContactModelMechanical& prototype_;
  Convention convention_;
  PropertyIndices index_{};
  EnergyIndices energy_index_;
  double activity_distance_ = 0.0;
  std::vector<ContactRecord> records_;
  std::vector<ContactGeometry> staged_;       // per record: this step's input (while records_[i].staged)
  std::vector<std::uint32_t> staged_list_;    // the staged records of this update, in order
  ContactKernel requested_ = ContactKernel::batch;
  const plugin::BatchLaw* batch_ = nullptr;   // the plugin's batch law when the batch path runs
  const plugin::BatchLaw* fast_law_ = nullptr;  // the plugin's batch law (version 3) when the fast kernel runs
  // The fast kernel's state, one per record (records' order) while it runs. Invariant: a record's
  // axes.normal is its fast contact's last normal; its shear_force lies in that plane.
  std::vector<plugin::FastContact> fast_;
  // Some contact's needs_validate was set since the last update (the fast kernel validates only then,
  // on one thread: the coefficient sets are shared).
  bool validations_pending_ = true;
  // The fast kernel's per-thread counts of an update (its own cache line each: no false sharing).
  struct alignas(64) FastTally {
    std::uint64_t updates = 0, replacements = 0;
  };
  std::vector<FastTally> fast_tallies_;
  std::uint64_t layout_generation_ = 0;
  // The layout generation at the last update that staged every record (each was seen in that pass,
  // so remove_stale has nothing to remove and skips its pass over the records), else kNoGeneration.
  static constexpr std::uint64_t kNoGeneration = ~std::uint64_t{0};
  std::uint64_t all_staged_generation_ = kNoGeneration;
  mutable BatchStore store_;                  // the batch path's state (mutable: model() stores into models)
  KeyIndex lookup_;
  double retired_dashpot_energy_ = 0.0, retired_slip_energy_ = 0.0;
  std::uint64_t axes_replacements_ = 0;
  std::uint64_t contact_updates_ = 0;
};

}  // namespace hertzmorph::engine
