#include "experiments/lattice_pack.h"

#include <cmath>
#include <random>

namespace hertzmorph::experiments {

void build_lattice_pack(engine::Scene& scene, const LatticePackConfig& config) {
  require("count", config.count, closed_closed(1.0, 1e7));
  require("squeeze", config.squeeze, closed_open(0.0, 0.1));
  const SemiAxes axes = semi_axes_eq5(config.shape);
  const Eigen::Vector3d spacing = 2.0 * Eigen::Vector3d(axes.a, axes.b, axes.c) * (1.0 - config.squeeze);
  const int n = static_cast<int>(std::ceil(std::cbrt(static_cast<double>(config.count)) - 1e-9));
  std::mt19937_64 random(config.seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int placed = 0;
  for (int k = 0; k < n && placed < config.count; ++k)
    for (int j = 0; j < n && placed < config.count; ++j)
      for (int i = 0; i < n && placed < config.count; ++i, ++placed) {
        const Eigen::Vector3d centre =
            (Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5) + config.jitter_position * Eigen::Vector3d(unit(random), unit(random), unit(random)))
                .cwiseProduct(spacing);
        const Eigen::Vector3d axis = Eigen::Vector3d(unit(random), unit(random), unit(random)).normalized();
        const Eigen::Quaterniond turn(Eigen::AngleAxisd(config.jitter_angle * unit(random), axis));
        scene.bodies.add(config.shape, scene.material().density, centre, turn);
      }
  // Six walls at the lattice's faces, normals pointing inward, with the same small squeeze.
  const Eigen::Vector3d extent = n * spacing;
  for (int d = 0; d < 3; ++d) {
    engine::Wall low, high;
    low.normal = Eigen::Vector3d::Unit(d);
    low.point = Eigen::Vector3d::Zero();
    low.point[d] = config.squeeze * spacing[d] / 2.0;
    high.normal = -Eigen::Vector3d::Unit(d);
    high.point = Eigen::Vector3d::Zero();
    high.point[d] = extent[d] - config.squeeze * spacing[d] / 2.0;
    scene.walls.push_back(low);
    scene.walls.push_back(high);
  }
}

}  // namespace hertzmorph::experiments
