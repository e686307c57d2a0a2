// The PFC-style mechanical contact-model plugin interface: what a host and a model share.
//
// Mirrors Itasca's ContactModelMechanical surface (shared/notes/pfc-interface.md) with standard
// C++ types instead of Qt's. Lifecycle, per contact:
//   prototype = createInstance();  model = prototype->clone(); model->copy(*prototype);
//   model->validate(state, dt)            when created, after a property change, each batch
//   model->forceDisplacementLaw(state, dt) every step while checkActivity(gap) is true
//   new_model->propagateStateInformation(old, old_axes, new_axes) when the host replaces a
//                                          contact's axes: the old model's shear force is turned
//                                          into the new axes and ADDED to the new model's, the old
//                                          model's is ZEROED, its energies move across (PFC's way)
//   model->resetForcesAndMoments()        when the contact goes inactive
//   if (model->isOKToDelete()) model->destroy();   never `delete` across the library boundary
//
// Conventions (SI units throughout):
//   - local axes (normal, shear_s, shear_t) are right-handed and orthonormal; the normal points
//     from end 1 to end 2;
//   - increments are of end 2 relative to end 1, in local axes; the normal one is > 0 when opening;
//   - gap < 0 is an overlap;
//   - the model's force is the force on end 2, in local axes, its normal component > 0 in
//     compression; the force on end 1 is its negative.
#pragma once

#include <Eigen/Core>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

// HERTZMORPH_PLUGIN_EXPORT marks the plugin's C entry points. The interface class is only
// made visible (for RTTI across the boundary); hosts never link against the plugin.
#if defined(_WIN32)
#if defined(HERTZMORPH_BUILDING_PLUGIN)
#define HERTZMORPH_PLUGIN_EXPORT __declspec(dllexport)
#else
#define HERTZMORPH_PLUGIN_EXPORT
#endif
#define HERTZMORPH_INTERFACE_VISIBLE
#else
#define HERTZMORPH_PLUGIN_EXPORT __attribute__((visibility("default")))
#define HERTZMORPH_INTERFACE_VISIBLE __attribute__((visibility("default")))
#endif

namespace hertzmorph::plugin {

// The prefix every mechanical contact-model plugin name carries (PFC's naming).
inline constexpr std::string_view kMechanicalPluginPrefix = "contactmodelmechanical3d";
// The major version of this interface; a host refuses a plugin with another major version.
inline constexpr int kInterfaceMajorVersion = 1;

// A property value (PFC's QVariant). Vectors are in local contact axes unless a property's
// documentation says otherwise.
using PropertyValue = std::variant<bool, long long, double, std::string, Eigen::Vector3d>;

inline const char* type_name(const PropertyValue& value) {
  switch (value.index()) {
    case 0: return "bool";
    case 1: return "integer";
    case 2: return "double";
    case 3: return "string";
    default: return "vector";
  }
}

struct LocalAxes {
  Eigen::Vector3d normal{1.0, 0.0, 0.0};   // from end 1 to end 2
  Eigen::Vector3d shear_s{0.0, 1.0, 0.0};
  Eigen::Vector3d shear_t{0.0, 0.0, 1.0};  // normal x shear_s
  // Local components of a global vector, and back.
  Eigen::Vector3d to_local(const Eigen::Vector3d& global) const {
    return {normal.dot(global), shear_s.dot(global), shear_t.dot(global)};
  }
  Eigen::Vector3d to_global(const Eigen::Vector3d& local) const {
    return local.x() * normal + local.y() * shear_s + local.z() * shear_t;
  }
};

// What the host knows of one end at the contact.
struct EndGeometry {
  // The end's two principal curvatures at the contact, 1/m (a ball: 1/R, 1/R; a facet: 0, 0).
  double principal_curvature[2] = {0.0, 0.0};
  // The contact point on this end's surface in the end's body frame (centre at the origin,
  // principal axes along x, y, z), m. Used when the model has a shape for this end.
  Eigen::Vector3d surface_point_body = Eigen::Vector3d::Zero();
  bool has_surface_point = false;
  // The contact's shear axes (shear_s, shear_t) in this end's body frame: needed by models that
  // use the orientation of the curvature (the `elliptic` convention).
  Eigen::Vector3d shear_s_body = Eigen::Vector3d::UnitX();
  Eigen::Vector3d shear_t_body = Eigen::Vector3d::UnitY();
  bool has_shear_axes = false;
};

// The state the host hands the model every step (PFC's ContactModelMechanicalState).
struct ContactState {
  double gap = 0.0;                                                          // m, < 0 overlap
  Eigen::Vector3d relative_translation_increment = Eigen::Vector3d::Zero();  // m, local axes
  Eigen::Vector3d relative_rotation_increment = Eigen::Vector3d::Zero();     // rad, local axes
  EndGeometry end1;
  EndGeometry end2;
  double effective_mass = 0.0;  // kg, m1 m2 / (m1 + m2) (Eq 18), for the dashpots
  bool energy_tracking = false;  // accumulate energies this step
  bool can_fail = true;          // false: no slip this step (PFC's canFail_, `model solve elastic`)
  bool activated = false;        // first step after the contact became active
};

struct EffectiveStiffness {
  double normal = 0.0;  // N/m
  double shear = 0.0;   // N/m
};

class HERTZMORPH_INTERFACE_VISIBLE ContactModelMechanical {
 public:
  // Identity.
  virtual std::string getName() const = 0;  // the model's short name, e.g. "hertzmorph"
  virtual int getMinorVersion() const = 0;

