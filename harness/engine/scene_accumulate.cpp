// The end of the update stage and the accumulate stage of a step (scene.h): each contact's share of
// the sums, computed in parallel (each writes only its own share), and the shares added in contact
// order: into each body by the thread that owns the body (its own contacts, listed in contact order),
// into the walls and the unbalanced-force sum on one thread. Only the additions keep an order, the
// same on any thread count: that is what makes the result independent of it. On one thread the fast
// kernel adds each contact's share as it is updated (add_share): in contact order, every body, wall
// and sum then receives the same terms in the same order, with no shares stored.
#include <cmath>
#include <fmt/format.h>

#include "engine/integrator.h"
#include "engine/parallel.h"
#include "engine/scene.h"

namespace hertzmorph::engine {

// After the table's update: the overlap limit (the run stops at the first contact beyond it, in
// contact order) and each contact's share of the sums, in parallel.
void Scene::prepare_shares(double dt, int threads) {
  resize_shares();
  // Read only but for contact i's own share; parallel_for rethrows the lowest contact's error: the
  // first in contact order.
  parallel_for(table_.records().size(), threads, [&](std::size_t i) { share_of(i, dt); });
}

void Scene::resize_shares() {
  const std::size_t n = table_.records().size();
  shares_.resize(n);
  share_magnitude_.resize(n);
  share_applies_.resize(n);
}

bool Scene::share_applies(const ContactRecord& c, double dt) const {
  if (!(c.seen == passes_ + 1 && c.active)) return false;
  const std::size_t b = c.b;
  const double shortest =
      c.wall >= 0 ? bodies.axes[b].shortest() : std::min(bodies.axes[b].shortest(), bodies.axes[c.a].shortest());
  if (-c.gap > settings.overlap_limit * shortest)
    throw EngineError(fmt::format(
        "step {}, t = {:.6g} s: contact {} - body {}: overlap {:.4g} m exceeds {} x the shortest semi-axis "
        "({:.4g} m); the timestep {:.3g} s is too large or the bodies move too fast",
        steps_ + 1, time_ + dt, c.wall >= 0 ? fmt::format("wall {}", c.wall) : fmt::format("body {}", c.a), b, -c.gap,
        settings.overlap_limit, settings.overlap_limit * shortest, dt));
  return true;
}

void Scene::share_of(std::size_t i, double dt) {
  const ContactRecord& c = table_.records()[i];
  ContactShare& share = shares_[i];
  share.applies = share_applies(c, dt);
  share_applies_[i] = share.applies ? 1 : 0;
  share_magnitude_[i] = 0.0;
  if (!share.applies) return;
  share.a = c.a;
  share.b = c.b;
  share.wall = c.wall;
  share.force = c.force;
  share_magnitude_[i] = c.force.norm();
  // The lever arm from end 2's centre, in a periodic cell its image nearest end 1 (the one the
  // contact was found with: the positions have not changed since).
  const Eigen::Vector3d centre_b = c.wall < 0 ? image_of(c.b, c.a) : bodies.position[c.b];
  share.torque_2 = (c.contact_point - centre_b).cross(c.force) + c.moment_2;
  if (c.wall < 0) share.torque_1 = (c.contact_point - bodies.position[c.a]).cross(-c.force) + c.moment_1;
}

// accumulate's additions for contact i, made at once: on one thread, in contact order, each body
// and each wall then receives its contacts' terms in the order accumulate adds them, and so do the
// unbalanced-force sums (the same bits, without the shares written and read back).
void Scene::add_share(std::size_t i, double dt) {
  const ContactRecord& c = table_.records()[i];
  // (accumulate adds a 0 for a contact that does not apply: to a sum of norms from +0, a no-op.)
  if (!share_applies(c, dt)) return;
  contact_force_sum_ += c.force.norm();
  ++forced_contacts_;
  // The torques without the model's moments, which are zero under the fast kernel (fast_load_model):
  // a term then differs at most in the sign of a zero, which leaves every sum as it was (each
  // starts at +0, and x + (+-0) is x for x != 0, +0 for x = +0).
  const Eigen::Vector3d centre_b = c.wall < 0 ? image_of(c.b, c.a) : bodies.position[c.b];
  bodies.force[c.b] += c.force;
  bodies.torque[c.b] += (c.contact_point - centre_b).cross(c.force);
  if (c.wall < 0) {
    bodies.force[c.a] -= c.force;
    bodies.torque[c.a] += (c.contact_point - bodies.position[c.a]).cross(-c.force);
    return;
  }
  Wall& wall = walls[c.wall];
  wall.force -= c.force;
  wall.elastic_force -= c.force - c.dashpot * c.axes.normal;
  wall.normal_stiffness += c.normal_stiffness;
}

void Scene::index_body_contacts() {
  const std::vector<ContactRecord>& records = table_.records();
  const std::size_t n = bodies.size();
  if (body_contact_layout_ == table_.layout_generation() && body_contact_bodies_ == n) return;
  if (records.size() >= (std::size_t{1} << 31))
    throw EngineError(fmt::format("the scene has {} contacts; at most 2^31 - 1", records.size()));
  body_contact_start_.assign(n + 1, 0);
  wall_contact_list_.clear();
  for (std::size_t k = 0; k < records.size(); ++k) {
    const ContactRecord& c = records[k];
    ++body_contact_start_[c.b + 1];
    if (c.wall >= 0)
      wall_contact_list_.push_back(static_cast<std::uint32_t>(k));
    else
      ++body_contact_start_[c.a + 1];
  }
  for (std::size_t i = 0; i < n; ++i) body_contact_start_[i + 1] += body_contact_start_[i];
  body_contact_entries_.resize(body_contact_start_[n]);
  std::vector<std::uint32_t> next(body_contact_start_.begin(), body_contact_start_.end() - 1);
  for (std::size_t k = 0; k < records.size(); ++k) {  // increasing k: each body's list in contact order
    const ContactRecord& c = records[k];
    const auto entry = static_cast<std::uint32_t>(k) << 1;
    if (c.wall < 0) body_contact_entries_[next[c.a]++] = entry | 1u;
    body_contact_entries_[next[c.b]++] = entry;
  }
  body_contact_layout_ = table_.layout_generation();
  body_contact_bodies_ = n;
}

void Scene::accumulate(int threads, double last_half_step, bool added) {
  const std::vector<ContactRecord>& records = table_.records();
  if (!added) index_body_contacts();
  body_force_norm_.resize(bodies.size());
  parallel_for(bodies.size(), threads, [&](std::size_t i) {
    Eigen::Vector3d& force = bodies.force[i];
    Eigen::Vector3d& torque = bodies.torque[i];
    if (!added) {  // (added: no lists were built, the shares are in the sums already)
      for (std::uint32_t e = body_contact_start_[i]; e < body_contact_start_[i + 1]; ++e) {
        const std::uint32_t entry = body_contact_entries_[e];
        const ContactShare& share = shares_[entry >> 1];
        if (!share.applies) continue;
        if ((entry & 1u) != 0) {  // end 1
          force -= share.force;
          torque += share.torque_1;
        } else {
          force += share.force;
          torque += share.torque_2;
        }
      }
    }
    // -0.0 marks a fixed body (settle_body_sums); a free one's norm is never negative zero.
    body_force_norm_[i] = bodies.fixity[i] == 0 ? force.norm() : -0.0;
    // Cundall's local damping: each force component reduced by alpha |F| against the velocity.
    if (settings.local_damping > 0.0) {
      const Eigen::Vector3d& omega = omega_[i];
      for (int k = 0; k < 3; ++k) {
        force[k] -= settings.local_damping * std::abs(force[k]) *
                    (bodies.velocity[i][k] > 0.0 ? 1.0 : bodies.velocity[i][k] < 0.0 ? -1.0 : 0.0);
        torque[k] -= settings.local_damping * std::abs(torque[k]) * (omega[k] > 0.0 ? 1.0 : omega[k] < 0.0 ? -1.0 : 0.0);
      }
    }
    // The step's last kick, in the same pass: nothing after the sums reads a body's velocity or
    // moves one before the step ends (the walls' servos read only the walls' sums).
    if (last_half_step > 0.0) {
      kick_body(bodies, i, last_half_step);
      if (!bodies.velocity[i].allFinite() || !bodies.angular_momentum[i].allFinite())
        throw EngineError(fmt::format("step {}: body {} has a non-finite velocity", steps_ + 1, i));
    }
  });
  if (added) return;
  contact_sums_pending_ = true;  // the contacts' sums when asked (settle_contact_sums)
  for (const std::uint32_t k : wall_contact_list_) {
    const ContactShare& share = shares_[k];
    if (!share.applies) continue;
    const ContactRecord& c = records[k];
    Wall& wall = walls[share.wall];
    wall.force -= share.force;
    wall.elastic_force -= share.force - c.dashpot * c.axes.normal;
    wall.normal_stiffness += c.normal_stiffness;
  }
}

// The free bodies' |F| summed in body order, and their count, from the norms accumulate took (-0.0
// for a fixed body), which stay as they are until the next pass. A fixed body adds -0.0, which leaves
// a sum from +0.0 as it was (x + -0 = x; +0 + -0 = +0): the bits of a sum that skips it.
void Scene::settle_body_sums() const {
  if (!body_sums_pending_) return;
  body_sums_pending_ = false;
  body_force_sum_ = 0.0;
  free_bodies_ = 0;
  for (const double norm : body_force_norm_) {
    body_force_sum_ += norm;
    free_bodies_ += std::signbit(norm) ? 0 : 1;
  }
}

// The unbalanced-force sums over the last pass's contacts, from its shares' magnitudes, which stay
// as they are until the next pass: the same additions in the same order as right after the pass.
void Scene::settle_contact_sums() const {
  if (!contact_sums_pending_) return;
  contact_sums_pending_ = false;
  for (std::size_t k = 0; k < share_applies_.size(); ++k) {
    contact_force_sum_ += share_magnitude_[k];  // + 0.0 where it does not apply: the same bits
    forced_contacts_ += share_applies_[k];
  }
}

}  // namespace hertzmorph::engine
