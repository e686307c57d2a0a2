// Host-side local contact axes. The model keeps its shear force in these axes, so the host turns
// them with the contact plane each step (parallel transport: the minimal rotation taking the old
// normal to the new one), which rotates the stored shear force with the contact frame.
#pragma once

#include <Eigen/Geometry>

#include "hertzmorph/contact_model_mechanical.h"
#include "hertzmorph/rotation.h"

namespace hertzmorph::host {

// Axes for a new contact: shear_s is any unit vector normal to the normal.
inline plugin::LocalAxes initial_axes(const Eigen::Vector3d& normal) {
  plugin::LocalAxes axes;
  axes.normal = normal.normalized();
  axes.shear_s = axes.normal.unitOrthogonal();
  axes.shear_t = axes.normal.cross(axes.shear_s);
  return axes;
}

// A frame of the plane normal to a unit `normal` (kept as given): the fast kernel's axes for a
// model's archive (it carries no shear axes).
inline plugin::LocalAxes plane_axes(const Eigen::Vector3d& normal) {
  plugin::LocalAxes axes;
  axes.normal = normal;
  axes.shear_s = normal.unitOrthogonal();
  axes.shear_t = normal.cross(axes.shear_s);
  return axes;
}

// The previous axes carried to a new normal by the minimal rotation between the normals.
inline plugin::LocalAxes transport_axes(const plugin::LocalAxes& previous, const Eigen::Vector3d& new_normal) {
  const Eigen::Vector3d n = new_normal.normalized();
  plugin::LocalAxes axes;
  axes.normal = n;
  // The minimal rotation taking the old normal m to n, applied to a vector v normal to m (Rodrigues'
  // formula reduced): R v = v - (v . n) / (1 + m . n) (m + n). No square root, no cross product;
  // near a half turn (m . n -> -1) the general form handles the ill-defined axis.
  const double cosine = previous.normal.dot(n);
  const Eigen::Vector3d s = cosine > -0.5 ? Eigen::Vector3d(previous.shear_s - previous.shear_s.dot(n) / (1.0 + cosine) *
                                                                                   (previous.normal + n))
                                          : rotate_between(previous.normal, n, previous.shear_s);
  axes.shear_s = (s - s.dot(n) * n).normalized();  // remove round-off drift out of the plane
  axes.shear_t = n.cross(axes.shear_s);
  return axes;
}

}  // namespace hertzmorph::host
