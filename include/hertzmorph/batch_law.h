// The optional batched entry point of a contact-model plugin: the law of a whole array of contacts
// in one call, their state in structure-of-arrays form owned by the host's contact table.
//
// A plugin that offers it exports `getBatchLaw` (C linkage) returning a BatchLaw whose version() is
// kBatchLawVersion. A host uses it when the loaded plugin exports it (and the scene's convention is
// one it supports) and falls back to the per-contact PFC path otherwise, so a third-party plugin
// keeps working. Every contact still has its PFC model: it holds the properties, takes part in
// PFC's hand-over and is what the host archives; the batch state is written into it (store) before
// any of those, and read from it (load) after (creation, restore, hand-over). Both paths call the
// same functions of the plugin for the law, so they give bit-identical results.
//
// Version 3 adds the fast kernel's law (update_global, load_global, store_global): the same law on
// contacts laid out one after another (FastContact), their shear history in global axes. Version 2
// (without it) still runs the `batch` kernel; version 1 lacked
// LawCoefficients::shear_stiffness_overlap_prefactor; a host runs the per-contact path for a plugin
// of any other version. Scope: models without contact moments (the host sets them to zero), whose
// state is the results below plus three energies (strain, slip, dashpot).
#pragma once

#include <cstddef>
#include <cstdint>

#include "hertzmorph/contact_model_mechanical.h"
#include "hertzmorph/ellipsoid.h"
#include "hertzmorph/force_law.h"

