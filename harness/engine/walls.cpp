#include "engine/walls.h"

#include <algorithm>
#include <cmath>

namespace hertzmorph::engine {

WallContact ellipsoid_wall_contact(const geometry::EllipsoidPose& body, const Wall& wall) {
  WallContact contact;
  contact.surface_point_body = support_point(body.axes, -(body.rotation.transpose() * wall.normal));
  const Eigen::Vector3d deepest = body.position + body.rotation * contact.surface_point_body;
  contact.gap = (deepest - wall.point).dot(wall.normal);
  contact.contact_point = deepest - 0.5 * contact.gap * wall.normal;
  return contact;
}

double wall_stress(const Wall& wall) { return wall.servo.area > 0.0 ? -wall.force.dot(wall.normal) / wall.servo.area : 0.0; }
double wall_elastic_stress(const Wall& wall) {
  return wall.servo.area > 0.0 ? -wall.elastic_force.dot(wall.normal) / wall.servo.area : 0.0;
}

void update_servo(Wall& wall, double dt) {
  if (!wall.servo.enabled) return;
  const double error = wall_elastic_stress(wall) - wall.servo.target_stress;  // > 0: too much stress, back off
  // With no contact yet, approach at the largest speed allowed.
  const double speed = wall.normal_stiffness > 0.0
                           ? wall.servo.gain * wall.servo.area / (wall.normal_stiffness * dt) * error
                           : -wall.servo.max_speed;
  const double clamped = std::max(-wall.servo.max_speed, std::min(wall.servo.max_speed, speed));
  // Positive error moves the wall against its normal (out of the domain).
  wall.velocity = -clamped * wall.normal;
}

}  // namespace hertzmorph::engine
