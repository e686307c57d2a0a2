#include "geometry/pair_samples.h"

#include <Eigen/Geometry>
#include <random>

namespace hertzmorph::geometry {

PairSamples random_overlapping_pairs(const ShapeParameters& shape, int count, double overlap, std::uint64_t seed) {
  PairSamples set;
  const SemiAxes axes = semi_axes_eq5(shape);
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int i = 0; i < count; ++i) {
    auto turn = [&] {
      return Eigen::AngleAxisd(3.14159 * unit(random), Eigen::Vector3d(unit(random), unit(random), unit(random)).normalized())
          .toRotationMatrix();
    };
    EllipsoidPose pa{Eigen::Vector3d::Zero(), turn(), axes}, pb{Eigen::Vector3d::Zero(), turn(), axes};
    const Eigen::Vector3d direction = Eigen::Vector3d(unit(random), unit(random), unit(random)).normalized();
    double near = 0.0, far = 4.0 * axes.longest();  // bisection on the distance for gap = -overlap
    for (int k = 0; k < 60; ++k) {
      pb.position = 0.5 * (near + far) * direction;
      (ellipsoid_contact(pa, pb).gap < -overlap ? near : far) = 0.5 * (near + far);
    }
    pb.position = near * direction;
    set.a.push_back(pa);
    set.b.push_back(pb);
    set.lambda.push_back(ellipsoid_contact(pa, pb).lambda);
  }
  return set;
}

}  // namespace hertzmorph::geometry
