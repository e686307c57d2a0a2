// `harness validate`: the two-particle test for every particle of the shape library in both
// conventions, a table, a JSON report with the theory curves for the figures (Figs 3-6).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "experiments/twoparticle.h"
#include "io/inputs.h"

namespace hertzmorph::experiments {

struct ValidationReport {
  std::vector<TwoParticleResult> cases;
  double max_rel_error = 0.0;
  bool passed = false;
  double wall_time = 0.0;  // s
};

ValidationReport run_validation(const plugin::ContactModelMechanical& prototype, const io::ShapeLibrary& shapes,
                                const TwoParticleConfig& base);

std::string validation_table(const ValidationReport& report);

// The report, plus theory curves against Omega (S = Omega^2, D_e = 6.3 mm) and against D_e
// (P3's Omega, S), for the plots.
nlohmann::ordered_json validation_json(const ValidationReport& report, const TwoParticleConfig& base);

}  // namespace hertzmorph::experiments
