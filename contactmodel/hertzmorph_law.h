// The hertzmorph law of one contact, as functions of its coefficients, its motion and its state:
// the one place both entry points run (HertzMorphModel::forceDisplacementLaw, the PFC path, and
// the batch law of include/hertzmorph/batch_law.h), so that the two give bit-identical results.
// Internal to the plugin.
#pragma once

#include <Eigen/Core>

#include "hertzmorph/batch_law.h"
#include "hertzmorph/ellipsoid.h"
#include "hertzmorph/force_law.h"
#include "hertzmorph/material.h"

namespace hertzmorph::plugin {

// How the two ends' shear moduli and Poisson ratios combine for Eq 21.
enum class ShearCombination { mean, pfc };

// Settable properties. Invariant: every field holds a value accepted by setProperty.
struct ModelProperties {
  Convention convention = Convention::paper;
  ElasticMaterial material[2] = {{0.0, 0.0}, {0.0, 0.0}};  // unset until the host sets them
  double friction = 0.0;
  double normal_damping_ratio = 0.0;
  double shear_damping_ratio = 0.0;
  // PFC Hertz's dp_mode: 0 full dashpots; 1 the normal dashpot never makes F_n < 0; 2 no shear
  // dashpot while slipping; 3 both (1 and 2). The article's model is 2 (the default).
  long long dashpot_mode = 2;
  ShearCombination shear_combination = ShearCombination::mean;  // mean: Eq 22; pfc: PFC Hertz's rule
  double reference_gap = 0.0;  // m; active while gap <= reference_gap
  ShapeParameters shape[2] = {{1.0, 1.0, 0.0}, {1.0, 1.0, 0.0}};  // D_e = 0: no shape
};

// The contact's results of the last step (read-only properties); shear_force is the history. N = 2:
// shear vectors in the contact's local axes (s, t), the model's and the batch law's; N = 3: in
// global axes, in the contact plane, the fast law's (force_law.h, ShearVector).
template <int N>
struct BasicContactResults {
  double overlap = 0.0;
  double effective_radius = 0.0;  // R_m, Eq 13
  double hertz_force = 0.0;       // Eq 15
  double normal_dashpot_force = 0.0;
  double normal_stiffness = 0.0;  // Eq 18
  double shear_stiffness = 0.0;   // Eq 21
  ShearVector<N> shear_force = ShearVector<N>::Zero();  // elastic, Eq 23: the history
  ShearVector<N> shear_dashpot_force = ShearVector<N>::Zero();
  bool slipping = false;
  double eccentricity_squared = -1.0;  // `elliptic`: the contact ellipse's e^2 (a warm start), else -1
  EffectiveStiffness timestep_stiffness;  // for the host's critical timestep, see force_law.h
};
using ContactResults = BasicContactResults<2>;
using GlobalContactResults = BasicContactResults<3>;

struct ContactEnergies {
  double strain = 0.0;   // instantaneous
  double slip = 0.0;     // accumulated
  double dashpot = 0.0;  // accumulated
};

// The coefficients of a set of properties (Eqs 5, 14, 21, 22; the dashpots' timestep factors).
// Throws InputError naming a Young's modulus that is not set.
LawCoefficients derive_law_coefficients(const ModelProperties& properties);

// Sum of the two principal curvatures of one end at the contact (1/R_x + 1/R_y of Eq 13). With a
// shape for this end, the article's way: the ellipsoid's own curvature at the contact point the
// host gave in the end's body frame (2H, closed form; `surface_point` nullptr: none given); a
// sphere needs no point. Without a shape, the host's principal curvatures (PFC's way: a ball 1/R,
// a facet 0). `end` (0 or 1) only names the end in messages.
double end_curvature_sum(const LawCoefficients::End& coefficients, int end, const Eigen::Vector3d* surface_point,
                         const double host_curvature[2]);

// The checks of a step's motion (finite increment; a positive timestep and mass when damped).
void check_law_motion(const LawCoefficients& k, const Eigen::Vector3d& increment, double effective_mass,
                      double timestep);

// Eqs 13, 15, 18 and 21 (conventions paper and hertz): R_m from the two ends' curvature sums, then
// the Hertz force and both stiffnesses for r.overlap (set by the caller), from one square root
// (force_law.h, circular_hertz_mindlin).
template <int N>
void circular_hertz(const LawCoefficients& k, double curvature_sum_1, double curvature_sum_2, BasicContactResults<N>& r);

// Eqs 18 and 21 for the `elliptic` convention, once r holds the overlap, R_m and the Hertz force.
void elliptic_stiffnesses(const LawCoefficients& k, ContactResults& r);

// The rest of a step once r holds the overlap, R_m, the Hertz force and the stiffnesses (Eqs 19-26):
// dashpots, the shear update from r's previous shear force, the timestep stiffness and, when
// tracking, the energies e. Then the results' finiteness: throws InputError (naming the first
// non-finite result) before anything is committed by the caller. `increment`: the relative
// translation increment in local axes (normal, s, t).
void mindlin_step(const LawCoefficients& k, double gap, const Eigen::Vector3d& increment, double effective_mass,
                  double timestep, bool can_fail, bool energy_tracking, ContactResults& r, ContactEnergies& e);
// The same with the increment split: its normal part (n . du) and its shear part (in r's axes: local
// (s, t) for N = 2, global for N = 3); `increment` (either axes) only for messages.
template <int N>
void mindlin_step(const LawCoefficients& k, double gap, double normal_increment, const ShearVector<N>& shear_increment,
                  const Eigen::Vector3d& increment, double effective_mass, double timestep, bool can_fail,
                  bool energy_tracking, BasicContactResults<N>& r, ContactEnergies& e);

// resetForcesAndMoments: the forces, slip and timestep stiffness of a contact that stopped being
// active (R_m and the stiffnesses keep their last values); the strain energy when there is storage.
template <int N>
void reset_law_results(BasicContactResults<N>& r, ContactEnergies* e);

// The plugin's batch law (getBatchLaw).
const BatchLaw& hertzmorph_batch_law();

}  // namespace hertzmorph::plugin
