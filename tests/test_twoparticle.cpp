// The two-particle validation through the dlopen'ed plugin: all ten particles, both conventions.
#include <catch2/catch.hpp>
#include <cmath>

#include <Eigen/Geometry>

#include "experiments/twoparticle.h"
#include "hertzmorph/elliptic_hertz.h"
#include "host/plugin_library.h"
#include "io/inputs.h"

using namespace hertzmorph;

TEST_CASE("two-particle test: every particle, both conventions, within 5 % (near round-off)") {
  const host::PluginLibrary library(HERTZMORPH_TEST_PLUGIN_PATH);
  const host::ModelPtr prototype = library.create_instance();
  const io::ShapeLibrary shapes = io::load_shapes(io::default_data_directory() + "/shapes.json");
  REQUIRE(shapes.names.size() == 10);
  for (Convention convention : {Convention::paper, Convention::hertz}) {
    for (const std::string& name : shapes.names) {
      experiments::TwoParticleConfig config;
      config.shape_name = name;
      config.shape = shapes.find(name);
      config.convention = convention;
      const auto r = experiments::run_twoparticle(*prototype, config);
      INFO(name << " " << convention_name(convention) << " max error " << r.max_rel_error);
      CHECK(r.passed);
      CHECK(r.max_rel_error < 0.05);
      // Exact geometry: the normal stage is exact to round-off; the tangential stage moves the
      // contact point 0.25 um off each tip, which changes the overlap by ~1e-5 relative.
      CHECK(r.hertz.rel_error < 1e-9);
      CHECK(r.normal_dashpot.rel_error < 1e-9);
      CHECK(r.shear_elastic.rel_error < 1e-4);
      CHECK(r.shear_dashpot.rel_error < 1e-4);
      CHECK(r.overlap_measured == Approx(5e-6).epsilon(1e-9));
      CHECK(r.contacts_created == 1);
    }
  }
}

TEST_CASE("two-particle P3 against numbers worked by hand (Table 1, paper convention)") {
  const host::PluginLibrary library(HERTZMORPH_TEST_PLUGIN_PATH);
  const host::ModelPtr prototype = library.create_instance();
  experiments::TwoParticleConfig config;  // P3 by default
  const auto r = experiments::run_twoparticle(*prototype, config);
  // a = b = 2.500157 mm, c = 5.000313 mm; tip R_m = a^2/c = 1.250078 mm.
  CHECK(r.effective_radius_dem == Approx(1.250078e-3).epsilon(1e-6));
  // E_e = 5.494505e9; F = (4/3) E_e sqrt(1.250078e-3) (5e-6)^1.5 = 7.326007e9 * 0.0353564 * 1.118034e-8 = 2.895949 N
  CHECK(r.hertz.dem == Approx(2.895949).epsilon(1e-5));
  // m = 2500 (4/3) pi a^2 c = 3.273108e-4 kg, m* = m/2; k_n = E_e sqrt(2 R_m delta) = 614323.6 N/m;
  // F_d = 2 (0.02) sqrt(1.636554e-4 * 614323.6) * 1 m/s = 0.04 * 10.02683 = 0.4010733 N
  CHECK(r.normal_dashpot.dem == Approx(0.4010733).epsilon(1e-6));
  // k_s = 2 G^(2/3)/(2 - nu) [3 (1 - nu) R_m F]^(1/3) = 2.888010e6 * 0.1966257 = 567868.8 N/m;
  // F_s = k_s 0.5 um = 0.2839344 N; F_ds = 0.04 sqrt(m* k_s) 0.5 m/s = 0.1928054 N
  CHECK(r.shear_elastic.dem == Approx(0.2839344).epsilon(1e-5));
  CHECK(r.shear_dashpot.dem == Approx(0.1928054).epsilon(1e-5));
}

TEST_CASE("two-particle P3 at another overlap: Hertz scales as overlap^(3/2), R_m unchanged") {
  const host::PluginLibrary library(HERTZMORPH_TEST_PLUGIN_PATH);
  const host::ModelPtr prototype = library.create_instance();
  experiments::TwoParticleConfig config;  // P3 tip to tip, paper convention
  config.overlap_target = 12e-6;          // a 400 kPa triaxial's median overlap (harness twoparticle --overlap)
  const auto r = experiments::run_twoparticle(*prototype, config);
  CHECK(r.effective_radius_dem == Approx(1.250078e-3).epsilon(1e-6));
  // 2.895949 N at 5 um (the case above) times (12/5)^1.5 = 3.718064: 10.767325 N.
  CHECK(r.hertz.dem == Approx(10.767325).epsilon(1e-5));
  config.overlap_target = std::nan("");
  CHECK_THROWS_WITH(experiments::run_twoparticle(*prototype, config), Catch::Contains("overlap = nan"));
}

