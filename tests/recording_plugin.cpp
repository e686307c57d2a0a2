// A contact-model plugin for the host's lifecycle test: the project's model behind a wrapper that
// records every lifecycle call (clone, copy, setProperty, validate, forceDisplacementLaw,
// propagateStateInformation, resetForcesAndMoments, isOKToDelete, destroy) in one log, which the
// test reads through an extra entry point. Its setProperty always asks for a validate (returns
// true), so that the host's "validate after a property change that asks for it" is seen.
#include <string>
#include <vector>

#include "hertzmorph/contact_model_mechanical.h"
#include "hertzmorph_model.h"

namespace {

using namespace hertzmorph::plugin;

std::vector<std::string>& log() {
  static std::vector<std::string> calls;
  return calls;
}

class RecordingModel final : public ContactModelMechanical {
 public:
  explicit RecordingModel(ContactModelMechanical* inner) : inner_(inner) {}

  std::string getName() const override { return "recording"; }
  int getMinorVersion() const override { return 0; }
  ContactModelMechanical* clone() const override {
    log().push_back("clone");
    return new RecordingModel(inner_->clone());
  }
  void copy(const ContactModelMechanical& from) override {
    log().push_back("copy");
    inner_->copy(*static_cast<const RecordingModel&>(from).inner_);
  }
  void destroy() override {
    log().push_back("destroy");
    delete this;
  }
  std::string getProperties() const override { return inner_->getProperties(); }
  PropertyValue getProperty(unsigned index) const override { return inner_->getProperty(index); }
  bool setProperty(unsigned index, const PropertyValue& value) override {
    log().push_back("setProperty");
    inner_->setProperty(index, value);
    return true;
  }
  bool getPropertyReadOnly(unsigned index) const override { return inner_->getPropertyReadOnly(index); }
  unsigned getPropertyIndex(std::string_view name) const override { return inner_->getPropertyIndex(name); }
  bool validate(ContactState& state, double timestep) override {
    log().push_back("validate");
    return inner_->validate(state, timestep);
  }
  bool checkActivity(double gap) const override { return inner_->checkActivity(gap); }
  double getActivityDistance() const override { return inner_->getActivityDistance(); }
  bool isSliding() const override { return inner_->isSliding(); }
  bool forceDisplacementLaw(ContactState& state, double timestep) override {
    log().push_back("forceDisplacementLaw");
    return inner_->forceDisplacementLaw(state, timestep);
  }
  void propagateStateInformation(ContactModelMechanical& old_model, const LocalAxes& old_axes,
                                 const LocalAxes& new_axes) override {
    log().push_back("propagateStateInformation");
    inner_->propagateStateInformation(*static_cast<RecordingModel&>(old_model).inner_, old_axes, new_axes);
  }
  void setForce(const Eigen::Vector3d& force, double gap) override { inner_->setForce(force, gap); }
  void resetForcesAndMoments() override {
    log().push_back("resetForcesAndMoments");
    inner_->resetForcesAndMoments();
  }
  bool isOKToDelete() const override {
    log().push_back("isOKToDelete");
    return inner_->isOKToDelete();
  }
  Eigen::Vector3d getForce() const override { return inner_->getForce(); }
  Eigen::Vector3d getMomentOn1() const override { return inner_->getMomentOn1(); }
  Eigen::Vector3d getMomentOn2() const override { return inner_->getMomentOn2(); }
  EffectiveStiffness getEffectiveTranslationalStiffness() const override {
    return inner_->getEffectiveTranslationalStiffness();
  }
  EffectiveStiffness getEffectiveRotationalStiffness() const override { return inner_->getEffectiveRotationalStiffness(); }
  std::string getEnergies() const override { return inner_->getEnergies(); }
  double getEnergy(unsigned index) const override { return inner_->getEnergy(index); }
  bool getEnergyAccumulate(unsigned index) const override { return inner_->getEnergyAccumulate(index); }
  void setEnergy(unsigned index, double value) override { inner_->setEnergy(index, value); }
  std::string archive() const override { return inner_->archive(); }
  void restore(const std::string& archived) override { inner_->restore(archived); }

 private:
  ~RecordingModel() override { inner_->destroy(); }
  ContactModelMechanical* inner_;
};

}  // namespace

extern "C" {
HERTZMORPH_PLUGIN_EXPORT const char* getName() { return "contactmodelmechanical3drecording"; }
HERTZMORPH_PLUGIN_EXPORT int getMajorVersion() { return kInterfaceMajorVersion; }
HERTZMORPH_PLUGIN_EXPORT int getMinorVersion() { return 0; }
HERTZMORPH_PLUGIN_EXPORT void* createInstance() {
  ContactModelMechanical* model = new RecordingModel(new HertzMorphModel());
  return model;
}
// The calls recorded since the last clear, comma-separated; the pointer lives until the next call.
HERTZMORPH_PLUGIN_EXPORT const char* recordedCalls() {
  static std::string joined;
  joined.clear();
  for (const std::string& call : log()) joined += (joined.empty() ? "" : ",") + call;
  return joined.c_str();
}
HERTZMORPH_PLUGIN_EXPORT void clearRecordedCalls() { log().clear(); }
}