namespace hertzmorph::plugin {

inline constexpr int kBatchLawVersion = 3;
inline constexpr int kBatchLawOldestVersion = 2;  // the oldest a host runs (`batch` only: no fast law)
inline constexpr int kFastLawVersion = 3;         // the first with the fast kernel's law
inline constexpr const char* kGetBatchLawSymbol = "getBatchLaw";

// What the law of one contact needs from its model's properties, derived once when they change
// (what `validate` derives). Plain data: the host keeps one copy per distinct set and each contact
// refers to its set by index.
struct LawCoefficients {
  Convention convention = Convention::paper;
  double effective_modulus = 0.0;          // E_e, Eq 14 (Pa)
  double shear_modulus = 0.0;              // G_e, Eq 22 (Pa)
  double shear_poisson_ratio = 0.0;        // nu_e, Eq 22
  double shear_stiffness_prefactor = 0.0;  // Eq 21's material part
  double shear_stiffness_overlap_prefactor = 0.0;  // Eq 21 with Eq 15 (paper, hertz): k_s / (R_m delta)^(1/2), N/m^2
  double normal_timestep_factor = 1.0, shear_timestep_factor = 1.0;  // dashpot_timestep_factor(beta)
  double friction = 0.0;
  double normal_damping_ratio = 0.0, shear_damping_ratio = 0.0;
  double reference_gap = 0.0;  // m; active while gap <= reference_gap
  long long dashpot_mode = 2;  // PFC's dp_mode (see the model's dashpot_mode property)
  struct End {
    bool has_shape = false;  // false: the host's principal curvatures
    bool is_sphere = false;
    double sphere_curvature_sum = 0.0;  // 2/R for a sphere (1/m)
    SemiAxes axes{0.0, 0.0, 0.0};       // m
  } end[2];
};

// The arrays of one table, each indexed by contact (the table's record index); per-contact vectors
// are stored as consecutive components (3 for a vector, 2 for a shear pair). `in` arrays are this
// step's inputs, written by the host; the rest are the contacts' state, read and written by the law.
struct BatchArrays {
  // in
  const std::uint32_t* coefficient_set = nullptr;  // index into the coefficient sets
  const double* gap = nullptr;                     // m, < 0: overlap
  const double* increment = nullptr;               // m, 3: relative translation increment (normal, s, t)
  const double* effective_mass = nullptr;          // kg (Eq 18)
  const double* surface_point[2] = {nullptr, nullptr};    // m, 3: each end's contact point, its body frame
  const std::uint8_t* has_surface_point[2] = {nullptr, nullptr};
  const double* host_curvature[2] = {nullptr, nullptr};   // 1/m, 2: each end's principal curvatures
  // state (the last step's results; shear_force is the history)
  std::uint8_t* active = nullptr;                  // out: 1 when gap <= the reference gap
  double* overlap = nullptr;                       // m
  double* effective_radius = nullptr;              // m, R_m (Eq 13)
  double* hertz_force = nullptr;                   // N (Eq 15)
  double* normal_dashpot_force = nullptr;          // N
  double* normal_stiffness = nullptr;              // N/m (Eq 18)
  double* shear_stiffness = nullptr;               // N/m (Eq 21)
  double* shear_force = nullptr;                   // N, 2 (s, t): elastic, Eq 23
  double* shear_dashpot_force = nullptr;           // N, 2
  std::uint8_t* slipping = nullptr;
  double* timestep_stiffness = nullptr;            // N/m, 2 (normal, shear): for the critical timestep
  std::uint8_t* has_energies = nullptr;            // energy storage exists (tracking was on once)
  double* strain_energy = nullptr;                 // J
  double* slip_energy = nullptr;                   // J, accumulated
  double* dashpot_energy = nullptr;                // J, accumulated
};

// One contact of the fast kernel (version 3): this step's inputs and the contact's state side by
// side, in global axes. The shear vectors lie in the contact plane; the host turns the history
// (shear_force) with the plane before each step (the minimal rotation from the last normal to this
// one, then the pair's twist about it), which is what PFC's turn of the local axes does to it.
struct alignas(64) FastContact {
  // in (this step)
  double normal[3] = {0.0, 0.0, 1.0};  // unit, from end 1 to end 2
  double increment[3] = {0.0, 0.0, 0.0};  // m: end 2's relative translation increment against end 1
  double gap = 0.0;             // m, < 0: overlap
  double effective_mass = 0.0;  // kg (Eq 18)
  double surface_point[2][3] = {{0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}};  // m: each end's point, its body frame
  double host_curvature[2][2] = {{0.0, 0.0}, {0.0, 0.0}};           // 1/m: each end's principal curvatures
  std::uint32_t coefficient_set = 0;
  std::uint8_t has_surface_point[2] = {0, 0};
  // state (the last step's results; shear_force is the history)
  std::uint8_t active = 0;  // out: 1 when gap <= the reference gap
  std::uint8_t slipping = 0;
  std::uint8_t has_energies = 0;  // energy storage exists (tracking was on once)
  double overlap = 0.0;               // m
  double effective_radius = 0.0;      // m, R_m (Eq 13)
  double hertz_force = 0.0;           // N (Eq 15)
  double normal_dashpot_force = 0.0;  // N
  double normal_stiffness = 0.0;      // N/m (Eq 18)
  double shear_stiffness = 0.0;       // N/m (Eq 21)
  double shear_force[3] = {0.0, 0.0, 0.0};          // N, elastic (Eq 23), global axes
  double shear_dashpot_force[3] = {0.0, 0.0, 0.0};  // N, global axes
  double timestep_stiffness[2] = {0.0, 0.0};        // N/m (normal, shear): for the critical timestep
  double strain_energy = 0.0, slip_energy = 0.0, dashpot_energy = 0.0;  // J (slip, dashpot: accumulated)
};

class HERTZMORPH_INTERFACE_VISIBLE BatchLaw {
 public:
  virtual int version() const = 0;
  // Whether the law of this convention runs here (else the host uses the per-contact path).
  virtual bool supports(Convention convention) const = 0;
  // A configured model's coefficients, with the checks of its validate (InputError when a
  // property the law needs is unset). `model` is one of this plugin's models.
  virtual LawCoefficients coefficients(const ContactModelMechanical& model) const = 0;
  // A model's state into contact `index` of the arrays, and back.
  virtual void load(const ContactModelMechanical& model, const BatchArrays& arrays, std::size_t index) const = 0;
  virtual void store(const BatchArrays& arrays, std::size_t index, ContactModelMechanical& model) const = 0;
  // The law (or, for a gap beyond the reference gap, the reset) of contacts[0..count): PFC's
  // checkActivity, then forceDisplacementLaw or resetForcesAndMoments, for each. Throws InputError
  // for a state the law refuses, after writing the position in `contacts` of the contact that
  // failed to *failed; the contacts before it are updated, it and those after are unchanged.
  virtual void update(const LawCoefficients* sets, const BatchArrays& arrays, const std::uint32_t* contacts,
                      std::size_t count, double timestep, bool energy_tracking, std::size_t* failed) const = 0;

  // Version 3 (kFastLawVersion): the fast kernel. A model's state into a FastContact, its shear
  // vectors turned from the model's local axes `axes` into global ones, and back.
  virtual void load_global(const ContactModelMechanical& model, const LocalAxes& axes, FastContact& contact) const = 0;
  virtual void store_global(const FastContact& contact, const LocalAxes& axes, ContactModelMechanical& model) const = 0;
  // The law of contacts[0..count), as update() does it, in global axes: checkActivity, then the
  // law or the reset. Throws InputError for a state the law refuses, after writing the failed
  // contact's position to *failed (those before it updated, it and those after unchanged).
  // A contact that was inactive (active == 0) and whose finite gap is beyond its set's reference_gap
  // stays so and keeps its state: the law changes nothing of it, and a host may leave it out.
  virtual void update_global(const LawCoefficients* sets, FastContact* contacts, std::size_t count, double timestep,
                             bool energy_tracking, std::size_t* failed) const = 0;

 protected:
  BatchLaw() = default;
  ~BatchLaw() = default;  // owned by the plugin (a static object)
};

extern "C" {
using GetBatchLawFunction = const BatchLaw* (*)();
}

}  // namespace hertzmorph::plugin
