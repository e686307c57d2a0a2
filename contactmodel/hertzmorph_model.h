// The hertzmorph contact model: the article's shape-aware Hertz-Mindlin law behind the
// PFC-style plugin surface. A thin adapter: it checks and stores properties, keeps the
// contact's history (shear force, slip, energies) and calls the pure functions of
// include/hertzmorph/force_law.h. It knows nothing about bodies or time loops.
#pragma once

#include <memory>

#include "hertzmorph/contact_model_mechanical.h"
#include "hertzmorph/elliptic_hertz.h"
#include "hertzmorph/ellipsoid.h"
#include "hertzmorph/force_law.h"
#include "hertzmorph/material.h"
#include "hertzmorph_law.h"

namespace hertzmorph::plugin {

inline constexpr int kModelMinorVersion = 0;
// 2: dashpot_mode in PFC's numbering, shear_combination (an archive of version 1 is read with its
// dashpot_mode 0, 1 as PFC's 2, 3).
inline constexpr int kArchiveVersion = 2;

// Cache-line aligned (also on the heap, through C++17's aligned new): the host may run the law of
// different contacts on different threads, and two models sharing a line would slow both.
class alignas(64) HertzMorphModel final : public ContactModelMechanical {
 public:
  HertzMorphModel() = default;

  std::string getName() const override { return "hertzmorph"; }
  int getMinorVersion() const override { return kModelMinorVersion; }

  ContactModelMechanical* clone() const override { return new HertzMorphModel(); }
  void copy(const ContactModelMechanical& from) override;
  void destroy() override { delete this; }

  std::string getProperties() const override;
  PropertyValue getProperty(unsigned index) const override;
  bool setProperty(unsigned index, const PropertyValue& value) override;
  bool getPropertyReadOnly(unsigned index) const override;
  unsigned getPropertyIndex(std::string_view name) const override;

  bool validate(ContactState& state, double timestep) override;
  bool checkActivity(double gap) const override { return gap <= properties_.reference_gap; }
  double getActivityDistance() const override { return properties_.reference_gap; }
  bool isSliding() const override { return results_.slipping; }
  bool forceDisplacementLaw(ContactState& state, double timestep) override;
  void propagateStateInformation(ContactModelMechanical& old_model, const LocalAxes& old_axes,
                                 const LocalAxes& new_axes) override;
  void setForce(const Eigen::Vector3d& local_force, double gap) override;
  void resetForcesAndMoments() override;
  bool isOKToDelete() const override { return true; }

  Eigen::Vector3d getForce() const override;
  Eigen::Vector3d getMomentOn1() const override { return Eigen::Vector3d::Zero(); }
  Eigen::Vector3d getMomentOn2() const override { return Eigen::Vector3d::Zero(); }
  EffectiveStiffness getEffectiveTranslationalStiffness() const override;
  EffectiveStiffness getEffectiveRotationalStiffness() const override { return {}; }

  std::string getEnergies() const override { return "strain,slip,dashpot"; }
  double getEnergy(unsigned index) const override;
  bool getEnergyAccumulate(unsigned index) const override;
  void setEnergy(unsigned index, double value) override;

  std::string archive() const override;
  void restore(const std::string& archived) override;

  const ModelProperties& properties() const { return properties_; }
  const ContactResults& results() const { return results_; }

 private:
  ~HertzMorphModel() override = default;
  friend class HertzMorphBatchLaw;  // reads the properties, moves the state in and out of its arrays
  void update_derived();
  Eigen::Matrix2d curvature_tensor(int end, const EndGeometry& geometry) const;

  ModelProperties properties_;
  LawCoefficients derived_;       // from properties_ while derived_current_
  bool derived_current_ = false;
  ContactResults results_;
  std::unique_ptr<ContactEnergies> energies_;  // allocated when energy tracking is first on
};

}  // namespace hertzmorph::plugin
