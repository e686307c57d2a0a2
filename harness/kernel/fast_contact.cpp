#include "kernel/fast_contact.h"

#include "hertzmorph/force_law.h"
#include "hertzmorph/rotation.h"

namespace hertzmorph::kernel {
namespace {

using Vector3Map = Eigen::Map<Eigen::Vector3d>;
using ConstVector3Map = Eigen::Map<const Eigen::Vector3d>;

// The minimal rotation taking unit m to unit n, applied to v in m's plane, then v's round-off out of
// n's plane removed (host::transport_axes's reduced Rodrigues form; the general one near a half turn).
void turn_with_plane(Vector3Map v, const Eigen::Vector3d& m, const Eigen::Vector3d& n) {
  const double cosine = m.dot(n);
  if (cosine > -0.5)
    v -= v.dot(n) / (1.0 + cosine) * (m + n);
  else
    v = rotate_between(m, n, v);
  v -= v.dot(n) * n;
}

}  // namespace

void hand_over(plugin::FastContact& contact, const Eigen::Vector3d& last_normal, const Eigen::Vector3d& normal) {
  const Eigen::Vector3d turned = rotate_between(last_normal, normal, Vector3Map(contact.shear_force));
  plugin::FastContact fresh;
  fresh.coefficient_set = contact.coefficient_set;
  fresh.has_energies = contact.has_energies;
  fresh.strain_energy = contact.strain_energy;
  fresh.slip_energy = contact.slip_energy;
  fresh.dashpot_energy = contact.dashpot_energy;
  Vector3Map history(fresh.shear_force);
  history = turned - turned.dot(normal) * normal;
  contact = fresh;
}

void prepare(plugin::FastContact& contact, const Eigen::Vector3d& last_normal, bool handed_over,
             const Eigen::Vector3d& normal, double gap, const Eigen::Vector3d& relative_velocity,
             const Eigen::Vector3d& spin, double effective_mass, double dt) {
  const Eigen::Vector3d& n = normal;
  // The history turned with the plane, then twisted by the pair's mean spin about the normal:
  // v -> cos v + sin n x v.
  Vector3Map history(contact.shear_force);
  if (history.x() != 0.0 || history.y() != 0.0 || history.z() != 0.0) {
    if (!handed_over) turn_with_plane(history, last_normal, n);
    if (const double twist = spin.dot(n) * dt; twist != 0.0) {
      double co = 1.0, si = 0.0;
      small_angle_cos_sin(twist, co, si);
      history = co * history + si * n.cross(history);
    }
  }
  Vector3Map(contact.normal) = n;
  contact.gap = gap;
  Vector3Map(contact.increment) = relative_velocity * dt;
  contact.effective_mass = effective_mass;
}

Eigen::Vector3d contact_force(const plugin::FastContact& contact) {
  return (contact.hertz_force + contact.normal_dashpot_force) * ConstVector3Map(contact.normal) +
         ConstVector3Map(contact.shear_force) + ConstVector3Map(contact.shear_dashpot_force);
}

double strain_energy(const plugin::FastContact& contact) {
  if (contact.active == 0) return 0.0;
  return normal_strain_energy(contact.hertz_force, contact.overlap) +
         shear_strain_energy<3>(ConstVector3Map(contact.shear_force), contact.shear_stiffness);
}

}  // namespace hertzmorph::kernel
