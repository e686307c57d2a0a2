#include "hertzmorph_law.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "hertzmorph/input_error.h"
#include "hertzmorph_model.h"

namespace hertzmorph::plugin {
namespace {

#if defined(__GNUC__)
#define HERTZMORPH_COLD __attribute__((cold, noinline))
#elif defined(_MSC_VER)
#define HERTZMORPH_COLD __declspec(noinline)
#else
#define HERTZMORPH_COLD
#endif

// The named diagnosis of a step whose results' magnitudes do not sum to a finite number: throws
// naming the first non-finite result; returns if every one is finite (only their sum overflowed).
// Cold: off the law's hot path.
template <int N>
HERTZMORPH_COLD void check_results_finite(const BasicContactResults<N>& r, const ContactEnergies& e, double gap,
                                          const Eigen::Vector3d& du, double reference_gap, double timestep) {
  // The shear components by name: (s, t) in local axes, (x, y, z) in global axes.
  static const char* const axis[2][3] = {{"s", "t", ""}, {"x", "y", "z"}};
  std::vector<std::pair<std::string, double>> outputs = {
      {"overlap (reference_gap - gap)", r.overlap},
      {"effective_radius", r.effective_radius},
      {"hertz_force", r.hertz_force},
      {"normal_dashpot_force", r.normal_dashpot_force},
      {"normal_force", r.hertz_force + r.normal_dashpot_force},
      {"normal_stiffness", r.normal_stiffness},
      {"shear_stiffness", r.shear_stiffness}};
  for (int i = 0; i < N; ++i) outputs.emplace_back(std::string("shear_force ") + axis[N - 2][i], r.shear_force[i]);
  for (int i = 0; i < N; ++i)
    outputs.emplace_back(std::string("shear_dashpot_force ") + axis[N - 2][i], r.shear_dashpot_force[i]);
  for (int i = 0; i < N; ++i)
    outputs.emplace_back(std::string("force ") + axis[N - 2][i], r.shear_force[i] + r.shear_dashpot_force[i]);
  outputs.insert(outputs.end(), {{"normal timestep stiffness", r.timestep_stiffness.normal},
                                 {"shear timestep stiffness", r.timestep_stiffness.shear},
                                 {"strain energy", e.strain},
                                 {"slip energy", e.slip},
                                 {"dashpot energy", e.dashpot}});
  for (const auto& [name, value] : outputs)
    if (!std::isfinite(value))
      throw InputError(std::string("forceDisplacementLaw: ") + name + " = " + format_number(value) + " from gap = " +
                       format_number(gap) + " m, reference_gap = " + format_number(reference_gap) +
                       " m, relative_translation_increment = (" + format_number(du.x()) + ", " +
                       format_number(du.y()) + ", " + format_number(du.z()) + ") m, timestep = " +
                       format_number(timestep) + " s; valid range is a state and properties whose results are finite");
}

}  // namespace

LawCoefficients derive_law_coefficients(const ModelProperties& p) {
  for (int end = 0; end < 2; ++end) {
    const ElasticMaterial& m = p.material[end];
    if (!(m.young_modulus > 0.0))
      throw InputError("young_modulus_" + std::to_string(end + 1) + " is not set (" +
                       format_number(m.young_modulus) + "); valid range is " + young_modulus_range().to_string());
  }
  LawCoefficients k;
  k.convention = p.convention;
  k.effective_modulus = effective_young_modulus_eq14(p.material[0], p.material[1]);
  const EffectiveShear shear = p.shear_combination == ShearCombination::mean
                                   ? effective_shear_eq22(p.material[0], p.material[1])
                                   : effective_shear_pfc_hertz(p.material[0], p.material[1]);
  k.shear_modulus = shear.shear_modulus;
  k.shear_poisson_ratio = shear.poisson_ratio;
  k.shear_stiffness_prefactor = shear_stiffness_prefactor_eq21(shear.shear_modulus, shear.poisson_ratio);
  if (p.convention != Convention::elliptic)
    k.shear_stiffness_overlap_prefactor =
        shear_stiffness_overlap_prefactor_eq21(p.convention, k.shear_stiffness_prefactor, k.effective_modulus);
  k.normal_timestep_factor = dashpot_timestep_factor(p.normal_damping_ratio);
  k.shear_timestep_factor = dashpot_timestep_factor(p.shear_damping_ratio);
  k.friction = p.friction;
  k.normal_damping_ratio = p.normal_damping_ratio;
  k.shear_damping_ratio = p.shear_damping_ratio;
  k.reference_gap = p.reference_gap;
  k.dashpot_mode = p.dashpot_mode;
  for (int end = 0; end < 2; ++end) {
    const ShapeParameters& shape = p.shape[end];
    LawCoefficients::End& e = k.end[end];
    e.has_shape = shape.equivalent_diameter > 0.0;
    if (!e.has_shape) continue;
    e.axes = semi_axes_eq5(shape);
    e.is_sphere = e.axes.is_sphere();
    e.sphere_curvature_sum = 2.0 / e.axes.a;
  }
  return k;
}

double end_curvature_sum(const LawCoefficients::End& e, int end, const Eigen::Vector3d* surface_point,
                         const double host_curvature[2]) {
  const auto which = [end] { return "end " + std::to_string(end + 1); };  // only for messages
  if (e.has_shape) {
    if (e.is_sphere) return e.sphere_curvature_sum;
    if (surface_point == nullptr)
      throw InputError(which() + " has an ellipsoid shape but the host gave no contact point in its body frame");
    const Eigen::Vector3d& p = *surface_point;
    const double off_surface = implicit_surface(e.axes, p);
    if (!(std::abs(off_surface) <= 1e-6))
      throw InputError(which() + " contact point (" + format_number(p.x()) + ", " + format_number(p.y()) + ", " +
                       format_number(p.z()) + ") m is not on its surface: x^2/a^2 + y^2/b^2 + z^2/c^2 - 1 = " +
                       format_number(off_surface) + "; valid range is [-1e-6, 1e-6]");
    return 2.0 * mean_curvature(e.axes, p);
  }
  const double sum = host_curvature[0] + host_curvature[1];
  if (!(host_curvature[0] >= 0.0 && host_curvature[1] >= 0.0 && std::isfinite(sum)))
    throw InputError(which() + " principal curvatures (" + format_number(host_curvature[0]) + ", " +
                     format_number(host_curvature[1]) + ") 1/m are invalid; valid range is [0, inf) each");
  return sum;
}

void check_law_motion(const LawCoefficients& k, const Eigen::Vector3d& du, double effective_mass, double timestep) {
  if (!du.allFinite())
    throw InputError("relative_translation_increment = (" + format_number(du.x()) + ", " + format_number(du.y()) +
                     ", " + format_number(du.z()) + ") m is not finite; valid range is finite values");
  if (k.normal_damping_ratio > 0.0 || k.shear_damping_ratio > 0.0) {
    if (!(timestep > 0.0 && std::isfinite(timestep))) throw_out_of_range("timestep", timestep, positive("s"));
    if (!(effective_mass > 0.0 && std::isfinite(effective_mass)))
      throw_out_of_range("effective_mass", effective_mass, positive("kg"));
  }
}

template <int N>
void circular_hertz(const LawCoefficients& k, double curvature_1, double curvature_2, BasicContactResults<N>& r) {
  if (!(curvature_1 + curvature_2 > 0.0))
    throw InputError("contact curvature: the two ends' curvature sums add to " + format_number(curvature_1 + curvature_2) +
                     " 1/m; valid range is (0, inf) (two flat ends have no effective radius)");
  r.effective_radius = effective_radius_eq13(curvature_1, curvature_2);
  const CircularHertzMindlin law = circular_hertz_mindlin(k.convention, k.effective_modulus,
                                                          k.shear_stiffness_overlap_prefactor, r.effective_radius, r.overlap);
  r.hertz_force = law.hertz_force;
  r.normal_stiffness = law.normal_stiffness;
  r.shear_stiffness = law.shear_stiffness;
}

void elliptic_stiffnesses(const LawCoefficients& k, ContactResults& r) {
  r.normal_stiffness = normal_stiffness_eq18(k.effective_modulus, r.effective_radius, r.overlap);
  r.shear_stiffness = shear_stiffness_eq21(k.shear_stiffness_prefactor, r.effective_radius, r.hertz_force);
}

void mindlin_step(const LawCoefficients& k, double gap, const Eigen::Vector3d& du, double effective_mass,
                  double timestep, bool can_fail, bool energy_tracking, ContactResults& r, ContactEnergies& e) {
  const Eigen::Vector2d shear_increment = du.tail<2>();
  mindlin_step<2>(k, gap, du.x(), shear_increment, du, effective_mass, timestep, can_fail, energy_tracking, r, e);
}

template <int N>
void mindlin_step(const LawCoefficients& k, double gap, double normal_increment, const ShearVector<N>& shear_increment,
                  const Eigen::Vector3d& du, double effective_mass, double timestep, bool can_fail,
                  bool energy_tracking, BasicContactResults<N>& r, ContactEnergies& e) {

  // Dashpots (Eqs 19, 26) cost nothing when their ratio is zero.
  r.normal_dashpot_force = 0.0;
  if (k.normal_damping_ratio > 0.0) {
    r.normal_dashpot_force =
        normal_dashpot_force_eq19(k.normal_damping_ratio, effective_mass, r.normal_stiffness, -normal_increment / timestep);
    if ((k.dashpot_mode == 1 || k.dashpot_mode == 3) && r.hertz_force + r.normal_dashpot_force < 0.0)
      r.normal_dashpot_force = -r.hertz_force;
  }
  const ShearVector<N> previous_shear = r.shear_force;
  if (!can_fail) {
    // PFC's `model solve elastic`: the Mindlin spring without the Coulomb cap, nothing slips.
    r.shear_force -= r.shear_stiffness * shear_increment;  // Eq 20
    r.slipping = false;
  } else if (k.friction > 0.0) {
    const BasicShearUpdate<N> update = shear_force_eq23<N>(r.shear_force, shear_increment, r.shear_stiffness, k.friction, r.hertz_force);
    r.shear_force = update.force;
    r.slipping = update.slipping;
  } else {
    // Frictionless: no shear force and no shear history. Any tangential motion is sliding (the
    // Coulomb limit is zero), so no shear dashpot acts either, as in Eq 23 with mu = 0.
    r.shear_force.setZero();
    r.slipping = shear_increment.squaredNorm() > 0.0;
  }
  // Modes 2 and 3 (the default 2): while slipping the tangential force is the Coulomb force alone,
  // no shear dashpot on top of it, so that |F_s| never exceeds mu F_n. Modes 0 and 1 keep it.
  r.shear_dashpot_force.setZero();
  if (k.shear_damping_ratio > 0.0 && !(r.slipping && k.dashpot_mode >= 2))
    r.shear_dashpot_force =
        shear_dashpot_force_eq26<N>(k.shear_damping_ratio, effective_mass, r.shear_stiffness, shear_increment / timestep);
  const double tangent = hertz_tangent_stiffness(r.hertz_force, r.overlap);
  r.timestep_stiffness = {std::max(tangent, r.normal_stiffness) * k.normal_timestep_factor,
                          r.shear_stiffness * k.shear_timestep_factor};

  if (energy_tracking) {
    e.strain = normal_strain_energy(r.hertz_force, r.overlap) + shear_strain_energy<N>(r.shear_force, r.shear_stiffness);
    e.dashpot -= r.normal_dashpot_force * normal_increment + r.shear_dashpot_force.dot(shear_increment);
    if (r.slipping && r.shear_stiffness > 0.0) {
      // Shear displacement not taken up elastically is slip; it dissipates the mean force times it.
      const ShearVector<N> elastic_increment = -(r.shear_force - previous_shear) / r.shear_stiffness;
      const ShearVector<N> slip_increment = shear_increment - elastic_increment;
      // Only dissipation accumulates (PFC clamps the increment the same way).
      e.slip -= std::min(0.0, 0.5 * (previous_shear + r.shear_force).dot(slip_increment));
    }
  }
  // Finite inputs can still overflow the law (an overlap, a modulus, a curvature, an increment or a
  // timestep near double's limits): refuse the step rather than store an infinite or NaN result.
  // Any NaN or infinity makes this sum non-finite (so might an overflow of the sum alone: then the
  // named check finds nothing and the step goes on).
  const double magnitude_sum = std::abs(r.overlap) + std::abs(r.effective_radius) + std::abs(r.hertz_force) +
                               std::abs(r.normal_dashpot_force) + std::abs(r.normal_stiffness) +
                               std::abs(r.shear_stiffness) + r.shear_force.cwiseAbs().sum() +
                               r.shear_dashpot_force.cwiseAbs().sum() + std::abs(r.timestep_stiffness.normal) +
                               std::abs(r.timestep_stiffness.shear) + std::abs(e.strain) + std::abs(e.slip) +
                               std::abs(e.dashpot);
  if (!std::isfinite(magnitude_sum)) check_results_finite(r, e, gap, du, k.reference_gap, timestep);
}

template <int N>
void reset_law_results(BasicContactResults<N>& r, ContactEnergies* e) {
  r.hertz_force = 0.0;
  r.normal_dashpot_force = 0.0;
  r.shear_force.setZero();
  r.shear_dashpot_force.setZero();
  r.slipping = false;
  r.overlap = 0.0;
  r.timestep_stiffness = {};
  if (e != nullptr) e->strain = 0.0;
}

namespace {

// Contact i's state in the arrays as the model holds it, and back.
ContactResults results_at(const BatchArrays& a, std::size_t i) {
  ContactResults r;
  r.overlap = a.overlap[i];
  r.effective_radius = a.effective_radius[i];
  r.hertz_force = a.hertz_force[i];
  r.normal_dashpot_force = a.normal_dashpot_force[i];
  r.normal_stiffness = a.normal_stiffness[i];
  r.shear_stiffness = a.shear_stiffness[i];
  r.shear_force = {a.shear_force[2 * i], a.shear_force[2 * i + 1]};
  r.shear_dashpot_force = {a.shear_dashpot_force[2 * i], a.shear_dashpot_force[2 * i + 1]};
  r.slipping = a.slipping[i] != 0;
  r.timestep_stiffness = {a.timestep_stiffness[2 * i], a.timestep_stiffness[2 * i + 1]};
  return r;
}

void put_results(const ContactResults& r, const BatchArrays& a, std::size_t i) {
  a.overlap[i] = r.overlap;
  a.effective_radius[i] = r.effective_radius;
  a.hertz_force[i] = r.hertz_force;
  a.normal_dashpot_force[i] = r.normal_dashpot_force;
  a.normal_stiffness[i] = r.normal_stiffness;
  a.shear_stiffness[i] = r.shear_stiffness;
  a.shear_force[2 * i] = r.shear_force.x();
  a.shear_force[2 * i + 1] = r.shear_force.y();
  a.shear_dashpot_force[2 * i] = r.shear_dashpot_force.x();
  a.shear_dashpot_force[2 * i + 1] = r.shear_dashpot_force.y();
  a.slipping[i] = r.slipping ? 1 : 0;
  a.timestep_stiffness[2 * i] = r.timestep_stiffness.normal;
  a.timestep_stiffness[2 * i + 1] = r.timestep_stiffness.shear;
}

void put_energies(const ContactEnergies& e, const BatchArrays& a, std::size_t i) {
  a.strain_energy[i] = e.strain;
  a.slip_energy[i] = e.slip;
  a.dashpot_energy[i] = e.dashpot;
}

// One contact of the batch: what HertzMorphModel's checkActivity + forceDisplacementLaw (or
// resetForcesAndMoments) do, on the arrays, with the same functions.
void update_one(const LawCoefficients& k, const BatchArrays& a, std::size_t i, double timestep, bool energy_tracking) {
  const double gap = a.gap[i];
  require("gap", gap, any_finite("m"));
  const bool has_energies = a.has_energies[i] != 0;
  if (!(gap <= k.reference_gap)) {
    if (a.active[i] != 0) {
      ContactResults r = results_at(a, i);
      ContactEnergies e{a.strain_energy[i], a.slip_energy[i], a.dashpot_energy[i]};
      reset_law_results(r, has_energies ? &e : nullptr);
      put_results(r, a, i);
      if (has_energies) put_energies(e, a, i);
    }
    a.active[i] = 0;
    return;
  }
  const Eigen::Vector3d du(a.increment[3 * i], a.increment[3 * i + 1], a.increment[3 * i + 2]);
  const double mass = a.effective_mass[i];
  check_law_motion(k, du, mass, timestep);
  ContactResults r = results_at(a, i);
  r.overlap = k.reference_gap - gap;
  double curvature[2];
  for (int end = 0; end < 2; ++end) {
    const Eigen::Vector3d point(a.surface_point[end][3 * i], a.surface_point[end][3 * i + 1],
                                a.surface_point[end][3 * i + 2]);
    curvature[end] = end_curvature_sum(k.end[end], end, a.has_surface_point[end][i] != 0 ? &point : nullptr,
                                       &a.host_curvature[end][2 * i]);
  }
  circular_hertz(k, curvature[0], curvature[1], r);
  ContactEnergies e = has_energies ? ContactEnergies{a.strain_energy[i], a.slip_energy[i], a.dashpot_energy[i]}
                                   : ContactEnergies{};
  mindlin_step(k, gap, du, mass, timestep, true, energy_tracking, r, e);
  put_results(r, a, i);
  if (energy_tracking) {
    put_energies(e, a, i);
    a.has_energies[i] = 1;
  }
  a.active[i] = 1;
}

// r's results with other shear vectors (its scalars as they are): between the model's local (s, t)
// results and the fast law's global ones.
template <int N, int M>
BasicContactResults<N> with_shear(const BasicContactResults<M>& r, const ShearVector<N>& shear_force,
                                  const ShearVector<N>& shear_dashpot_force) {
  BasicContactResults<N> out;
  out.overlap = r.overlap;
  out.effective_radius = r.effective_radius;
  out.hertz_force = r.hertz_force;
  out.normal_dashpot_force = r.normal_dashpot_force;
  out.normal_stiffness = r.normal_stiffness;
  out.shear_stiffness = r.shear_stiffness;
  out.shear_force = shear_force;
  out.shear_dashpot_force = shear_dashpot_force;
  out.slipping = r.slipping;
  out.eccentricity_squared = r.eccentricity_squared;
  out.timestep_stiffness = r.timestep_stiffness;
  return out;
}

// The fast kernel's contact: its state as the fast law holds it (global axes), and back.
GlobalContactResults results_of(const FastContact& c) {
  GlobalContactResults r;
  r.overlap = c.overlap;
  r.effective_radius = c.effective_radius;
  r.hertz_force = c.hertz_force;
  r.normal_dashpot_force = c.normal_dashpot_force;
  r.normal_stiffness = c.normal_stiffness;
  r.shear_stiffness = c.shear_stiffness;
  r.shear_force = Eigen::Vector3d(c.shear_force[0], c.shear_force[1], c.shear_force[2]);
  r.shear_dashpot_force = Eigen::Vector3d(c.shear_dashpot_force[0], c.shear_dashpot_force[1], c.shear_dashpot_force[2]);
  r.slipping = c.slipping != 0;
  r.timestep_stiffness = {c.timestep_stiffness[0], c.timestep_stiffness[1]};
  return r;
}

void put_results(const GlobalContactResults& r, FastContact& c) {
  c.overlap = r.overlap;
  c.effective_radius = r.effective_radius;
  c.hertz_force = r.hertz_force;
  c.normal_dashpot_force = r.normal_dashpot_force;
  c.normal_stiffness = r.normal_stiffness;
  c.shear_stiffness = r.shear_stiffness;
  for (int k = 0; k < 3; ++k) {
    c.shear_force[k] = r.shear_force[k];
    c.shear_dashpot_force[k] = r.shear_dashpot_force[k];
  }
  c.slipping = r.slipping ? 1 : 0;
  c.timestep_stiffness[0] = r.timestep_stiffness.normal;
  c.timestep_stiffness[1] = r.timestep_stiffness.shear;
}

void put_energies(const ContactEnergies& e, FastContact& c) {
  c.strain_energy = e.strain;
  c.slip_energy = e.slip;
  c.dashpot_energy = e.dashpot;
}

// One contact of the fast law: update_one's steps in global axes. The increment splits into its
// part along the normal (the local x) and its part in the contact plane (the local (s, t)).
void update_one_global(const LawCoefficients& k, FastContact& c, double timestep, bool energy_tracking) {
  const double gap = c.gap;
  require("gap", gap, any_finite("m"));
  const bool has_energies = c.has_energies != 0;
  if (!(gap <= k.reference_gap)) {
    if (c.active != 0) {
      GlobalContactResults r = results_of(c);
      ContactEnergies e{c.strain_energy, c.slip_energy, c.dashpot_energy};
      reset_law_results(r, has_energies ? &e : nullptr);
      put_results(r, c);
      if (has_energies) put_energies(e, c);
    }
    c.active = 0;
    return;
  }
  const Eigen::Vector3d du(c.increment[0], c.increment[1], c.increment[2]);
  const double mass = c.effective_mass;
  check_law_motion(k, du, mass, timestep);
  const Eigen::Vector3d n(c.normal[0], c.normal[1], c.normal[2]);
  const double normal_increment = n.dot(du);
  const Eigen::Vector3d shear_increment = du - normal_increment * n;
  GlobalContactResults r = results_of(c);
  r.overlap = k.reference_gap - gap;
  double curvature[2];
  for (int end = 0; end < 2; ++end) {
    const Eigen::Vector3d point(c.surface_point[end][0], c.surface_point[end][1], c.surface_point[end][2]);
    curvature[end] =
        end_curvature_sum(k.end[end], end, c.has_surface_point[end] != 0 ? &point : nullptr, c.host_curvature[end]);
  }
  circular_hertz(k, curvature[0], curvature[1], r);
  ContactEnergies e = has_energies ? ContactEnergies{c.strain_energy, c.slip_energy, c.dashpot_energy} : ContactEnergies{};
  mindlin_step<3>(k, gap, normal_increment, shear_increment, du, mass, timestep, true, energy_tracking, r, e);
  put_results(r, c);
  if (energy_tracking) {
    put_energies(e, c);
    c.has_energies = 1;
  }
  c.active = 1;
}

const HertzMorphModel& own_model(const ContactModelMechanical& model) {
  const auto* own = dynamic_cast<const HertzMorphModel*>(&model);
  if (own == nullptr)
    throw InputError("batch law: the model is '" + model.getName() + "', expected 'hertzmorph'");
  return *own;
}

}  // namespace

// The batch law: the model's state in the table's arrays; the same functions as the model's law.
class HertzMorphBatchLaw final : public BatchLaw {
 public:
  int version() const override { return kBatchLawVersion; }
  // `elliptic` needs the curvature tensors in the shear axes: the per-contact path runs it.
  bool supports(Convention convention) const override { return convention != Convention::elliptic; }

