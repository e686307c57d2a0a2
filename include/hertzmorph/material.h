// Elastic material constants of the two ends and the article's effective combinations.
#pragma once

#include "hertzmorph/input_error.h"

namespace hertzmorph {

struct ElasticMaterial {
  double young_modulus;  // Pa, > 0
  double poisson_ratio;  // [0, 0.5)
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

}  // namespace hertzmorph
