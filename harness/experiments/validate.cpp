#include "experiments/validate.h"

#include <chrono>
#include <fmt/format.h>

#include "revision.h"
#include "version.h"

namespace hertzmorph::experiments {

ValidationReport run_validation(const plugin::ContactModelMechanical& prototype, const io::ShapeLibrary& shapes,
                                const TwoParticleConfig& base) {
  ValidationReport report;
  const auto start = std::chrono::steady_clock::now();
  report.passed = true;
  for (Convention convention : {Convention::paper, Convention::hertz}) {
    for (const std::string& name : shapes.names) {
      TwoParticleConfig config = base;
      config.shape_name = name;
      config.shape = shapes.find(name);
      config.convention = convention;
      config.record_history = false;
      report.cases.push_back(run_twoparticle(prototype, config));
      report.max_rel_error = std::max(report.max_rel_error, report.cases.back().max_rel_error);
      report.passed = report.passed && report.cases.back().passed;
    }
  }
  report.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

std::string validation_table(const ValidationReport& report) {
  std::string out = fmt::format("{:<6} {:<5} {:>6} {:>5} {:>7} {:>9} | {:>10} {:>9} | {:>10} {:>9} | {:>10} {:>9} | {:>10} {:>9} | {}\n",
                                "conv", "shape", "Omega", "S", "D_e/mm", "R_m/mm", "F_H/N", "err", "F_dn/N",
                                "err", "F_s/N", "err", "F_ds/N", "err", "result");
  for (const TwoParticleResult& r : report.cases) {
    const TwoParticleConfig& c = r.config;
    out += fmt::format("{:<6} {:<5} {:>6.2f} {:>5.2f} {:>7.2f} {:>9.5f} | {:>10.5g} {:>9.2e} | {:>10.5g} {:>9.2e} | {:>10.5g} {:>9.2e} | {:>10.5g} {:>9.2e} | {}\n",
                       convention_name(c.convention), c.shape_name, c.shape.aspect_ratio, c.shape.sphericity_index,
                       c.shape.equivalent_diameter * 1e3, r.effective_radius_dem * 1e3, r.hertz.dem,
                       r.hertz.rel_error, r.normal_dashpot.dem, r.normal_dashpot.rel_error, r.shear_elastic.dem,
                       r.shear_elastic.rel_error, r.shear_dashpot.dem, r.shear_dashpot.rel_error,
                       r.passed ? "pass" : "FAIL");
  }
  out += fmt::format("{} cases, max relative error {:.3e} (tolerance {}), {}, {:.3f} s\n", report.cases.size(),
                     report.max_rel_error, report.cases.empty() ? 0.05 : report.cases.front().tolerance,
                     report.passed ? "all passed" : "FAILED", report.wall_time);
  return out;
}

nlohmann::ordered_json validation_json(const ValidationReport& report, const TwoParticleConfig& base) {
  nlohmann::ordered_json cases = nlohmann::ordered_json::array();
  for (const TwoParticleResult& r : report.cases) cases.push_back(summary_json(r));

  auto curve_point = [&](const ShapeParameters& shape, Convention convention) {
    TwoParticleConfig config = base;
    config.shape = shape;
    config.convention = convention;
    const TwoParticleTheory t = twoparticle_theory(config);
    return nlohmann::ordered_json{{"aspect_ratio", shape.aspect_ratio},
                          {"sphericity", shape.sphericity_index},
                          {"equivalent_diameter", shape.equivalent_diameter},
                          {"R_m", t.effective_radius},
                          {"hertz", t.hertz_force},
                          {"normal_dashpot", t.normal_dashpot_force},
                          {"shear_elastic", t.shear_elastic_force},
                          {"shear_dashpot", t.shear_dashpot_force}};
  };
  nlohmann::ordered_json curves = nlohmann::ordered_json::object();
  for (Convention convention : {Convention::paper, Convention::hertz}) {
    nlohmann::ordered_json by_shape = nlohmann::ordered_json::array(), by_size = nlohmann::ordered_json::array();
    for (int i = 0; i <= 70; ++i) {
      const double omega = 0.30 + 0.01 * i;  // S = Omega^2 (a = b), D_e = 6.3 mm
      by_shape.push_back(curve_point({omega, omega * omega, 0.0063}, convention));
    }
    for (int i = 0; i <= 55; ++i) {
      const double diameter = 0.0035 + 0.0001 * i;  // P3 shape
      by_size.push_back(curve_point({0.5, 0.25, diameter}, convention));
    }
    curves[convention_name(convention)] = {{"against_aspect_ratio", by_shape}, {"against_equivalent_diameter", by_size}};
  }
  const engine::ContactKernel kernel = report.cases.empty() ? base.kernel : report.cases.front().kernel;
  return nlohmann::ordered_json{{"hertzmorph_version", kVersion}, {"hertzmorph_revision", kRevision},
                        {"kernel", engine::kernel_name(kernel)}, {"kernel_version", engine::kernel_version(kernel)},
                        {"cases", cases},
                        {"max_rel_error", report.max_rel_error},
                        {"tolerance", 0.05},
                        {"passed", report.passed},
                        {"wall_time", report.wall_time},
                        {"theory_curves", curves}};
}

}  // namespace hertzmorph::experiments
