#include "experiments/random_pack.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <numeric>
#include <random>

#include "geometry/ellipsoid_contact.h"
#include "hertzmorph/input_error.h"

namespace hertzmorph::experiments {
namespace {

double uniform(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

}  // namespace

std::vector<std::size_t> kind_counts(const std::vector<ParticleKind>& kinds, std::size_t count) {
  std::vector<std::size_t> counts(kinds.size(), 0);
  double total = 0.0;
  for (const ParticleKind& k : kinds) total += k.number_fraction;
  std::vector<std::pair<double, std::size_t>> remainders;
  std::size_t assigned = 0;
  for (std::size_t i = 0; i < kinds.size(); ++i) {
    const double exact = static_cast<double>(count) * kinds[i].number_fraction / total;
    counts[i] = static_cast<std::size_t>(std::floor(exact));
    assigned += counts[i];
    remainders.push_back({exact - std::floor(exact), i});
  }
  std::stable_sort(remainders.begin(), remainders.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
  for (std::size_t k = 0; assigned < count; ++k, ++assigned) ++counts[remainders[k % remainders.size()].second];
  return counts;
}

Eigen::Quaterniond uniform_rotation(double u1, double u2, double u3) {
  const double r1 = std::sqrt(1.0 - u1), r2 = std::sqrt(u1);
  const double t1 = 2.0 * M_PI * u2, t2 = 2.0 * M_PI * u3;
  return Eigen::Quaterniond(r2 * std::cos(t2), r1 * std::sin(t1), r1 * std::cos(t1), r2 * std::sin(t2)).normalized();
}

std::vector<std::size_t> random_pack(engine::Bodies& bodies, const RandomPackConfig& config) {
  if (config.kinds.empty()) throw InputError("random pack: no particle kinds given");
  const std::vector<std::size_t> counts = kind_counts(config.kinds, config.count);
  // Largest first: they are the hardest to place.
  std::vector<std::size_t> order(config.kinds.size());
  std::iota(order.begin(), order.end(), 0);
  std::vector<SemiAxes> kind_axes;
  for (const ParticleKind& k : config.kinds) kind_axes.push_back(semi_axes_eq5(k.shape));
  std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
    return kind_axes[x].longest() > kind_axes[y].longest();
  });

  std::mt19937_64 rng(config.seed);
  const Eigen::Vector3d extent = config.box_max - config.box_min;
  double largest = 0.0;
  for (const SemiAxes& a : kind_axes) largest = std::max(largest, a.longest());
  // A uniform grid of cells of one largest diameter: a body's neighbours lie in the 27 cells around it.
  const double cell = 2.0 * largest * (1.0 + config.clearance);
  const Eigen::Vector3i cells = (extent / cell).array().ceil().cast<int>().max(1);
  std::vector<std::vector<std::size_t>> grid(static_cast<std::size_t>(cells.prod()));
  auto cell_of = [&](const Eigen::Vector3d& x) {
    Eigen::Vector3i c;
    for (int k = 0; k < 3; ++k)
      c[k] = std::clamp(static_cast<int>(std::floor((x[k] - config.box_min[k]) / cell)), 0, cells[k] - 1);
    return c;
  };
  auto flat = [&](const Eigen::Vector3i& c) { return static_cast<std::size_t>((c.z() * cells.y() + c.y()) * cells.x() + c.x()); };

  const std::size_t first = bodies.size();
  std::vector<std::size_t> kind_of;
  const double grow = 1.0 + config.clearance;
  for (const std::size_t kind : order) {
    const SemiAxes axes = kind_axes[kind];
    const SemiAxes grown{axes.a * grow, axes.b * grow, axes.c * grow};
    for (std::size_t placed = 0; placed < counts[kind]; ++placed) {
      bool done = false;
      for (std::size_t attempt = 0; attempt < config.max_attempts && !done; ++attempt) {
        const Eigen::Quaterniond q = uniform_rotation(uniform(rng), uniform(rng), uniform(rng));
        const Eigen::Matrix3d rotation = q.toRotationMatrix();
        // Half-extents along the box axes, so that the body lies wholly inside.
        Eigen::Vector3d half;
        for (int k = 0; k < 3; ++k) half[k] = half_width(grown, rotation.transpose().col(k));
        if ((extent.array() <= 2.0 * half.array()).any()) break;
        Eigen::Vector3d x;
        for (int k = 0; k < 3; ++k)
          x[k] = config.box_min[k] + half[k] + uniform(rng) * (extent[k] - 2.0 * half[k]);
        const Eigen::Vector3i c = cell_of(x);
        bool free = true;
        for (int dz = -1; dz <= 1 && free; ++dz)
          for (int dy = -1; dy <= 1 && free; ++dy)
            for (int dx = -1; dx <= 1 && free; ++dx) {
              const Eigen::Vector3i n = c + Eigen::Vector3i(dx, dy, dz);
              if ((n.array() < 0).any() || (n.array() >= cells.array()).any()) continue;
              for (const std::size_t j : grid[flat(n)]) {
                const double reach = (bodies.bounding_radius[j] + axes.longest()) * grow;
                if ((bodies.position[j] - x).squaredNorm() >= reach * reach) continue;
                const SemiAxes& other = bodies.axes[j];
                const geometry::EllipsoidContact contact = geometry::ellipsoid_contact(
                    {bodies.position[j], bodies.rotation(j), SemiAxes{other.a * grow, other.b * grow, other.c * grow}},
                    {x, rotation, grown});
                // S(lambda*) >= 1: the grown shapes do not overlap (no_solution: far apart).
                if (contact.status == geometry::ContactStatus::not_converged ||
                    (contact.status == geometry::ContactStatus::ok && contact.contact_function < 1.0)) {
                  free = false;
                  break;
                }
              }
            }
        if (!free) continue;
        const std::size_t index = bodies.add(config.kinds[kind].shape,
                                              config.kinds[kind].material ? config.kinds[kind].material->density
                                                                          : config.density,
                                              x, q);
        grid[flat(c)].push_back(index);
        kind_of.push_back(kind);
        done = true;
      }
      if (!done)
        throw InputError(fmt::format(
            "random pack: could not place body {} of {} ({}) without overlap in {} attempts; the box "
            "{:.4g} x {:.4g} x {:.4g} m is too small for the count (a loose solid fraction of about 0.2 works; less in a box of few bodies)",
            bodies.size() - first + 1, config.count, config.kinds[kind].name, config.max_attempts, extent.x(), extent.y(),
            extent.z()));
    }
  }
  return kind_of;
}

}  // namespace hertzmorph::experiments
