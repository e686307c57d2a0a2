#include "analysis/porosity.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

namespace hertzmorph::analysis {

SampledPorosity sampled_porosity(const engine::Bodies& bodies, const Eigen::Vector3d& low, const Eigen::Vector3d& high,
                                 double spacing) {
  if (!(spacing > 0.0) || !std::isfinite(spacing) || !(low.array() < high.array()).all() || !low.allFinite() ||
      !high.allFinite())
    throw std::invalid_argument("sampled_porosity: needs low < high on every axis and a finite spacing > 0");
  const Eigen::Vector3d extent = high - low;
  Eigen::Vector3i n;
  for (int k = 0; k < 3; ++k) n[k] = std::max(1, static_cast<int>(std::ceil(extent[k] / spacing)));
  const Eigen::Vector3d step = extent.cwiseQuotient(n.cast<double>());

  // The bodies that can reach the region, binned by centre into cubes of the largest bounding
  // diameter: a point's bodies are in its own bin and the 26 around it.
  double reach = 0.0;
  for (std::size_t i = 0; i < bodies.size(); ++i) reach = std::max(reach, bodies.bounding_radius[i]);
  const double bin = std::max(2.0 * reach, spacing);
  const Eigen::Vector3d origin = low - Eigen::Vector3d::Constant(reach);
  Eigen::Vector3i bins;
  for (int k = 0; k < 3; ++k) bins[k] = std::max(1, static_cast<int>(std::ceil((extent[k] + 2.0 * reach) / bin)));
  auto bin_of = [&](const Eigen::Vector3d& x, int k) {
    return std::clamp(static_cast<int>(std::floor((x[k] - origin[k]) / bin)), 0, bins[k] - 1);
  };
  std::vector<std::vector<std::uint32_t>> members(static_cast<std::size_t>(bins.prod()));
  // Per body, what the point test needs: centre, R^T (world -> body) and 1/a^2, 1/b^2, 1/c^2.
  std::vector<Eigen::Matrix3d> to_body(bodies.size());
  std::vector<Eigen::Vector3d> inverse_square(bodies.size());
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    const Eigen::Vector3d& x = bodies.position[i];
    if (((x.array() < (low.array() - reach)) || (x.array() > (high.array() + reach))).any()) continue;
    to_body[i] = bodies.rotation(i).transpose();
    const SemiAxes& a = bodies.axes[i];
    inverse_square[i] = {1.0 / (a.a * a.a), 1.0 / (a.b * a.b), 1.0 / (a.c * a.c)};
    members[(static_cast<std::size_t>(bin_of(x, 2)) * bins[1] + bin_of(x, 1)) * bins[0] + bin_of(x, 0)].push_back(
        static_cast<std::uint32_t>(i));
  }
  auto inside_any = [&](const Eigen::Vector3d& p) {
    const int bx = bin_of(p, 0), by = bin_of(p, 1), bz = bin_of(p, 2);
    for (int z = std::max(0, bz - 1); z <= std::min(bins[2] - 1, bz + 1); ++z)
      for (int y = std::max(0, by - 1); y <= std::min(bins[1] - 1, by + 1); ++y)
        for (int x = std::max(0, bx - 1); x <= std::min(bins[0] - 1, bx + 1); ++x)
          for (std::uint32_t i : members[(static_cast<std::size_t>(z) * bins[1] + y) * bins[0] + x]) {
            const Eigen::Vector3d d = p - bodies.position[i];
            if (d.squaredNorm() > bodies.bounding_radius[i] * bodies.bounding_radius[i]) continue;
            const Eigen::Vector3d local = to_body[i] * d;  // (x/a)^2 + (y/b)^2 + (z/c)^2 <= 1
            if (local.cwiseAbs2().dot(inverse_square[i]) <= 1.0) return true;
          }
    return false;
  };
  std::size_t solid = 0;
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i)
        if (inside_any(low + Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5).cwiseProduct(step))) ++solid;
  SampledPorosity out;
  out.points = static_cast<std::size_t>(n.prod());
  out.porosity = 1.0 - static_cast<double>(solid) / static_cast<double>(out.points);
  out.spacing = step.maxCoeff();
  return out;
}

}  // namespace hertzmorph::analysis
