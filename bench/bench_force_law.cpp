// Cost of ONE forceDisplacementLaw call of the hertzmorph contact model, called through the
// plugin loaded at run time (dlopen via host::PluginLibrary, as the harness and PFC do): a
// virtual call across the library boundary, never inlined into the host.
//
// Plugin path: $HERTZMORPH_MODEL if set, else the path of the plugin target this program was
// built with (HERTZMORPH_BENCH_PLUGIN_PATH).
//
// Every case runs a realistic steady contact: overlap 5 um (gap = -5e-6 m), no normal motion,
// a shear increment of +-1e-10 m along shear_s alternating sign each call (so the elastic shear
// force stays bounded, far below the Coulomb cap: no slip), m* = 1.6e-4 kg, dt = 1e-8 s.
// Material: Table 1 (E = 1e10 Pa, nu = 0.3, mu = 0.3, damping ratios 0.02) unless a case says
// otherwise.
//
//   ./build/bin/bench_force_law --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <memory>
#include <stdexcept>
#include <string>
#include <variant>

#include "hertzmorph/contact_model_mechanical.h"
#include "hertzmorph/ellipsoid.h"
#include "host/plugin_library.h"

#ifndef HERTZMORPH_BENCH_PLUGIN_PATH
#define HERTZMORPH_BENCH_PLUGIN_PATH ""
#endif