TEST_CASE("two-particle test rejects bad configuration, naming the value") {
  const host::PluginLibrary library(HERTZMORPH_TEST_PLUGIN_PATH);
  const host::ModelPtr prototype = library.create_instance();
  experiments::TwoParticleConfig config;
  config.timestep = -1.0;
  CHECK_THROWS_WITH(experiments::run_twoparticle(*prototype, config), Catch::Contains("timestep = -1"));  // the field; the CLI says --dt
  config = {};
  config.overlap_target = 2e-3;  // more than half the shortest semi-axis
  CHECK_THROWS_WITH(experiments::run_twoparticle(*prototype, config), Catch::Contains("overlap = 0.002"));
  config = {};
  config.shape.aspect_ratio = std::nan("");
  CHECK_THROWS_WITH(experiments::run_twoparticle(*prototype, config), Catch::Contains("aspect_ratio = nan"));
}

TEST_CASE("two-particle test with turned bodies: tip-tip, side-side parallel and crossed, tip-side") {
  const host::PluginLibrary library(HERTZMORPH_TEST_PLUGIN_PATH);
  const host::ModelPtr prototype = library.create_instance();
  const auto about = [](const Eigen::Vector3d& axis, double degrees) {
    return Eigen::Quaterniond(Eigen::AngleAxisd(degrees * kPi / 180.0, axis));
  };
  const Eigen::Vector3d y = Eigen::Vector3d::UnitY(), z = Eigen::Vector3d::UnitZ();
  // P2 (triaxial by Eq 5: a = 2.774818, b = 2.719804, c = 4.141519 mm) and P3 (a = b).
  for (const ShapeParameters& shape : {ShapeParameters{0.67, 0.44, 0.0063}, ShapeParameters{0.5, 0.25, 0.0063}}) {
    const SemiAxes s = semi_axes_eq5(shape);
    const double a = s.a, b = s.b, c = s.c;
    // Curvature sums by hand: the tip (0, 0, c): c/a^2 + c/b^2. Turned y:90, body x points to
    // global -z, so the highest point of the lower body is (-a, 0, 0) and the lowest of the upper
    // (a, 0, 0): a/b^2 + a/c^2. Crossed (upper also z:90): the same point of the upper body.
    const double tip = c / (a * a) + c / (b * b), side = a / (b * b) + a / (c * c);
    struct Case {
      const char* name;
      Eigen::Quaterniond lower, upper;
      double lower_sum, upper_sum;
    };
    const Case cases[] = {
        {"tip to tip", Eigen::Quaterniond::Identity(), Eigen::Quaterniond::Identity(), tip, tip},
        {"side to side, parallel", about(y, 90), about(y, 90), side, side},
        {"side to side, crossed", about(y, 90), about(z, 90) * about(y, 90), side, side},
        {"tip to side", Eigen::Quaterniond::Identity(), about(y, 90), tip, side},
    };
    for (const Case& k : cases) {
      for (Convention convention : {Convention::paper, Convention::hertz}) {
        experiments::TwoParticleConfig config;
        config.shape = shape;
        config.convention = convention;
        config.rotation_lower = k.lower;
        config.rotation_upper = k.upper;
        const auto r = experiments::run_twoparticle(*prototype, config);
        INFO(k.name << ", Omega " << shape.aspect_ratio << ", " << convention_name(convention) << ", max error "
                    << r.max_rel_error);
        const double r_m = 4.0 / (k.lower_sum + k.upper_sum);  // Eq 13
        CHECK(r.effective_radius_theory == Approx(r_m).epsilon(1e-12));
        CHECK(r.effective_radius_dem == Approx(r_m).epsilon(1e-9));
        CHECK(r.overlap_measured == Approx(5e-6).epsilon(1e-6));
        CHECK(r.hertz.rel_error < 1e-6);
        CHECK(r.max_rel_error < 1e-4);
        CHECK(r.passed);
      }
    }
  }
}

