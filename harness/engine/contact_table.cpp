#include "engine/contact_table.h"

#include <algorithm>
#include <fmt/format.h>

#include "engine/parallel.h"
#include "hertzmorph/rotation.h"
#include "host/checked_model.h"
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

// Carries c's axes to the new normal (unless this update replaced them), then twists them by the
// pair's mean spin about the normal (PFC's second turn of the contact frame), which turns the
// stored shear force with the bodies.
void carry_axes(ContactRecord& c, const ContactMotion& motion, double dt) {
  if (!c.axes_replaced) c.axes = host::transport_axes(c.axes, motion.normal);
  if (const double twist = motion.spin.dot(c.axes.normal) * dt; twist != 0.0) {
    double co = 1.0, si = 0.0;
    small_angle_cos_sin(twist, co, si);
    const Eigen::Vector3d s_axis = co * c.axes.shear_s + si * c.axes.shear_t;
    c.axes.shear_t = c.axes.normal.cross(s_axis);
    c.axes.shear_s = s_axis;
  }
}

// One end's geometry for the model, its shear axes from the contact's local axes.
void describe_end(plugin::EndGeometry& end, const EndInput& in, bool has_point, const plugin::LocalAxes& local) {
  const PrincipalCurvatures k = host_curvatures(in);
  end.principal_curvature[0] = k.major;
  end.principal_curvature[1] = k.minor;
  if (has_point) {
    end.surface_point_body = in.point_body;
    end.has_surface_point = true;
  }
  if (in.rotation != nullptr) {
    end.shear_s_body = in.rotation->transpose() * local.shear_s;
    end.shear_t_body = in.rotation->transpose() * local.shear_t;
    end.has_shear_axes = true;
  }
}

}  // namespace

PrincipalCurvatures host_curvatures(const EndInput& in) {
  const SemiAxes& axes = *in.axes;
  return in.pebble_radius > 0.0 ? PrincipalCurvatures{1.0 / in.pebble_radius, 1.0 / in.pebble_radius}
         : axes.is_sphere()     ? PrincipalCurvatures{1.0 / axes.a, 1.0 / axes.a}
                                : principal_curvatures(axes, in.point_body);
}

