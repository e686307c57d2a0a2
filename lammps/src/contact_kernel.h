// One contact's step, as the harness's engine takes it (harness/engine/scene.cpp, update_contact):
// the local axes carried to the new normal (parallel transport, or PFC's hand-over past 60 degrees)
// and twisted by the pair's mean spin, the relative velocity of the contact point, and the law of
// the very model the harness loads (contactmodel/hertzmorph_model.cpp, linked here instead of
// dlopen'ed). Free of LAMMPS: the pair style and the wall fix call it, and so do the tests.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <memory>
#include <array>

#include "hertzmorph/contact_model_mechanical.h"
#include "hertzmorph/ellipsoid.h"
#include "hertzmorph/force_law.h"
#include "hertzmorph_model.h"

namespace hertzmorph::lmp {

// What a contact keeps between steps (and what migrates with its atoms): the local axes (shear_t is
// normal x shear_s), the model's elastic shear force in them, the Perram-Wertheim warm start, and
// whether the model was active. `key` > 0: the partner atom's tag; < 0: a wall (-wall id).
struct ContactEntry {
  double key = 0.0;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();
  Eigen::Vector3d shear_s = Eigen::Vector3d::UnitY();
  Eigen::Vector2d shear_force = Eigen::Vector2d::Zero();
  double lambda = 0.5;
  bool active = false;
  std::uint64_t seen = 0;  // bookkeeping of the pass that last updated it (not communicated)

  static constexpr int kPacked = 11;  // doubles per entry in exchange and restart buffers
  void pack(double* buf) const;
  void unpack(const double* buf);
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
  Eigen::Vector3d shear_elastic = Eigen::Vector3d::Zero(), shear_dashpot = Eigen::Vector3d::Zero();  // global
};

// A hertzmorph model per (material 1, material 2, shape 1, shape 2), its properties set and validated
// once; each step a contact loads its shear force into it (setForce with zero normal force), runs the
// law and reads the results back, so the contact's history is all in ContactEntry.
class ModelCache {
 public:
  ModelCache(Convention convention, long long dashpot_mode, bool pfc_shear_combination)
      : convention_(convention), dashpot_mode_(dashpot_mode), pfc_(pfc_shear_combination) {}
  // wall_material: the wall's own E and nu (young_modulus 0: the body's), wall friction.
  plugin::HertzMorphModel& model(const Material& m1, const Material& m2, const ShapeParameters* shape1,
                                 const ShapeParameters* shape2, bool wall);
  void clear() { models_.clear(); }
  Convention convention() const { return convention_; }

 private:
  using Key = std::array<double, 17>;  // both materials, both shapes, wall flag
  struct Deleter {
    void operator()(plugin::HertzMorphModel* m) const { m->destroy(); }
  };
  Convention convention_;
  long long dashpot_mode_;
  bool pfc_;
  std::map<Key, std::unique_ptr<plugin::HertzMorphModel, Deleter>> models_;
};

// The step of one existing (or just created) contact. `fresh`: created this pass (axes from the
// normal). `setup`: forces at the start of a run (zero increments, no twist). Throws
// hertzmorph::InputError from the model.
ContactOutput update_contact(ContactEntry& entry, bool fresh, double gap, const Eigen::Vector3d& normal,
                             const EndState& end1, const EndState& end2, plugin::HertzMorphModel& model, double dt,
                             bool setup);

// Two spheres in closed form (the harness's sphere_contact).
struct SphereGeometry {
  bool ok = false;
  double gap = 0.0;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();
  Eigen::Vector3d contact_point = Eigen::Vector3d::Zero();
};
SphereGeometry sphere_contact(const Eigen::Vector3d& xa, double ra, const Eigen::Vector3d& xb, double rb);

}  // namespace hertzmorph::lmp
