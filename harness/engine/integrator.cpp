#include "engine/integrator.h"

#include "engine/parallel.h"

namespace hertzmorph::engine {
namespace {

// Rotation about body axis k by omega_k * tau, with omega_k from the current orientation.
void rotate_about_body_axis(Eigen::Quaterniond& q, const Eigen::Vector3d& angular_momentum,
                            const Eigen::Vector3d& inertia, int k, double tau) {
  const double omega_k = (q.conjugate() * angular_momentum)[k] / inertia[k];
  const double half = 0.5 * omega_k * tau;
  Eigen::Quaterniond turn(std::cos(half), 0.0, 0.0, 0.0);
  turn.vec()[k] = std::sin(half);
  q = q * turn;
}

}  // namespace

Eigen::Quaterniond free_rotation(const Eigen::Quaterniond& orientation, const Eigen::Vector3d& angular_momentum,
                                 const Eigen::Vector3d& inertia, double step) {
  if (inertia.x() == inertia.y() && inertia.y() == inertia.z()) {
    // Isotropic (a sphere): omega = L / I is constant in the world frame, so the exact motion is one
    // turn by |omega| step about it.
    const double speed = angular_momentum.norm() / inertia.x();
    const double half = 0.5 * speed * step;
    if (!(half > 0.0)) return orientation;
    const Eigen::Vector3d axis = angular_momentum / angular_momentum.norm();
    const Eigen::Quaterniond turn(std::cos(half), std::sin(half) * axis.x(), std::sin(half) * axis.y(),
                                  std::sin(half) * axis.z());
    return (turn * orientation).normalized();
  }
  Eigen::Quaterniond q = orientation;
  rotate_about_body_axis(q, angular_momentum, inertia, 0, 0.5 * step);
  rotate_about_body_axis(q, angular_momentum, inertia, 1, 0.5 * step);
  rotate_about_body_axis(q, angular_momentum, inertia, 2, step);
  rotate_about_body_axis(q, angular_momentum, inertia, 1, 0.5 * step);
  rotate_about_body_axis(q, angular_momentum, inertia, 0, 0.5 * step);
  return q.normalized();
}

void kick(Bodies& bodies, double half_step, int threads) {
  parallel_for(bodies.size(), threads, [&](std::size_t i) {
    const std::uint8_t fixed = bodies.fixity[i];
    Eigen::Vector3d& v = bodies.velocity[i];
    const Eigen::Vector3d dv = bodies.force[i] * (bodies.inverse_mass[i] * half_step);
    for (int k = 0; k < 3; ++k) v[k] = (fixed & (1u << k)) ? bodies.prescribed_velocity[i][k] : v[k] + dv[k];
    if (!bodies.rotation_held(i)) bodies.angular_momentum[i] += bodies.torque[i] * half_step;
    // Partly held: keep L consistent with the held components of omega (their reaction torque).
    if (bodies.rotation_partly_held(i)) bodies.set_angular_velocity(i, bodies.angular_velocity(i));
  });
}

void drift(Bodies& bodies, double step, int threads) {
  parallel_for(bodies.size(), threads, [&](std::size_t i) {
    bodies.position[i] += bodies.velocity[i] * step;
    if (bodies.rotation_partly_held(i)) {
      // Constrained: turn at the constrained omega over the step (first order in the rotation;
      // L's free components, unchanged here, carry the motion to the next kick).
      const Eigen::Vector3d omega = bodies.angular_velocity(i);
      const double angle = omega.norm() * step;
      if (angle > 0.0)
        bodies.orientation[i] = (Eigen::Quaterniond(Eigen::AngleAxisd(angle, omega / omega.norm())) * bodies.orientation[i]).normalized();
    } else if (bodies.rotation_held(i)) {
      const Eigen::Vector3d& omega = bodies.prescribed_angular_velocity[i];
      const double angle = omega.norm() * step;
      if (angle > 0.0) {
        bodies.orientation[i] = (Eigen::Quaterniond(Eigen::AngleAxisd(angle, omega.normalized())) * bodies.orientation[i]).normalized();
        bodies.set_angular_velocity(i, omega);
      }
    } else {
      bodies.orientation[i] = free_rotation(bodies.orientation[i], bodies.angular_momentum[i], bodies.inertia[i], step);
    }
  });
}

void affine_map(Bodies& bodies, const Eigen::Vector3d& factor, int threads) {
  parallel_for(bodies.size(), threads, [&](std::size_t i) { bodies.position[i] = bodies.position[i].cwiseProduct(factor); });
}

}  // namespace hertzmorph::engine
