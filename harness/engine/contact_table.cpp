#include "engine/contact_table.h"

#include <algorithm>
#include <fmt/format.h>

#include "hertzmorph/rotation.h"
#include "host/contact_axes.h"

namespace hertzmorph::engine {
namespace {

unsigned resolve(const plugin::ContactModelMechanical& model, const char* name) {
  const unsigned index = model.getPropertyIndex(name);
  if (index == 0)
    throw EngineError(fmt::format("the loaded contact model '{}' has no property '{}'", model.getName(), name));
  return index;
}

// The 1-based index of an energy by name in a model's getEnergies(), 0 if it has none of that name.
unsigned energy_index(const plugin::ContactModelMechanical& model, std::string_view name) {
  const std::vector<std::string> names = plugin::split_names(model.getEnergies());
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<unsigned>(i + 1);
  return 0;
}

// One end's geometry for the model, its shear axes from the contact's local axes.
void describe_end(plugin::EndGeometry& end, const EndInput& in, const plugin::LocalAxes& local) {
  const SemiAxes& axes = *in.axes;
  const PrincipalCurvatures k = in.pebble_radius > 0.0 ? PrincipalCurvatures{1.0 / in.pebble_radius, 1.0 / in.pebble_radius}
                                : axes.is_sphere()     ? PrincipalCurvatures{1.0 / axes.a, 1.0 / axes.a}
                                                       : principal_curvatures(axes, *in.point_body);
  end.principal_curvature[0] = k.major;
  end.principal_curvature[1] = k.minor;
  if (in.point_body != nullptr) {
    end.surface_point_body = *in.point_body;
    end.has_surface_point = true;
  }
  if (in.rotation != nullptr) {
    end.shear_s_body = in.rotation->transpose() * local.shear_s;
    end.shear_t_body = in.rotation->transpose() * local.shear_t;
    end.has_shear_axes = true;
  }
}

}  // namespace

ContactTable::ContactTable(const plugin::ContactModelMechanical& prototype, Convention convention)
    : prototype_(prototype), convention_(convention) {
  activity_distance_ = std::max(0.0, prototype.getActivityDistance());
  energy_index_ = {energy_index(prototype, "strain"), energy_index(prototype, "slip"), energy_index(prototype, "dashpot")};
  index_ = {resolve(prototype, "convention"),           resolve(prototype, "young_modulus_1"),
            resolve(prototype, "young_modulus_2"),      resolve(prototype, "poisson_ratio_1"),
            resolve(prototype, "poisson_ratio_2"),      resolve(prototype, "friction"),
            resolve(prototype, "normal_damping_ratio"), resolve(prototype, "shear_damping_ratio"),
            resolve(prototype, "aspect_ratio_1"),       resolve(prototype, "sphericity_1"),
            resolve(prototype, "equivalent_diameter_1"), resolve(prototype, "aspect_ratio_2"),
            resolve(prototype, "sphericity_2"),         resolve(prototype, "equivalent_diameter_2"),
            prototype.getPropertyIndex("normal_dashpot_force"), prototype.getPropertyIndex("effective_radius")};
}

ContactRecord* ContactTable::find(std::uint64_t key) {
  const auto found = lookup_.find(key);
  return found == lookup_.end() ? nullptr : &records_[found->second];
}

ContactRecord& ContactTable::create(std::uint64_t key, std::uint32_t a, std::uint32_t b, std::int32_t wall,
                                    std::int32_t pebble_a, std::int32_t pebble_b, const ContactProperties& p,
                                    const Eigen::Vector3d& normal) {
  ContactRecord c;
  c.a = a;
  c.b = b;
  c.wall = wall;
  c.pebble_a = pebble_a;
  c.pebble_b = pebble_b;
  c.model = host::make_contact_model(prototype_);
  plugin::ContactModelMechanical& m = *c.model;
  m.setProperty(index_.convention, std::string(convention_name(convention_)));
  m.setProperty(index_.young_1, p.young_modulus_1);
  m.setProperty(index_.young_2, p.young_modulus_2);
  m.setProperty(index_.poisson_1, p.poisson_ratio_1);
  m.setProperty(index_.poisson_2, p.poisson_ratio_2);
  m.setProperty(index_.friction, p.friction);
  m.setProperty(index_.normal_damping, p.normal_damping_ratio);
  m.setProperty(index_.shear_damping, p.shear_damping_ratio);
  if (p.shape_1 != nullptr) {
    m.setProperty(index_.aspect_1, p.shape_1->aspect_ratio);
    m.setProperty(index_.sphericity_1, p.shape_1->sphericity_index);
    m.setProperty(index_.diameter_1, p.shape_1->equivalent_diameter);
  }
  if (p.shape_2 != nullptr) {
    m.setProperty(index_.aspect_2, p.shape_2->aspect_ratio);
    m.setProperty(index_.sphericity_2, p.shape_2->sphericity_index);
    m.setProperty(index_.diameter_2, p.shape_2->equivalent_diameter);
  }
  c.axes = host::initial_axes(normal);
  c.needs_validate = true;  // validated with its first state (update), as PFC at creation
  records_.push_back(std::move(c));
  lookup_[key] = records_.size() - 1;
  return records_.back();
}

bool ContactTable::update(ContactRecord& c, const ContactMotion& motion, const EndInput* end_1, const EndInput& end_2,
                          double dt, bool energy_tracking, bool wall_results, std::uint64_t step) {
  c.gap = motion.gap;
  c.contact_point = motion.point;
  if (c.axes.normal.dot(motion.normal) < kAxesReplacementCosine && c.active)
    replace_axes(c, motion.normal);
  else
    c.axes = host::transport_axes(c.axes, motion.normal);
  // PFC's second turn of the contact frame: the pair's mean spin about the normal twists the shear
  // axes (and so the stored shear force) with the bodies.
  if (const double twist = motion.spin.dot(c.axes.normal) * dt; twist != 0.0) {
    double co = 1.0, si = 0.0;
    small_angle_cos_sin(twist, co, si);
    const Eigen::Vector3d s_axis = co * c.axes.shear_s + si * c.axes.shear_t;
    c.axes.shear_t = c.axes.normal.cross(s_axis);
    c.axes.shear_s = s_axis;
  }
  plugin::ContactState state;
  state.gap = motion.gap;
  state.relative_translation_increment = c.axes.to_local(motion.relative_velocity * dt);
  state.effective_mass = motion.effective_mass;
  state.energy_tracking = energy_tracking;
  if (end_1 != nullptr) describe_end(state.end1, *end_1, c.axes);
  describe_end(state.end2, end_2, c.axes);
  if (c.needs_validate) {
    c.model->validate(state, dt);
    c.needs_validate = false;
  }
  const bool active = c.model->checkActivity(motion.gap);
  state.activated = active && !c.active;
  if (active) {
    c.model->forceDisplacementLaw(state, dt);
  } else if (c.active) {
    c.model->resetForcesAndMoments();
  }
  c.active = active;
  if (!active) return false;
  c.force = c.axes.to_global(c.model->getForce());  // on end 2
  if (!c.force.allFinite())
    throw EngineError(fmt::format("step {}: contact force on body {} is not finite", step, c.b));
  c.moment_2 = c.axes.to_global(c.model->getMomentOn2());
  if (wall_results) {
    c.dashpot = 0.0;
    if (index_.normal_dashpot_force != 0) {
      const plugin::PropertyValue value = c.model->getProperty(index_.normal_dashpot_force);
      if (const auto* d = std::get_if<double>(&value)) c.dashpot = *d;
    }
    c.normal_stiffness = c.model->getEffectiveTranslationalStiffness().normal;
  } else {
    c.moment_1 = c.axes.to_global(c.model->getMomentOn1());
  }
  return true;
}

void ContactTable::retire(ContactRecord& c) {
  if (energy_index_.dashpot != 0) retired_dashpot_energy_ += c.model->getEnergy(energy_index_.dashpot);
  if (energy_index_.slip != 0) retired_slip_energy_ += c.model->getEnergy(energy_index_.slip);
  c.model->resetForcesAndMoments();
}

// PFC's hand-over (a ball moving from one wall facet to the next): a new model, cloned from the old
// one with its properties copied, takes the old one's shear force turned into the new axes and its
// energies (propagateStateInformation adds them to the new model and zeroes the old one's); the old
// model is then freed. The new model is validated before its first law call.
void ContactTable::replace_axes(ContactRecord& c, const Eigen::Vector3d& normal) {
  host::ModelPtr fresh = host::make_contact_model(*c.model);
  const plugin::LocalAxes fresh_axes = host::initial_axes(normal);
  fresh->propagateStateInformation(*c.model, c.axes, fresh_axes);
  retire(c);  // its energies were handed over (zero now); frees nothing the new model needs
  c.model = std::move(fresh);
  c.axes = fresh_axes;
  c.needs_validate = true;
  ++axes_replacements_;
}

void ContactTable::remove_stale(std::uint64_t pass, std::vector<std::int32_t>& pair_contact) {
  for (std::size_t i = 0; i < records_.size();) {
    ContactRecord& c = records_[i];
    if (c.seen > pass || !c.model->isOKToDelete()) {
      ++i;
      continue;
    }
    retire(c);
    lookup_.erase(key_of(c));
    if (c.pair_slot >= 0) pair_contact[c.pair_slot] = -1;
    if (i + 1 != records_.size()) {
      records_[i] = std::move(records_.back());
      const ContactRecord& moved = records_[i];
      lookup_[key_of(moved)] = i;
      if (moved.pair_slot >= 0) pair_contact[moved.pair_slot] = static_cast<std::int32_t>(i);
    }
    records_.pop_back();
  }
}

void ContactTable::begin_cycles() {
  for (ContactRecord& c : records_) c.needs_validate = true;
}

void ContactTable::set_body_friction(double friction) {
  for (ContactRecord& c : records_)
    if (c.wall < 0 && c.model->setProperty(index_.friction, friction)) c.needs_validate = true;
}

void ContactTable::rebuild_lookup() {
  lookup_.clear();
  for (std::size_t i = 0; i < records_.size(); ++i) {
    records_[i].pair_slot = -1;
    lookup_[key_of(records_[i])] = i;
  }
}

void ContactTable::clear() {
  records_.clear();
  lookup_.clear();
}

double ContactTable::dashpot_energy() const {
  double sum = retired_dashpot_energy_;
  if (energy_index_.dashpot != 0)
    for (const ContactRecord& c : records_) sum += c.model->getEnergy(energy_index_.dashpot);
  return sum;
}

double ContactTable::slip_energy() const {
  double sum = retired_slip_energy_;
  if (energy_index_.slip != 0)
    for (const ContactRecord& c : records_) sum += c.model->getEnergy(energy_index_.slip);
  return sum;
}

double ContactTable::strain_energy() const {
  double sum = 0.0;
  if (energy_index_.strain != 0)
    for (const ContactRecord& c : records_) sum += c.model->getEnergy(energy_index_.strain);
  return sum;
}

double ContactTable::effective_radius(const ContactRecord& c) const {
  if (index_.effective_radius == 0) return 0.0;
  const plugin::PropertyValue value = c.model->getProperty(index_.effective_radius);
  const auto* r = std::get_if<double>(&value);
  return r != nullptr ? *r : 0.0;
}

}  // namespace hertzmorph::engine
