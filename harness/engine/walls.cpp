#include "engine/walls.h"

#include <cmath>

namespace hertzmorph::engine {

WallContact ellipsoid_wall_contact(const geometry::EllipsoidPose& body, const Wall& wall) {
  const Eigen::Vector3d n_body = body.rotation.transpose() * wall.normal;
  const Eigen::Vector3d squares(body.axes.a * body.axes.a, body.axes.b * body.axes.b, body.axes.c * body.axes.c);
  const Eigen::Vector3d scaled = squares.cwiseProduct(n_body);  // M n in the body frame
  const double support = std::sqrt(n_body.dot(scaled));       // the ellipsoid's half-width along n
  WallContact contact;
  contact.surface_point_body = -scaled / support;
  const Eigen::Vector3d deepest = body.position + body.rotation * contact.surface_point_body;
  contact.gap = (deepest - wall.point).dot(wall.normal);
  contact.contact_point = deepest - 0.5 * contact.gap * wall.normal;
  return contact;
}

}  // namespace hertzmorph::engine
