#include "export/lammps_data.h"

#include <algorithm>
#include <fmt/format.h>

#include "hertzmorph/input_error.h"

namespace hertzmorph::io {

std::string lammps_data(const engine::Bodies& bodies, const Eigen::Vector3d& box_min, const Eigen::Vector3d& box_max,
                        const std::string& title, LammpsFlavour flavour) {
  const bool hertzmorph = flavour == LammpsFlavour::hertzmorph;
  std::uint32_t types = 1;
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    types = std::max(types, bodies.material[i] + 1);
    if (!hertzmorph && !bodies.axes[i].is_sphere())
      throw InputError(fmt::format("LAMMPS export: body {} is not a sphere (semi-axes {:.4g}, {:.4g}, {:.4g} m); "
                                   "valid input is a scene of spheres (or the hertzmorph flavour, for hertzmorph-lmp)",
                                   i, bodies.axes[i].a, bodies.axes[i].b, bodies.axes[i].c));
    if (hertzmorph && bodies.clump[i] >= 0)
      throw InputError(fmt::format("LAMMPS export: body {} is a clump; valid input for hertzmorph-lmp is exact "
                                   "ellipsoids (it has no clumps)",
                                   i));
    if (hertzmorph && bodies.fixity[i] != 0)
      throw InputError(fmt::format("LAMMPS export: body {} has fixed degrees of freedom (mask {}); valid input for "
                                   "hertzmorph-lmp is free bodies (fix them in the deck instead)",
                                   i, bodies.fixity[i]));
  }
  std::string out = fmt::format("LAMMPS data file: {}\n\n{} atoms\n{} atom types\n\n", title, bodies.size(), types);
  out += fmt::format("{:.17g} {:.17g} xlo xhi\n{:.17g} {:.17g} ylo yhi\n{:.17g} {:.17g} zlo zhi\n\nAtoms # sphere\n\n",
                     box_min.x(), box_max.x(), box_min.y(), box_max.y(), box_min.z(), box_max.z());
  bool moving = false;
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    // hertzmorph: D_e, so that LAMMPS's sphere mass is the ellipsoid's (Eq 4); a sphere's D_e is 2a.
    const double diameter = hertzmorph ? bodies.shape[i].equivalent_diameter : 2.0 * bodies.axes[i].a;
    const double volume = 3.14159265358979323846 / 6.0 * diameter * diameter * diameter;
    const Eigen::Vector3d& x = bodies.position[i];
    out += fmt::format("{} {} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n", i + 1, bodies.material[i] + 1, diameter,
                       bodies.mass[i] / volume, x.x(), x.y(), x.z());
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
  if (hertzmorph) {
    out += "\nHertzmorph\n\n";
    for (std::size_t i = 0; i < bodies.size(); ++i) {
      const ShapeParameters& s = bodies.shape[i];
      const Eigen::Quaterniond& q = bodies.orientation[i];
      const Eigen::Vector3d& l = bodies.angular_momentum[i];
      out += fmt::format("{} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n", i + 1,
                         s.aspect_ratio, s.sphericity_index, q.w(), q.x(), q.y(), q.z(), l.x(), l.y(), l.z());
    }
  }
  return out;
}

}  // namespace hertzmorph::io
