#include "engine/bodies.h"

#include <Eigen/LU>

namespace hertzmorph::engine {

std::size_t Bodies::add(const ShapeParameters& parameters, double density, const Eigen::Vector3d& centre,
                        const Eigen::Quaterniond& rotation, std::uint32_t material_index) {
  const SemiAxes semi = semi_axes_eq5(parameters);
  const double body_mass = hertzmorph::mass(semi, density);
  shape.push_back(parameters);
  axes.push_back(semi);
  bounding_radius.push_back(semi.longest());
  clump.push_back(-1);
  material.push_back(material_index);
  position.push_back(centre);
  orientation.push_back(rotation.normalized());
  velocity.push_back(Eigen::Vector3d::Zero());
  angular_momentum.push_back(Eigen::Vector3d::Zero());
  force.push_back(Eigen::Vector3d::Zero());
  torque.push_back(Eigen::Vector3d::Zero());
  mass.push_back(body_mass);
  inverse_mass.push_back(1.0 / body_mass);
  inertia.push_back(principal_inertia(semi, body_mass));
  fixity.push_back(0);
  prescribed_velocity.push_back(Eigen::Vector3d::Zero());
  prescribed_angular_velocity.push_back(Eigen::Vector3d::Zero());
  return size() - 1;
}

Eigen::Vector3d Bodies::angular_velocity(std::size_t i) const {
  if (rotation_held(i)) return prescribed_angular_velocity[i];
  if (rotation_partly_held(i)) {
    // Rows of held axes: omega_k = prescribed_k; free rows: (I_w omega)_k = L_k.
    const Eigen::Matrix3d r = rotation(i);
    const Eigen::Matrix3d world_inertia = r * inertia[i].asDiagonal() * r.transpose();
    Eigen::Matrix3d system = world_inertia;
    Eigen::Vector3d rhs = angular_momentum[i];
    for (int k = 0; k < 3; ++k) {
      if (!(fixity[i] & (kFixRotationX << k))) continue;
      system.row(k) = Eigen::Vector3d::Unit(k).transpose();
      rhs[k] = prescribed_angular_velocity[i][k];
    }
    return system.partialPivLu().solve(rhs);
  }
  const Eigen::Vector3d& inertia_i = inertia[i];
  if (inertia_i.x() == inertia_i.y() && inertia_i.y() == inertia_i.z()) return angular_momentum[i] / inertia_i.x();
  const Eigen::Quaterniond& q = orientation[i];
  const Eigen::Vector3d body = q.conjugate() * angular_momentum[i];
  return q * body.cwiseQuotient(inertia_i);
}

void Bodies::set_angular_velocity(std::size_t i, const Eigen::Vector3d& omega) {
  const Eigen::Quaterniond& q = orientation[i];
  angular_momentum[i] = q * (inertia[i].cwiseProduct(q.conjugate() * omega));
}

void Bodies::fix(std::size_t i, std::uint8_t mask, const Eigen::Vector3d& v, const Eigen::Vector3d& omega) {
  fixity[i] = mask;
  prescribed_velocity[i] = v;
  prescribed_angular_velocity[i] = omega;
  for (int k = 0; k < 3; ++k)
    if (mask & (1u << k)) velocity[i][k] = v[k];
  if (mask & kFixRotation) {
    // Held components take the prescribed values, free ones keep the current motion.
    Eigen::Vector3d current = Eigen::Vector3d::Zero();
    {
      const Eigen::Quaterniond& q = orientation[i];
      current = q * (q.conjugate() * angular_momentum[i]).cwiseQuotient(inertia[i]);
    }
    for (int k = 0; k < 3; ++k)
      if (mask & (kFixRotationX << k)) current[k] = omega[k];
    set_angular_velocity(i, current);
  }
}

double Bodies::kinetic_energy(std::size_t i) const {
  const Eigen::Vector3d body_l = orientation[i].conjugate() * angular_momentum[i];
  return 0.5 * mass[i] * velocity[i].squaredNorm() + 0.5 * body_l.cwiseProduct(body_l).cwiseQuotient(inertia[i]).sum();
}

}  // namespace hertzmorph::engine
