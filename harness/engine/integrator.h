// Time integration: velocity Verlet for translation; for rotation, the symplectic splitting of
// the free rigid body into exact rotations about the principal axes (Dullweber, Leimkuhler &
// McLachlan 1997; the idea behind NO_SQUISH), see docs/engine.md.
//
//   kick(dt/2):  v += F/m dt/2,  L += tau dt/2          (world frame)
//   drift(dt):   x += v dt;  free rotation over dt:  X(dt/2) Y(dt/2) Z(dt) Y(dt/2) X(dt/2),
//                each an exact rotation about one body axis at omega_k = (R^T L)_k / I_k
//                (isotropic bodies, spheres: the single exact turn about omega = L / I)
//   forces at the new positions, then kick(dt/2)
//
// The free rotation never changes L (world), so |L| is conserved exactly without torque, and
// the energy error stays bounded (no drift). Fixed degrees of freedom follow their prescribed
// velocities.
#pragma once

#include "engine/bodies.h"

namespace hertzmorph::engine {

// Each body on its own: `threads` > 1 splits the bodies among threads with identical results.
void kick(Bodies& bodies, double half_step, int threads = 1);
void drift(Bodies& bodies, double step, int threads = 1);
// The same for body i alone: a loop that does more to each body (Scene::step) calls these.
void kick_body(Bodies& bodies, std::size_t i, double half_step);
void drift_body(Bodies& bodies, std::size_t i, double step);

// The free rotation of one body over `step` at constant world angular momentum (exposed for tests).
Eigen::Quaterniond free_rotation(const Eigen::Quaterniond& orientation, const Eigen::Vector3d& angular_momentum,
                                 const Eigen::Vector3d& inertia, double step);

}  // namespace hertzmorph::engine
