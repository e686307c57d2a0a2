// The article's modified Hertz-Mindlin contact law, Eqs 13-26, as pure functions (SI units).
//
// Three named conventions (paper-notes §1, docs/model.md):
//   paper : Eqs 13, 15, 18, 19, 21, 23, 26 exactly as printed. R_m of Eq 13 is PFC's R-bar
//           (R_m = R for two equal spheres of radius R), and Eq 15 uses it directly.
//   hertz : classical Hertz. Eq 15 takes R* = R_m / 2 (the classical effective radius), so
//           that k_n of Eq 18 equals dF/d(delta). Eqs 18 and 21 are unchanged.
//   elliptic: beyond the article: the exact Hertz solution from the relative curvature tensor
//           (elliptic_hertz.h) replaces Eqs 13 and 15; R_m := 2 R_e in Eqs 18 and 21.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <optional>
#include <string>
#include <string_view>

#include "hertzmorph/input_error.h"

namespace hertzmorph {

enum class Convention { paper, hertz, elliptic };

inline const char* convention_name(Convention convention) {
  switch (convention) {
    case Convention::paper: return "paper";
    case Convention::hertz: return "hertz";
    default: return "elliptic";
  }
}

inline std::optional<Convention> parse_convention(std::string_view name) {
  if (name == "paper") return Convention::paper;
  if (name == "hertz") return Convention::hertz;
  if (name == "elliptic") return Convention::elliptic;
  return std::nullopt;
}

inline constexpr const char* kConventionChoices = "paper, hertz, elliptic";

// Eq 13: 1/R_m = (1/2)(1/R_1 + 1/R_2) = (1/4)(1/R_x1 + 1/R_y1 + 1/R_x2 + 1/R_y2), written
// with each end's sum of principal curvatures (1/R_x + 1/R_y; 0 for a flat wall).
// Precondition: curvature_sum_1 + curvature_sum_2 > 0 (two flat ends have no finite R_m).
inline double effective_radius_eq13(double curvature_sum_1, double curvature_sum_2) {
  return 4.0 / (curvature_sum_1 + curvature_sum_2);
}

// The radius that enters Eq 15 under each convention (`elliptic` reduces to `hertz` for a
// circular contact).
inline double hertz_radius(Convention convention, double effective_radius) {
  return convention == Convention::paper ? effective_radius : 0.5 * effective_radius;
}

// Eq 15: F_H^n = (4/3) E_e R^(1/2) delta_n^(3/2), R = R_m (paper) or R_m/2 (hertz).
inline double hertz_normal_force_eq15(Convention convention, double effective_modulus, double effective_radius,
                                      double overlap) {
  if (overlap <= 0.0) return 0.0;
  return 4.0 / 3.0 * effective_modulus * std::sqrt(hertz_radius(convention, effective_radius)) * overlap *
         std::sqrt(overlap);
}

// Eq 18: k_n = E_e sqrt(2 R_m delta_n) (both conventions; equals dF/d(delta) of Eq 15 only
// under `hertz`; under `paper` it is 1/sqrt(2) of that derivative).
inline double normal_stiffness_eq18(double effective_modulus, double effective_radius, double overlap) {
  if (overlap <= 0.0) return 0.0;
  return effective_modulus * std::sqrt(2.0 * effective_radius * overlap);
}

// Eq 18: m* = m_1 m_2 / (m_1 + m_2); an infinite mass (fixed body) gives m* = the other mass.
inline double effective_mass_eq18(double mass_1, double mass_2) {
  if (std::isinf(mass_1)) return mass_2;
  if (std::isinf(mass_2)) return mass_1;
  return mass_1 * mass_2 / (mass_1 + mass_2);
}

// Eqs 17 and 25: C = 2 beta sqrt(m* k).
inline double dashpot_coefficient_eq17(double damping_ratio, double effective_mass, double stiffness) {
  return 2.0 * damping_ratio * std::sqrt(effective_mass * stiffness);
}

// Eqs 16 and 19: F_d^n = C^n d(delta_n)/dt, with the approach rate positive while closing.
inline double normal_dashpot_force_eq19(double damping_ratio, double effective_mass, double normal_stiffness,
                                        double approach_rate) {
  return dashpot_coefficient_eq17(damping_ratio, effective_mass, normal_stiffness) * approach_rate;
}

// Eq 21: k_s = 2 G_e^(2/3) / (2 - nu_e) [3 (1 - nu_e) R_m F^n]^(1/3), with F^n the Hertz force,
// split as k_s = P (R_m F^n)^(1/3) with the material prefactor P = 2 G_e^(2/3) (3 (1 - nu_e))^(1/3) / (2 - nu_e),
// so that a contact computes P once (validate) and one cube root per step.
inline double shear_stiffness_prefactor_eq21(double shear_modulus, double poisson_ratio) {
  return 2.0 * std::cbrt(shear_modulus * shear_modulus * 3.0 * (1.0 - poisson_ratio)) / (2.0 - poisson_ratio);
}
inline double shear_stiffness_eq21(double prefactor, double effective_radius, double hertz_force) {
  return hertz_force > 0.0 ? prefactor * std::cbrt(effective_radius * hertz_force) : 0.0;
}
inline double shear_stiffness_eq21(double shear_modulus, double poisson_ratio, double effective_radius,
                                   double hertz_force) {
  return shear_stiffness_eq21(shear_stiffness_prefactor_eq21(shear_modulus, poisson_ratio), effective_radius,
                              hertz_force);
}

// Eqs 15, 18 and 21 of a circular contact (`paper`, `hertz`) from one square root. With
// root = (R_m delta_n)^(1/2): Eq 15 is F = (4/3) E_e c root delta_n with c = (R/R_m)^(1/2) (1 under
// `paper`, 1/sqrt(2) under `hertz`); Eq 18 is k_n = E_e sqrt(2) root; and Eq 15 put into Eq 21's
// (R_m F)^(1/3) = ((4/3) E_e c)^(1/3) root gives k_s = Q root with Q = P ((4/3) E_e c)^(1/3), a
// material constant (shear_stiffness_overlap_prefactor_eq21). Algebraically the functions above; it
// saves two square roots and the cube root of every law step.
inline double hertz_radius_factor(Convention convention) {  // (R / R_m)^(1/2)
  return std::sqrt(hertz_radius(convention, 1.0));
}
inline double shear_stiffness_overlap_prefactor_eq21(Convention convention, double stiffness_prefactor,
                                                     double effective_modulus) {
  return stiffness_prefactor * std::cbrt(4.0 / 3.0 * effective_modulus * hertz_radius_factor(convention));
}
struct CircularHertzMindlin {
  double hertz_force = 0.0;      // N, Eq 15
  double normal_stiffness = 0.0; // N/m, Eq 18
  double shear_stiffness = 0.0;  // N/m, Eq 21
};
inline CircularHertzMindlin circular_hertz_mindlin(Convention convention, double effective_modulus,
                                                   double shear_overlap_prefactor, double effective_radius,
                                                   double overlap) {
  if (overlap <= 0.0) return {};
  const double root = std::sqrt(effective_radius * overlap);
  return {4.0 / 3.0 * effective_modulus * hertz_radius_factor(convention) * root * overlap,
          effective_modulus * std::sqrt(2.0) * root, shear_overlap_prefactor * root};
}

// Shear vectors: the two tangential components (s, t) in the contact's local axes (N = 2, PFC's
// way), or the tangential vector in global axes (N = 3, the fast kernel's: the caller keeps it in
// the contact plane). The functions below take N = 2 unless told (shear_force_eq23<3>(...)).
template <int N>
using ShearVector = Eigen::Matrix<double, N, 1>;
template <class T>
struct NonDeduced {
  using type = T;
};
template <int N>
using ShearArgument = typename NonDeduced<ShearVector<N>>::type;

// Eqs 20 and 23, incrementally: F_s <- F_s - k_s du_s (the force on end 2 opposes its relative
// shear displacement), then the Coulomb cap |F_s| <= mu F^n (slip).
template <int N>
struct BasicShearUpdate {
  ShearVector<N> force;  // N, elastic (Mindlin) shear force after the step
  bool slipping;         // true if the Coulomb cap was reached
};
using ShearUpdate = BasicShearUpdate<2>;

template <int N = 2>
inline BasicShearUpdate<N> shear_force_eq23(const ShearArgument<N>& previous_force, const ShearArgument<N>& shear_increment,
                                            double shear_stiffness, double friction, double hertz_force) {
  ShearVector<N> trial = previous_force - shear_stiffness * shear_increment;  // Eq 20
  const double limit = friction * hertz_force;                                // Eq 23, mu F^n
  const double magnitude_squared = trial.squaredNorm();
  if (magnitude_squared > limit * limit) {
    const double magnitude = std::sqrt(magnitude_squared);
    return {trial * (limit / magnitude), true};
  }
  return {trial, false};
}

// Eq 23 in total (non-incremental) form, for a monotonic displacement from rest at constant F^n:
// F_s = k_s delta_s below the cap, mu F^n above it.
inline double shear_force_total_eq23(double shear_stiffness, double shear_displacement, double friction,
                                     double hertz_force) {
  const double elastic = shear_stiffness * std::abs(shear_displacement);
  return std::min(elastic, friction * hertz_force);
}

// Eqs 24-26: F_d^s = C^s d(delta_s)/dt with C^s = 2 beta_s sqrt(m* k_s); opposing the rate.
inline double shear_dashpot_force_eq26(double damping_ratio, double effective_mass, double shear_stiffness,
                                       double shear_rate) {
  return dashpot_coefficient_eq17(damping_ratio, effective_mass, shear_stiffness) * shear_rate;
}

// Eq 26 as a force vector on end 2 in the shear plane, opposing the shear rate.
template <int N = 2>
inline ShearVector<N> shear_dashpot_force_eq26(double damping_ratio, double effective_mass, double shear_stiffness,
                                               const ShearArgument<N>& shear_rate) {
  return -dashpot_coefficient_eq17(damping_ratio, effective_mass, shear_stiffness) * shear_rate;
}

// The stiffness a host should use for its critical timestep: the tangent dF/d(delta) of Eq 15
// (1.5 F / delta; equals Eq 18's k_n under `hertz`, sqrt(2) k_n under `paper`), raised for a
// dashpot of ratio beta: central differences are stable for dt < 2 (sqrt(1 + beta^2) - beta) / omega,
// which is the undamped limit with k / (sqrt(1 + beta^2) - beta)^2.
inline double dashpot_timestep_factor(double damping_ratio) {
  const double reduction = std::sqrt(1.0 + damping_ratio * damping_ratio) - damping_ratio;
  return 1.0 / (reduction * reduction);
}
inline double hertz_tangent_stiffness(double hertz_force, double overlap) {
  return overlap > 0.0 ? 1.5 * hertz_force / overlap : 0.0;
}

// Elastic strain energy stored in the contact: normal part = integral of Eq 15 over delta =
// (2/5) F_H delta; shear part = |F_s|^2 / (2 k_s) (as PFC's Hertz model).
inline double normal_strain_energy(double hertz_force, double overlap) {
  return overlap > 0.0 ? 0.4 * hertz_force * overlap : 0.0;
}
template <int N = 2>
inline double shear_strain_energy(const ShearArgument<N>& shear_force, double shear_stiffness) {
  return shear_stiffness > 0.0 ? shear_force.squaredNorm() / (2.0 * shear_stiffness) : 0.0;
}

}  // namespace hertzmorph
