// A hostile contact-model plugin for the host's boundary tests (test_reliability, cli.plugin_*,
// fuzz_plugin_boundary): the project's model behind a wrapper that misbehaves on command. The
// command is the environment variable HERTZMORPH_HOSTILE, read at every call:
//   (unset or "")   behave as the project's model
//   throw_int       forceDisplacementLaw throws an int (not a std::exception)
//   throw_std       forceDisplacementLaw throws std::runtime_error
//   nan_force       getForce returns NaN in the normal component
//   huge_force      getForce returns 1e300 N in the normal component
//   nan_energy      getEnergy returns NaN
//   huge_moment     getMomentOn2 returns 1e300 N m
//   negative_stiffness  getEffectiveTranslationalStiffness returns a normal stiffness of -1 N/m
//   null_clone      clone returns null
//   throw_create    createInstance throws an int
// The extra entry point hostileSetMode sets the mode from inside a process (the fuzzer), taking
// precedence over the environment once called.
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>

#include "hertzmorph/contact_model_mechanical.h"
#include "hertzmorph_model.h"

namespace {

using namespace hertzmorph::plugin;

std::string& forced_mode() {
  static std::string mode;
  return mode;
}
bool& mode_forced() {
  static bool forced = false;
  return forced;
}

std::string mode() {
  if (mode_forced()) return forced_mode();
  const char* value = std::getenv("HERTZMORPH_HOSTILE");
  return value != nullptr ? value : "";
}

class HostileModel final : public ContactModelMechanical {
 public:
  explicit HostileModel(ContactModelMechanical* inner) : inner_(inner) {}

  std::string getName() const override { return "hostile"; }
  int getMinorVersion() const override { return 0; }
  ContactModelMechanical* clone() const override {
    if (mode() == "null_clone") return nullptr;
    return new HostileModel(inner_->clone());
  }
  void copy(const ContactModelMechanical& from) override {
    inner_->copy(*static_cast<const HostileModel&>(from).inner_);
  }
  void destroy() override { delete this; }
  std::string getProperties() const override { return inner_->getProperties(); }
  PropertyValue getProperty(unsigned index) const override { return inner_->getProperty(index); }
  bool setProperty(unsigned index, const PropertyValue& value) override { return inner_->setProperty(index, value); }
  bool getPropertyReadOnly(unsigned index) const override { return inner_->getPropertyReadOnly(index); }
  unsigned getPropertyIndex(std::string_view name) const override { return inner_->getPropertyIndex(name); }
  bool validate(ContactState& state, double timestep) override { return inner_->validate(state, timestep); }
  bool checkActivity(double gap) const override { return inner_->checkActivity(gap); }
  double getActivityDistance() const override { return inner_->getActivityDistance(); }
  bool isSliding() const override { return inner_->isSliding(); }
  bool forceDisplacementLaw(ContactState& state, double timestep) override {
    const std::string m = mode();
    if (m == "throw_int") throw 42;
    if (m == "throw_std") throw std::runtime_error("hostile plugin: forceDisplacementLaw failed on purpose");
    return inner_->forceDisplacementLaw(state, timestep);
  }
  void propagateStateInformation(ContactModelMechanical& old_model, const LocalAxes& old_axes,
                                 const LocalAxes& new_axes) override {
    inner_->propagateStateInformation(*static_cast<HostileModel&>(old_model).inner_, old_axes, new_axes);
  }
  void setForce(const Eigen::Vector3d& force, double gap) override { inner_->setForce(force, gap); }
  void resetForcesAndMoments() override { inner_->resetForcesAndMoments(); }
  bool isOKToDelete() const override { return inner_->isOKToDelete(); }
  Eigen::Vector3d getForce() const override {
    Eigen::Vector3d f = inner_->getForce();
    const std::string m = mode();
    if (m == "nan_force") f.x() = std::numeric_limits<double>::quiet_NaN();
    if (m == "huge_force") f.x() = 1e300;
    return f;
  }
  Eigen::Vector3d getMomentOn1() const override { return inner_->getMomentOn1(); }
  Eigen::Vector3d getMomentOn2() const override {
    Eigen::Vector3d moment = inner_->getMomentOn2();
    if (mode() == "huge_moment") moment.y() = 1e300;
    return moment;
  }
  EffectiveStiffness getEffectiveTranslationalStiffness() const override {
    EffectiveStiffness k = inner_->getEffectiveTranslationalStiffness();
    if (mode() == "negative_stiffness") k.normal = -1.0;
    return k;
  }
  EffectiveStiffness getEffectiveRotationalStiffness() const override { return inner_->getEffectiveRotationalStiffness(); }
  std::string getEnergies() const override { return inner_->getEnergies(); }
  double getEnergy(unsigned index) const override {
    if (mode() == "nan_energy") return std::numeric_limits<double>::quiet_NaN();
    return inner_->getEnergy(index);
  }
  bool getEnergyAccumulate(unsigned index) const override { return inner_->getEnergyAccumulate(index); }
  void setEnergy(unsigned index, double value) override { inner_->setEnergy(index, value); }
  std::string archive() const override { return inner_->archive(); }
  void restore(const std::string& archived) override { inner_->restore(archived); }

 private:
  ~HostileModel() override { inner_->destroy(); }
  ContactModelMechanical* inner_;
};

}  // namespace

extern "C" {
HERTZMORPH_PLUGIN_EXPORT const char* getName() { return "contactmodelmechanical3dhostile"; }
HERTZMORPH_PLUGIN_EXPORT int getMajorVersion() { return kInterfaceMajorVersion; }
HERTZMORPH_PLUGIN_EXPORT int getMinorVersion() { return 0; }
HERTZMORPH_PLUGIN_EXPORT void* createInstance() {
  if (mode() == "throw_create") throw 7;
  ContactModelMechanical* model = new HostileModel(new HertzMorphModel());
  return model;
}
HERTZMORPH_PLUGIN_EXPORT void hostileSetMode(const char* value) {
  mode_forced() = true;
  forced_mode() = value != nullptr ? value : "";
}
}
