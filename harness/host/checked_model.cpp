// The checked boundary (host/checked_model.h): every call into a loaded plugin's model guarded, its
// exceptions named by plugin and call, its results checked for finite, bounded values.
#include "host/checked_model.h"

#include <cmath>
#include <fmt/format.h>
#include <string>
#include <utility>

#include "hertzmorph/input_error.h"
#include "host/plugin_library.h"

namespace hertzmorph::host {

nlohmann::json PluginIdentity::to_json() const {
  return {{"path", path}, {"name", name}, {"version", fmt::format("{}.{}", major_version, minor_version)}, {"hash", hash}};
}

std::string PluginIdentity::label() const { return "contact-model plugin " + name + " (" + path + ")"; }

namespace {

// Runs one plugin call: InputError passes, anything else becomes a PluginCallError naming the
// plugin and the call.
template <typename Call>
auto guarded(const std::string& label, const char* call, Call&& body) -> decltype(body()) {
  try {
    return body();
  } catch (const InputError&) {
    throw;
  } catch (const PluginCallError&) {
    throw;  // from a nested checked model (propagateStateInformation, copy)
  } catch (const std::exception& e) {
    throw PluginCallError(label + ": " + call + " threw " + e.what());
  } catch (...) {
    throw PluginCallError(label + ": " + call + " threw an exception that is not a std::exception");
  }
}

[[noreturn]] void refuse_value(const std::string& label, const char* call, const std::string& what, double value,
                               const std::string& limit) {
  throw PluginCallError(label + ": " + call + " returned " + what + " = " + format_number(value) + " (" + limit +
                        "); the plugin is broken or was given a state it cannot handle");
}

void check_bounded(const std::string& label, const char* call, const char* what, double value, double max,
                   const char* unit) {
  if (!std::isfinite(value)) refuse_value(label, call, what, value, "not a finite number");
  if (std::abs(value) > max) refuse_value(label, call, what, value, fmt::format("|value| above {:g} {}", max, unit));
}

void check_vector(const std::string& label, const char* call, const Eigen::Vector3d& v, double max, const char* unit) {
  static const char* component[] = {"x (normal)", "y (shear s)", "z (shear t)"};
  for (int k = 0; k < 3; ++k) check_bounded(label, call, component[k], v[k], max, unit);
}

void check_stiffness(const std::string& label, const char* call, const plugin::EffectiveStiffness& k) {
  for (const auto& [what, value] : {std::pair{"normal", k.normal}, std::pair{"shear", k.shear}}) {
    check_bounded(label, call, what, value, kMaxPluginStiffness, "");
    if (value < 0.0) refuse_value(label, call, what, value, "negative stiffness");
  }
}

}  // namespace

CheckedModel::CheckedModel(plugin::ContactModelMechanical* inner, std::shared_ptr<const std::string> label,
                           const plugin::BatchLaw* batch_law)
    : inner_(inner), label_(std::move(label)), batch_law_(batch_law) {}

const plugin::BatchLaw* batch_law_of(const plugin::ContactModelMechanical& model) {
  const auto* checked = dynamic_cast<const CheckedModel*>(&model);
  return checked != nullptr ? checked->batch_law() : nullptr;
}
const plugin::ContactModelMechanical& unchecked(const plugin::ContactModelMechanical& model) {
  const auto* checked = dynamic_cast<const CheckedModel*>(&model);
  return checked != nullptr ? checked->inner() : model;
}
std::string label_of(const plugin::ContactModelMechanical& model) {
  const auto* checked = dynamic_cast<const CheckedModel*>(&model);
  return checked != nullptr ? checked->label() : "contact model '" + model.getName() + "'";
}
plugin::ContactModelMechanical& unchecked(plugin::ContactModelMechanical& model) {
  auto* checked = dynamic_cast<CheckedModel*>(&model);
  return checked != nullptr ? checked->inner() : model;
}

CheckedModel::~CheckedModel() {
  try {
    inner_->destroy();
  } catch (...) {  // a destructor must not throw; the model is lost either way
  }
}

const plugin::ContactModelMechanical& CheckedModel::unwrap(const plugin::ContactModelMechanical& other) {
  const auto* checked = dynamic_cast<const CheckedModel*>(&other);
  return checked != nullptr ? *checked->inner_ : other;
}
plugin::ContactModelMechanical& CheckedModel::unwrap(plugin::ContactModelMechanical& other) {
  auto* checked = dynamic_cast<CheckedModel*>(&other);
  return checked != nullptr ? *checked->inner_ : other;
}

std::string CheckedModel::getName() const {
  return guarded(*label_, "getName()", [&] { return inner_->getName(); });
}
int CheckedModel::getMinorVersion() const {
  return guarded(*label_, "getMinorVersion()", [&] { return inner_->getMinorVersion(); });
}
plugin::ContactModelMechanical* CheckedModel::clone() const {
  plugin::ContactModelMechanical* made = guarded(*label_, "clone()", [&] { return inner_->clone(); });
  if (made == nullptr) throw PluginCallError(*label_ + ": clone() returned null");
  return new CheckedModel(made, label_, batch_law_);
}
void CheckedModel::copy(const plugin::ContactModelMechanical& from) {
  guarded(*label_, "copy()", [&] { inner_->copy(unwrap(from)); });
}
void CheckedModel::destroy() { delete this; }
std::string CheckedModel::getProperties() const {
  return guarded(*label_, "getProperties()", [&] { return inner_->getProperties(); });
}
plugin::PropertyValue CheckedModel::getProperty(unsigned index) const {
  plugin::PropertyValue value = guarded(*label_, "getProperty()", [&] { return inner_->getProperty(index); });
  // A number the host reads as a result (normal_force, effective_radius, ...) must be finite.
  if (const double* number = std::get_if<double>(&value); number != nullptr && !std::isfinite(*number))
    refuse_value(*label_, "getProperty()", fmt::format("property {}", index), *number, "not a finite number");
  if (const Eigen::Vector3d* vector = std::get_if<Eigen::Vector3d>(&value); vector != nullptr && !vector->allFinite())
    refuse_value(*label_, "getProperty()", fmt::format("property {}", index), vector->squaredNorm(), "not finite");
  return value;
}
bool CheckedModel::setProperty(unsigned index, const plugin::PropertyValue& value) {
  return guarded(*label_, "setProperty()", [&] { return inner_->setProperty(index, value); });
}
bool CheckedModel::getPropertyReadOnly(unsigned index) const {
  return guarded(*label_, "getPropertyReadOnly()", [&] { return inner_->getPropertyReadOnly(index); });
}
unsigned CheckedModel::getPropertyIndex(std::string_view name) const {
  return guarded(*label_, "getPropertyIndex()", [&] { return inner_->getPropertyIndex(name); });
}
bool CheckedModel::validate(plugin::ContactState& state, double timestep) {
  return guarded(*label_, "validate()", [&] { return inner_->validate(state, timestep); });
}
bool CheckedModel::checkActivity(double gap) const {
  return guarded(*label_, "checkActivity()", [&] { return inner_->checkActivity(gap); });
}
double CheckedModel::getActivityDistance() const {
  const double d = guarded(*label_, "getActivityDistance()", [&] { return inner_->getActivityDistance(); });
  check_bounded(*label_, "getActivityDistance()", "the activity distance", d, kMaxPluginActivityDistance, "m");
  if (d < 0.0) refuse_value(*label_, "getActivityDistance()", "the activity distance", d, "negative");
  return d;
}
bool CheckedModel::isSliding() const {
  return guarded(*label_, "isSliding()", [&] { return inner_->isSliding(); });
}
bool CheckedModel::forceDisplacementLaw(plugin::ContactState& state, double timestep) {
  return guarded(*label_, "forceDisplacementLaw()", [&] { return inner_->forceDisplacementLaw(state, timestep); });
}
void CheckedModel::propagateStateInformation(plugin::ContactModelMechanical& old_model, const plugin::LocalAxes& old_axes,
                                             const plugin::LocalAxes& new_axes) {
  guarded(*label_, "propagateStateInformation()",
          [&] { inner_->propagateStateInformation(unwrap(old_model), old_axes, new_axes); });
}
void CheckedModel::setForce(const Eigen::Vector3d& local_force, double gap) {
  guarded(*label_, "setForce()", [&] { inner_->setForce(local_force, gap); });
}
void CheckedModel::resetForcesAndMoments() {
  guarded(*label_, "resetForcesAndMoments()", [&] { inner_->resetForcesAndMoments(); });
}
bool CheckedModel::isOKToDelete() const {
  return guarded(*label_, "isOKToDelete()", [&] { return inner_->isOKToDelete(); });
}
Eigen::Vector3d CheckedModel::getForce() const {
  const Eigen::Vector3d f = guarded(*label_, "getForce()", [&] { return inner_->getForce(); });
  check_vector(*label_, "getForce()", f, kMaxPluginForce, "N");
  return f;
}
Eigen::Vector3d CheckedModel::getMomentOn1() const {
  const Eigen::Vector3d m = guarded(*label_, "getMomentOn1()", [&] { return inner_->getMomentOn1(); });
  check_vector(*label_, "getMomentOn1()", m, kMaxPluginMoment, "N m");
  return m;
}
Eigen::Vector3d CheckedModel::getMomentOn2() const {
  const Eigen::Vector3d m = guarded(*label_, "getMomentOn2()", [&] { return inner_->getMomentOn2(); });
  check_vector(*label_, "getMomentOn2()", m, kMaxPluginMoment, "N m");
  return m;
}
plugin::EffectiveStiffness CheckedModel::getEffectiveTranslationalStiffness() const {
  const auto k = guarded(*label_, "getEffectiveTranslationalStiffness()",
                         [&] { return inner_->getEffectiveTranslationalStiffness(); });
  check_stiffness(*label_, "getEffectiveTranslationalStiffness()", k);
  return k;
}
plugin::EffectiveStiffness CheckedModel::getEffectiveRotationalStiffness() const {
  const auto k =
      guarded(*label_, "getEffectiveRotationalStiffness()", [&] { return inner_->getEffectiveRotationalStiffness(); });
  check_stiffness(*label_, "getEffectiveRotationalStiffness()", k);
  return k;
}
std::string CheckedModel::getEnergies() const {
  return guarded(*label_, "getEnergies()", [&] { return inner_->getEnergies(); });
}
double CheckedModel::getEnergy(unsigned index) const {
  const double e = guarded(*label_, "getEnergy()", [&] { return inner_->getEnergy(index); });
  check_bounded(*label_, "getEnergy()", fmt::format("energy {}", index).c_str(), e, kMaxPluginEnergy, "J");
  return e;
}
bool CheckedModel::getEnergyAccumulate(unsigned index) const {
  return guarded(*label_, "getEnergyAccumulate()", [&] { return inner_->getEnergyAccumulate(index); });
}
void CheckedModel::setEnergy(unsigned index, double value) {
  guarded(*label_, "setEnergy()", [&] { inner_->setEnergy(index, value); });
}
std::string CheckedModel::archive() const {
  return guarded(*label_, "archive()", [&] { return inner_->archive(); });
}
void CheckedModel::restore(const std::string& archived) {
  guarded(*label_, "restore()", [&] { inner_->restore(archived); });
}

}  // namespace hertzmorph::host
