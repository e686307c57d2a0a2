// The fast kernel's step of one contact, shared by both hosts (the harness's contact table,
// engine/fast_kernel.cpp, and the LAMMPS pair style and wall fix, lammps/src/contact_kernel.cpp):
// the shear history in global axes (plugin::FastContact) turned with the contact plane, the step's
// inputs written beside it, the plugin's fast law (batch law version 3, update_global) called by the
// host, and the force read back in global axes. Pure functions of the contact's state and motion:
// no host machinery.
//
// The same physics as the reference kernels to rounding: PFC turns a contact's local axes by the
// minimal rotation from the last normal to the new one, then by the pair's twist about it, and the
// shear force's local components stay; here the same two rotations act on the global shear force.
// Invariant: a contact's shear_force lies in the plane of its last normal (round-off out of the
// plane removed at each turn).
#pragma once

#include <Eigen/Core>
#include <cmath>

#include "hertzmorph/batch_law.h"

namespace hertzmorph::kernel {

// PFC replaces a contact's local axes when its normal turns past 60 degrees in one step
// (propagateStateInformation hands the old model's state to a new one).
inline constexpr double kAxesReplacementCosine = 0.5;

// Whether an active contact whose last normal was `last_normal` hands its state over this step.
inline bool hands_over(bool active, const Eigen::Vector3d& last_normal, const Eigen::Vector3d& normal) {
  return active && last_normal.dot(normal) < kAxesReplacementCosine;
}

// Whether a contact that was inactive at its last step stays so at this gap (m): a finite gap beyond
// its coefficient set's reference gap. The fast law then changes nothing of it (batch_law.h,
// update_global; its shear history is zero and prepare does not turn it), so a host may skip its
// motion and the law and keep only its new normal.
inline bool stays_inactive(bool was_active, double gap, const plugin::LawCoefficients& coefficients) {
  return !was_active && std::isfinite(gap) && gap > coefficients.reference_gap;
}

// PFC's hand-over as the fast state sees it: a fresh model's results (zero), the old shear force
// turned into the new plane by the minimal rotation (what propagateStateInformation hands over),
// the coefficient set and the energies kept.
void hand_over(plugin::FastContact& contact, const Eigen::Vector3d& last_normal, const Eigen::Vector3d& normal);

// This step's motion of the contact: its unit `normal` from end 1 to end 2, its `gap` (m, < 0:
// overlap), the `relative_velocity` of end 2's contact point against end 1's (m/s), the pair's mean
// `spin` (rad/s; end 2's for a wall) and the effective mass (kg, Eq 18). The history is turned with
// the plane from `last_normal` to `normal` (unless `handed_over`: the hand-over turned it already),
// then twisted by the spin about the normal over dt; the step's inputs (normal, gap, increment,
// effective mass) are written into the contact. The ends' inputs (surface points, host curvatures)
// are the host's to write.
void prepare(plugin::FastContact& contact, const Eigen::Vector3d& last_normal, bool handed_over,
             const Eigen::Vector3d& normal, double gap, const Eigen::Vector3d& relative_velocity,
             const Eigen::Vector3d& spin, double effective_mass, double dt);

// getForce in global axes after the law: the Hertz and dashpot forces, normal and shear, as the
// model sums them. N, on end 2.
Eigen::Vector3d contact_force(const plugin::FastContact& contact);

// J: the elastic strain energy stored in the contact now, (2/5) F_H delta + |F_s|^2 / (2 k_s), as the
// law's energy tracking computes it (zero for an inactive contact).
double strain_energy(const plugin::FastContact& contact);

}  // namespace hertzmorph::kernel