  LawCoefficients coefficients(const ContactModelMechanical& model) const override {
    const HertzMorphModel& own = own_model(model);
    if (!supports(own.properties_.convention))
      throw InputError(std::string("batch law: convention ") + convention_name(own.properties_.convention) +
                       " runs on the per-contact path; valid conventions here are paper, hertz");
    return derive_law_coefficients(own.properties_);
  }

  void load(const ContactModelMechanical& model, const BatchArrays& a, std::size_t i) const override {
    const HertzMorphModel& own = own_model(model);
    put_results(own.results_, a, i);
    a.has_energies[i] = own.energies_ ? 1 : 0;
    put_energies(own.energies_ ? *own.energies_ : ContactEnergies{}, a, i);
  }

  void store(const BatchArrays& a, std::size_t i, ContactModelMechanical& model) const override {
    auto& own = const_cast<HertzMorphModel&>(own_model(model));
    const double eccentricity = own.results_.eccentricity_squared;
    own.results_ = results_at(a, i);
    own.results_.eccentricity_squared = eccentricity;
    if (a.has_energies[i] != 0) {
      if (!own.energies_) own.energies_ = std::make_unique<ContactEnergies>();
      *own.energies_ = ContactEnergies{a.strain_energy[i], a.slip_energy[i], a.dashpot_energy[i]};
    } else {
      own.energies_.reset();
    }
  }

