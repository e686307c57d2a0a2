#include "analysis/micromechanics.h"

#include <algorithm>
#include <cmath>

namespace hertzmorph::analysis {

Eigen::Matrix3d average_stress(const std::vector<engine::ContactSample>& contacts,
                               const std::vector<Eigen::Vector3d>& positions, double volume) {
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
  for (const engine::ContactSample& c : contacts) {
    if (c.wall >= 0)
      sum -= (c.point - positions[c.b]) * c.force.transpose();
    else
      sum += (positions[c.b] - positions[c.a]) * c.force.transpose();
  }
  const Eigen::Matrix3d stress = sum / volume;
  return 0.5 * (stress + stress.transpose());
}

Eigen::Matrix3d love_weber_stress(const std::vector<engine::ContactSample>& contacts, double volume) {
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
  for (const engine::ContactSample& c : contacts) sum += c.branch * c.force.transpose();
  const Eigen::Matrix3d stress = sum / volume;
  return 0.5 * (stress + stress.transpose());
}

std::vector<engine::ContactSample> load_bearing_pairs(const std::vector<engine::ContactSample>& contacts) {
  std::vector<engine::ContactSample> pairs;
  pairs.reserve(contacts.size());
  for (const engine::ContactSample& c : contacts)
    if (c.wall < 0 && c.normal_force > 0.0) pairs.push_back(c);
  return pairs;
}

// Eq 27
Eigen::Matrix3d fabric_tensor(const std::vector<engine::ContactSample>& pairs) {
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
  for (const engine::ContactSample& c : pairs) sum += c.normal * c.normal.transpose();
  return pairs.empty() ? sum : Eigen::Matrix3d(sum / static_cast<double>(pairs.size()));
}

// Eqs 28-29
double fabric_anisotropy_xz(const std::vector<engine::ContactSample>& pairs) {
  double cos_sum = 0.0, sin_sum = 0.0;
  std::size_t counted = 0;
  for (const engine::ContactSample& c : pairs) {
    const double x = c.normal.x(), z = c.normal.z();
    const double projected2 = x * x + z * z;
    if (!(projected2 > 1e-24)) continue;
    // theta from z: cos theta = z / r, sin theta = x / r; cos 2 theta = (z^2 - x^2) / r^2, sin 2 theta = 2 x z / r^2.
    cos_sum += (z * z - x * x) / projected2;
    sin_sum += 2.0 * x * z / projected2;
    ++counted;
  }
  return counted == 0 ? 0.0 : std::hypot(cos_sum, sin_sum) / static_cast<double>(counted);
}

double coordination_number(std::size_t load_bearing_pairs, std::size_t bodies) {
  return bodies == 0 ? 0.0 : 2.0 * static_cast<double>(load_bearing_pairs) / static_cast<double>(bodies);
}

ForceStatistics force_statistics(const std::vector<engine::ContactSample>& pairs) {
  ForceStatistics s;
  s.contacts = pairs.size();
  if (pairs.empty()) return s;
  double normal = 0.0, tangential = 0.0, area = 0.0, stress_max = 0.0;
  for (const engine::ContactSample& c : pairs) {
    normal += c.normal_force;
    tangential += c.shear_force;
    const double contact_area = M_PI * c.effective_radius * std::max(c.overlap, 0.0);  // Eq 11
    area += contact_area;
    if (contact_area > 0.0) stress_max = std::max(stress_max, c.normal_force / contact_area);
  }
  const double count = static_cast<double>(pairs.size());
  s.mean_normal_force = normal / count;
  s.mean_tangential_force = tangential / count;
  s.mean_contact_area = area / count;
  std::size_t strong = 0;
  for (const engine::ContactSample& c : pairs)
    if (c.normal_force > s.mean_normal_force) ++strong;
  s.strong_fraction = static_cast<double>(strong) / count;
  // Eq 33
  s.stress_concentration_factor = s.mean_normal_force > 0.0 ? s.mean_contact_area * stress_max / s.mean_normal_force : 0.0;
  return s;
}

std::vector<CdfPoint> empirical_cdf(std::vector<double> values, std::size_t points) {
  std::vector<CdfPoint> cdf;
  if (values.empty() || points == 0) return cdf;
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  const std::size_t taken = std::min(points, n);
  for (std::size_t k = 0; k < taken; ++k) {
    // Evenly spaced ranks, the last one the largest value.
    const std::size_t rank = taken == 1 ? n : 1 + (k * (n - 1)) / (taken - 1);  // 1-based
    cdf.push_back({values[rank - 1], static_cast<double>(rank) / static_cast<double>(n)});
  }
  return cdf;
}

}  // namespace hertzmorph::analysis
