// The end of the update stage and the accumulate stage of a step (scene.h): each contact's share of
// the sums, computed in parallel (each writes only its own share), and the shares added into bodies
// and walls on one thread in contact order (only the additions keep an order: that is what makes the
// result independent of the thread count).
#include <fmt/format.h>

#include "engine/parallel.h"
#include "engine/scene.h"

namespace hertzmorph::engine {

// After the table's update: the overlap limit (the run stops at the first contact beyond it, in
// contact order) and each contact's share of the sums, in parallel.
void Scene::prepare_shares(double dt, int threads) {
  shares_.resize(table_.records().size());
  // Read only but for contact i's own share; parallel_for rethrows the lowest contact's error: the
  // first in contact order.
  parallel_for(table_.records().size(), threads, [&](std::size_t i) { share_of(i, dt); });
}

void Scene::share_of(std::size_t i, double dt) {
  const std::uint64_t pass = passes_ + 1;
  const ContactRecord& c = table_.records()[i];
  ContactShare& share = shares_[i];
  share.applies = c.seen == pass && c.active;
  if (!share.applies) return;
  const std::size_t b = c.b;
  const double shortest =
      c.wall >= 0 ? bodies.axes[b].shortest() : std::min(bodies.axes[b].shortest(), bodies.axes[c.a].shortest());
  if (-c.gap > settings.overlap_limit * shortest)
    throw EngineError(fmt::format(
        "step {}, t = {:.6g} s: contact {} - body {}: overlap {:.4g} m exceeds {} x the shortest semi-axis "
        "({:.4g} m); the timestep {:.3g} s is too large or the bodies move too fast",
        steps_ + 1, time_ + dt, c.wall >= 0 ? fmt::format("wall {}", c.wall) : fmt::format("body {}", c.a), b, -c.gap,
        settings.overlap_limit, settings.overlap_limit * shortest, dt));
  share.a = c.a;
  share.b = c.b;
  share.wall = c.wall;
  share.force = c.force;
  share.force_magnitude = c.force.norm();
  // The lever arm from end 2's centre, in a periodic cell its image nearest end 1 (the one the
  // contact was found with: the positions have not changed since).
  const Eigen::Vector3d centre_b = c.wall < 0 ? image_of(c.b, c.a) : bodies.position[b];
  share.torque_2 = (c.contact_point - centre_b).cross(c.force) + c.moment_2;
  if (c.wall < 0) share.torque_1 = (c.contact_point - bodies.position[c.a]).cross(-c.force) + c.moment_1;
}

void Scene::accumulate() {
  const std::vector<ContactRecord>& records = table_.records();
  for (std::size_t i = 0; i < records.size(); ++i) {
    const ContactShare& share = shares_[i];
    if (!share.applies) continue;
    contact_force_sum_ += share.force_magnitude;
    ++forced_contacts_;
    const std::size_t b = share.b;
    bodies.force[b] += share.force;
    bodies.torque[b] += share.torque_2;
    if (share.wall >= 0) {
      const ContactRecord& c = records[i];
      Wall& wall = walls[share.wall];
      wall.force -= share.force;
      wall.elastic_force -= share.force - c.dashpot * c.axes.normal;
      wall.normal_stiffness += c.normal_stiffness;
    } else {
      const std::size_t a = share.a;
      bodies.force[a] -= share.force;
      bodies.torque[a] += share.torque_1;
    }
  }
}

}  // namespace hertzmorph::engine
