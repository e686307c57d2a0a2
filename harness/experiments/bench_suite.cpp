#include "experiments/bench_suite.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>

#include "engine/clock.h"
#include "experiments/collide.h"
#include "experiments/triaxial.h"
#include "experiments/twoparticle.h"
#include "geometry/ellipsoid_contact.h"
#include "geometry/pair_samples.h"
#include "hertzmorph/input_error.h"

namespace hertzmorph::experiments {
namespace {

using Json = nlohmann::ordered_json;
using Clock = std::chrono::steady_clock;

using engine::seconds_since;

// The median wall time of `repeat` calls of run().
template <class Run>
double median_seconds(int repeat, Run&& run) {
  std::vector<double> seconds;
  for (int k = 0; k < repeat; ++k) {
    const auto start = Clock::now();
    run();
    seconds.push_back(seconds_since(start));
  }
  return median(seconds);
}

double relative(double value, double reference) { return std::abs(value - reference) / std::abs(reference); }

// Hertz's elastic impact of two equal spheres (radius R, mass m, relative speed v):
//   m* = m/2, R* = R/2, E* = E / (2 (1 - nu^2)),
//   delta_max = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5),
//   t_c = 2 (delta_max / v) Integral_0^1 dx / sqrt(1 - x^(5/2)) = 2 sqrt(pi) Gamma(7/5) / Gamma(9/10) x delta_max / v,
//   restitution 1.
Json impacts(const plugin::ContactModelMechanical& prototype, int repeat) {
  const double diameter = 0.0063, radius = diameter / 2.0, speed = 1.0;
  Material material;  // Table 1, without dashpots
  material.normal_damping_ratio = 0.0;
  material.shear_damping_ratio = 0.0;
  const double mass = material.density * 4.0 / 3.0 * 3.14159265358979323846 * radius * radius * radius;
  const double m_star = mass / 2.0, r_star = radius / 2.0;
  const double e_star = material.young_modulus / (2.0 * (1.0 - material.poisson_ratio * material.poisson_ratio));
  const double overlap = std::pow(15.0 * m_star * speed * speed / (16.0 * e_star * std::sqrt(r_star)), 0.4);
  const double duration = 2.0 * std::sqrt(3.14159265358979323846) * std::tgamma(1.4) / std::tgamma(0.9) * overlap / speed;
  Json points = Json::array();
  for (int steps_per_contact : {5, 10, 20, 40, 80, 160, 320}) {
    CollideConfig config;
    config.a = ShapeParameters{1.0, 1.0, diameter};
    config.b = config.a;
    config.speed = speed;
    config.material = material;
    config.convention = Convention::hertz;
    config.energy_tracking = false;
    config.timestep = duration / steps_per_contact;
    CollideResult r;
    const double seconds = median_seconds(repeat, [&] { r = run_collide(prototype, config); });
    const double duration_error = relative(r.contact_duration, duration);
    const double overlap_error = relative(r.max_overlap, overlap);
    const double restitution_error = std::abs(r.restitution_normal - 1.0);
    points.push_back({{"steps_per_contact", steps_per_contact},
                      {"integrator", "velocity Verlet"},
                      {"timestep", config.timestep},
                      {"steps", r.steps},
                      {"contact_duration", r.contact_duration},
                      {"contact_duration_reference", duration},
                      {"max_overlap", r.max_overlap},
                      {"max_overlap_reference", overlap},
                      {"restitution", r.restitution_normal},
                      {"contact_duration_error", duration_error},
                      {"max_overlap_error", overlap_error},
                      {"restitution_error", restitution_error},
                      {"error", std::max({duration_error, overlap_error, restitution_error})},
                      {"seconds", seconds}});
  }
  return points;
}

Json narrow_phase(int repeat) {
  const geometry::PairSamples set = geometry::random_overlapping_pairs({0.5, 0.25, 0.0063}, 1024, 2.5e-6, 7);
  std::vector<geometry::EllipsoidContact> reference;
  for (std::size_t i = 0; i < set.a.size(); ++i)
    reference.push_back(geometry::ellipsoid_contact(set.a[i], set.b[i], 0.5, 1e-15));
  Json points = Json::array();
  for (bool warm : {true, false})
    for (double tolerance : {1e-2, 1e-3, 1e-5, 1e-7, 1e-9, 1e-11, 1e-13, 1e-15}) {
      // A warm start is the converged lambda of the pair moved by a typical step: perturbed by 1e-4.
      double depth_error = 0.0, normal_error = 0.0, iterations = 0.0;
      for (std::size_t i = 0; i < set.a.size(); ++i) {
        const auto c = geometry::ellipsoid_contact(set.a[i], set.b[i], warm ? set.lambda[i] * (1.0 + 1e-4) : 0.5, tolerance);
        depth_error = std::max(depth_error, std::abs(c.gap - reference[i].gap) / std::abs(reference[i].gap));
        normal_error = std::max(normal_error, std::acos(std::clamp(c.normal.dot(reference[i].normal), -1.0, 1.0)));
        iterations += c.iterations;
      }
      std::vector<double> ns;
      for (int k = 0; k < repeat; ++k) {
        double sink = 0.0;
        const int rounds = 20;
        const auto start = Clock::now();
        for (int round = 0; round < rounds; ++round)
          for (std::size_t i = 0; i < set.a.size(); ++i)
            sink += geometry::ellipsoid_contact(set.a[i], set.b[i], warm ? set.lambda[i] * (1.0 + 1e-4) : 0.5, tolerance).gap;
        ns.push_back(1e9 * seconds_since(start) / (rounds * static_cast<double>(set.a.size())));
        volatile double keep = sink;  // keeps the loop's results alive
        (void)keep;
      }
      points.push_back({{"start", warm ? "warm" : "cold"},
                        {"lambda_tolerance", tolerance},
                        {"mean_iterations", iterations / static_cast<double>(set.a.size())},
                        {"depth_error", depth_error},
                        {"normal_error", normal_error},
                        {"error", depth_error},
                        {"ns_per_pair", median(ns)}});
    }
  return points;
}

// The two-particle test of P3 in two orientations: tip to tip (the article's set-up: both long axes
// along the line of centres) and side by side (both turned 90 degrees about y: the equators touch),
// exact and as clumps whose contacts take the ellipsoid's curvature (the article's way) or the
// pebble's (PFC's default).
Json geometry_front(const plugin::ContactModelMechanical& prototype, int repeat) {
  Json points = Json::array();
  const Eigen::Quaterniond side(Eigen::AngleAxisd(0.5 * 3.14159265358979323846, Eigen::Vector3d::UnitY()));
  for (const char* orientation : {"tip", "side"})
    for (const char* curvature : {"ellipsoid", "pebble"})
      for (int spheres : {0, 5, 11, 21, 41, 81}) {  // odd: a pebble at the middle, where the sides touch
        if (spheres == 0 && std::string(curvature) == "pebble") continue;  // exact has one curvature
        TwoParticleConfig config;
        config.shape_name = "P3";
        config.record_history = false;
        if (std::string(orientation) == "side") config.rotation_lower = config.rotation_upper = side;
        if (spheres > 0) {
          config.geometry = TwoParticleGeometry::clump;
          config.spheres = spheres;
          config.pebble_curvature = std::string(curvature) == "pebble";
        }
        TwoParticleResult r;
        const double seconds = median_seconds(repeat, [&] { r = run_twoparticle(prototype, config); });
        const double steps = static_cast<double>(r.normal_steps + r.shear_steps);
        const double force_error = relative(r.hertz.dem, r.hertz.theory);
        const double shear_error = relative(r.shear_elastic.dem, r.shear_elastic.theory);
        points.push_back({{"orientation", orientation},
                          {"geometry", spheres > 0 ? "clump" : "exact"},
                          {"curvature", spheres > 0 ? curvature : "ellipsoid"},
                          {"spheres", spheres},
                          {"pebble_contacts", r.contacts_at_overlap},
                          {"hertz_force", r.hertz.dem},
                          {"hertz_force_theory", r.hertz.theory},
                          {"hertz_force_error", force_error},
                          {"shear_force_error", shear_error},
                          {"surface_error_max", r.clump_surface_error_max},
                          {"error", std::max(force_error, shear_error)},
                          {"steps", steps},
                          {"seconds", seconds},
                          {"seconds_per_step", seconds / steps}});
      }
  return points;
}

Json triaxial_front(const plugin::ContactModelMechanical& prototype, const std::string& scratch) {
  struct Run {
    double inertial_number;
    std::size_t particles;
  };
  const std::vector<Run> runs{{2.5e-4, 100}, {4e-3, 100}, {2e-3, 100}, {1e-3, 100}, {5e-4, 100}, {1e-3, 200}};
  Json points = Json::array();
  double reference_peak = 0.0, reference_ratio = 0.0;
  for (const Run& run : runs) {
    TriaxialConfig c;
    c.sample = "Shape3";
    c.kinds = {{"P3", {0.5, 0.25, 0.0063}, 1.0, std::nullopt}};
    c.particles = run.particles;
    c.loading_value = run.inertial_number;
    c.final_axial_strain = 0.06;
    c.output_interval = 0.0025;
    c.out_dir = fmt::format("{}/hertzmorph-bench-triaxial-{}-{}", scratch, run.particles, run.inertial_number);
    c.vtu = c.plots = c.progress = false;
    c.checkpoint_interval = 0.0;
    const auto start = Clock::now();
    const TriaxialOutcome outcome = run_triaxial(prototype, c);
    const double seconds = seconds_since(start);
    std::filesystem::remove_all(c.out_dir);
    const double peak = outcome.summary["peak"]["deviatoric_stress"].get<double>();
    const double ratio = outcome.summary["critical_state_ratio"].get<double>();
    if (points.empty()) {
      reference_peak = peak;
      reference_ratio = ratio;
    }
    const double peak_error = relative(peak, reference_peak), ratio_error = relative(ratio, reference_ratio);
    points.push_back({{"inertial_number", run.inertial_number},
                      {"particles", run.particles},
                      {"geometry", "exact"},
                      {"reference", points.empty()},
                      {"final_axial_strain", c.final_axial_strain},
                      {"peak_deviatoric_stress", peak},
                      {"stress_ratio_1_to_6_percent", ratio},
                      {"peak_error", peak_error},
                      {"stress_ratio_error", ratio_error},
                      {"error", std::max(peak_error, ratio_error)},
                      {"steps", outcome.summary["steps"]},
                      {"seconds", seconds}});
  }
  return points;
}

}  // namespace

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

void check_bench_sections(const std::vector<std::string>& sections) {
  for (const std::string& section : sections)
    if (section != "impacts" && section != "narrow" && section != "geometry" && section != "triaxial")
      throw InputError("bench suite: section '" + section + "' is unknown; valid sections are impacts, narrow, geometry, triaxial");
}

Json run_bench_suite(const plugin::ContactModelMechanical& prototype, const BenchSuiteConfig& config) {
  require("repeat", config.repeat, closed_closed(1.0, 100.0));
  check_bench_sections(config.sections);
  Json out = Json::object();
  for (const std::string& section : config.sections) {
    const auto start = Clock::now();
    if (section == "impacts") out["impacts"] = impacts(prototype, config.repeat);
    if (section == "narrow") out["narrow"] = narrow_phase(config.repeat);
    if (section == "geometry") out["geometry"] = geometry_front(prototype, config.repeat);
    if (section == "triaxial") out["triaxial"] = triaxial_front(prototype, config.scratch_directory);
    out["section_seconds"][section] = seconds_since(start);
  }
  return out;
}

}  // namespace hertzmorph::experiments