  void update(const LawCoefficients* sets, const BatchArrays& a, const std::uint32_t* contacts, std::size_t count,
              double timestep, bool energy_tracking, std::size_t* failed) const override {
    std::size_t n = 0;
    try {
      for (; n < count; ++n) {
        const std::uint32_t i = contacts[n];
        update_one(sets[a.coefficient_set[i]], a, i, timestep, energy_tracking);
      }
    } catch (...) {
      if (failed != nullptr) *failed = n;
      throw;
    }
  }

  // The model's (s, t) shear vectors into global axes with its local axes, and back.
  void load_global(const ContactModelMechanical& model, const LocalAxes& axes, FastContact& c) const override {
    const HertzMorphModel& own = own_model(model);
    const ContactResults& m = own.results_;
    put_results(with_shear<3>(m, Eigen::Vector3d(m.shear_force.x() * axes.shear_s + m.shear_force.y() * axes.shear_t),
                              Eigen::Vector3d(m.shear_dashpot_force.x() * axes.shear_s +
                                              m.shear_dashpot_force.y() * axes.shear_t)),
                c);
    c.has_energies = own.energies_ ? 1 : 0;
    put_energies(own.energies_ ? *own.energies_ : ContactEnergies{}, c);
  }

  void store_global(const FastContact& c, const LocalAxes& axes, ContactModelMechanical& model) const override {
    auto& own = const_cast<HertzMorphModel&>(own_model(model));
    const GlobalContactResults r = results_of(c);
    const double eccentricity = own.results_.eccentricity_squared;  // the model's own (elliptic warm start)
    own.results_ = with_shear<2>(r, Eigen::Vector2d(axes.shear_s.dot(r.shear_force), axes.shear_t.dot(r.shear_force)),
                                 Eigen::Vector2d(axes.shear_s.dot(r.shear_dashpot_force),
                                                 axes.shear_t.dot(r.shear_dashpot_force)));
    own.results_.eccentricity_squared = eccentricity;
    if (c.has_energies != 0) {
      if (!own.energies_) own.energies_ = std::make_unique<ContactEnergies>();
      *own.energies_ = ContactEnergies{c.strain_energy, c.slip_energy, c.dashpot_energy};
    } else {
      own.energies_.reset();
    }
  }

