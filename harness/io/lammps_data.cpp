#include "io/lammps_data.h"

#include <fmt/format.h>

#include "hertzmorph/input_error.h"

namespace hertzmorph::io {

std::string lammps_data(const engine::Bodies& bodies, const Eigen::Vector3d& box_min, const Eigen::Vector3d& box_max,
                        const std::string& title) {
  std::string out = fmt::format("LAMMPS data file: {}\n\n{} atoms\n1 atom types\n\n", title, bodies.size());
  out += fmt::format("{:.17g} {:.17g} xlo xhi\n{:.17g} {:.17g} ylo yhi\n{:.17g} {:.17g} zlo zhi\n\nAtoms # sphere\n\n",
                     box_min.x(), box_max.x(), box_min.y(), box_max.y(), box_min.z(), box_max.z());
  bool moving = false;
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    if (!bodies.axes[i].is_sphere())
      throw InputError(fmt::format("LAMMPS export: body {} is not a sphere (semi-axes {:.4g}, {:.4g}, {:.4g} m); "
                                   "valid input is a scene of spheres",
                                   i, bodies.axes[i].a, bodies.axes[i].b, bodies.axes[i].c));
    const double diameter = 2.0 * bodies.axes[i].a;
    const double volume = 3.14159265358979323846 / 6.0 * diameter * diameter * diameter;
    const Eigen::Vector3d& x = bodies.position[i];
    out += fmt::format("{} 1 {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n", i + 1, diameter, bodies.mass[i] / volume,
                       x.x(), x.y(), x.z());
    moving = moving || bodies.velocity[i].squaredNorm() > 0.0 || bodies.angular_momentum[i].squaredNorm() > 0.0;
  }
  if (moving) {
    out += "\nVelocities\n\n";
    for (std::size_t i = 0; i < bodies.size(); ++i) {
      const Eigen::Vector3d& v = bodies.velocity[i];
      const Eigen::Vector3d w = bodies.angular_velocity(i);
      out += fmt::format("{} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n", i + 1, v.x(), v.y(), v.z(), w.x(), w.y(),
                         w.z());
    }
  }
  return out;
}

}  // namespace hertzmorph::io
