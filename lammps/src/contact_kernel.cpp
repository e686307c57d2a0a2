#include "contact_kernel.h"

#include <cmath>
#include <algorithm>
#include <limits>
#include <string>

#include "hertzmorph/rotation.h"
#include "host/contact_axes.h"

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
  for (int k = 0; k < 3; ++k) buf[4 + k] = shear_s[k];
  buf[7] = shear_force.x();
  buf[8] = shear_force.y();
  buf[9] = lambda;
  buf[10] = active ? 1.0 : 0.0;
}

void ContactEntry::unpack(const double* buf) {
  key = buf[0];
  for (int k = 0; k < 3; ++k) normal[k] = buf[1 + k];
  for (int k = 0; k < 3; ++k) shear_s[k] = buf[4 + k];
  shear_force = Eigen::Vector2d(buf[7], buf[8]);
  lambda = buf[9];
  active = buf[10] != 0.0;
  seen = 0;
}

plugin::HertzMorphModel& ModelCache::model(const Material& m1, const Material& m2, const ShapeParameters* shape1,
                                           const ShapeParameters* shape2, bool wall) {
  const ShapeParameters none{1.0, 1.0, 0.0};
  const ShapeParameters& s1 = shape1 ? *shape1 : none;
  const ShapeParameters& s2 = shape2 ? *shape2 : none;
  const Key key{m1.young_modulus,      m1.poisson_ratio,       m1.friction,        m1.normal_damping_ratio,
                m1.shear_damping_ratio, m2.young_modulus,       m2.poisson_ratio,   m2.friction,
                m2.normal_damping_ratio, m2.shear_damping_ratio, s1.aspect_ratio,    s1.sphericity_index,
                s1.equivalent_diameter, s2.aspect_ratio,        s2.sphericity_index, s2.equivalent_diameter,
                wall ? 1.0 : 0.0};
  const auto found = models_.find(key);
  if (found != models_.end()) return *found->second;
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
  return *models_.emplace(key, std::move(m)).first->second;
}

ContactOutput update_contact(ContactEntry& entry, bool fresh, double gap, const Eigen::Vector3d& normal,
                             const EndState& end1, const EndState& end2, plugin::HertzMorphModel& model, double dt,
                             bool setup) {
  plugin::LocalAxes axes;
  if (fresh) {
    axes = host::initial_axes(normal);
    entry.shear_force.setZero();
    entry.active = false;
  } else {
    axes.normal = entry.normal;
    axes.shear_s = entry.shear_s;
    axes.shear_t = entry.normal.cross(entry.shear_s);
    if (axes.normal.dot(normal) < 0.5 && entry.active) {
      // PFC's hand-over (Scene::replace_axes + propagateStateInformation): fresh axes for the new
      // normal, the old shear force turned by the minimal rotation between the normals.
      const plugin::LocalAxes replaced = host::initial_axes(normal);
      const Eigen::Vector3d old_shear = entry.shear_force.x() * axes.shear_s + entry.shear_force.y() * axes.shear_t;
      const Eigen::Vector3d turned = rotate_between(axes.normal, replaced.normal, old_shear);
      entry.shear_force = Eigen::Vector2d(replaced.shear_s.dot(turned), replaced.shear_t.dot(turned));
      axes = replaced;
    } else {
      axes = host::transport_axes(axes, normal);
    }
  }
  // PFC's second turn: the pair's mean spin about the normal twists the shear axes.
  {
    const Eigen::Vector3d spin = end1.axes == nullptr ? end2.omega : Eigen::Vector3d(0.5 * (end2.omega + end1.omega));
    const double twist = spin.dot(axes.normal) * dt;
    if (twist != 0.0 && !setup) {
      double co = 1.0, si = 0.0;
      small_angle_cos_sin(twist, co, si);
      const Eigen::Vector3d s_axis = co * axes.shear_s + si * axes.shear_t;
      axes.shear_t = axes.normal.cross(s_axis);
      axes.shear_s = s_axis;
    }
  }
  Eigen::Vector3d relative = end2.velocity + end2.omega.cross(end2.arm);
  relative -= end1.velocity + end1.omega.cross(end1.arm);
  double effective_mass = effective_mass_eq18(end1.mass, end2.mass);
  if (std::isinf(effective_mass)) effective_mass = end2.mass;
  if (setup) relative.setZero();
  plugin::ContactState state;
  state.gap = gap;
  state.relative_translation_increment = axes.to_local(relative * dt);
  state.effective_mass = effective_mass;
  const bool shear_axes = model.properties().convention == Convention::elliptic;
  describe(state.end1, end1, axes, shear_axes);
  describe(state.end2, end2, axes, shear_axes);

  model.setForce(Eigen::Vector3d(0.0, entry.shear_force.x(), entry.shear_force.y()), gap);
  const bool active = model.checkActivity(gap);
  state.activated = active && !entry.active;
  ContactOutput out;
  if (active) {
    model.forceDisplacementLaw(state, dt);
  } else {
    model.resetForcesAndMoments();
  }
  entry.active = active;
  entry.normal = axes.normal;
  entry.shear_s = axes.shear_s;
  entry.shear_force = active ? model.results().shear_force : Eigen::Vector2d::Zero();
  out.active = active;
  if (!active) return out;
  const plugin::ContactResults& r = model.results();
  out.force = axes.to_global(model.getForce());
  out.hertz_force = r.hertz_force;
  out.normal_dashpot_force = r.normal_dashpot_force;
  out.effective_radius = r.effective_radius;
  out.overlap = r.overlap;
  out.strain_energy = normal_strain_energy(r.hertz_force, r.overlap) + shear_strain_energy(r.shear_force, r.shear_stiffness);
  out.shear_elastic = r.shear_force.x() * axes.shear_s + r.shear_force.y() * axes.shear_t;
  out.shear_dashpot = r.shear_dashpot_force.x() * axes.shear_s + r.shear_dashpot_force.y() * axes.shear_t;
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
