// The scene's clumps: templates per body and the pebble contacts of clump pairs and clump-wall
// pairs (the detect stage's third narrow phase; docs/engine.md, "Clumps" and "Culling pebble pairs").
#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "engine/scene.h"
#include "geometry/clump.h"

namespace hertzmorph::engine {

void Scene::make_clump(std::size_t i, int spheres) {
  for (std::size_t k = 0; k < clumps.size(); ++k) {
    const SemiAxes& t = clumps[k].axes;
    if (t.a == bodies.axes[i].a && t.b == bodies.axes[i].b && t.c == bodies.axes[i].c &&
        clumps[k].spheres_requested == spheres) {
      bodies.clump[i] = static_cast<std::int32_t>(k);
      return;
    }
  }
  if (static_cast<std::size_t>(spheres) > kMaxPebbles)
    throw_out_of_range("spheres", spheres, closed_closed(1.0, static_cast<double>(kMaxPebbles)));
  clumps.push_back(geometry::bubble_pack(bodies.axes[i], spheres));
  bodies.clump[i] = static_cast<std::int32_t>(clumps.size() - 1);
}

// Pebble pairs of two clumps: each touching pair is a contact of its own. The pair's m* is shared
// among its pebble contacts in proportion to their last normal stiffness (equally while none has
// one yet), so that the dashpots damp the pair like one contact of the summed stiffness instead of
// growing with the number of pebble contacts.
void Scene::clump_pair(std::uint32_t a, std::uint32_t b) {
  if (bodies.clump[a] < 0 || bodies.clump[b] < 0)
    throw EngineError(fmt::format("bodies {} and {}: a clump against an exact ellipsoid is not supported; make both "
                                  "clumps or both exact", a, b));
  const geometry::ClumpTemplate& ta = clumps[bodies.clump[a]];
  const geometry::ClumpTemplate& tb = clumps[bodies.clump[b]];
  const Eigen::Vector3d centre_b = image_of(b, a);  // b itself without a periodic cell
  candidates_.clear();
  // Every pebble lies inside its body's bounding sphere (|c_i| + r_i <= the longest semi-axis), and
  // a pebble margin is at most the margin of the larger shortest semi-axis (a pebble's radius is at
  // most its body's shortest semi-axis), either kind of margin: bounding spheres apart
  // by more than that leave no pebble pair within reach (the 1e-9 slack: the rounding of the tests
  // below). Exact: nothing would be found. Part of the culling (cull_pebbles off: every pebble pair
  // is tested, the reference the culling's test compares with).
  const bool whole_bodies = ta.pebbles.size() == 1 && tb.pebbles.size() == 1;
  const double longest_shortest = std::max(bodies.axes[a].shortest(), bodies.axes[b].shortest());
  const double pair_reach = (bodies.bounding_radius[a] + bodies.bounding_radius[b] +
                             std::max(detection_margin(longest_shortest),
                                      pebble_detection_margin(longest_shortest, false))) *
                            (1.0 + 1e-9);
  if (settings.cull_pebbles && (centre_b - bodies.position[a]).squaredNorm() > pair_reach * pair_reach) return;
  double stiffness_sum = 0.0;
  while (pebble_axes_.size() < clumps.size()) pebble_axes_.push_back(geometry::pebble_axis(clumps[pebble_axes_.size()]));
  const geometry::PebbleAxis& line = pebble_axes_[bodies.clump[b]];
  const bool cull = settings.cull_pebbles && line.axis >= 0;
  const std::int32_t count_b = static_cast<std::int32_t>(tb.pebbles.size());
  // a's pebbles in b's body frame: local_i = offset + turn c_i. Used only to cut pebble pairs, with a
  // relative slack of 1e-9 against the rounding, far wider than the difference to the global-frame
  // values below; every pair that passes is computed in the global frame, so the contacts and
  // their bits are those of testing every pair there.
  const Eigen::Matrix3d turn = rotation_[b].transpose() * rotation_[a];
  const Eigen::Vector3d offset = rotation_[b].transpose() * (bodies.position[a] - centre_b);
  const double line_margin = cull ? pebble_detection_margin(line.radius_max, whole_bodies) : 0.0;
  for (std::int32_t i = 0; i < static_cast<std::int32_t>(ta.pebbles.size()); ++i) {
    const geometry::Pebble& pi = ta.pebbles[i];
    const Eigen::Vector3d local = offset + turn * pi.centre;
    std::int32_t first = 0, last = count_b;  // the pebbles of b to test: [first, last)
    if (cull) {
      // Pebble j of b (centre t_j on b's pebble line) is within reach of pebble i (at s along the
      // line, h from it) only if (t_j - s)^2 + h^2 = |d|^2 <= (r_i + r_j + margin)^2 <= reach^2
      // (the margin grows with the radius): h <= reach, and t_j within s +- sqrt(reach^2 - h^2).
      const double reach = (pi.radius + line.radius_max + line_margin) * (1.0 + 1e-9);
      const double along = local[line.axis];
      const double h2 = local[(line.axis + 1) % 3] * local[(line.axis + 1) % 3] + local[(line.axis + 2) % 3] * local[(line.axis + 2) % 3];
      if (h2 > reach * reach) continue;
      const double window = std::sqrt(reach * reach - h2);
      first = static_cast<std::int32_t>(std::lower_bound(line.coordinate.begin(), line.coordinate.end(), along - window) -
                                        line.coordinate.begin());
      last = static_cast<std::int32_t>(std::upper_bound(line.coordinate.begin(), line.coordinate.end(), along + window) -
                                       line.coordinate.begin());
    }
    bool have_centre = false;
    Eigen::Vector3d ci;  // pebble i's centre, global frame (when a pair passes the cut)
    for (std::int32_t j = first; j < last; ++j) {
      const geometry::Pebble& pj = tb.pebbles[j];
      const double margin = pebble_detection_margin(std::min(pi.radius, pj.radius), whole_bodies);
      const double reach = pi.radius + pj.radius + margin;
      if (settings.cull_pebbles) {
        const double cut = reach * (1.0 + 1e-9);
        if ((pj.centre - local).squaredNorm() > cut * cut) continue;
      }
      if (!have_centre) {
        ci = bodies.position[a] + rotation_[a] * pi.centre;
        have_centre = true;
      }
      const Eigen::Vector3d d = centre_b + rotation_[b] * pj.centre - ci;
      const double distance2 = d.squaredNorm();
      if (distance2 > reach * reach) continue;
      const double distance = std::sqrt(distance2);
      if (!(distance > 0.0)) throw EngineError(fmt::format("step {}: pebbles of bodies {} and {} coincide", steps_ + 1, a, b));
      const std::int64_t existing = table_.index_of(pair_key(a, b, i, j));
      const double k = existing >= 0 && table_.records()[existing].active
                           ? table_.timestep_stiffness(table_.records()[existing]).normal
                           : 0.0;
      stiffness_sum += k;
      candidates_.push_back({i, j, existing, distance - pi.radius - pj.radius, k, d / distance, ci});
    }
  }
  const std::size_t touching = static_cast<std::size_t>(std::count_if(
      candidates_.begin(), candidates_.end(), [](const auto& c) { return c.gap < 0.0; }));
  for (const auto& candidate : candidates_) {
    const std::int32_t i = candidate.i, j = candidate.j;
    const geometry::Pebble& pi = ta.pebbles[i];
    const geometry::Pebble& pj = tb.pebbles[j];
    const Eigen::Vector3d& n = candidate.normal;
    const Eigen::Vector3d& ci = candidate.centre_a;
    const double gap = candidate.gap;
    const double share = stiffness_sum > 0.0 ? std::max(candidate.stiffness, 1e-3 * stiffness_sum) / stiffness_sum
                                             : 1.0 / std::max<std::size_t>(1, touching);
    const Eigen::Vector3d na = rotation_[a].transpose() * n, nb = -(rotation_[b].transpose() * n);
    const Eigen::Vector3d sa = geometry::pebble_surface_point(bodies.axes[a], pi, na, settings.pebble_curvature);
    const Eigen::Vector3d sb = geometry::pebble_surface_point(bodies.axes[b], pj, nb, settings.pebble_curvature);
    // Found above, or new (creation only appends, so the indices found above stay valid).
    ContactRecord& c = candidate.existing >= 0 ? table_.records()[static_cast<std::size_t>(candidate.existing)]
                                               : find_or_create(pair_key(a, b, i, j), a, b, -1, n, i, j);
    stage_contact(c, gap, n, ci + (pi.radius + 0.5 * gap) * n, &sa, sb, settings.pebble_curvature ? pi.radius : 0.0,
                  settings.pebble_curvature ? pj.radius : 0.0, std::min(1.0, share));
  }
}

// Pebbles of a clump against a wall.
void Scene::clump_wall(std::uint32_t b, std::int32_t w) {
  const Wall& wall = walls[w];
  const geometry::ClumpTemplate& t = clumps[bodies.clump[b]];
  const Eigen::Vector3d n_body = -(rotation_[b].transpose() * wall.normal);  // toward the wall
  for (std::int32_t j = 0; j < static_cast<std::int32_t>(t.pebbles.size()); ++j) {
    const geometry::Pebble& p = t.pebbles[j];
    const Eigen::Vector3d centre = bodies.position[b] + rotation_[b] * p.centre;
    const double gap = (centre - wall.point).dot(wall.normal) - p.radius;
    if (gap >= pebble_detection_margin(p.radius, t.pebbles.size() == 1)) continue;
    const Eigen::Vector3d surface = geometry::pebble_surface_point(bodies.axes[b], p, n_body, settings.pebble_curvature);
    ContactRecord& c = find_or_create(wall_key(w, b, j), b, b, w, wall.normal, -1, j);
    stage_contact(c, gap, wall.normal, centre - (p.radius + 0.5 * gap) * wall.normal, nullptr, surface, 0.0,
                  settings.pebble_curvature ? p.radius : 0.0);
  }
}

}  // namespace hertzmorph::engine
