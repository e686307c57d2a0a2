// The fast kernel of the contact table (engine/contact_kernel.h): each staged contact in one pass,
// its step the shared fast kernel's (kernel/fast_contact.h: the history in global axes turned with
// the contact plane, the plugin's fast law called on it in place, its force read back in global
// axes). No local axes are carried: the record keeps only its last normal.
#include <algorithm>
#include <fmt/format.h>

#include "engine/contact_table.h"
#include "engine/parallel.h"
#include "kernel/fast_contact.h"
#include "host/checked_model.h"
#include "host/contact_axes.h"

namespace hertzmorph::engine {

using Vector3Map = Eigen::Map<Eigen::Vector3d>;

// Every staged contact in one parallel pass over the table (no serial pass over it but the validation
// of new coefficient sets, when some contact needs one), each in record order on its thread (the
// one that staged it, where the caller says which: `owner`): the hand-over of axes where its normal
// jumped, then its update. The counts per thread, summed after.
void ContactTable::update_staged_fast(double dt, bool energy_tracking, std::uint64_t step, int threads,
                                      const std::function<void(std::size_t)>& after, const std::uint16_t* owner) {
  if (validations_pending_) {
    for (std::size_t i = 0; i < records_.size(); ++i) {
      ContactRecord& c = records_[i];
      if (!c.needs_validate) continue;
      fast_[i].coefficient_set = store_.intern(fast_law_->coefficients(host::unchecked(*c.model)));
      c.needs_validate = false;
    }
    validations_pending_ = false;
  }
  fast_tallies_.assign(static_cast<std::size_t>(std::max(1, threads)), FastTally{});
  const auto update = [&](std::size_t i) {
    ContactRecord& c = records_[i];
    if (!c.staged) {
      if (after) after(i);
      return;
    }
    c.staged = false;
    FastTally& tally = fast_tallies_[static_cast<std::size_t>(thread_index())];
    ++tally.updates;
    if (c.idle) {  // staying inactive: its normal is staged already (stage_idle), its state stays
      c.idle = false;
      c.axes_replaced = false;
      if (after) after(i);
      return;
    }
    const Eigen::Vector3d& normal = staged_[i].motion.normal;
    c.axes_replaced = kernel::hands_over(c.active, c.axes.normal, normal);
    if (c.axes_replaced) {
      fast_replace_axes(c, normal);
      ++tally.replacements;
    }
    update_fast(i, dt, energy_tracking, step);
    if (after) after(i);
  };
  if (owner != nullptr)
    parallel_for_owned(records_.size(), threads, owner, update);
  else
    parallel_for(records_.size(), threads, update);
  std::uint64_t staged = 0;
  for (const FastTally& tally : fast_tallies_) {
    staged += tally.updates;
    axes_replacements_ += tally.replacements;
  }
  contact_updates_ += staged;
  all_staged_generation_ = staged == records_.size() ? layout_generation_ : kNoGeneration;
}

void ContactTable::update_fast(std::size_t i, double dt, bool energy_tracking, std::uint64_t step) {
  ContactRecord& c = records_[i];
  plugin::FastContact& f = fast_[i];
  const ContactGeometry& g = staged_[i];
  const ContactMotion& motion = g.motion;
  kernel::prepare(f, c.axes.normal, c.axes_replaced, motion.normal, c.gap, motion.relative_velocity, motion.spin,
                  motion.effective_mass, dt);
  c.axes.normal = motion.normal;
  const plugin::LawCoefficients& coefficients = store_.sets()[f.coefficient_set];
  for (int end = 0; end < 2; ++end) {
    const bool present = end == 1 || g.has_end_1;
    const EndInput& in = end == 0 ? g.end_1 : g.end_2;
    // The host's curvatures only for an end whose model has no shape (the law reads them only then).
    if (present && !coefficients.end[end].has_shape) {
      const PrincipalCurvatures k = host_curvatures(in);
      f.host_curvature[end][0] = k.major;
      f.host_curvature[end][1] = k.minor;
    }
    const bool has_point = present && (end == 0 ? g.has_point_1 : g.has_point_2);
    f.has_surface_point[end] = has_point ? 1 : 0;
    if (has_point) Vector3Map(f.surface_point[end]) = in.point_body;
  }
  std::size_t failed = 0;
  fast_law_->update_global(store_.sets().data(), &f, 1, dt, energy_tracking, &failed);
  c.active = f.active != 0;
  if (!c.active) return;
  const Eigen::Vector3d force = kernel::contact_force(f);
  if (!force.allFinite())
    throw EngineError(fmt::format("step {}: contact force on body {} is not finite", step, c.b));
  if (!(force.cwiseAbs().maxCoeff() <= host::kMaxPluginForce))
    throw host::PluginCallError(fmt::format("{}: fast law: contact force ({:.6g}, {:.6g}, {:.6g}) N on body {} is "
                                            "beyond the limit of {:g} N per component",
                                            host::label_of(prototype_), force.x(), force.y(), force.z(), c.b,
                                            host::kMaxPluginForce));
  c.force = force;  // its moments stay zero: a batch law's models have none (batch_law.h; fast_load_model)
  if (c.wall >= 0) {
    c.dashpot = f.normal_dashpot_force;
    c.normal_stiffness = f.timestep_stiffness[0];
  }
}

// PFC's hand-over (ContactTable::replace_axes) as the fast kernel's state sees it: a fresh model's
// results (zero), the old shear force turned into the new plane by the minimal rotation (what
// propagateStateInformation hands over), the energies kept.
void ContactTable::fast_replace_axes(ContactRecord& c, const Eigen::Vector3d& normal) {
  plugin::FastContact& f = fast_[index(c)];
  kernel::hand_over(f, c.axes.normal, normal);
  c.axes.normal = normal;
  // Its coefficient set stays: the new model's properties are the old one's (PFC validates the new
  // model; its coefficients are these). The caller counts the replacement.
}

void ContactTable::fast_store_model(std::size_t i) const {
  fast_law_->store_global(fast_[i], axes(records_[i]), host::unchecked(*records_[i].model));
}

void ContactTable::fast_load_model(std::size_t i) {
  ContactRecord& c = records_[i];
  fast_law_->load_global(host::unchecked(*c.model), c.axes, fast_[i]);
  fast_[i].active = c.active ? 1 : 0;
  c.moment_1.setZero();  // and zero from here on: the fast kernel's contacts have no moments
  c.moment_2.setZero();
}

void ContactTable::permute(const std::vector<std::uint32_t>& order) {
  if (fast_law_ == nullptr || order.size() != records_.size())
    throw EngineError(fmt::format("contact table: a reorder of {} records for {} (fast kernel only)", order.size(),
                                  records_.size()));
  std::vector<ContactRecord> records;
  std::vector<ContactGeometry> staged;
  std::vector<plugin::FastContact> fast;
  records.reserve(order.size());
  staged.reserve(order.size());
  fast.reserve(order.size());
  for (const std::uint32_t from : order) {
    records.push_back(std::move(records_[from]));
    staged.push_back(staged_[from]);
    fast.push_back(fast_[from]);
  }
  records_.swap(records);
  ++layout_generation_;
  staged_.swap(staged);
  fast_.swap(fast);
  for (std::size_t i = 0; i < records_.size(); ++i) lookup_.assign(key_of(records_[i]), i);
}

}  // namespace hertzmorph::engine
