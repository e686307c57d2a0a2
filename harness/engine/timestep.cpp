#include "engine/timestep.h"

#include <cmath>

#include "hertzmorph/material.h"

namespace hertzmorph::engine {

double rayleigh_timestep(double radius, const Material& material) {
  const double g = shear_modulus({material.young_modulus, material.poisson_ratio});
  return kPi * radius * std::sqrt(material.density / g) / (0.1631 * material.poisson_ratio + 0.8766);
}

double off_centre_mass_factor(const SemiAxes& axes) {
  const Eigen::Vector3d inertia = principal_inertia(axes, 1.0);  // per unit mass: m cancels
  double factor = 1.0;
  for (int i = 0; i <= 32; ++i) {
    for (int j = 0; j < 64; ++j) {
      const Eigen::Vector3d r = surface_point(axes, kPi * i / 32.0, 2.0 * kPi * j / 64.0);
      const Eigen::Vector3d arm = r.cross(outward_normal(axes, r));
      factor = std::max(factor, 1.0 + arm.cwiseProduct(arm).cwiseQuotient(inertia).sum());
    }
  }
  return factor;
}

double hertz_contact_time(double effective_mass, double hertz_radius, double effective_modulus, double speed) {
  return 2.868 * std::pow(effective_mass * effective_mass /
                              (hertz_radius * effective_modulus * effective_modulus * speed), 0.2);
}

TimestepEstimate estimate_timestep(const SemiAxes& axes, const Material& material, double safety) {
  TimestepEstimate e;
  e.rayleigh = rayleigh_timestep(axes.shortest(), material);
  e.mass_factor = off_centre_mass_factor(axes);
  e.critical = e.rayleigh / std::sqrt(e.mass_factor);
  e.safety = safety;
  return e;
}

}  // namespace hertzmorph::engine
