// The minimal rotation between two unit vectors, shared by the plugin (propagateStateInformation)
// and the host (carrying local contact axes from step to step).
#pragma once

#include <cmath>

#include <Eigen/Geometry>

namespace hertzmorph {

// Applies to v the smallest rotation that takes unit vector `from` onto unit vector `to`
// (Rodrigues). Antiparallel vectors: a half turn about an axis normal to `from`, fixed by
// Eigen's unitOrthogonal() so that the result is deterministic.
inline Eigen::Vector3d rotate_between(const Eigen::Vector3d& from, const Eigen::Vector3d& to,
                                      const Eigen::Vector3d& v) {
  const Eigen::Vector3d axis = from.cross(to);
  const double sine = axis.norm();
  const double cosine = from.dot(to);
  if (sine < 1e-15) {
    if (cosine > 0.0) return v;
    const Eigen::Vector3d half_turn_axis = from.unitOrthogonal();
    return 2.0 * half_turn_axis * half_turn_axis.dot(v) - v;
  }
  const Eigen::Vector3d k = axis / sine;
  return v * cosine + k.cross(v) * sine + k * k.dot(v) * (1.0 - cosine);
}

// cos and sin of a small angle: Taylor series below 1e-3 rad (truncation under 1e-21, below double
// precision), libm above. The hosts' frame twist uses it, so that they agree to the bit.
inline void small_angle_cos_sin(double angle, double& co, double& si) {
  if (std::abs(angle) < 1e-3) {
    const double a2 = angle * angle;
    co = 1.0 - 0.5 * a2 * (1.0 - a2 / 12.0);
    si = angle * (1.0 - a2 / 6.0 * (1.0 - a2 / 20.0));
    return;
  }
  co = std::cos(angle);
  si = std::sin(angle);
}

}  // namespace hertzmorph