  void update_global(const LawCoefficients* sets, FastContact* contacts, std::size_t count, double timestep,
                     bool energy_tracking, std::size_t* failed) const override {
    std::size_t n = 0;
    try {
      for (; n < count; ++n) update_one_global(sets[contacts[n].coefficient_set], contacts[n], timestep, energy_tracking);
    } catch (...) {
      if (failed != nullptr) *failed = n;
      throw;
    }
  }
};

const BatchLaw& hertzmorph_batch_law() {
  static const HertzMorphBatchLaw law;
  return law;
}

template void circular_hertz<2>(const LawCoefficients&, double, double, ContactResults&);
template void circular_hertz<3>(const LawCoefficients&, double, double, GlobalContactResults&);
template void mindlin_step<2>(const LawCoefficients&, double, double, const ShearVector<2>&, const Eigen::Vector3d&,
                              double, double, bool, bool, ContactResults&, ContactEnergies&);
template void mindlin_step<3>(const LawCoefficients&, double, double, const ShearVector<3>&, const Eigen::Vector3d&,
                              double, double, bool, bool, GlobalContactResults&, ContactEnergies&);
template void reset_law_results<2>(ContactResults&, ContactEnergies*);
template void reset_law_results<3>(GlobalContactResults&, ContactEnergies*);

}  // namespace hertzmorph::plugin
