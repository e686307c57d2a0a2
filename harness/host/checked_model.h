// The plugin boundary, checked: a contact model from a loaded plugin behind a wrapper that
// catches everything the plugin throws and checks every value it returns, as the engine checks
// its own. The host hands the engine a checked prototype (PluginLibrary::create_checked_instance);
// host::make_contact_model clones it, and the clone of a CheckedModel is a CheckedModel, so every
// contact's model is checked without the engine knowing.
//
// At the boundary:
//   - hertzmorph::InputError passes through unchanged: it is the interface's way of refusing a
//     value (a property out of range, a state the model cannot take), which the host reports as bad
//     input (exit 2);
//   - any other std::exception, and anything thrown that is not a std::exception, becomes a
//     PluginCallError naming the plugin (name and path), the call and what was thrown;
//   - a returned force, moment, stiffness, energy or activity distance that is not finite or is
//     beyond the limits below becomes a PluginCallError naming the plugin, the call, the value and
//     the limit; clone() and createInstance() must not return null.
// A run that meets a PluginCallError breaks: the harness exits 1 with its message.
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "hertzmorph/batch_law.h"
#include "hertzmorph/contact_model_mechanical.h"
#include "hertzmorph/run_error.h"

namespace hertzmorph::host {

// A plugin call that threw something other than an InputError, or returned a value the host
// refuses.
class PluginCallError : public RunError {
 public:
  using RunError::RunError;
};

// Limits on returned values: far beyond any contact the engine accepts (Young's modulus, sizes and
// the 10 % overlap limit bound a Hertz force well below 1e24 N), so a value above one is a broken
// plugin, not physics.
inline constexpr double kMaxPluginForce = 1e24;      // N, each component of getForce
inline constexpr double kMaxPluginMoment = 1e24;     // N m, each component
inline constexpr double kMaxPluginStiffness = 1e30;  // N/m (translational) or N m/rad (rotational), >= 0
inline constexpr double kMaxPluginEnergy = 1e30;     // J, |energy|
inline constexpr double kMaxPluginActivityDistance = 1e3;  // m, >= 0

// Who the plugin is: recorded in every summary and compared on resume.
struct PluginIdentity {
  std::string path;  // absolute
  std::string name;  // its getName()
  int major_version = 0, minor_version = 0;
  std::string hash;  // FNV-1a 64 of the library file, 16 hex digits
  nlohmann::json to_json() const;
  std::string label() const;  // "contact-model plugin NAME (PATH)" for messages
};

class CheckedModel final : public plugin::ContactModelMechanical {
 public:
  // Takes ownership of `inner` (freed with its destroy()). `label` names the plugin in messages;
  // `batch_law`: the plugin's batch law (nullptr: it has none), handed on to every clone.
  CheckedModel(plugin::ContactModelMechanical* inner, std::shared_ptr<const std::string> label,
               const plugin::BatchLaw* batch_law = nullptr);

  const plugin::ContactModelMechanical& inner() const { return *inner_; }
  plugin::ContactModelMechanical& inner() { return *inner_; }
  const plugin::BatchLaw* batch_law() const { return batch_law_; }
  const std::string& label() const { return *label_; }

  std::string getName() const override;
  int getMinorVersion() const override;
  plugin::ContactModelMechanical* clone() const override;
  void copy(const plugin::ContactModelMechanical& from) override;
  void destroy() override;
  std::string getProperties() const override;
  plugin::PropertyValue getProperty(unsigned index) const override;
  bool setProperty(unsigned index, const plugin::PropertyValue& value) override;
  bool getPropertyReadOnly(unsigned index) const override;
  unsigned getPropertyIndex(std::string_view name) const override;
  bool validate(plugin::ContactState& state, double timestep) override;
  bool checkActivity(double gap) const override;
  double getActivityDistance() const override;
  bool isSliding() const override;
  bool forceDisplacementLaw(plugin::ContactState& state, double timestep) override;
  void propagateStateInformation(plugin::ContactModelMechanical& old_model, const plugin::LocalAxes& old_axes,
                                 const plugin::LocalAxes& new_axes) override;
  void setForce(const Eigen::Vector3d& local_force, double gap) override;
  void resetForcesAndMoments() override;
  bool isOKToDelete() const override;
  Eigen::Vector3d getForce() const override;
  Eigen::Vector3d getMomentOn1() const override;
  Eigen::Vector3d getMomentOn2() const override;
  plugin::EffectiveStiffness getEffectiveTranslationalStiffness() const override;
  plugin::EffectiveStiffness getEffectiveRotationalStiffness() const override;
  std::string getEnergies() const override;
  double getEnergy(unsigned index) const override;
  bool getEnergyAccumulate(unsigned index) const override;
  void setEnergy(unsigned index, double value) override;
  std::string archive() const override;
  void restore(const std::string& archived) override;

 private:
  ~CheckedModel() override;
  // The model behind `other`: a CheckedModel's inner model, else `other` itself.
  static const plugin::ContactModelMechanical& unwrap(const plugin::ContactModelMechanical& other);
  static plugin::ContactModelMechanical& unwrap(plugin::ContactModelMechanical& other);

  plugin::ContactModelMechanical* inner_;
  std::shared_ptr<const std::string> label_;
  const plugin::BatchLaw* batch_law_ = nullptr;
};

// The batch law of the plugin a checked model came from (nullptr: none, or not a checked model),
// and the plugin's own model behind a checked one (the batch law's calls take that).
const plugin::BatchLaw* batch_law_of(const plugin::ContactModelMechanical& model);
const plugin::ContactModelMechanical& unchecked(const plugin::ContactModelMechanical& model);
plugin::ContactModelMechanical& unchecked(plugin::ContactModelMechanical& model);
// How messages name the plugin of a model: a checked model's label, else the model's name.
std::string label_of(const plugin::ContactModelMechanical& model);

}  // namespace hertzmorph::host
