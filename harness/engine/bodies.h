// Rigid ellipsoids, stored by field for the hot loop (structure of arrays).
//
// Invariants: every vector has size(); orientation is a unit quaternion (body -> world);
// angular_momentum is in world axes and is the state the integrator evolves (the angular velocity
// is derived from it, or prescribed); inertia is principal, in body axes, of the true ellipsoid.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "hertzmorph/ellipsoid.h"

namespace hertzmorph::engine {

// Degrees of freedom a body can have fixed (bit mask).
// Rotations are about the world axes. All three held: the body turns at
// prescribed_angular_velocity. Some held: those components of omega are prescribed, the others
// follow the free rows of L = I_w omega (the reaction torque acts only about the held axes).
enum Fixity : std::uint8_t {
  kFixX = 1,
  kFixY = 2,
  kFixZ = 4,
  kFixTranslation = 7,
  kFixRotationX = 8,
  kFixRotationY = 16,
  kFixRotationZ = 32,
  kFixRotation = 56,  // all three rotations
  kFixAll = 63,
};

struct Bodies {
  // Shape, per body.
  std::vector<ShapeParameters> shape;
  std::vector<SemiAxes> axes;
  std::vector<double> bounding_radius;  // m, the longest semi-axis
  std::vector<std::int32_t> clump;      // index of the body's clump template in the scene, -1: exact ellipsoid
  // Index of the body's material in the scene's materials (Scene::add_material; 0: the scene's own).
  // A contact takes its two ends' materials, as PFC's contacts inherit their pieces' properties.
  std::vector<std::uint32_t> material;
  // State.
  std::vector<Eigen::Vector3d> position;          // m
  std::vector<Eigen::Quaterniond> orientation;    // body -> world
  std::vector<Eigen::Vector3d> velocity;          // m/s
  std::vector<Eigen::Vector3d> angular_momentum;  // kg m^2/s, world
  // Accumulators of the current step.
  std::vector<Eigen::Vector3d> force;   // N
  std::vector<Eigen::Vector3d> torque;  // N m
  // Inertia.
  std::vector<double> mass, inverse_mass;              // kg, 1/kg (0 when translation is fixed)
  std::vector<Eigen::Vector3d> inertia;                // kg m^2, principal, body axes
  // Constraints.
  std::vector<std::uint8_t> fixity;
  std::vector<Eigen::Vector3d> prescribed_velocity;          // for fixed translations
  std::vector<Eigen::Vector3d> prescribed_angular_velocity;  // for held rotations (world axes)

  bool rotation_held(std::size_t i) const { return (fixity[i] & kFixRotation) == kFixRotation; }
  bool rotation_partly_held(std::size_t i) const {
    return (fixity[i] & kFixRotation) != 0 && !rotation_held(i);
  }

  std::size_t size() const { return position.size(); }

  // Adds a body of the given shape and density at rest; returns its index.
  std::size_t add(const ShapeParameters& parameters, double density, const Eigen::Vector3d& centre,
                  const Eigen::Quaterniond& rotation = Eigen::Quaterniond::Identity(), std::uint32_t material_index = 0);

  Eigen::Matrix3d rotation(std::size_t i) const { return orientation[i].toRotationMatrix(); }
  // omega = R I^-1 R^T L, or the prescribed value for a body whose rotation is fixed.
  Eigen::Vector3d angular_velocity(std::size_t i) const;
  // Sets L = R I R^T omega (honours an angular velocity set directly).
  void set_angular_velocity(std::size_t i, const Eigen::Vector3d& omega);
  void fix(std::size_t i, std::uint8_t mask, const Eigen::Vector3d& velocity = Eigen::Vector3d::Zero(),
           const Eigen::Vector3d& angular_velocity = Eigen::Vector3d::Zero());

  double kinetic_energy(std::size_t i) const;  // translational + rotational, J
};

}  // namespace hertzmorph::engine
