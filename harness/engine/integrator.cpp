#include "engine/integrator.h"

#include "engine/parallel.h"
#include "hertzmorph/rotation.h"

namespace hertzmorph::engine {
namespace {

// One turn of the splitting: about body axis k by theta = omega_k tau, omega_k = L_body[k] / I_k.
// The orientation becomes q (cos theta/2 + sin theta/2 e_k), the quaternion product written out for
// a turn with one axis component; the world-frame L is constant during a free turn, so its body-frame
// components turn by -theta about e_k (a plane rotation of the other two). Carrying L_body through
// the five turns replaces five full rotations of L by q with one.
void rotate_about_body_axis(Eigen::Quaterniond& q, Eigen::Vector3d& angular_momentum_body,
                            const Eigen::Vector3d& inertia, int k, double tau) {
  const double half = 0.5 * angular_momentum_body[k] / inertia[k] * tau;
  double co = 1.0, si = 0.0;
  small_angle_cos_sin(half, co, si);
  const int i = (k + 1) % 3, j = (k + 2) % 3;
  const double w = q.w(), vk = q.vec()[k], vi = q.vec()[i], vj = q.vec()[j];
  q.w() = co * w - si * vk;
  q.vec()[k] = co * vk + si * w;
  q.vec()[i] = co * vi + si * vj;
  q.vec()[j] = co * vj - si * vi;
  const double cos_full = co * co - si * si, sin_full = 2.0 * si * co;
  const double li = angular_momentum_body[i], lj = angular_momentum_body[j];
  angular_momentum_body[i] = cos_full * li + sin_full * lj;
  angular_momentum_body[j] = cos_full * lj - sin_full * li;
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
  Eigen::Vector3d body = orientation.conjugate() * angular_momentum;  // R^T L
  rotate_about_body_axis(q, body, inertia, 0, 0.5 * step);
  rotate_about_body_axis(q, body, inertia, 1, 0.5 * step);
  rotate_about_body_axis(q, body, inertia, 2, step);
  rotate_about_body_axis(q, body, inertia, 1, 0.5 * step);
  rotate_about_body_axis(q, body, inertia, 0, 0.5 * step);
  return q.normalized();
}

void kick_body(Bodies& bodies, std::size_t i, double half_step) {
  const std::uint8_t fixed = bodies.fixity[i];
  Eigen::Vector3d& v = bodies.velocity[i];
  const Eigen::Vector3d dv = bodies.force[i] * (bodies.inverse_mass[i] * half_step);
  for (int k = 0; k < 3; ++k) v[k] = (fixed & (1u << k)) ? bodies.prescribed_velocity[i][k] : v[k] + dv[k];
  if (!bodies.rotation_held(i)) bodies.angular_momentum[i] += bodies.torque[i] * half_step;
  // Partly held: keep L consistent with the held components of omega (their reaction torque).
  if (bodies.rotation_partly_held(i)) bodies.set_angular_velocity(i, bodies.angular_velocity(i));
}

void kick(Bodies& bodies, double half_step, int threads) {
  parallel_for(bodies.size(), threads, [&](std::size_t i) { kick_body(bodies, i, half_step); });
}

void drift_body(Bodies& bodies, std::size_t i, double step) {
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
}

void drift(Bodies& bodies, double step, int threads) {
  parallel_for(bodies.size(), threads, [&](std::size_t i) { drift_body(bodies, i, step); });
}

}  // namespace hertzmorph::engine
