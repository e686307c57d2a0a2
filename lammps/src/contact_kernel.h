// One contact's step in LAMMPS, on the harness's fast kernel (harness/kernel/fast_contact.h: the
// shear history in global axes, turned with the contact plane and twisted by the pair's mean spin,
// PFC's hand-over past 60 degrees) and the fast law of the very model the harness loads
// (contactmodel/hertzmorph_law.cpp, linked here instead of dlopen'ed: batch law version 3,
// update_global). The `elliptic` convention, which the fast law does not run, calls the model's own
// law per contact in a frame of the contact plane made from the normal (its result does not depend
// on which). Free of LAMMPS: the pair style and the wall fix call it, and so do the tests.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <memory>
#include <array>
#include <vector>

#include "hertzmorph/batch_law.h"
#include "hertzmorph/contact_model_mechanical.h"
#include "hertzmorph/ellipsoid.h"
#include "hertzmorph/force_law.h"
#include "hertzmorph_model.h"

namespace hertzmorph::lmp {

// What a contact keeps between steps (and what migrates with its atoms): the fast kernel's history,
// its last normal and the model's elastic shear force in global axes (in that normal's plane), the
// Perram-Wertheim warm start, and whether the model was active. `key` > 0: the partner atom's tag;
// < 0: a wall (-wall id).
struct ContactEntry {
  double key = 0.0;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();
  Eigen::Vector3d shear_force = Eigen::Vector3d::Zero();  // N, global axes
  double lambda = 0.5;
  bool active = false;
  std::uint64_t seen = 0;  // bookkeeping of the pass that last updated it (not communicated)

  static constexpr int kPacked = 9;  // doubles per entry in exchange and restart buffers
  void pack(double* buf) const;
  void unpack(const double* buf);
  // The entry of a restart file written before the fast kernel (11 doubles: key, normal, shear_s,
  // the shear force's (s, t) components, lambda, active), its shear force turned into global axes.
  static constexpr int kPackedLocalAxes = 11;
  void unpack_local_axes(const double* buf);
};

// A material as the harness's Material has it (SI units).
struct Material {
  double young_modulus = 0.0;
  double poisson_ratio = 0.0;
  double friction = 0.0;
  double normal_damping_ratio = 0.0;
  double shear_damping_ratio = 0.0;
};

// One end of a contact this step. `point_body`: its surface point in its own body frame; `arm`:
// from its centre to the contact point (global axes).
struct EndState {
  const SemiAxes* axes = nullptr;       // nullptr: a wall (flat, no shape)
  const ShapeParameters* shape = nullptr;
  const Eigen::Matrix3d* rotation = nullptr;  // body -> global
  Eigen::Vector3d point_body = Eigen::Vector3d::Zero();
  Eigen::Vector3d arm = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d omega = Eigen::Vector3d::Zero();
  double mass = 0.0;  // kg; infinity for a wall
};

struct ContactOutput {
  bool active = false;
  Eigen::Vector3d force = Eigen::Vector3d::Zero();  // N, on end 2, global axes
  double hertz_force = 0.0, normal_dashpot_force = 0.0, effective_radius = 0.0, overlap = 0.0;
  // J, stored in the contact now: (2/5) F_H delta + |F_s|^2 / (2 k_s), as the law's energy tracking
  // (contactmodel/hertzmorph_law.cpp) and the harness's Scene::strain_energy compute it.
  double strain_energy = 0.0;
  // J, dissipated in this step by slip and by the dashpots (normal and shear), when tracked
  // (update_contact's energy_tracking; the law's energy tracking).
  double slip_energy = 0.0, dashpot_energy = 0.0;
  Eigen::Vector3d shear_elastic = Eigen::Vector3d::Zero(), shear_dashpot = Eigen::Vector3d::Zero();  // global
};

// A hertzmorph model per (material 1, material 2, shape 1, shape 2), its properties set and validated
// once, and its law's coefficients (the fast law's coefficient set, as the harness's contact table
// keeps them). The contact's history is all in ContactEntry.
class ModelCache {
 public:
  ModelCache(Convention convention, long long dashpot_mode, bool pfc_shear_combination);
  struct Configured {
    plugin::HertzMorphModel* model = nullptr;  // the model (elliptic: its law runs per contact)
    std::uint32_t coefficient_set = 0;          // index into sets() (paper, hertz: the fast law)
  };
  // wall_material: the wall's own E and nu (young_modulus 0: the body's), wall friction.
  const Configured& configured(const Material& m1, const Material& m2, const ShapeParameters* shape1,
                               const ShapeParameters* shape2, bool wall);
  void clear();
  Convention convention() const { return convention_; }
  // The plugin's fast law, or nullptr for a convention it does not run (elliptic).
  const plugin::BatchLaw* fast_law() const { return fast_law_; }
  const plugin::LawCoefficients* sets() const { return sets_.data(); }

 private:
  using Key = std::array<double, 17>;  // both materials, both shapes, wall flag
  struct Deleter {
    void operator()(plugin::HertzMorphModel* m) const { m->destroy(); }
  };
  Convention convention_;
  long long dashpot_mode_;
  bool pfc_;
  const plugin::BatchLaw* fast_law_ = nullptr;
  std::vector<std::unique_ptr<plugin::HertzMorphModel, Deleter>> models_;
  std::vector<plugin::LawCoefficients> sets_;
  std::map<Key, Configured> configured_;
  // The last lookup (a bed of one material and shape finds it every time without the map).
  Key last_key_{};
  const Configured* last_ = nullptr;
};

// The step of one existing (or just created) contact. `fresh`: created this pass (no history).
// `setup`: forces at the start of a run (zero increments, no twist). `energy_tracking`: the step's
// dissipation too (ContactOutput::slip_energy, dashpot_energy). Throws hertzmorph::InputError from
// the law.
ContactOutput update_contact(ContactEntry& entry, bool fresh, double gap, const Eigen::Vector3d& normal,
                             const EndState& end1, const EndState& end2, const ModelCache& models,
                             const ModelCache::Configured& configured, double dt, bool setup,
                             bool energy_tracking = false);

// Two spheres in closed form (the harness's sphere_contact).
struct SphereGeometry {
  bool ok = false;
  double gap = 0.0;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();
  Eigen::Vector3d contact_point = Eigen::Vector3d::Zero();
};
SphereGeometry sphere_contact(const Eigen::Vector3d& xa, double ra, const Eigen::Vector3d& xb, double rb);

}  // namespace hertzmorph::lmp
