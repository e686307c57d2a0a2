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

namespace hertzmorph::plugin {

inline constexpr int kModelMinorVersion = 0;
// 2: dashpot_mode in PFC's numbering, shear_combination (an archive of version 1 is read with its
// dashpot_mode 0, 1 as PFC's 2, 3).
inline constexpr int kArchiveVersion = 2;

// How the two ends' shear moduli and Poisson ratios combine for Eq 21.
enum class ShearCombination { mean, pfc };

// Settable properties. Invariant: every field holds a value accepted by setProperty.
struct ModelProperties {
  Convention convention = Convention::paper;
  ElasticMaterial material[2] = {{0.0, 0.0}, {0.0, 0.0}};  // unset until the host sets them
  double friction = 0.0;
  double normal_damping_ratio = 0.0;
  double shear_damping_ratio = 0.0;
  // PFC Hertz's dp_mode: 0 full dashpots; 1 the normal dashpot never makes F_n < 0; 2 no shear
  // dashpot while slipping; 3 both (1 and 2). The article's model is 2 (the default).
  long long dashpot_mode = 2;
  ShearCombination shear_combination = ShearCombination::mean;  // mean: Eq 22; pfc: PFC Hertz's rule
  double reference_gap = 0.0;  // m; active while gap <= reference_gap
  ShapeParameters shape[2] = {{1.0, 1.0, 0.0}, {1.0, 1.0, 0.0}};  // D_e = 0: no shape
};

// Coefficients derived from the properties by validate().
struct DerivedCoefficients {
  bool current = false;
  double effective_modulus = 0.0;  // E_e, Eq 14
  EffectiveShear shear{0.0, 0.0};  // G_e, nu_e, Eq 22
  double shear_stiffness_prefactor = 0.0;  // Eq 21's material part
  double normal_timestep_factor = 1.0, shear_timestep_factor = 1.0;  // dashpot_timestep_factor(beta)
  struct End {
    bool has_shape = false;
    bool is_sphere = false;
    double sphere_curvature_sum = 0.0;  // 2/R for a sphere
    SemiAxes axes{0.0, 0.0, 0.0};
  } end[2];
};

// The contact's results of the last step (read-only properties).
struct ContactResults {
  double overlap = 0.0;
  double effective_radius = 0.0;  // R_m, Eq 13
  double hertz_force = 0.0;       // Eq 15
  double normal_dashpot_force = 0.0;
  double normal_stiffness = 0.0;  // Eq 18
  double shear_stiffness = 0.0;   // Eq 21
  Eigen::Vector2d shear_force = Eigen::Vector2d::Zero();  // elastic, Eq 23: the history
  Eigen::Vector2d shear_dashpot_force = Eigen::Vector2d::Zero();
  bool slipping = false;
  double eccentricity_squared = -1.0;  // `elliptic`: the contact ellipse's e^2 (a warm start), else -1
  EffectiveStiffness timestep_stiffness;  // for the host's critical timestep, see force_law.h
};

struct ContactEnergies {
  double strain = 0.0;   // instantaneous
  double slip = 0.0;     // accumulated
  double dashpot = 0.0;  // accumulated
};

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
  void update_derived();
  double curvature_sum(int end, const EndGeometry& geometry) const;
  Eigen::Matrix2d curvature_tensor(int end, const EndGeometry& geometry) const;

  ModelProperties properties_;
  DerivedCoefficients derived_;
  ContactResults results_;
  std::unique_ptr<ContactEnergies> energies_;  // allocated when energy tracking is first on
};

}  // namespace hertzmorph::plugin
