#include "engine/periodic_cell.h"

#include <cmath>
#include <string>

#include "hertzmorph/input_error.h"

namespace hertzmorph::engine {
namespace {

constexpr const char* kAxis[3] = {"x", "y", "z"};

}  // namespace

void check_periodic_cell(const PeriodicCell& cell) {
  for (int k = 0; k < 3; ++k) {
    require(std::string("periodic cell length L_") + kAxis[k], cell.lengths[k], positive("m"));
    require(std::string("periodic cell strain rate ") + kAxis[k], cell.strain_rate[k], any_finite("1/s"));
  }
}

void PeriodicCell::deform(double dt) {
  const Eigen::Vector3d factor = step_factor(dt);
  for (int k = 0; k < 3; ++k)
    if (!(factor[k] > 0.0))
      throw_out_of_range(std::string("periodic cell strain rate ") + kAxis[k] + " x dt", strain_rate[k] * dt,
                         open_open(-1.0, kInf));
  lengths = lengths.cwiseProduct(factor);
}

WrappedPosition wrap(const PeriodicCell& cell, const Eigen::Vector3d& x) {
  WrappedPosition out{x, Eigen::Vector3i::Zero()};
  for (int k = 0; k < 3; ++k) {
    const double length = cell.lengths[k];
    double& p = out.position[k];
    if (p >= 0.0 && p < length) continue;  // inside: untouched
    const double whole = std::floor(p / length);
    p -= whole * length;
    int shift = static_cast<int>(whole);
    // floor and the subtraction round: bring p into [0, L) exactly.
    if (p >= length) {
      p -= length;
      ++shift;
    }
    if (p < 0.0) {
      p += length;
      --shift;
    }
    if (p >= length) p = 0.0;  // -tiny + L rounds to L: 0 is the nearest point of [0, L)
    out.shift[k] = shift;
  }
  return out;
}

}  // namespace hertzmorph::engine
