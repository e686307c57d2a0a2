#include "law.h"

#include <pybind11/numpy.h>
#include <cmath>
#include <string>
#include <utility>

#include "experiments/twoparticle.h"
#include "hertzmorph/ellipsoid.h"
#include "hertzmorph/force_law.h"
#include "hertzmorph/input_error.h"
#include "hertzmorph/material.h"

namespace py = pybind11;

namespace hertzmorph::python {
Convention convention_of(const std::string& name) {
  const auto parsed = parse_convention(name);
  if (!parsed) throw InputError("convention = '" + name + "' is unknown; valid values are " + kConventionChoices);
  return *parsed;
}

void require_choice(const char* parameter, const std::string& value, std::initializer_list<const char*> valid) {
  std::string list;
  for (const char* v : valid) {
    if (value == v) return;
    list += (list.empty() ? "" : ", ") + std::string(v);
  }
  throw InputError(std::string(parameter) + " = '" + value + "' is unknown; valid values are " + list);
}

namespace {

double checked(const char* name, double value, const Range& range) { return require(name, value, range); }

ElasticMaterial elastic(const char* e, double young, const char* nu, double poisson) {
  return {checked(e, young, young_modulus_range()), checked(nu, poisson, poisson_ratio_range())};
}

}  // namespace

void bind_law(py::module_& m) {
  // Eq 5 (each semi-axis; the Python wrapper returns the three together).
  m.def("_semi_axis", py::vectorize([](double aspect_ratio, double sphericity, double equivalent_diameter, int axis) {
          const SemiAxes s = semi_axes_eq5({aspect_ratio, sphericity, equivalent_diameter});
          return axis == 0 ? s.a : axis == 1 ? s.b : s.c;
        }),
        py::arg("aspect_ratio"), py::arg("sphericity"), py::arg("equivalent_diameter"), py::arg("axis"));
  // Eqs 2-4 backwards: Omega = a/c, S = ab/c^2, D_e = 2 (abc)^(1/3).
  m.def("_shape_parameter", py::vectorize([](double a, double b, double c, int which) {
          for (const auto& [name, v] : {std::pair{"a", a}, std::pair{"b", b}, std::pair{"c", c}})
            checked(name, v, positive("m"));
          if (!(a <= b * (1.0 + 1e-12) && b <= c * (1.0 + 1e-12)))
            throw InputError("semi-axes a = " + format_number(a) + ", b = " + format_number(b) + ", c = " +
                             format_number(c) + " m: valid is a <= b <= c (c the longest)");
          return which == 0 ? a / c : which == 1 ? a * b / (c * c) : 2.0 * std::cbrt(a * b * c);
        }),
        py::arg("a"), py::arg("b"), py::arg("c"), py::arg("which"));
  m.def("volume", py::vectorize([](double aspect_ratio, double sphericity, double equivalent_diameter) {
          return volume(semi_axes_eq5({aspect_ratio, sphericity, equivalent_diameter}));  // Eq 4
        }),
        py::arg("aspect_ratio"), py::arg("sphericity"), py::arg("equivalent_diameter"),
        "Eq 4: the ellipsoid's volume (4/3) pi a b c = pi D_e^3 / 6, m^3");
  m.def("mass", py::vectorize([](double aspect_ratio, double sphericity, double equivalent_diameter, double density) {
          checked("density", density, positive("kg/m^3"));
          return mass(semi_axes_eq5({aspect_ratio, sphericity, equivalent_diameter}), density);
        }),
        py::arg("aspect_ratio"), py::arg("sphericity"), py::arg("equivalent_diameter"), py::arg("density"),
        "the ellipsoid's mass rho pi D_e^3 / 6, kg");
  m.def("wadell_sphericity", py::vectorize([](double aspect_ratio, double sphericity, double equivalent_diameter) {
          return wadell_sphericity(semi_axes_eq5({aspect_ratio, sphericity, equivalent_diameter}));
        }),
        py::arg("aspect_ratio"), py::arg("sphericity"), py::arg("equivalent_diameter"),
        "Wadell's sphericity: the surface of the equal-volume sphere over the ellipsoid's");
  m.def("effective_radius", py::vectorize([](double curvature_sum_1, double curvature_sum_2) {
          checked("curvature_sum_1", curvature_sum_1, closed_open(0.0, INFINITY, "1/m"));
          checked("curvature_sum_2", curvature_sum_2, closed_open(0.0, INFINITY, "1/m"));
          return effective_radius_eq13(curvature_sum_1, curvature_sum_2);
        }),
        py::arg("curvature_sum_1"), py::arg("curvature_sum_2"),
        "Eq 13: R_m from each end's sum of principal curvatures 1/R_x + 1/R_y (1/m; 0 for a flat wall), m");
  m.def("effective_modulus", py::vectorize([](double e1, double nu1, double e2, double nu2) {
          return effective_young_modulus_eq14(elastic("young_modulus_1", e1, "poisson_ratio_1", nu1),
                                              elastic("young_modulus_2", e2, "poisson_ratio_2", nu2));
        }),
        py::arg("young_modulus_1"), py::arg("poisson_ratio_1"), py::arg("young_modulus_2"), py::arg("poisson_ratio_2"),
        "Eq 14: 1/E_e = (1 - nu_1^2)/E_1 + (1 - nu_2^2)/E_2, Pa");
  m.def("hertz_force", py::vectorize([](double effective_modulus, double effective_radius, double overlap,
                                        std::string convention) {
          checked("effective_modulus", effective_modulus, positive("Pa"));
          checked("effective_radius", effective_radius, positive("m"));
          checked("overlap", overlap, closed_open(0.0, INFINITY, "m"));
          return hertz_normal_force_eq15(convention_of(convention), effective_modulus, effective_radius, overlap);
        }),
        py::arg("effective_modulus"), py::arg("effective_radius"), py::arg("overlap"), py::arg("convention") = "paper",
        "Eq 15: F_H = (4/3) E_e R^(1/2) delta^(3/2), R = R_m (paper) or R_m / 2 (hertz), N");
  m.def("normal_stiffness", py::vectorize([](double effective_modulus, double effective_radius, double overlap) {
          checked("effective_modulus", effective_modulus, positive("Pa"));
          checked("effective_radius", effective_radius, positive("m"));
          checked("overlap", overlap, closed_open(0.0, INFINITY, "m"));
          return normal_stiffness_eq18(effective_modulus, effective_radius, overlap);
        }),
        py::arg("effective_modulus"), py::arg("effective_radius"), py::arg("overlap"),
        "Eq 18: k_n = E_e sqrt(2 R_m delta), N/m");
  m.def("effective_mass", py::vectorize([](double mass_1, double mass_2) {
          for (const auto& [name, value] : {std::pair{"mass_1", mass_1}, std::pair{"mass_2", mass_2}})
            if (!(std::isinf(value) && value > 0.0))  // inf: a fixed body (a wall)
              checked(name, value, positive("kg (or inf: a fixed body)"));
          return effective_mass_eq18(mass_1, mass_2);
        }),
        py::arg("mass_1"), py::arg("mass_2"), "Eq 18: m* = m_1 m_2 / (m_1 + m_2), kg");
  m.def("normal_dashpot_force", py::vectorize([](double damping_ratio, double effective_mass, double normal_stiffness,
                                                 double approach_rate) {
          checked("damping_ratio", damping_ratio, damping_ratio_range());
          checked("effective_mass", effective_mass, positive("kg"));
          checked("normal_stiffness", normal_stiffness, closed_open(0.0, INFINITY, "N/m"));
          return normal_dashpot_force_eq19(damping_ratio, effective_mass, normal_stiffness, approach_rate);
        }),
        py::arg("damping_ratio"), py::arg("effective_mass"), py::arg("normal_stiffness"), py::arg("approach_rate"),
        "Eqs 16, 17, 19: F_d = 2 beta sqrt(m* k_n) d(delta)/dt, N (approach_rate > 0 while closing, m/s)");
  m.def("shear_stiffness", py::vectorize([](double shear_modulus, double poisson_ratio, double effective_radius,
                                            double hertz_force) {
          checked("shear_modulus", shear_modulus, positive("Pa"));
          checked("poisson_ratio", poisson_ratio, poisson_ratio_range());
          checked("effective_radius", effective_radius, positive("m"));
          checked("hertz_force", hertz_force, closed_open(0.0, INFINITY, "N"));
          return shear_stiffness_eq21(shear_modulus, poisson_ratio, effective_radius, hertz_force);
        }),
        py::arg("shear_modulus"), py::arg("poisson_ratio"), py::arg("effective_radius"), py::arg("hertz_force"),
        "Eq 21: k_s = 2 G_e^(2/3) / (2 - nu_e) [3 (1 - nu_e) R_m F_H]^(1/3), N/m");
  m.def("shear_force", py::vectorize([](double shear_stiffness, double shear_displacement, double friction,
                                        double normal_force) {
          checked("shear_stiffness", shear_stiffness, closed_open(0.0, INFINITY, "N/m"));
          checked("friction", friction, friction_range());
          checked("normal_force", normal_force, closed_open(0.0, INFINITY, "N"));
          return shear_force_total_eq23(shear_stiffness, shear_displacement, friction, normal_force);
        }),
        py::arg("shear_stiffness"), py::arg("shear_displacement"), py::arg("friction"), py::arg("normal_force"),
        "Eq 23 for a monotonic displacement from rest: min(k_s |u|, mu F_n), N (the sign of u)");
  m.def("shear_dashpot_force", py::vectorize([](double damping_ratio, double effective_mass, double shear_stiffness,
                                                double shear_rate) {
          checked("damping_ratio", damping_ratio, damping_ratio_range());
          checked("effective_mass", effective_mass, positive("kg"));
          checked("shear_stiffness", shear_stiffness, closed_open(0.0, INFINITY, "N/m"));
          return shear_dashpot_force_eq26(damping_ratio, effective_mass, shear_stiffness, shear_rate);
        }),
        py::arg("damping_ratio"), py::arg("effective_mass"), py::arg("shear_stiffness"), py::arg("shear_rate"),
        "Eqs 24-26: F_d^s = 2 beta_s sqrt(m* k_s) d(delta_s)/dt, N");
  m.def(
      "twoparticle_theory",
      [](double aspect_ratio, double sphericity, double equivalent_diameter, const std::string& convention,
         double overlap, double shear_displacement) {
        experiments::TwoParticleConfig c;
        c.shape = {aspect_ratio, sphericity, equivalent_diameter};
        c.convention = convention_of(convention);
        c.overlap_target = checked("overlap", overlap, positive("m"));
        c.shear_displacement = checked("shear_displacement", shear_displacement, positive("m"));
        (void)semi_axes_eq5(c.shape);
        const experiments::TwoParticleTheory t = experiments::twoparticle_theory(c);
        py::dict d;
        d["effective_radius"] = t.effective_radius;
        d["hertz_force"] = t.hertz_force;
        d["normal_dashpot_force"] = t.normal_dashpot_force;
        d["shear_elastic_force"] = t.shear_elastic_force;
        d["shear_dashpot_force"] = t.shear_dashpot_force;
        d["curvature_sum_lower"] = t.curvature_sum_lower;
        d["curvature_sum_upper"] = t.curvature_sum_upper;
        return d;
      },
      py::arg("aspect_ratio"), py::arg("sphericity"), py::arg("equivalent_diameter"), py::arg("convention") = "paper",
      py::arg("overlap") = 5e-6, py::arg("shear_displacement") = 0.5e-6,
      "The two-particle test's analytic values (Section 3.1, Eqs 13, 15, 19, 23, 26) for Table 1's material, tip to "
      "tip, at the harness's default velocities: a dict of N and m");
}

}  // namespace hertzmorph::python