TEST_CASE("elliptic convention: side by side, parallel and crossed prolate pairs, by hand") {
  const host::PluginLibrary library(HERTZMORPH_TEST_PLUGIN_PATH);
  const host::ModelPtr prototype = library.create_instance();
  const ShapeParameters p3{0.5, 0.25, 0.0063};
  const SemiAxes s = semi_axes_eq5(p3);
  const double a = s.a, c = s.c;
  const Eigen::Quaterniond side(Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitY()));
  const Eigen::Quaterniond crossed = Eigen::Quaterniond(Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitZ())) * side;
  experiments::TwoParticleConfig config;
  config.shape = p3;
  config.convention = Convention::elliptic;
  config.rotation_lower = side;
  // Parallel: each body's curvatures at the equator are 1/a across and a/c^2 along the common
  // long axis, so A = a/c^2, B = 1/a (half the sums), B/A = c^2/a^2 = 4, R_e = 1/(2 sqrt(AB)) = c/2.
  config.rotation_upper = side;
  auto r = experiments::run_twoparticle(*prototype, config);
  CHECK(r.effective_radius_dem == Approx(c).epsilon(1e-9));  // R_m = 2 R_e
  const double e_star = 1e10 / (2 * 0.91);
  const double parallel_force = 4.0 / 3.0 * e_star * std::sqrt(c / 2) * std::pow(5e-6, 1.5) * elliptic::ellipticity_factor(4.0);
  CHECK(r.hertz.dem == Approx(parallel_force).epsilon(1e-8));
  CHECK(r.max_rel_error < 1e-4);
  // Crossed: the tensors add to (1/a + a/c^2) I: a circle, exactly the `hertz` result.
  config.rotation_upper = crossed;
  r = experiments::run_twoparticle(*prototype, config);
  CHECK(r.effective_radius_dem == Approx(4.0 / (2.0 * (1.0 / a + a / (c * c)))).epsilon(1e-9));
  config.convention = Convention::hertz;
  const auto h = experiments::run_twoparticle(*prototype, config);
  CHECK(r.hertz.dem == Approx(h.hertz.dem).epsilon(1e-9));
  // Against Eq 13 (`hertz`) the parallel pair's force is sqrt((c/2)/(R_m/2)) * factor(4) higher.
  CHECK(parallel_force / h.hertz.dem == Approx(std::sqrt((c / 2) * (1.0 / a + a / (c * c))) * elliptic::ellipticity_factor(4.0)).epsilon(1e-8));
}

TEST_CASE("two-particle test: the plugin's batch law and PFC's per-contact calls give the same bits") {
  // The checked prototype carries the plugin's batch law (the harness's way); the summary and the
  // whole history, every double written shortest round-trip, must match byte for byte.
  const host::PluginLibrary library(HERTZMORPH_TEST_PLUGIN_PATH);
  const host::ModelPtr prototype = library.create_checked_instance();
  REQUIRE(library.batch_law() != nullptr);
  const io::ShapeLibrary shapes = io::load_shapes(io::default_data_directory() + "/shapes.json");
  for (const char* name : {"P1", "P3", "S5"}) {
    for (const bool clump : {false, true}) {
      experiments::TwoParticleConfig config;
      config.shape_name = name;
      config.shape = shapes.find(name);
      config.material.normal_damping_ratio = config.material.shear_damping_ratio = 0.2;  // the dashpots too
      if (clump) config.geometry = experiments::TwoParticleGeometry::clump;
      config.kernel = engine::ContactKernel::batch;
      const auto batch = experiments::run_twoparticle(*prototype, config);
      config.kernel = engine::ContactKernel::pfc;
      const auto pfc = experiments::run_twoparticle(*prototype, config);
      INFO(name << (clump ? " clump" : " exact"));
      REQUIRE(batch.history.size() > 100);
      CHECK(experiments::history_csv(batch) == experiments::history_csv(pfc));
      // The same report but for the kernel each names.
      auto batch_summary = experiments::summary_json(batch), pfc_summary = experiments::summary_json(pfc);
      CHECK(batch_summary["run"]["kernel"] == "batch");
      CHECK(pfc_summary["run"]["kernel"] == "pfc");
      batch_summary["run"].erase("kernel");
      pfc_summary["run"].erase("kernel");
      CHECK(batch_summary.dump() == pfc_summary.dump());
    }
  }
}
