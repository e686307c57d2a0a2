#include "contact_kernel.h"

#include <cmath>
#include <algorithm>
#include <limits>
#include <string>

#include "hertzmorph/rotation.h"
#include "host/contact_axes.h"
#include "kernel/fast_contact.h"

namespace hertzmorph::lmp {
namespace {

void set(plugin::HertzMorphModel& m, const char* name, const plugin::PropertyValue& value) {
  const unsigned index = m.getPropertyIndex(name);
  if (index == 0) throw InputError(std::string("the hertzmorph model has no property '") + name + "'");
  m.setProperty(index, value);
}

void describe(plugin::EndGeometry& end, const EndState& s, const plugin::LocalAxes& axes, bool shear_axes) {
  if (s.axes == nullptr) return;  // a wall: flat, principal curvatures 0
  const PrincipalCurvatures k =
      s.axes->is_sphere() ? PrincipalCurvatures{1.0 / s.axes->a, 1.0 / s.axes->a} : principal_curvatures(*s.axes, s.point_body);
  end.principal_curvature[0] = k.major;
  end.principal_curvature[1] = k.minor;
  end.surface_point_body = s.point_body;
  end.has_surface_point = true;
  if (shear_axes) {
    end.shear_s_body = s.rotation->transpose() * axes.shear_s;
    end.shear_t_body = s.rotation->transpose() * axes.shear_t;
    end.has_shear_axes = true;
  }
}

}  // namespace

void ContactEntry::pack(double* buf) const {
  buf[0] = key;
  for (int k = 0; k < 3; ++k) buf[1 + k] = normal[k];
  for (int k = 0; k < 3; ++k) buf[4 + k] = shear_force[k];
  buf[7] = lambda;
  buf[8] = active ? 1.0 : 0.0;
}

void ContactEntry::unpack(const double* buf) {
  key = buf[0];
  for (int k = 0; k < 3; ++k) normal[k] = buf[1 + k];
  for (int k = 0; k < 3; ++k) shear_force[k] = buf[4 + k];
  lambda = buf[7];
  active = buf[8] != 0.0;
  seen = 0;
}

void ContactEntry::unpack_local_axes(const double* buf) {
  key = buf[0];
  for (int k = 0; k < 3; ++k) normal[k] = buf[1 + k];
  const Eigen::Vector3d shear_s(buf[4], buf[5], buf[6]);
  shear_force = buf[7] * shear_s + buf[8] * normal.cross(shear_s);
  lambda = buf[9];
  active = buf[10] != 0.0;
  seen = 0;
}

ModelCache::ModelCache(Convention convention, long long dashpot_mode, bool pfc_shear_combination)
    : convention_(convention), dashpot_mode_(dashpot_mode), pfc_(pfc_shear_combination) {
  const plugin::BatchLaw& law = plugin::hertzmorph_batch_law();
  if (law.version() >= plugin::kFastLawVersion && law.supports(convention_)) fast_law_ = &law;
}

void ModelCache::clear() {
  last_ = nullptr;
  configured_.clear();
  sets_.clear();
  models_.clear();
}

const ModelCache::Configured& ModelCache::configured(const Material& m1, const Material& m2,
                                                     const ShapeParameters* shape1, const ShapeParameters* shape2,
                                                     bool wall) {
  const ShapeParameters none{1.0, 1.0, 0.0};
  const ShapeParameters& s1 = shape1 ? *shape1 : none;
  const ShapeParameters& s2 = shape2 ? *shape2 : none;
  const Key key{m1.young_modulus,      m1.poisson_ratio,       m1.friction,        m1.normal_damping_ratio,
                m1.shear_damping_ratio, m2.young_modulus,       m2.poisson_ratio,   m2.friction,
                m2.normal_damping_ratio, m2.shear_damping_ratio, s1.aspect_ratio,    s1.sphericity_index,
                s1.equivalent_diameter, s2.aspect_ratio,        s2.sphericity_index, s2.equivalent_diameter,
                wall ? 1.0 : 0.0};
  if (last_ != nullptr && key == last_key_) return *last_;
  last_key_ = key;
  const auto found = configured_.find(key);
  if (found != configured_.end()) return *(last_ = &found->second);
  std::unique_ptr<plugin::HertzMorphModel, Deleter> m(new plugin::HertzMorphModel());
  set(*m, "convention", std::string(convention_name(convention_)));
  set(*m, "young_modulus_1", m1.young_modulus);
  set(*m, "young_modulus_2", m2.young_modulus);
  set(*m, "poisson_ratio_1", m1.poisson_ratio);
  set(*m, "poisson_ratio_2", m2.poisson_ratio);
  // The harness's mixing (Scene::find_or_create): friction the smaller of the ends' (a wall's own for a
  // wall contact, passed as m1.friction), damping ratios the mean of the ends'.
  set(*m, "friction", wall ? m1.friction : std::min(m1.friction, m2.friction));
  set(*m, "normal_damping_ratio", 0.5 * (m1.normal_damping_ratio + m2.normal_damping_ratio));
  set(*m, "shear_damping_ratio", 0.5 * (m1.shear_damping_ratio + m2.shear_damping_ratio));
  set(*m, "dashpot_mode", dashpot_mode_);
  set(*m, "shear_combination", std::string(pfc_ ? "pfc" : "mean"));
  if (shape1) {
    set(*m, "aspect_ratio_1", s1.aspect_ratio);
    set(*m, "sphericity_1", s1.sphericity_index);
    set(*m, "equivalent_diameter_1", s1.equivalent_diameter);
  }
  if (shape2) {
    set(*m, "aspect_ratio_2", s2.aspect_ratio);
    set(*m, "sphericity_2", s2.sphericity_index);
    set(*m, "equivalent_diameter_2", s2.equivalent_diameter);
  }
  plugin::ContactState state;
  m->validate(state, 1.0);
  Configured configured;
  configured.model = m.get();
  if (fast_law_ != nullptr) {
    configured.coefficient_set = static_cast<std::uint32_t>(sets_.size());
    sets_.push_back(fast_law_->coefficients(*m));
  }
  models_.push_back(std::move(m));
  return *(last_ = &configured_.emplace(key, configured).first->second);
}

namespace {

// The fast law on one contact (kernel/fast_contact.h), its history already turned and its inputs
// written; the ends' points, for the ends that have a shape (a wall's end is flat: zero host
// curvatures).
ContactOutput fast_step(plugin::FastContact& f, const EndState& end1, const EndState& end2, const ModelCache& models,
                        double dt, bool energy_tracking) {
  const EndState* ends[2] = {&end1, &end2};
  for (int end = 0; end < 2; ++end) {
    const bool has_point = ends[end]->axes != nullptr;
    f.has_surface_point[end] = has_point ? 1 : 0;
    if (has_point) Eigen::Map<Eigen::Vector3d>(f.surface_point[end]) = ends[end]->point_body;
  }
  std::size_t failed = 0;
  // The law accumulates dissipation onto the contact's energies: from zero, this step's alone.
  f.has_energies = energy_tracking ? 1 : 0;
  f.slip_energy = 0.0;
  f.dashpot_energy = 0.0;
  models.fast_law()->update_global(models.sets(), &f, 1, dt, energy_tracking, &failed);
  ContactOutput out;
  out.active = f.active != 0;
  if (!out.active) return out;
  out.force = kernel::contact_force(f);
  out.hertz_force = f.hertz_force;
  out.normal_dashpot_force = f.normal_dashpot_force;
  out.effective_radius = f.effective_radius;
  out.overlap = f.overlap;
  out.strain_energy = kernel::strain_energy(f);
  out.shear_elastic = Eigen::Vector3d(f.shear_force[0], f.shear_force[1], f.shear_force[2]);
  out.shear_dashpot = Eigen::Vector3d(f.shear_dashpot_force[0], f.shear_dashpot_force[1], f.shear_dashpot_force[2]);
  out.slip_energy = f.slip_energy;
  out.dashpot_energy = f.dashpot_energy;
  return out;
}

// The model's own law on one contact (elliptic), in a frame of the plane made from the normal: the
// history read into it and the results read back out of it.
ContactOutput model_step(plugin::FastContact& f, const EndState& end1, const EndState& end2,
                         plugin::HertzMorphModel& model, bool was_active, double dt, bool energy_tracking) {
  const Eigen::Vector3d normal(f.normal[0], f.normal[1], f.normal[2]);
  const plugin::LocalAxes axes = host::plane_axes(normal);
  const Eigen::Vector3d history(f.shear_force[0], f.shear_force[1], f.shear_force[2]);
  plugin::ContactState state;
  state.gap = f.gap;
  state.relative_translation_increment = axes.to_local(Eigen::Vector3d(f.increment[0], f.increment[1], f.increment[2]));
  state.effective_mass = f.effective_mass;
  const bool shear_axes = model.properties().convention == Convention::elliptic;
  describe(state.end1, end1, axes, shear_axes);
  describe(state.end2, end2, axes, shear_axes);
  model.setForce(Eigen::Vector3d(0.0, axes.shear_s.dot(history), axes.shear_t.dot(history)), f.gap);
  const bool active = model.checkActivity(f.gap);
  state.activated = active && !was_active;
  ContactOutput out;
  out.active = active;
  f.active = active ? 1 : 0;
  if (!active) {
    model.resetForcesAndMoments();
    return out;
  }
  state.energy_tracking = energy_tracking;
  if (energy_tracking) {  // the model's energies 2 (slip) and 3 (dashpot) from zero: this step's alone
    model.setEnergy(2, 0.0);
    model.setEnergy(3, 0.0);
  }
  model.forceDisplacementLaw(state, dt);
  const plugin::ContactResults& r = model.results();
  const Eigen::Vector3d elastic = r.shear_force.x() * axes.shear_s + r.shear_force.y() * axes.shear_t;
  for (int k = 0; k < 3; ++k) f.shear_force[k] = elastic[k];
  out.force = axes.to_global(model.getForce());
  out.hertz_force = r.hertz_force;
  out.normal_dashpot_force = r.normal_dashpot_force;
  out.effective_radius = r.effective_radius;
  out.overlap = r.overlap;
  out.strain_energy = normal_strain_energy(r.hertz_force, r.overlap) + shear_strain_energy(r.shear_force, r.shear_stiffness);
  out.shear_elastic = elastic;
  out.shear_dashpot = r.shear_dashpot_force.x() * axes.shear_s + r.shear_dashpot_force.y() * axes.shear_t;
  if (energy_tracking) {
    out.slip_energy = model.getEnergy(2);
    out.dashpot_energy = model.getEnergy(3);
  }
  return out;
}

}  // namespace

ContactOutput update_contact(ContactEntry& entry, bool fresh, double gap, const Eigen::Vector3d& normal,
                             const EndState& end1, const EndState& end2, const ModelCache& models,
                             const ModelCache::Configured& configured, double dt, bool setup,
                             bool energy_tracking) {
  if (fresh) {
    entry.normal = normal;
    entry.shear_force.setZero();
    entry.active = false;
  }
  // A contact inactive since its last step that stays so (kernel::stays_inactive): neither its motion
  // nor the law is computed; its last normal follows, as after a law call.
  if (models.fast_law() != nullptr &&
      kernel::stays_inactive(entry.active, gap, models.sets()[configured.coefficient_set])) {
    entry.normal = normal;
    entry.shear_force.setZero();
    return ContactOutput{};
  }
  // The relative velocity of the contact point and the pair's mean spin (PFC's second turn of the
  // contact frame); none at set-up (a force evaluation, no step).
  Eigen::Vector3d relative = end2.velocity + end2.omega.cross(end2.arm);
  relative -= end1.velocity + end1.omega.cross(end1.arm);
  Eigen::Vector3d spin = end1.axes == nullptr ? end2.omega : Eigen::Vector3d(0.5 * (end2.omega + end1.omega));
  if (setup) {
    relative.setZero();
    spin.setZero();
  }
  double effective_mass = effective_mass_eq18(end1.mass, end2.mass);
  if (std::isinf(effective_mass)) effective_mass = end2.mass;

  plugin::FastContact f;
  f.coefficient_set = configured.coefficient_set;
  f.active = entry.active ? 1 : 0;
  for (int k = 0; k < 3; ++k) f.shear_force[k] = entry.shear_force[k];
  const bool handed_over = kernel::hands_over(entry.active, entry.normal, normal);
  if (handed_over) kernel::hand_over(f, entry.normal, normal);
  kernel::prepare(f, entry.normal, handed_over, normal, gap, relative, spin, effective_mass, dt);
  const ContactOutput out =
      models.fast_law() != nullptr ? fast_step(f, end1, end2, models, dt, energy_tracking)
                                   : model_step(f, end1, end2, *configured.model, entry.active, dt, energy_tracking);
  entry.active = out.active;
  entry.normal = normal;
  if (out.active)
    entry.shear_force = Eigen::Vector3d(f.shear_force[0], f.shear_force[1], f.shear_force[2]);
  else
    entry.shear_force.setZero();
  return out;
}

SphereGeometry sphere_contact(const Eigen::Vector3d& xa, double ra, const Eigen::Vector3d& xb, double rb) {
  SphereGeometry c;
  const Eigen::Vector3d r = xb - xa;
  const double distance = r.norm();
  if (!(distance > 0.0)) return c;
  c.ok = true;
  c.normal = r / distance;
  c.gap = distance - ra - rb;
  c.contact_point = xa + (ra + 0.5 * c.gap) * c.normal;
  return c;
}

}  // namespace hertzmorph::lmp
