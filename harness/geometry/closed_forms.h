// Closed-form contact geometry: two spheres, and an ellipsoid against a plane (a plane as a point
// and a normal). Pure functions, as the Perram-Wertheim narrow phase (ellipsoid_contact.h) they
// stand in for where the shapes allow.
#pragma once

#include <Eigen/Core>

#include "geometry/ellipsoid_contact.h"
#include "hertzmorph/ellipsoid.h"

namespace hertzmorph::geometry {

// Two spheres (the narrow phase's answer for spheres, without its iteration). The normal points
// from A to B; the body-frame surface points are left to the caller (only needed when a model
// uses them). Coincident centres have no defined normal: status not_converged.
inline EllipsoidContact sphere_contact(const Eigen::Vector3d& xa, double ra, const Eigen::Vector3d& xb, double rb) {
  EllipsoidContact c;
  const Eigen::Vector3d r = xb - xa;
  const double distance = r.norm();
  if (!(distance > 0.0)) return c;
  c.status = ContactStatus::ok;
  c.normal = r / distance;
  c.gap = distance - ra - rb;
  c.contact_point = xa + (ra + 0.5 * c.gap) * c.normal;
  return c;
}

struct Plane {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();   // a point on the plane, m
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // unit, towards the side the bodies are on
};

struct PlaneContact {
  double gap = 0.0;                                             // m, < 0 overlap
  Eigen::Vector3d contact_point = Eigen::Vector3d::Zero();       // midway between plane and body point
  Eigen::Vector3d surface_point_body = Eigen::Vector3d::Zero();  // on the body, body frame
};

// A sphere against a plane; the surface point in the body frame is left to the caller (R^T (-r n)).
inline PlaneContact sphere_plane_contact(const Eigen::Vector3d& centre, double radius, const Plane& plane) {
  PlaneContact contact;
  contact.gap = (centre - plane.point).dot(plane.normal) - radius;
  contact.contact_point = centre - (radius + 0.5 * contact.gap) * plane.normal;
  return contact;
}

// The ellipsoid's point deepest along -normal is x - M n / sqrt(n^T M n), M = R diag(a^2, b^2, c^2) R^T
// (support_point); the gap is its height above the plane. The contact normal is the plane's.
inline PlaneContact ellipsoid_plane_contact(const EllipsoidPose& body, const Plane& plane) {
  PlaneContact contact;
  contact.surface_point_body = support_point(body.axes, -(body.rotation.transpose() * plane.normal));
  const Eigen::Vector3d deepest = body.position + body.rotation * contact.surface_point_body;
  contact.gap = (deepest - plane.point).dot(plane.normal);
  contact.contact_point = deepest - 0.5 * contact.gap * plane.normal;
  return contact;
}

}  // namespace hertzmorph::geometry