  // Allocation stays inside the plugin.
  virtual ContactModelMechanical* clone() const = 0;
  virtual void copy(const ContactModelMechanical& from) = 0;  // properties, not history
  virtual void destroy() = 0;

  // Properties: comma-separated names, addressed by 1-based index.
  virtual std::string getProperties() const = 0;
  virtual PropertyValue getProperty(unsigned index) const = 0;
  // Throws hertzmorph::InputError (a std::invalid_argument) on a bad value, leaving the model
  // unchanged. Returns true when the host must recompute its timestep.
  virtual bool setProperty(unsigned index, const PropertyValue& value) = 0;
  virtual bool getPropertyReadOnly(unsigned index) const = 0;
  // 1-based index of a property name, 0 if unknown.
  virtual unsigned getPropertyIndex(std::string_view name) const = 0;

  // Lifecycle.
  virtual bool validate(ContactState& state, double timestep) = 0;  // returns checkActivity(gap)
  virtual bool checkActivity(double gap) const = 0;
  // The largest gap at which the contact is active (PFC's activity distance, the model's rgap): a
  // host keeps a contact while its gap is below this (and its own detection margin).
  virtual double getActivityDistance() const = 0;
  virtual bool isSliding() const = 0;
  virtual bool forceDisplacementLaw(ContactState& state, double timestep) = 0;  // false if inactive
  // Hands old_model's state over to this model (see the lifecycle above); old_model is changed
  // (its shear force and energies are zeroed). Throws InputError for axes that are not orthonormal
  // or a model of another type, leaving both models unchanged.
  virtual void propagateStateInformation(ContactModelMechanical& old_model, const LocalAxes& old_axes,
                                         const LocalAxes& new_axes) = 0;
  // Sets the contact's force (local axes, normal > 0 compressive) at the current gap, as PFC's
  // setForce: the shear components become the shear history, and the normal one moves the
  // reference gap so that the law gives that normal force at this gap (models that cannot do
  // that throw InputError).
  virtual void setForce(const Eigen::Vector3d& local_force, double gap) = 0;
  virtual void resetForcesAndMoments() = 0;
  virtual bool isOKToDelete() const = 0;

  // Results, in local axes: force on end 2 (normal > 0 compressive) and extra moments
  // on each end (beyond the lever arm of the force, which the host adds). PFC 6+ models return
  // the total moment, lever arm included (they ask the contact for it); this interface keeps the
  // lever arm with the host, which knows the geometry (docs/model.md, D11).
  virtual Eigen::Vector3d getForce() const = 0;
  virtual Eigen::Vector3d getMomentOn1() const = 0;
  virtual Eigen::Vector3d getMomentOn2() const = 0;
  virtual EffectiveStiffness getEffectiveTranslationalStiffness() const = 0;
  virtual EffectiveStiffness getEffectiveRotationalStiffness() const = 0;

  // Energies: comma-separated names, 1-based index; storage exists only once tracking is on.
  virtual std::string getEnergies() const = 0;
  virtual double getEnergy(unsigned index) const = 0;
  virtual bool getEnergyAccumulate(unsigned index) const = 0;
  virtual void setEnergy(unsigned index, double value) = 0;

  // Save and restore the model's properties and history (a JSON text). restore throws
  // hertzmorph::InputError on a malformed or incompatible archive and leaves the model unchanged.
  virtual std::string archive() const = 0;
  virtual void restore(const std::string& archived) = 0;

 protected:
  ContactModelMechanical() = default;
  ContactModelMechanical(const ContactModelMechanical&) = default;
  ContactModelMechanical& operator=(const ContactModelMechanical&) = default;
  virtual ~ContactModelMechanical() = default;  // destroy() only
};

// Split a comma-separated list (getProperties, getEnergies) into names.
inline std::vector<std::string> split_names(const std::string& list) {
  std::vector<std::string> names;
  std::string current;
  for (char ch : list) {
    if (ch == ',') {
      names.push_back(current);
      current.clear();
    } else if (ch != ' ') {
      current.push_back(ch);
    }
  }
  if (!current.empty()) names.push_back(current);
  return names;
}

// The four C entry points every plugin exports (PFC's names).
extern "C" {
using GetNameFunction = const char* (*)();
using GetVersionFunction = int (*)();
using CreateInstanceFunction = void* (*)();
}
inline constexpr const char* kGetNameSymbol = "getName";
inline constexpr const char* kGetMajorVersionSymbol = "getMajorVersion";
inline constexpr const char* kGetMinorVersionSymbol = "getMinorVersion";
inline constexpr const char* kCreateInstanceSymbol = "createInstance";

}  // namespace hertzmorph::plugin
