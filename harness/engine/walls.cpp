#include "engine/walls.h"

#include <algorithm>
#include <cmath>

namespace hertzmorph::engine {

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
