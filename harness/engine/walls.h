// Flat walls (infinite planes) with a prescribed velocity and a servo. Their contact geometry is
// geometry/closed_forms.h's (a wall's plane() is a point and a normal).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "geometry/closed_forms.h"

namespace hertzmorph::engine {

// A stress-controlled wall (PFC's servo): each step its normal velocity is set to
//   v = G (sigma_measured - sigma_target),  G = gain A / (k_sum dt),
// with sigma the normal force of the particles on the wall over its area A and k_sum the summed
// normal stiffness of its contacts (the plugin's timestep stiffness), clamped to max_speed. The
// wall moves along its normal (into the domain when the stress is below the target).
// sigma excludes the contacts' normal dashpot forces: those grow with the wall's own speed
// (C v / A), and fed back through the gain (G C / A = 2 alpha beta / (omega dt) >> 1 at DEM
// timesteps) they would make the servo chatter between +-max_speed.
struct Servo {
  bool enabled = false;
  double target_stress = 0.0;  // Pa, compressive > 0
  double area = 0.0;           // m^2
  double gain = 0.5;           // the dimensionless alpha, 0 < alpha < 1
  double max_speed = 1.0;      // m/s
};

struct Wall {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();      // a point on the plane, m
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();     // unit, pointing into the domain
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();    // m/s, prescribed
  double friction = 0.0;                                 // wall contacts are frictionless by default
  double young_modulus = 0.0;  // Pa; 0: the particles' material (a very large value: a rigid wall)
  double poisson_ratio = -1.0; // < 0: the particles' material
  Servo servo;
  // Summed over the wall's contacts each step:
  Eigen::Vector3d force = Eigen::Vector3d::Zero();       // N, force ON the wall
  Eigen::Vector3d elastic_force = Eigen::Vector3d::Zero();  // N, the same without the normal dashpots
  double normal_stiffness = 0.0;                         // N/m, sum of k_n

  geometry::Plane plane() const { return {point, normal}; }
};

// The wall's normal stress from the particles (Pa, compressive > 0): -force . normal / area;
// wall_elastic_stress without the normal dashpots (what the servo controls).
double wall_stress(const Wall& wall);
double wall_elastic_stress(const Wall& wall);

// Sets a servo wall's velocity from its last measured force and stiffness (no-op otherwise).
void update_servo(Wall& wall, double dt);

}  // namespace hertzmorph::engine
