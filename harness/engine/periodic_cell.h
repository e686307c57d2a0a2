// A periodic cell: an axis-aligned cuboid [0, L_x) x [0, L_y) x [0, L_z) (origin fixed at 0,
// lengths in m), periodic in all three directions, deformed homogeneously at a diagonal strain
// rate (1/s per axis; a servo on the stresses sets it later).
//
// Deformation (scheme: affine map of the positions, velocities are fluctuations). Each step, after
// the drift x += v dt, every body's centre and the cell are mapped by the same factor,
//     x_k <- x_k (1 + rate_k dt),   L_k <- L_k (1 + rate_k dt),
// so a body's velocity v is its fluctuation about the homogeneous field u(x) = rate o x (o: per
// component), and its total velocity is v + rate o x. The image of body b shifted by k o L (k
// integer) sits at x_b + k o L and moves at v_b + rate o (x_b + k o L) = (v_b + rate o x_b) +
// k o Ldot with Ldot = rate o L: the images move with the cell. The fluctuation v is periodic (a body
// that re-enters at the other face keeps it), so wrapping needs no velocity correction. Kinetic
// energies are those of the fluctuations; the affine field's inertia is neglected (quasi-static).
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace hertzmorph::engine {

struct PeriodicCell {
  Eigen::Vector3d lengths = Eigen::Vector3d::Ones();       // m, (L_x, L_y, L_z), each > 0 and finite
  Eigen::Vector3d strain_rate = Eigen::Vector3d::Zero();   // 1/s, d(ln L_k)/dt per axis, finite

  double volume() const { return lengths.prod(); }  // m^3
  // Ldot = rate o L, m/s: the velocity of the image shift k o L per unit k.
  Eigen::Vector3d length_rate() const { return strain_rate.cwiseProduct(lengths); }
  // The per-axis factor 1 + rate dt of one step; > 0 (checked by deform).
  Eigen::Vector3d step_factor(double dt) const {
    return Eigen::Vector3d::Ones() + strain_rate * dt;
  }
  // L <- L o (1 + rate dt). Throws hertzmorph::InputError naming the axis when a factor is not
  // positive (rate dt <= -1: the cell would collapse in one step).
  void deform(double dt);
};

// Throws hertzmorph::InputError naming the parameter ("periodic cell length L_x", "periodic cell
// strain rate x"), its value and the valid range for a length that is not positive and finite or a
// strain rate that is not finite.
void check_periodic_cell(const PeriodicCell& cell);

// A position wrapped into the cell: x = position + shift o L (to rounding), every component of
// position in [0, L_k) exactly (the rounding of x - shift L to L_k itself is taken back to 0).
struct WrappedPosition {
  Eigen::Vector3d position;
  Eigen::Vector3i shift;  // the whole number of cell lengths taken off each axis
};
// A component already in [0, L_k) is returned unchanged (bit for bit).
WrappedPosition wrap(const PeriodicCell& cell, const Eigen::Vector3d& x);

// The whole number of cell lengths k (per axis) that makes d + k o L the shortest image of the
// separation d: |d_k + k_k L_k| <= L_k / 2. Zero for every component with |d_k| <= L_k / 2.
// (Inline: every near pair and every contact asks it each step.)
inline Eigen::Vector3i image_shift(const PeriodicCell& cell, const Eigen::Vector3d& d) {
  Eigen::Vector3i shift = Eigen::Vector3i::Zero();
  for (int k = 0; k < 3; ++k) {
    const double length = cell.lengths[k];
    if (std::abs(d[k]) <= 0.5 * length) continue;
    shift[k] = -static_cast<int>(std::nearbyint(d[k] / length));
  }
  return shift;
}
// shift o L as a vector, m.
inline Eigen::Vector3d image_offset(const PeriodicCell& cell, const Eigen::Vector3i& shift) {
  return shift.cast<double>().cwiseProduct(cell.lengths);
}
// d + image_shift(d) o L: the minimum-image separation vector. Unique whenever |d_k + k L_k| <
// L_k / 2, which holds for every pair within reach of each other (the broad phase refuses a cell
// shorter than twice the longest reach).
inline Eigen::Vector3d minimum_image(const PeriodicCell& cell, const Eigen::Vector3d& d) {
  return d + image_offset(cell, image_shift(cell, d));
}

}  // namespace hertzmorph::engine
