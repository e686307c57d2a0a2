// Sample-scale measures of Section 4 of the article, as pure functions of the active contacts
// (engine::ContactSample) and the bodies: the average stress tensor, the fabric tensor and its
// anisotropy (Eqs 27-29), p and q (Eqs 30-31), the coordination number, strong contacts and the
// stress concentration factor K_mor (Eq 33). docs/validation.md gives the choices made where the
// article is silent.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "engine/scene.h"

namespace hertzmorph::analysis {

// Love-Weber average stress of the bodies in volume V (compression positive, symmetrised):
//   sigma = -(1/V) sum_bodies sum_contacts (x_c - x_body) (x) f_on_body,
// which for a body pair is (1/V) (x_b - x_a) (x) f_b (the branch vector) and for a body on a
// wall -(1/V) (x_c - x_b) (x) f_b. Inertia is neglected (quasi-static).
Eigen::Matrix3d average_stress(const std::vector<engine::ContactSample>& contacts,
                               const std::vector<Eigen::Vector3d>& positions, double volume);

// Love-Weber stress from the contacts' branch vectors (ContactSample::branch), compression positive,
// symmetrised:   sigma = sym( (1/V) sum_c l_c (x) f_c ),   f_c the force on end 2.
// In a periodic cell (no walls) V is the cell's volume and l the minimum-image branch vector, so
// contacts across faces count like interior ones; for any scene it equals average_stress (a wall
// contact's branch is from its contact point to the body's centre).
Eigen::Matrix3d love_weber_stress(const std::vector<engine::ContactSample>& contacts, double volume);

// The body-body contacts that carry load (normal force > 0); wall contacts are left out of every
// measure below.
std::vector<engine::ContactSample> load_bearing_pairs(const std::vector<engine::ContactSample>& contacts);

// Eq 27: F_ij = (1/N) sum n_i n_j over the contacts' unit normals (trace 1). Zero if N = 0.
Eigen::Matrix3d fabric_tensor(const std::vector<engine::ContactSample>& pairs);

// Eqs 28-29: the anisotropy in the x-z plane, theta the angle of the normal's projection on that
// plane from the z axis:  Delta = (1/N) sqrt((sum cos 2 theta)^2 + (sum sin 2 theta)^2).
// Normals along y (no projection) are left out of N. 0 for no contacts; 1 when all are aligned.
double fabric_anisotropy_xz(const std::vector<engine::ContactSample>& pairs);

// Eq 30, 31.
inline double mean_stress_eq30(double sigma1, double sigma3) { return (sigma1 + 2.0 * sigma3) / 3.0; }
inline double deviatoric_stress_eq31(double sigma1, double sigma3) { return sigma1 - sigma3; }

// 2 N_c / N_bodies.
double coordination_number(std::size_t load_bearing_pairs, std::size_t bodies);

struct ForceStatistics {
  std::size_t contacts = 0;
  double mean_normal_force = 0.0;     // N, <F_n>
  double mean_tangential_force = 0.0; // N, <|F_t|>
  double strong_fraction = 0.0;       // share of contacts with F_n > <F_n> (Radjai's strong network)
  // Eq 33: K_mor = sigma_max / sigma_mean = <A_c> sigma_max / <F_c>, with the contact area of
  // Eq 11, A_c = pi R_m delta_n (paper-notes 7), sigma_max = max over contacts of F_n / A_c and
  // <F_c> = <F_n>. 0 when there are no contacts.
  double stress_concentration_factor = 0.0;
  double mean_contact_area = 0.0;     // m^2, <A_c>
};

ForceStatistics force_statistics(const std::vector<engine::ContactSample>& pairs);

// An empirical CDF reduced to at most `points` (value, probability) pairs, the values sorted and
// the probability k / N of the k-th smallest (1 for the largest).
struct CdfPoint {
  double value = 0.0;
  double probability = 0.0;
};
std::vector<CdfPoint> empirical_cdf(std::vector<double> values, std::size_t points = 64);

}  // namespace hertzmorph::analysis
