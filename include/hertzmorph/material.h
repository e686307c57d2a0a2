// Elastic material constants of the two ends and the article's effective combinations.
#pragma once

#include "hertzmorph/input_error.h"

namespace hertzmorph {

struct ElasticMaterial {
  double young_modulus;  // Pa, > 0
  double poisson_ratio;  // [0, 0.5)
};

// A body's material: its elastic constants, density, friction and the damping ratios of its contacts
// (Table 1 by default). A contact combines its two ends' (engine/contact_table.h).
struct Material {
  double young_modulus = 1.0e10;  // Pa (Table 1)
  double poisson_ratio = 0.3;
  double density = 2500.0;  // kg/m^3
  double friction = 0.3;
  double normal_damping_ratio = 0.02;
  double shear_damping_ratio = 0.02;
};

inline const Range& young_modulus_range() { static const Range r = positive("Pa"); return r; }
inline const Range& poisson_ratio_range() { static const Range r = closed_open(0.0, 0.5); return r; }

inline double shear_modulus(const ElasticMaterial& m) { return m.young_modulus / (2.0 * (1.0 + m.poisson_ratio)); }

// Eq 14: 1/E_e = (1 - nu_1^2)/E_1 + (1 - nu_2^2)/E_2.
inline double effective_young_modulus_eq14(const ElasticMaterial& m1, const ElasticMaterial& m2) {
  return 1.0 / ((1.0 - m1.poisson_ratio * m1.poisson_ratio) / m1.young_modulus +
                (1.0 - m2.poisson_ratio * m2.poisson_ratio) / m2.young_modulus);
}

// Eq 22: G_e = (G_1 + G_2)/2 and nu_e = (nu_1 + nu_2)/2 (arithmetic means, as printed).
struct EffectiveShear {
  double shear_modulus;  // G_e, Pa
  double poisson_ratio;  // nu_e
};

inline EffectiveShear effective_shear_eq22(const ElasticMaterial& m1, const ElasticMaterial& m2) {
  return {0.5 * (shear_modulus(m1) + shear_modulus(m2)), 0.5 * (m1.poisson_ratio + m2.poisson_ratio)};
}

// PFC Hertz's rule for two different ends (its contact model combines the pieces' hz_shear and
// hz_poiss this way; an option beside Eq 22): with G_i = E_i / (2 (1 + nu_i)),
//   E* = 1 / ((1 - nu_1)/(2 G_1) + (1 - nu_2)/(2 G_2))      (= Eq 14's E_e)
//   g  = 1 / ((2 - nu_1)/G_1 + (2 - nu_2)/G_2)               (Mindlin's tangential compliance)
//   nu = (4 g - E*) / (2 g - E*),   G = 2 g (2 - nu),
// the pair (G, nu) that gives both the combined normal (G/(1 - nu) = E*) and the combined shear
// compliance; equal materials give G and nu back. Throws InputError if nu leaves (-1, 0.5].
inline EffectiveShear effective_shear_pfc_hertz(const ElasticMaterial& m1, const ElasticMaterial& m2) {
  const double g1 = shear_modulus(m1), g2 = shear_modulus(m2);
  const double normal = 1.0 / ((1.0 - m1.poisson_ratio) / (2.0 * g1) + (1.0 - m2.poisson_ratio) / (2.0 * g2));
  const double shear = 1.0 / ((2.0 - m1.poisson_ratio) / g1 + (2.0 - m2.poisson_ratio) / g2);
  const double nu = (4.0 * shear - normal) / (2.0 * shear - normal);
  if (!(nu > -1.0 && nu <= 0.5))
    throw InputError("shear_combination pfc: the combined Poisson ratio " + format_number(nu) +
                     " is outside PFC's valid range (-1, 0.5]");
  return {2.0 * shear * (2.0 - nu), nu};
}

}  // namespace hertzmorph
