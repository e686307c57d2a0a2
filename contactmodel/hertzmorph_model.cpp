#include "hertzmorph_model.h"

#include <array>
#include <cmath>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <utility>

#include "hertzmorph/input_error.h"
#include "hertzmorph/rotation.h"

namespace hertzmorph::plugin {
namespace {

// A number from a property value: double or integer; anything else is a type error.
double as_number(const char* name, const PropertyValue& value, const Range& range) {
  double number = 0.0;
  if (const auto* d = std::get_if<double>(&value)) {
    number = *d;
  } else if (const auto* i = std::get_if<long long>(&value)) {
    number = static_cast<double>(*i);
  } else {
    throw InputError(std::string(name) + " expects a number in " + range.to_string() + ", got a " + type_name(value));
  }
  return require(name, number, range);
}

const Range kReferenceGapRange = any_finite("m");
const Range kDiameterOrUnset = closed_closed(0.0, 1e3, "m (0 = no shape: use the host's curvatures)");

// An equivalent diameter: 0 (no shape) or a diameter Eq 5 accepts, so that validate cannot refuse
// a value setProperty took.
double as_diameter(const char* name, const PropertyValue& value) {
  const double diameter = as_number(name, value, kDiameterOrUnset);
  if (diameter != 0.0 && !equivalent_diameter_range().contains(diameter))
    throw InputError(std::string(name) + " = " + format_number(diameter) +
                     " is out of range; valid values are 0 (no shape: use the host's curvatures) or " +
                     equivalent_diameter_range().to_string());
  return diameter;
}

// The model's properties, one row each, in getProperties() order (1-based index = row + 1): the
// one place that says what a property is. `get` reads it from the properties and the last step's
// results; `set` (nullptr: read-only) checks a value and writes it into the properties; `timestep`
// is what setProperty returns (the host must recompute its timestep: the value changes a
// stiffness or a dashpot). getProperties, getPropertyIndex, get/setProperty, archive and restore
// are made from it.
struct PropertySpec {
  const char* name;
  PropertyValue (*get)(const ModelProperties&, const ContactResults&);
  void (*set)(ModelProperties&, const char* name, const PropertyValue&);
  bool timestep;
};

Eigen::Vector3d total_force(const ContactResults& r) {
  return {r.hertz_force + r.normal_dashpot_force, r.shear_force.x() + r.shear_dashpot_force.x(),
          r.shear_force.y() + r.shear_dashpot_force.y()};
}

using P = const ModelProperties&;
using R = const ContactResults&;
using W = ModelProperties&;
using V = const PropertyValue&;
using N = const char*;

const PropertySpec kProperties[] = {
    {"convention", [](P p, R) -> PropertyValue { return std::string(convention_name(p.convention)); },
     [](W p, N, V v) {
       const auto* text = std::get_if<std::string>(&v);
       if (text == nullptr)
         throw InputError(std::string("convention expects a string (one of ") + kConventionChoices + "), got a " +
                          type_name(v));
       const auto parsed = parse_convention(*text);
       if (!parsed) throw InputError("convention = '" + *text + "' is unknown; valid values are " + kConventionChoices);
       p.convention = *parsed;
     },
     true},
    {"young_modulus_1", [](P p, R) -> PropertyValue { return p.material[0].young_modulus; },
     [](W p, N n, V v) { p.material[0].young_modulus = as_number(n, v, young_modulus_range()); }, true},
    {"poisson_ratio_1", [](P p, R) -> PropertyValue { return p.material[0].poisson_ratio; },
     [](W p, N n, V v) { p.material[0].poisson_ratio = as_number(n, v, poisson_ratio_range()); }, true},
    {"young_modulus_2", [](P p, R) -> PropertyValue { return p.material[1].young_modulus; },
     [](W p, N n, V v) { p.material[1].young_modulus = as_number(n, v, young_modulus_range()); }, true},
    {"poisson_ratio_2", [](P p, R) -> PropertyValue { return p.material[1].poisson_ratio; },
     [](W p, N n, V v) { p.material[1].poisson_ratio = as_number(n, v, poisson_ratio_range()); }, true},
    {"friction", [](P p, R) -> PropertyValue { return p.friction; },
     [](W p, N n, V v) { p.friction = as_number(n, v, friction_range()); }, false},
    {"normal_damping_ratio", [](P p, R) -> PropertyValue { return p.normal_damping_ratio; },
     [](W p, N n, V v) { p.normal_damping_ratio = as_number(n, v, damping_ratio_range()); }, true},
    {"shear_damping_ratio", [](P p, R) -> PropertyValue { return p.shear_damping_ratio; },
     [](W p, N n, V v) { p.shear_damping_ratio = as_number(n, v, damping_ratio_range()); }, true},
    {"dashpot_mode", [](P p, R) -> PropertyValue { return p.dashpot_mode; },
     [](W p, N, V v) {
       const auto* mode = std::get_if<long long>(&v);
       if (mode == nullptr || *mode < 0 || *mode > 3)
         throw InputError("dashpot_mode expects an integer in [0, 3] (PFC's dp_mode: 0 full dashpots, 1 no tension "
                          "from the normal dashpot, 2 no shear dashpot while slipping, 3 both), got " +
                          (mode ? std::to_string(*mode) : std::string("a ") + type_name(v)));
       p.dashpot_mode = *mode;
     },
     true},
    {"reference_gap", [](P p, R) -> PropertyValue { return p.reference_gap; },
     [](W p, N n, V v) { p.reference_gap = as_number(n, v, kReferenceGapRange); }, false},
    {"aspect_ratio_1", [](P p, R) -> PropertyValue { return p.shape[0].aspect_ratio; },
     [](W p, N n, V v) { p.shape[0].aspect_ratio = as_number(n, v, aspect_ratio_range()); }, true},
    {"sphericity_1", [](P p, R) -> PropertyValue { return p.shape[0].sphericity_index; },
     [](W p, N n, V v) { p.shape[0].sphericity_index = as_number(n, v, sphericity_index_range()); }, true},
    {"equivalent_diameter_1", [](P p, R) -> PropertyValue { return p.shape[0].equivalent_diameter; },
     [](W p, N n, V v) { p.shape[0].equivalent_diameter = as_diameter(n, v); }, true},
    {"aspect_ratio_2", [](P p, R) -> PropertyValue { return p.shape[1].aspect_ratio; },
     [](W p, N n, V v) { p.shape[1].aspect_ratio = as_number(n, v, aspect_ratio_range()); }, true},
    {"sphericity_2", [](P p, R) -> PropertyValue { return p.shape[1].sphericity_index; },
     [](W p, N n, V v) { p.shape[1].sphericity_index = as_number(n, v, sphericity_index_range()); }, true},
    {"equivalent_diameter_2", [](P p, R) -> PropertyValue { return p.shape[1].equivalent_diameter; },
     [](W p, N n, V v) { p.shape[1].equivalent_diameter = as_diameter(n, v); }, true},
    {"shear_combination",
     [](P p, R) -> PropertyValue { return std::string(p.shear_combination == ShearCombination::mean ? "mean" : "pfc"); },
     [](W p, N, V v) {
       const auto* text = std::get_if<std::string>(&v);
       if (text == nullptr || (*text != "mean" && *text != "pfc"))
         throw InputError("shear_combination expects 'mean' (the article's Eq 22) or 'pfc' (PFC Hertz's rule), got " +
                          (text ? "'" + *text + "'" : std::string("a ") + type_name(v)));
       p.shear_combination = *text == "mean" ? ShearCombination::mean : ShearCombination::pfc;
     },
     true},
    // Read-only: the last step's results (local axes: normal, s, t; force on end 2, normal > 0 compressive).
    {"force", [](P, R r) -> PropertyValue { return total_force(r); }, nullptr, false},
    {"normal_force", [](P, R r) -> PropertyValue { return r.hertz_force + r.normal_dashpot_force; }, nullptr, false},
    {"hertz_force", [](P, R r) -> PropertyValue { return r.hertz_force; }, nullptr, false},
    {"normal_dashpot_force", [](P, R r) -> PropertyValue { return r.normal_dashpot_force; }, nullptr, false},
    {"shear_force", [](P, R r) -> PropertyValue { return Eigen::Vector3d(0.0, r.shear_force.x(), r.shear_force.y()); },
     nullptr, false},
    {"shear_dashpot_force",
     [](P, R r) -> PropertyValue { return Eigen::Vector3d(0.0, r.shear_dashpot_force.x(), r.shear_dashpot_force.y()); },
     nullptr, false},
    {"effective_radius", [](P, R r) -> PropertyValue { return r.effective_radius; }, nullptr, false},
    {"normal_stiffness", [](P, R r) -> PropertyValue { return r.normal_stiffness; }, nullptr, false},
    {"shear_stiffness", [](P, R r) -> PropertyValue { return r.shear_stiffness; }, nullptr, false},
    {"overlap", [](P, R r) -> PropertyValue { return r.overlap; }, nullptr, false},
    {"slip", [](P, R r) -> PropertyValue { return r.slipping; }, nullptr, false},
};
constexpr unsigned kPropertyCount = sizeof(kProperties) / sizeof(kProperties[0]);

const PropertySpec& spec(unsigned index) {
  if (index < 1 || index > kPropertyCount)
    throw InputError("property index " + std::to_string(index) + " is unknown; valid range is [1, " +
                     std::to_string(kPropertyCount) + "]");
  return kProperties[index - 1];
}

// 1-based index of a property by name (0 if none): for the few rows the archive's migration names.
unsigned index_of(std::string_view name) {
  for (unsigned i = 0; i < kPropertyCount; ++i)
    if (name == kProperties[i].name) return i + 1;
  return 0;
}

// Local axes handed to the model must be finite and orthonormal.
void check_axes(const char* which, const LocalAxes& axes) {
  const double tolerance = 1e-9;
  const bool ok = axes.normal.allFinite() && axes.shear_s.allFinite() && axes.shear_t.allFinite() &&
                  std::abs(axes.normal.squaredNorm() - 1.0) < tolerance &&
                  std::abs(axes.shear_s.squaredNorm() - 1.0) < tolerance &&
                  std::abs(axes.shear_t.squaredNorm() - 1.0) < tolerance &&
                  std::abs(axes.normal.dot(axes.shear_s)) < tolerance &&
                  std::abs(axes.normal.dot(axes.shear_t)) < tolerance && std::abs(axes.shear_s.dot(axes.shear_t)) < tolerance;
  if (!ok)
    throw InputError(std::string("propagateStateInformation: ") + which +
                     " are not finite orthonormal unit vectors; valid axes are orthonormal to within 1e-9");
}

}  // namespace

void HertzMorphModel::copy(const ContactModelMechanical& from) {
  const auto* other = dynamic_cast<const HertzMorphModel*>(&from);
  if (other == nullptr)
    throw InputError("copy: the source model is '" + from.getName() + "', expected 'hertzmorph'");
  properties_ = other->properties_;
  derived_current_ = false;
}

std::string HertzMorphModel::getProperties() const {
  std::string list;
  for (const PropertySpec& property : kProperties) {
    if (!list.empty()) list += ',';
    list += property.name;
  }
  return list;
}

unsigned HertzMorphModel::getPropertyIndex(std::string_view name) const { return index_of(name); }

bool HertzMorphModel::getPropertyReadOnly(unsigned index) const { return spec(index).set == nullptr; }

PropertyValue HertzMorphModel::getProperty(unsigned index) const { return spec(index).get(properties_, results_); }

bool HertzMorphModel::setProperty(unsigned index, const PropertyValue& value) {
  const PropertySpec& property = spec(index);
  if (property.set == nullptr) throw InputError(std::string(property.name) + " is read-only; it cannot be set");
  ModelProperties next = properties_;  // all checks happen on a copy: a throw leaves *this unchanged
  property.set(next, property.name, value);
  properties_ = next;
  derived_current_ = false;
  return property.timestep;
}

void HertzMorphModel::update_derived() {
  derived_ = derive_law_coefficients(properties_);
  derived_current_ = true;
}

bool HertzMorphModel::validate(ContactState& state, double /*timestep*/) {
  require("gap", state.gap, any_finite("m"));
  update_derived();
  return checkActivity(state.gap);
}

namespace {
// One end's curvature sum from what the host gave for it (hertzmorph_law.h).
double curvature_sum(const LawCoefficients::End& e, int end, const EndGeometry& geometry) {
  return end_curvature_sum(e, end, geometry.has_surface_point ? &geometry.surface_point_body : nullptr,
                           geometry.principal_curvature);
}
}  // namespace

// The end's curvature tensor in the contact's shear axes (s, t), for the `elliptic` convention:
// the ellipsoid's second fundamental form at the body-frame point; a sphere or an end without a
// shape (the host's principal curvatures, whose directions PFC does not give) is isotropic.
Eigen::Matrix2d HertzMorphModel::curvature_tensor(int end, const EndGeometry& geometry) const {
  const auto& e = derived_.end[end];
  const double sum = curvature_sum(e, end, geometry);  // checks the point or the host curvatures
  if (e.has_shape && !e.is_sphere) {
    if (!geometry.has_shear_axes || !geometry.shear_s_body.allFinite() || !geometry.shear_t_body.allFinite())
      throw InputError("end " + std::to_string(end + 1) +
                       ": the elliptic convention needs the contact's shear axes in the end's body frame");
    return elliptic::curvature_tensor(e.axes, geometry.surface_point_body, geometry.shear_s_body,
                                      geometry.shear_t_body);
  }
  return Eigen::Matrix2d::Identity() * (0.5 * sum);
}

// Invariant: a call that throws leaves the model as it was (results are built on a copy). The
// steps are the functions of hertzmorph_law.h, which the batch law runs too.
bool HertzMorphModel::forceDisplacementLaw(ContactState& state, double timestep) {
  if (!derived_current_) update_derived();
  require("gap", state.gap, any_finite("m"));
  if (!checkActivity(state.gap)) {
    resetForcesAndMoments();
    return false;
  }
  const LawCoefficients& k = derived_;
  const Eigen::Vector3d& du = state.relative_translation_increment;
  check_law_motion(k, du, state.effective_mass, timestep);
  ContactResults r = results_;
  r.overlap = k.reference_gap - state.gap;
  if (k.convention == Convention::elliptic) {
    // The relative curvature (sum of the two tensors in the common shear axes): h = A x^2 + B y^2.
    const Eigen::Vector2d ab =
        elliptic::half_principal(curvature_tensor(0, state.end1) + curvature_tensor(1, state.end2));
    if (!(ab.x() > 0.0))
      throw InputError("contact curvature: the relative curvature's smaller principal value is " +
                       format_number(2.0 * ab.x()) + " 1/m; valid range is (0, inf) (flat or saddle-shaped gap)");
    const elliptic::EllipticContact contact =
        elliptic::hertz_force(k.effective_modulus, ab.x(), ab.y(), r.overlap, r.eccentricity_squared);
    r.effective_radius = 2.0 * contact.equivalent_radius;  // in Eq 13's scale: R for equal spheres
    r.hertz_force = contact.force;
    r.eccentricity_squared = contact.eccentricity_squared;
    elliptic_stiffnesses(k, r);
  } else {
    circular_hertz(k, curvature_sum(k.end[0], 0, state.end1), curvature_sum(k.end[1], 1, state.end2), r);
  }
  ContactEnergies e = energies_ ? *energies_ : ContactEnergies{};  // committed with the results
  mindlin_step(k, state.gap, du, state.effective_mass, timestep, state.can_fail, state.energy_tracking, r, e);
  if (state.energy_tracking) {
    if (!energies_) energies_ = std::make_unique<ContactEnergies>();
    *energies_ = e;
  }
  results_ = r;
  return true;
}

void HertzMorphModel::resetForcesAndMoments() { reset_law_results(results_, energies_.get()); }

Eigen::Vector3d HertzMorphModel::getForce() const { return total_force(results_); }

EffectiveStiffness HertzMorphModel::getEffectiveTranslationalStiffness() const {
  return results_.timestep_stiffness;
}

void HertzMorphModel::propagateStateInformation(ContactModelMechanical& old_model, const LocalAxes& old_axes,
                                                const LocalAxes& new_axes) {
  check_axes("old_axes", old_axes);
  check_axes("new_axes", new_axes);
  auto* old = dynamic_cast<HertzMorphModel*>(&old_model);
  if (old == nullptr)
    throw InputError("propagateStateInformation: the old model is '" + old_model.getName() +
                     "', expected 'hertzmorph'");
  if (old == this) return;  // handing a model to itself changes nothing
  // The old elastic shear force, in global axes; turn it with the normal (the minimal rotation
  // taking the old normal to the new one), read it in the new shear axes and add it to ours.
  const Eigen::Vector3d old_shear =
      old->results_.shear_force.x() * old_axes.shear_s + old->results_.shear_force.y() * old_axes.shear_t;
  const Eigen::Vector3d turned = rotate_between(old_axes.normal, new_axes.normal, old_shear);
  const Eigen::Vector2d shear_force =
      results_.shear_force + Eigen::Vector2d(new_axes.shear_s.dot(turned), new_axes.shear_t.dot(turned));
  // Both models unchanged unless the sums are finite (huge finite forces or energies can overflow).
  if (!shear_force.allFinite())
    throw InputError("propagateStateInformation: the handed-over shear force (" + format_number(old_shear.norm()) +
                     " N) added to this model's does not give a finite force; valid forces sum to finite values");
  if (old->energies_ && energies_ &&
      !std::isfinite(energies_->strain + old->energies_->strain + energies_->slip + old->energies_->slip +
                     energies_->dashpot + old->energies_->dashpot))
    throw InputError("propagateStateInformation: the handed-over energies added to this model's are not finite; "
                     "valid energies sum to finite values");
  results_.shear_force = shear_force;
  old->results_.shear_force.setZero();
  old->results_.shear_dashpot_force.setZero();
  // Energies move across: added to ours, zeroed in the old model.
  if (old->energies_) {
    if (!energies_) energies_ = std::make_unique<ContactEnergies>();
    energies_->strain += old->energies_->strain;
    energies_->slip += old->energies_->slip;
    energies_->dashpot += old->energies_->dashpot;
    *old->energies_ = ContactEnergies{};
  }
}

void HertzMorphModel::setForce(const Eigen::Vector3d& local_force, double gap) {
  if (!local_force.allFinite())
    throw InputError("setForce: force = (" + format_number(local_force.x()) + ", " + format_number(local_force.y()) +
                     ", " + format_number(local_force.z()) + ") N is not finite; valid range is finite values");
  require("setForce: gap", gap, any_finite("m"));
  double reference_gap = properties_.reference_gap;
  if (local_force.x() > 0.0) {
    // The overlap at which Eq 15 gives this force with the contact's current effective radius.
    if (!derived_current_) update_derived();
    if (!(results_.effective_radius > 0.0) || properties_.convention == Convention::elliptic)
      throw InputError("setForce: a normal force needs the contact's effective radius from a step of the law "
                       "(and is not supported under the elliptic convention); valid normal force before that is 0");
    const double unit_overlap_force =
        hertz_normal_force_eq15(properties_.convention, derived_.effective_modulus, results_.effective_radius, 1.0);
    reference_gap = gap + std::cbrt(std::pow(local_force.x() / unit_overlap_force, 2.0));
    require("setForce: reference_gap", reference_gap, kReferenceGapRange);
  }
  properties_.reference_gap = reference_gap;
  derived_current_ = false;  // the law's copy of the reference gap
  results_.shear_force = local_force.tail<2>();
  results_.shear_dashpot_force.setZero();
  results_.normal_dashpot_force = 0.0;
  if (local_force.x() > 0.0) {
    results_.overlap = reference_gap - gap;
    results_.hertz_force = local_force.x();
  }
}

namespace {
void check_energy_index(unsigned index) {
  if (index < 1 || index > 3)
    throw InputError("energy index " + std::to_string(index) + " is unknown; valid range is [1, 3]");
}
}  // namespace

double HertzMorphModel::getEnergy(unsigned index) const {
  check_energy_index(index);
  if (!energies_) return 0.0;
  return index == 1 ? energies_->strain : index == 2 ? energies_->slip : energies_->dashpot;
}

bool HertzMorphModel::getEnergyAccumulate(unsigned index) const {
  check_energy_index(index);
  return index != 1;
}

void HertzMorphModel::setEnergy(unsigned index, double value) {
  check_energy_index(index);
  require("energy", value, any_finite("J"));
  if (!energies_) energies_ = std::make_unique<ContactEnergies>();
  (index == 1 ? energies_->strain : index == 2 ? energies_->slip : energies_->dashpot) = value;
}

std::string HertzMorphModel::archive() const {
  nlohmann::json properties = nlohmann::json::object();
  for (unsigned i = 1; i <= kPropertyCount; ++i) {
    if (getPropertyReadOnly(i)) continue;
    const PropertyValue value = getProperty(i);
    std::visit(
        [&](const auto& v) {
          using T = std::decay_t<decltype(v)>;
          if constexpr (std::is_same_v<T, Eigen::Vector3d>)
            properties[spec(i).name] = {v.x(), v.y(), v.z()};
          else
            properties[spec(i).name] = v;
        },
        value);
  }
  nlohmann::json history = {{"shear_force", {results_.shear_force.x(), results_.shear_force.y()}},
                            {"slip", results_.slipping}};
  if (energies_)
    history["energies"] = {{"strain", energies_->strain}, {"slip", energies_->slip}, {"dashpot", energies_->dashpot}};
  nlohmann::json out = {{"model", getName()},
                        {"archive_version", kArchiveVersion},
                        {"plugin_version", {kInterfaceMajorVersion, kModelMinorVersion}},
                        {"properties", properties},
                        {"history", history}};
  return out.dump();
}

void HertzMorphModel::restore(const std::string& archived) {
  nlohmann::json in;
  try {
    in = nlohmann::json::parse(archived);
  } catch (const std::exception& error) {
    throw InputError(std::string("restore: the archive is not valid JSON: ") + error.what());
  }
  try {
    if (!in.is_object() || in.value("model", std::string()) != getName())
      throw InputError("restore: the archive is not a hertzmorph model archive");
    if (!in.contains("archive_version") || !in.at("archive_version").is_number_integer())
      throw InputError("restore: archive_version must be an integer; valid value is " + std::to_string(kArchiveVersion));
    // Compared as a JSON number: get<int>() would wrap 4294967297 to 1.
    const nlohmann::json& version = in.at("archive_version");
    if (version != kArchiveVersion && version != 1)
      throw InputError("restore: archive_version = " + version.dump() + " is not supported; valid values are 1, " +
                       std::to_string(kArchiveVersion));
    const bool version_1 = version == 1;  // no shear_combination; dashpot_mode 0, 1 meant PFC's 2, 3
    // Rebuild on a scratch model so that a bad archive leaves *this unchanged.
    HertzMorphModel* scratch = new HertzMorphModel();
    struct Destroyer {
      HertzMorphModel* model;
      ~Destroyer() { model->destroy(); }
    } guard{scratch};
    const nlohmann::json& properties = in.at("properties");
    if (!properties.is_object()) throw InputError("restore: 'properties' must be an object");
    for (const PropertySpec& property : kProperties)
      if (property.set != nullptr && !properties.contains(property.name) &&
          !(version_1 && std::string_view(property.name) == "shear_combination"))
        throw InputError(std::string("restore: the archive lacks property '") + property.name + "'");
    for (auto it = properties.begin(); it != properties.end(); ++it) {
      const unsigned index = getPropertyIndex(it.key());
      if (index == 0 || getPropertyReadOnly(index))
        throw InputError("restore: property '" + it.key() + "' is not a settable property");
      const nlohmann::json& v = it.value();
      // Young's modulus 0 is the unset default (a model archived before the host set it), which
      // setProperty refuses: it restores as unset.
      if ((index == index_of("young_modulus_1") || index == index_of("young_modulus_2")) && v.is_number() &&
          v.get<double>() == 0.0)
        continue;
      PropertyValue value;
      if (v.is_string()) value = v.get<std::string>();
      else if (v.is_boolean()) value = v.get<bool>();
      else if (v.is_number_integer()) value = v.get<long long>();
      else if (v.is_number()) value = v.get<double>();
      else throw InputError("restore: property '" + it.key() + "' has an unsupported JSON type");
      if (version_1 && index == index_of("dashpot_mode")) {
        const auto* mode = std::get_if<long long>(&value);
        if (mode == nullptr || (*mode != 0 && *mode != 1))
          throw InputError("restore: a version 1 archive's dashpot_mode must be 0 or 1");
        value = *mode + 2;
      }
      scratch->setProperty(index, value);
    }
    const nlohmann::json& history = in.at("history");
    const auto shear = history.at("shear_force").get<std::array<double, 2>>();
    for (double component : shear) require("restore: shear_force", component, any_finite("N"));
    scratch->results_.shear_force = Eigen::Vector2d(shear[0], shear[1]);
    scratch->results_.slipping = history.at("slip").get<bool>();
    if (history.contains("energies")) {
      const nlohmann::json& e = history.at("energies");
      scratch->energies_ = std::make_unique<ContactEnergies>();
      scratch->energies_->strain = require("restore: strain energy", e.at("strain").get<double>(), any_finite("J"));
      scratch->energies_->slip = require("restore: slip energy", e.at("slip").get<double>(), any_finite("J"));
      scratch->energies_->dashpot = require("restore: dashpot energy", e.at("dashpot").get<double>(), any_finite("J"));
    }
    properties_ = scratch->properties_;
    derived_current_ = false;
    results_ = scratch->results_;
    energies_ = std::move(scratch->energies_);
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& error) {
    throw InputError(std::string("restore: the archive is malformed: ") + error.what());
  }
}

}  // namespace hertzmorph::plugin
