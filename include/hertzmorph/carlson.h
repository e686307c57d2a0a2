// Carlson's symmetric elliptic integrals R_F, R_D and R_G (duplication algorithm,
// B. C. Carlson, Numer. Algorithms 10 (1995) 13-26). Used for the ellipsoid's surface area.
#pragma once

#include <algorithm>
#include <cmath>

namespace hertzmorph::carlson {

// R_F(x, y, z) = 1/2 ∫ dt / sqrt((t+x)(t+y)(t+z)); x, y, z >= 0, at most one zero.
inline double rf(double x, double y, double z) {
  for (int iteration = 0; iteration < 100; ++iteration) {
    const double mean = (x + y + z) / 3.0;
    const double dx = 1.0 - x / mean, dy = 1.0 - y / mean, dz = 1.0 - z / mean;
    if (std::max({std::abs(dx), std::abs(dy), std::abs(dz)}) < 1e-4) {
      const double e2 = dx * dy - dz * dz, e3 = dx * dy * dz;
      return (1.0 - e2 / 10.0 + e3 / 14.0 + e2 * e2 / 24.0 - 3.0 * e2 * e3 / 44.0) / std::sqrt(mean);
    }
    const double sx = std::sqrt(x), sy = std::sqrt(y), sz = std::sqrt(z);
    const double lambda = sx * sy + sy * sz + sz * sx;
    x = (x + lambda) / 4.0;
    y = (y + lambda) / 4.0;
    z = (z + lambda) / 4.0;
  }
  return 1.0 / std::sqrt((x + y + z) / 3.0);
}

// R_D(x, y, z) = 3/2 ∫ dt / ((t+z) sqrt((t+x)(t+y)(t+z))); x, y >= 0, z > 0.
inline double rd(double x, double y, double z) {
  double sum = 0.0, factor = 1.0;
  for (int iteration = 0; iteration < 100; ++iteration) {
    const double mean = (x + y + 3.0 * z) / 5.0;
    const double dx = 1.0 - x / mean, dy = 1.0 - y / mean, dz = 1.0 - z / mean;
    if (std::max({std::abs(dx), std::abs(dy), std::abs(dz)}) < 1e-4) {
      const double ea = dx * dy, eb = dz * dz, ec = ea - eb, ed = ea - 6.0 * eb, ee = ed + ec + ec;
      const double series = 1.0 + ed * (-3.0 / 14.0 + 9.0 / 88.0 * ed - 4.5 / 26.0 * dz * ee) +
                            dz * (ee / 6.0 + dz * (-9.0 / 22.0 * ec + dz * 3.0 / 26.0 * ea));
      return 3.0 * sum + factor * series / (mean * std::sqrt(mean));
    }
    const double sx = std::sqrt(x), sy = std::sqrt(y), sz = std::sqrt(z);
    const double lambda = sx * sy + sy * sz + sz * sx;
    sum += factor / (sz * (z + lambda));
    factor /= 4.0;
    x = (x + lambda) / 4.0;
    y = (y + lambda) / 4.0;
    z = (z + lambda) / 4.0;
  }
  return 3.0 * sum;
}

// R_G(x, y, z) = (z R_F - (x-z)(y-z) R_D / 3 + sqrt(x y / z)) / 2, with z the largest argument.
inline double rg(double x, double y, double z) {
  double values[3] = {x, y, z};
  std::sort(values, values + 3);
  const double lo = values[0], mid = values[1], hi = values[2];
  return 0.5 * (hi * rf(lo, mid, hi) - (lo - hi) * (mid - hi) * rd(lo, mid, hi) / 3.0 + std::sqrt(lo * mid / hi));
}

}  // namespace hertzmorph::carlson