ContactTable::ContactTable(const plugin::ContactModelMechanical& prototype, Convention convention,
                           ContactKernel kernel)
    : prototype_(prototype), convention_(convention) {
  select_kernel(kernel);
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

ContactKernel ContactTable::kernel_for(const plugin::ContactModelMechanical& prototype, Convention convention,
                                       ContactKernel requested) {
  const plugin::BatchLaw* law = host::batch_law_of(prototype);
  if (requested == ContactKernel::pfc || law == nullptr || !law->supports(convention)) return ContactKernel::pfc;
  return requested == ContactKernel::fast && law->version() >= plugin::kFastLawVersion ? ContactKernel::fast
                                                                                     : ContactKernel::batch;
}

void ContactTable::select_kernel(ContactKernel kernel) {
  requested_ = kernel;
  const ContactKernel target = kernel_for(prototype_, convention_, kernel);
  if (target == this->kernel()) return;
  // The state back into the models (the fast kernel's in a frame of each contact's plane, which
  // becomes the record's axes), then out of them into the new kernel's arrays.
  if (batch_ != nullptr)
    for (std::size_t i = 0; i < records_.size(); ++i) batch_store_model(i);
  if (fast_law_ != nullptr)
    for (std::size_t i = 0; i < records_.size(); ++i) {
      ContactRecord& c = records_[i];
      fast_store_model(i);
      c.local_force = local_force(c);
      c.axes = axes(c);
    }
  batch_ = fast_law_ = nullptr;
  fast_.clear();
  if (target == ContactKernel::pfc) return;
  const plugin::BatchLaw* law = host::batch_law_of(prototype_);
  if (target == ContactKernel::batch) {
    batch_ = law;
    store_.resize(records_.size());
  } else {
    fast_law_ = law;
    fast_.resize(records_.size());
  }
  for (std::size_t i = 0; i < records_.size(); ++i) {
    if (batch_ != nullptr)
      batch_load_model(i);
    else
      fast_load_model(i);
    records_[i].needs_validate = true;  // its coefficient set, at its next update
  }
  validations_pending_ = true;
}

ContactRecord* ContactTable::find(std::uint64_t key) {
  const std::int64_t found = lookup_.find(key);
  return found < 0 ? nullptr : &records_[static_cast<std::size_t>(found)];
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
  validations_pending_ = true;
  records_.push_back(std::move(c));
  ++layout_generation_;
  staged_.emplace_back();
  lookup_.assign(key, records_.size() - 1);
  if (batch_ != nullptr) {
    store_.resize(records_.size());
    batch_load_model(records_.size() - 1);
  }
  if (fast_law_ != nullptr) {
    fast_.emplace_back();
    fast_load_model(records_.size() - 1);
  }
  return records_.back();
}

void ContactTable::update_staged(double dt, bool energy_tracking, std::uint64_t step, int threads,
                                 const std::function<void(std::size_t)>& after, const std::uint16_t* owner) {
  if (fast_law_ != nullptr) return update_staged_fast(dt, energy_tracking, step, threads, after, owner);
  prepare_staged();
  const std::size_t count = staged_list_.size();
  all_staged_generation_ = count == records_.size() ? layout_generation_ : kNoGeneration;
  contact_updates_ += count;
  if (batch_ == nullptr) {
    parallel_for(count, threads, [&](std::size_t n) {
      const std::uint32_t i = staged_list_[n];
      update_pfc(records_[i], staged_[i], dt, energy_tracking, step);
    });
    return;
  }
  // In chunks of contacts, each chunk whole on one thread: its inputs staged, the law in one call,
  // its results read back, while the chunk's records and arrays are still in cache (three loops over
  // all contacts streamed them from memory three times). Each thread takes a contiguous block of
  // chunks (parallel_for); the first failure (in contact order) is rethrown, as on one thread.
  constexpr std::size_t kChunk = 256;
  const std::size_t chunks = (count + kChunk - 1) / kChunk;
  const plugin::BatchArrays& arrays = store_.arrays();
  parallel_for(chunks, threads, [&](std::size_t chunk) {
    const std::size_t begin = chunk * kChunk, end = std::min(count, begin + kChunk);
    for (std::size_t n = begin; n < end; ++n) stage_batch_inputs(staged_list_[n], dt);
    std::size_t failed = 0;
    batch_->update(store_.sets().data(), arrays, staged_list_.data() + begin, end - begin, dt, energy_tracking,
                   &failed);
    for (std::size_t n = begin; n < end; ++n) read_batch_results(staged_list_[n], step);
  });
}

void ContactTable::prepare_staged() {
  staged_list_.clear();
  for (std::size_t i = 0; i < records_.size(); ++i) {
    ContactRecord& c = records_[i];
    if (!c.staged) continue;
    c.staged = false;
    staged_list_.push_back(static_cast<std::uint32_t>(i));
    c.axes_replaced = c.active && c.axes.normal.dot(staged_[i].motion.normal) < kAxesReplacementCosine;
    if (c.axes_replaced) replace_axes(c, staged_[i].motion.normal);
    if (batch_ != nullptr && c.needs_validate) {
      // The batch path's validate: the coefficients of the model's properties, shared by equal sets.
      store_.coefficient_set()[i] = store_.intern(batch_->coefficients(host::unchecked(*c.model)));
      c.needs_validate = false;
    }
  }
}

void ContactTable::update_pfc(ContactRecord& c, const ContactGeometry& g, double dt, bool energy_tracking,
                              std::uint64_t step) {
  const ContactMotion& motion = g.motion;
  carry_axes(c, motion, dt);
  plugin::ContactState state;
  state.gap = c.gap;
  state.relative_translation_increment = c.axes.to_local(motion.relative_velocity * dt);
  state.effective_mass = motion.effective_mass;
  state.energy_tracking = energy_tracking;
  if (g.has_end_1) describe_end(state.end1, g.end_1, g.has_point_1, c.axes);
  describe_end(state.end2, g.end_2, g.has_point_2, c.axes);
  if (c.needs_validate) {
    c.model->validate(state, dt);
    c.needs_validate = false;
  }
  const bool active = c.model->checkActivity(c.gap);
  state.activated = active && !c.active;
  if (active) {
    c.model->forceDisplacementLaw(state, dt);
  } else if (c.active) {
    c.model->resetForcesAndMoments();
  }
  c.active = active;
  if (!active) return;
  c.local_force = c.model->getForce();
  c.force = c.axes.to_global(c.local_force);  // on end 2
  if (!c.force.allFinite())
    throw EngineError(fmt::format("step {}: contact force on body {} is not finite", step, c.b));
  c.moment_2 = c.axes.to_global(c.model->getMomentOn2());
  if (c.wall >= 0) {  // the wall servo's: the dashpot force it leaves out and its gain
    c.dashpot = 0.0;
    if (index_.normal_dashpot_force != 0) {
      const plugin::PropertyValue value = c.model->getProperty(index_.normal_dashpot_force);
      if (const auto* d = std::get_if<double>(&value)) c.dashpot = *d;
    }
    c.normal_stiffness = c.model->getEffectiveTranslationalStiffness().normal;
  } else {
    c.moment_1 = c.axes.to_global(c.model->getMomentOn1());
  }
}

void ContactTable::stage_batch_inputs(std::size_t i, double dt) {
  ContactRecord& c = records_[i];
  const ContactGeometry& g = staged_[i];
  const ContactMotion& motion = g.motion;
  carry_axes(c, motion, dt);
  store_.gap()[i] = c.gap;
  const Eigen::Vector3d increment = c.axes.to_local(motion.relative_velocity * dt);
  for (int k = 0; k < 3; ++k) store_.increment()[3 * i + k] = increment[k];
  store_.effective_mass()[i] = motion.effective_mass;
  const plugin::LawCoefficients& coefficients = store_.sets()[store_.coefficient_set()[i]];
  for (int end = 0; end < 2; ++end) {
    const bool present = end == 1 || g.has_end_1;
    const EndInput& in = end == 0 ? g.end_1 : g.end_2;
    // The host's curvatures only for an end whose model has no shape (the law reads them only then).
    const PrincipalCurvatures k = present && !coefficients.end[end].has_shape ? host_curvatures(in)
                                                                               : PrincipalCurvatures{0.0, 0.0};
    store_.host_curvature(end)[2 * i] = k.major;
    store_.host_curvature(end)[2 * i + 1] = k.minor;
    const bool has_point = present && (end == 0 ? g.has_point_1 : g.has_point_2);
    store_.has_surface_point(end)[i] = has_point ? 1 : 0;
    if (has_point)
      for (int k3 = 0; k3 < 3; ++k3) store_.surface_point(end)[3 * i + k3] = in.point_body[k3];
  }
}

void ContactTable::read_batch_results(std::size_t i, std::uint64_t step) {
  ContactRecord& c = records_[i];
  const plugin::BatchArrays& a = store_.arrays();
  c.active = a.active[i] != 0;
  if (!c.active) return;
  // getForce: the Hertz and dashpot forces, normal and shear, as the model sums them.
  c.local_force = {a.hertz_force[i] + a.normal_dashpot_force[i], a.shear_force[2 * i] + a.shear_dashpot_force[2 * i],
                   a.shear_force[2 * i + 1] + a.shear_dashpot_force[2 * i + 1]};
  c.force = c.axes.to_global(c.local_force);
  if (!c.force.allFinite())
    throw EngineError(fmt::format("step {}: contact force on body {} is not finite", step, c.b));
  if (!(c.local_force.cwiseAbs().maxCoeff() <= host::kMaxPluginForce))
    throw host::PluginCallError(fmt::format("{}: batch law: contact force ({:.6g}, {:.6g}, {:.6g}) N on body {} is "
                                            "beyond the limit of {:g} N per component",
                                            host::label_of(prototype_), c.local_force.x(), c.local_force.y(),
                                            c.local_force.z(), c.b, host::kMaxPluginForce));
  c.moment_1.setZero();  // a batch law's models have no contact moments (batch_law.h)
  c.moment_2.setZero();
  if (c.wall >= 0) {
    c.dashpot = a.normal_dashpot_force[i];
    c.normal_stiffness = a.timestep_stiffness[2 * i];
  }
}

void ContactTable::batch_store_model(std::size_t i) const {
  batch_->store(store_.arrays(), i, host::unchecked(*records_[i].model));
}

void ContactTable::batch_load_model(std::size_t i) {
  batch_->load(host::unchecked(*records_[i].model), store_.arrays(), i);
  store_.arrays().active[i] = records_[i].active ? 1 : 0;
}

const plugin::ContactModelMechanical& ContactTable::model(const ContactRecord& c) const {
  if (batch_ != nullptr) batch_store_model(index(c));
  if (fast_law_ != nullptr) fast_store_model(index(c));
  return *c.model;
}

plugin::LocalAxes ContactTable::axes(const ContactRecord& c) const {
  return fast_law_ != nullptr ? host::plane_axes(c.axes.normal) : c.axes;
}

Eigen::Vector3d ContactTable::local_force(const ContactRecord& c) const {
  return fast_law_ != nullptr ? axes(c).to_local(c.force) : c.local_force;
}

Eigen::Vector3d ContactTable::fast_shear_force(const ContactRecord& c) const {
  const plugin::FastContact& f = fast_.at(index(c));
  return {f.shear_force[0], f.shear_force[1], f.shear_force[2]};
}

void ContactTable::set_fast_shear_force(const ContactRecord& c, const Eigen::Vector3d& shear_force) {
  plugin::FastContact& f = fast_.at(index(c));
  for (int k = 0; k < 3; ++k) f.shear_force[k] = shear_force[k];
}

plugin::EffectiveStiffness ContactTable::timestep_stiffness(const ContactRecord& c) const {
  if (fast_law_ != nullptr) {
    const plugin::FastContact& f = fast_[index(c)];
    return {f.timestep_stiffness[0], f.timestep_stiffness[1]};
  }
  if (batch_ == nullptr) return c.model->getEffectiveTranslationalStiffness();
  const std::size_t i = index(c);
  return {store_.arrays().timestep_stiffness[2 * i], store_.arrays().timestep_stiffness[2 * i + 1]};
}

// A contact leaves (deleted, or its model handed over): its accumulated energies are kept.
void ContactTable::retire(ContactRecord& c) {
  if (fast_law_ != nullptr) {  // the fast kernel's hand-over keeps a contact's energies (fast_replace_axes)
    const plugin::FastContact& f = fast_[index(c)];
    if (energy_index_.dashpot != 0 && f.has_energies != 0) retired_dashpot_energy_ += f.dashpot_energy;
    if (energy_index_.slip != 0 && f.has_energies != 0) retired_slip_energy_ += f.slip_energy;
    return;
  }
  if (batch_ != nullptr && !c.axes_replaced) {  // the arrays hold its energies (a hand-over: its model)
    const plugin::BatchArrays& a = store_.arrays();
    const std::size_t i = index(c);
    if (energy_index_.dashpot != 0 && a.has_energies[i] != 0) retired_dashpot_energy_ += a.dashpot_energy[i];
    if (energy_index_.slip != 0 && a.has_energies[i] != 0) retired_slip_energy_ += a.slip_energy[i];
    return;
  }
  if (energy_index_.dashpot != 0) retired_dashpot_energy_ += c.model->getEnergy(energy_index_.dashpot);
  if (energy_index_.slip != 0) retired_slip_energy_ += c.model->getEnergy(energy_index_.slip);
  c.model->resetForcesAndMoments();
}

// PFC's hand-over (a ball moving from one wall facet to the next): a new model, cloned from the old
// one with its properties copied, takes the old one's shear force turned into the new axes and its
// energies (propagateStateInformation adds them to the new model and zeroes the old one's); the old
// model is then freed. The new model is validated before its first law call.
void ContactTable::replace_axes(ContactRecord& c, const Eigen::Vector3d& normal) {
  if (batch_ != nullptr) batch_store_model(index(c));  // the hand-over works on the models
  host::ModelPtr fresh = host::make_contact_model(*c.model);
  const plugin::LocalAxes fresh_axes = host::initial_axes(normal);
  fresh->propagateStateInformation(*c.model, c.axes, fresh_axes);
  retire(c);  // its energies were handed over (zero now); frees nothing the new model needs
  c.model = std::move(fresh);
  c.axes = fresh_axes;
  c.needs_validate = true;
  if (batch_ != nullptr) batch_load_model(index(c));
  ++axes_replacements_;
}

void ContactTable::remove_stale(std::uint64_t pass, std::vector<std::int32_t>& pair_contact,
                                std::vector<std::int32_t>& wall_contact) {
  // Every record staged in this pass's update was seen in it (stage_contact marks both): none is stale.
  const bool all_seen = all_staged_generation_ == layout_generation_;
  all_staged_generation_ = kNoGeneration;
  if (all_seen) return;
  for (std::size_t i = 0; i < records_.size();) {
    ContactRecord& c = records_[i];
    if (c.seen > pass || !c.model->isOKToDelete()) {
      ++i;
      continue;
    }
    c.axes_replaced = false;
    retire(c);
    lookup_.erase(key_of(c));
    if (c.pair_slot >= 0) pair_contact[c.pair_slot] = -1;
    if (c.wall_slot >= 0) wall_contact[c.wall_slot] = -1;
    if (i + 1 != records_.size()) {
      records_[i] = std::move(records_.back());
      staged_[i] = staged_.back();
      if (batch_ != nullptr) store_.move(records_.size() - 1, i);
      if (fast_law_ != nullptr) fast_[i] = fast_.back();
      const ContactRecord& moved = records_[i];
      lookup_.assign(key_of(moved), i);
      if (moved.pair_slot >= 0) pair_contact[moved.pair_slot] = static_cast<std::int32_t>(i);
      if (moved.wall_slot >= 0) wall_contact[moved.wall_slot] = static_cast<std::int32_t>(i);
    }
    records_.pop_back();
    ++layout_generation_;
    staged_.pop_back();
    if (batch_ != nullptr) store_.resize(records_.size());
    if (fast_law_ != nullptr) fast_.pop_back();
  }
}

void ContactTable::begin_cycles() {
  for (ContactRecord& c : records_) c.needs_validate = true;
  validations_pending_ = true;
}

void ContactTable::set_body_friction(double friction) {
  for (ContactRecord& c : records_)
    // PFC validates again where setProperty asks; the batch path's coefficients follow every change.
    if (c.wall < 0 && (c.model->setProperty(index_.friction, friction) || batch_ != nullptr || fast_law_ != nullptr))
      c.needs_validate = true;
  validations_pending_ = true;
}

void ContactTable::rebuild_lookup() {
  ++layout_generation_;  // after a restore: the records may be new
  lookup_.clear();
  staged_.assign(records_.size(), ContactGeometry{});
  if (batch_ != nullptr) store_.resize(records_.size());
  if (fast_law_ != nullptr) fast_.assign(records_.size(), plugin::FastContact{});
  for (std::size_t i = 0; i < records_.size(); ++i) {
    records_[i].pair_slot = -1;
    records_[i].wall_slot = -1;
    records_[i].staged = false;
    lookup_.assign(key_of(records_[i]), i);
    if (batch_ != nullptr) batch_load_model(i);
    if (fast_law_ != nullptr) fast_load_model(i);
    if (batch_ != nullptr || fast_law_ != nullptr) records_[i].needs_validate = true;  // its coefficient set
  }
  validations_pending_ = true;
}

void ContactTable::clear() {
  records_.clear();
  ++layout_generation_;
  staged_.clear();
  store_.resize(0);
  fast_.clear();
  lookup_.clear();
}

// The sum over the contacts of one energy, after `sum` (the retired contacts' part), in contact order.
double ContactTable::energy_sum(double sum, unsigned energy, const double* batch_energy) const {
  if (energy == 0) return sum;
  if (fast_law_ != nullptr) {
    const double plugin::FastContact::*member = energy == energy_index_.strain  ? &plugin::FastContact::strain_energy
                                                : energy == energy_index_.slip ? &plugin::FastContact::slip_energy
                                                                                : &plugin::FastContact::dashpot_energy;
    for (const plugin::FastContact& f : fast_) sum += f.has_energies != 0 ? f.*member : 0.0;
    return sum;
  }
  if (batch_ == nullptr) {
    for (const ContactRecord& c : records_) sum += c.model->getEnergy(energy);
    return sum;
  }
  const std::uint8_t* has_energies = store_.arrays().has_energies;
  for (std::size_t i = 0; i < records_.size(); ++i) sum += has_energies[i] != 0 ? batch_energy[i] : 0.0;
  return sum;
}

double ContactTable::dashpot_energy() const {
  return energy_sum(retired_dashpot_energy_, energy_index_.dashpot, store_.arrays().dashpot_energy);
}
double ContactTable::slip_energy() const {
  return energy_sum(retired_slip_energy_, energy_index_.slip, store_.arrays().slip_energy);
}
double ContactTable::strain_energy() const {
  return energy_sum(0.0, energy_index_.strain, store_.arrays().strain_energy);
}

double ContactTable::effective_radius(const ContactRecord& c) const {
  if (index_.effective_radius == 0) return 0.0;
  if (fast_law_ != nullptr) return fast_[index(c)].effective_radius;
  if (batch_ != nullptr) return store_.arrays().effective_radius[index(c)];
  const plugin::PropertyValue value = c.model->getProperty(index_.effective_radius);
  const auto* r = std::get_if<double>(&value);
  return r != nullptr ? *r : 0.0;
}

}  // namespace hertzmorph::engine