namespace {

using hertzmorph::plugin::ContactModelMechanical;
using hertzmorph::plugin::ContactState;
using hertzmorph::plugin::PropertyValue;

constexpr double kYoungModulus = 1e10;     // Pa, Table 1
constexpr double kPoissonRatio = 0.3;      // Table 1
constexpr double kFriction = 0.3;          // Table 1
constexpr double kDampingRatio = 0.02;     // Table 1, normal and shear
constexpr double kEquivalentDiameter = 0.0063;  // m
constexpr double kGap = -5e-6;             // m (overlap 5 um)
constexpr double kShearStep = 1e-10;       // m per call, alternating sign
constexpr double kEffectiveMass = 1.6e-4;  // kg
constexpr double kTimestep = 1e-8;         // s

// P3 of the article: Omega = 0.5, S = 0.25 -> a = b = 2.50016e-3 m, c = 5.00031e-3 m.
constexpr double kP3AspectRatio = 0.5;
constexpr double kP3Sphericity = 0.25;

enum class Shape {
  sphere_shapes,           // both ends given shapes that are spheres (Omega = S = 1)
  ellipsoid_p3,            // both ends P3 ellipsoids, body-frame surface points in the state
  sphere_host_curvatures,  // no shapes (D_e = 0): the host's principal curvatures 1/R
};

struct Case {
  Shape shape;
  bool dashpots;
  bool energy_tracking;
};

std::unique_ptr<hertzmorph::host::PluginLibrary> g_library;

void set(ContactModelMechanical& model, const char* name, const PropertyValue& value) {
  const unsigned index = model.getPropertyIndex(name);
  if (index == 0) throw std::runtime_error(std::string("the plugin has no property '") + name + "'");
  model.setProperty(index, value);
}

template <typename T>
T get(const ContactModelMechanical& model, const char* name) {
  const unsigned index = model.getPropertyIndex(name);
  if (index == 0) throw std::runtime_error(std::string("the plugin has no property '") + name + "'");
  return std::get<T>(model.getProperty(index));
}

// The prototype of the contact type, as a host would configure it.
hertzmorph::host::ModelPtr make_prototype(const Case& c) {
  hertzmorph::host::ModelPtr prototype = g_library->create_instance();
  ContactModelMechanical& m = *prototype;
  set(m, "convention", std::string("paper"));
  set(m, "young_modulus_1", kYoungModulus);
  set(m, "young_modulus_2", kYoungModulus);
  set(m, "poisson_ratio_1", kPoissonRatio);
  set(m, "poisson_ratio_2", kPoissonRatio);
  set(m, "friction", kFriction);
  set(m, "normal_damping_ratio", c.dashpots ? kDampingRatio : 0.0);
  set(m, "shear_damping_ratio", c.dashpots ? kDampingRatio : 0.0);
  switch (c.shape) {
    case Shape::sphere_shapes:
      for (const char* suffix : {"_1", "_2"}) {
        set(m, (std::string("aspect_ratio") + suffix).c_str(), 1.0);
        set(m, (std::string("sphericity") + suffix).c_str(), 1.0);
        set(m, (std::string("equivalent_diameter") + suffix).c_str(), kEquivalentDiameter);
      }
      break;
    case Shape::ellipsoid_p3:
      for (const char* suffix : {"_1", "_2"}) {
        set(m, (std::string("aspect_ratio") + suffix).c_str(), kP3AspectRatio);
        set(m, (std::string("sphericity") + suffix).c_str(), kP3Sphericity);
        set(m, (std::string("equivalent_diameter") + suffix).c_str(), kEquivalentDiameter);
      }
      break;
    case Shape::sphere_host_curvatures:
      break;  // equivalent_diameter stays 0: no shape, use the host's curvatures
  }
  return prototype;
}

ContactState make_state(const Case& c) {
  ContactState s;
  s.gap = kGap;
  s.relative_translation_increment = Eigen::Vector3d(0.0, kShearStep, 0.0);
  s.relative_rotation_increment = Eigen::Vector3d::Zero();
  s.effective_mass = kEffectiveMass;
  s.energy_tracking = c.energy_tracking;
  s.activated = false;
  switch (c.shape) {
    case Shape::sphere_shapes:
      break;  // the model's own sphere curvature is used; the host gives nothing
    case Shape::ellipsoid_p3: {
      const hertzmorph::SemiAxes axes =
          hertzmorph::semi_axes_eq5({kP3AspectRatio, kP3Sphericity, kEquivalentDiameter});
      // Near the tip (0, 0, c), slightly off it, so the general curvature formula is exercised
      // rather than a tip/umbilic special case.
      const Eigen::Vector3d near_tip = hertzmorph::surface_point(axes, 0.05, 0.3);
      s.end1.surface_point_body = near_tip;
      s.end1.has_surface_point = true;
      s.end2.surface_point_body = near_tip;
      s.end2.has_surface_point = true;
      break;
    }
    case Shape::sphere_host_curvatures: {
      const double curvature = 2.0 / kEquivalentDiameter;  // 1/R
      s.end1.principal_curvature[0] = s.end1.principal_curvature[1] = curvature;
      s.end2.principal_curvature[0] = s.end2.principal_curvature[1] = curvature;
      break;
    }
  }
  return s;
}

void BM_ForceLaw(benchmark::State& bench, Case c) {
  hertzmorph::host::ModelPtr prototype;
  hertzmorph::host::ModelPtr model;
  ContactState contact;
  try {
    prototype = make_prototype(c);
    model = hertzmorph::host::make_contact_model(*prototype);
    contact = make_state(c);
    if (!model->validate(contact, kTimestep)) throw std::runtime_error("validate: the contact is not active");
    // Two warm-up calls (one each sign): the steady state must hold a force and not slip.
    for (int i = 0; i < 2; ++i) {
      if (!model->forceDisplacementLaw(contact, kTimestep))
        throw std::runtime_error("forceDisplacementLaw: the contact is not active");
      contact.relative_translation_increment.y() = -contact.relative_translation_increment.y();
    }
    if (!(get<double>(*model, "hertz_force") > 0.0)) throw std::runtime_error("no Hertz force in the steady state");
    if (get<bool>(*model, "slip")) throw std::runtime_error("the steady state slips (Coulomb cap reached)");
  } catch (const std::exception& error) {
    bench.SkipWithError(error.what());
    return;
  }

  ContactModelMechanical* const law = model.get();
  for (auto _ : bench) {
    bool active = law->forceDisplacementLaw(contact, kTimestep);
    benchmark::DoNotOptimize(active);
    contact.relative_translation_increment.y() = -contact.relative_translation_increment.y();
    benchmark::ClobberMemory();
  }

  // The shear force must have stayed bounded and elastic throughout.
  if (get<bool>(*model, "slip")) {
    bench.SkipWithError("the contact slipped during the run");
    return;
  }
  bench.SetItemsProcessed(static_cast<int64_t>(bench.iterations()));
  // Seconds per call (shown with an SI prefix, e.g. 25n = 25 ns); same as the Time column.
  bench.counters["per_call"] =
      benchmark::Counter(static_cast<double>(bench.iterations()), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  bench.counters["F_n"] = get<double>(*model, "hertz_force");
}

std::string plugin_path() {
  if (const char* env = std::getenv("HERTZMORPH_MODEL"); env != nullptr && env[0] != '\0') return env;
  const std::string built = HERTZMORPH_BENCH_PLUGIN_PATH;
  return built.empty() ? hertzmorph::host::default_plugin_path() : built;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    g_library = std::make_unique<hertzmorph::host::PluginLibrary>(plugin_path());
  } catch (const std::exception& error) {
    std::fprintf(stderr, "bench_force_law: %s\n", error.what());
    return 1;
  }

  benchmark::RegisterBenchmark("force_law/sphere_pair_shapes", BM_ForceLaw, Case{Shape::sphere_shapes, true, false});
  benchmark::RegisterBenchmark("force_law/ellipsoid_p3_surface_points", BM_ForceLaw,
                               Case{Shape::ellipsoid_p3, true, false});
  benchmark::RegisterBenchmark("force_law/ellipsoid_p3_dashpots_off", BM_ForceLaw,
                               Case{Shape::ellipsoid_p3, false, false});
  benchmark::RegisterBenchmark("force_law/ellipsoid_p3_energy_tracking", BM_ForceLaw,
                               Case{Shape::ellipsoid_p3, true, true});
  benchmark::RegisterBenchmark("force_law/sphere_pair_host_curvatures", BM_ForceLaw,
                               Case{Shape::sphere_host_curvatures, true, false});

  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::AddCustomContext("plugin", g_library->path());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  g_library.reset();  // every model was destroyed inside its benchmark
  return 0;
}
