#include "cli/twoparticle_command.h"

#include <fmt/format.h>
#include <iostream>

#include "experiments/twoparticle.h"
#include "experiments/validate.h"
#include "hertzmorph/ellipsoid.h"
#include "io/atomic_file.h"
#include "io/plot_script.h"
#include "io/run_directory.h"

namespace hertzmorph::cli {
namespace {

const FlagTable& twoparticle_flags() {
  static const FlagTable flags = {{"timestep", "--dt"}, {"spheres", "--spheres"}, {"overlap", "--overlap"}};
  return flags;
}

void print_twoparticle(const experiments::TwoParticleResult& r) {
  const auto& c = r.config;
  fmt::print("two-particle test: {} (Omega {:.4g}, S {:.4g}, D_e {:.4g} mm), convention '{}'\n", c.shape_name,
             c.shape.aspect_ratio, c.shape.sphericity_index, c.shape.equivalent_diameter * 1e3,
             convention_name(c.convention));
  fmt::print("  semi-axes a, b, c = {:.5f}, {:.5f}, {:.5f} mm; mass {:.5g} kg; Wadell sphericity {:.4f}\n",
             r.axes.a * 1e3, r.axes.b * 1e3, r.axes.c * 1e3, r.mass, r.wadell_sphericity);
  fmt::print("  overlap {:.6g} um (measured {:.9g} um), R_m {:.6g} mm (theory {:.6g} mm), dt {:.3g} s, {} + {} steps\n",
             c.overlap_target * 1e6, r.overlap_measured * 1e6, r.effective_radius_dem * 1e3,
             r.effective_radius_theory * 1e3, r.timestep, r.normal_steps, r.shear_steps);
  fmt::print("  {:<28} {:>14} {:>14} {:>11}\n", "force", "DEM / N", "theory / N", "rel. error");
  auto row = [](const char* name, const experiments::Comparison& cmp) {
    fmt::print("  {:<28} {:>14.8g} {:>14.8g} {:>11.3e}\n", name, cmp.dem, cmp.theory, cmp.rel_error);
  };
  row("normal Hertz (Eq 15)", r.hertz);
  row("normal dashpot (Eq 19)", r.normal_dashpot);
  row("tangential elastic (Eq 23)", r.shear_elastic);
  row("tangential dashpot (Eq 26)", r.shear_dashpot);
  fmt::print("  max relative error {:.3e} (tolerance {}): {}\n", r.max_rel_error, r.tolerance,
             r.passed ? "PASSED" : "FAILED");
}

int run_twoparticle(const Paths& paths, const TwoParticleOptions& o) {
  if (!o.out_dir.empty()) io::check_writable_directory(o.out_dir, "--out");  // before any work
  experiments::TwoParticleConfig config;
  config.geometry = o.geometry == "clump" ? experiments::TwoParticleGeometry::clump : experiments::TwoParticleGeometry::exact;
  config.spheres = o.spheres;
  config.pebble_curvature = o.curvature == "pebble";
  config.rotation_lower = parse_rotations("--rotate-lower", o.rotate_lower);
  config.rotation_upper = parse_rotations("--rotate-upper", o.rotate_upper);
  const int custom = o.omega.has_value() + o.sphericity.has_value() + o.diameter.has_value();
  if (custom != 0 && custom != 3) throw InputError("a custom particle needs all three of --omega, --sphericity and --de");
  if (custom == 3 && o.shape_option != nullptr && o.shape_option->count() > 0)
    throw InputError("--shape " + o.shape + " and --omega/--sphericity/--de both name the particle; give one");
  if (custom == 3) {
    config.shape_name = "custom";
    config.shape = {*o.omega, *o.sphericity, *o.diameter};  // each checked when parsed
  } else {
    config.shape_name = o.shape;
    config.shape = load_library(paths).find(o.shape);
  }
  config.convention = *parse_convention(o.convention);
  config.kernel = *engine::parse_kernel(o.kernel);
  config.material = load_material(paths);
  config.timestep = o.timestep;  // checked by the experiment
  config.overlap_target = o.overlap;
  config.progress = !o.no_progress;
  const auto library = load_plugin(paths);
  const host::ModelPtr prototype = library->create_checked_instance();
  const auto result = experiments::run_twoparticle(*prototype, config);
  nlohmann::ordered_json summary = experiments::summary_json(result);
  summary["run"]["plugin"] = library->identity().to_json();
  const std::string stem = "twoparticle_" + file_safe(config.shape_name) + "_" + o.convention;
  if (!o.out_dir.empty()) {
    io::ensure_directory(o.out_dir);
    io::write_file_atomically(o.out_dir + "/" + stem + "_history.csv", experiments::history_csv(result));
    io::write_file_atomically(o.out_dir + "/" + stem + ".json", summary.dump(2) + "\n");
  }
  if (o.json) std::cout << summary.dump(2) << "\n";
  else print_twoparticle(result);
  if (!o.json && !o.out_dir.empty()) fmt::print("  wrote {}/{}.json and _history.csv\n", o.out_dir, stem);
  return result.passed ? 0 : kExitFailed;
}

int run_validate(const Paths& paths, const ValidateOptions& o) {
  io::check_writable_directory(o.out_dir, "--out");  // before any work
  experiments::TwoParticleConfig base;
  base.material = load_material(paths);
  base.timestep = o.timestep;  // checked by the experiment
  base.kernel = *engine::parse_kernel(o.kernel);
  const auto shapes = load_library(paths);
  const auto library = load_plugin(paths);
  const host::ModelPtr prototype = library->create_checked_instance();
  const auto report = experiments::run_validation(*prototype, shapes, base);
  nlohmann::ordered_json out = experiments::validation_json(report, base);
  out["plugin"] = library->identity().to_json();
  if (o.json) std::cout << out.dump(2) << "\n";
  else std::cout << experiments::validation_table(report);
  if (!o.out_dir.empty()) {
    io::ensure_directory(o.out_dir);
    const std::string report_path = o.out_dir + "/validation.json";
    io::write_file_atomically(report_path, out.dump(2) + "\n");
    if (!o.json) fmt::print("wrote {}\n", report_path);
    if (!o.no_plots && !io::run_plot_script("plot_validation.py", {report_path, o.out_dir}, o.json))
      std::cerr << "warning: figures not made (needs python3 with matplotlib and scripts/plot_validation.py"
                << "); the numbers are in " << report_path << "\n";
  }
  return report.passed ? 0 : kExitFailed;
}

}  // namespace

CLI::App* add_twoparticle_command(CLI::App& app, TwoParticleOptions& o, Paths& paths) {
  auto* two = app.add_subcommand("twoparticle", "the two-particle validation of Section 3.1");
  const FlagTable& flags = twoparticle_flags();
  const experiments::ConfigFields& fields = experiments::twoparticle_config_fields();
  o.shape_option =
      two->add_option("--shape", o.shape, "particle name from data/shapes.json (P1-P5, S1-S5)")->capture_default_str();
  add_ranged_option(two, "--omega", o.omega, aspect_ratio_range(), "custom particle: aspect ratio Omega");
  add_ranged_option(two, "--sphericity", o.sphericity, sphericity_index_range(), "custom particle: sphericity index S = ab/c^2");
  add_ranged_option(two, "--de", o.diameter, equivalent_diameter_range(), "custom particle: equivalent diameter D_e");
  add_convention_option(two, o.convention);
  add_kernel_option(two, o.kernel);
  two->add_option("--rotate-lower", o.rotate_lower,
                  "turn the lower body: AXIS:DEG about global x|y|z, DEG in [-360, 360] (repeatable; y:90 lays it on its side)");
  two->add_option("--rotate-upper", o.rotate_upper, "turn the upper body: AXIS:DEG (repeatable)");
  two->add_option("--geometry", o.geometry, "exact ellipsoids or bubble-packed clumps")
      ->check(CLI::IsMember({"exact", "clump"}))
      ->capture_default_str();
  add_field_option(two, flags, fields, "spheres", o.spheres, "pebbles per clump (--geometry clump)")->capture_default_str();
  two->add_option("--curvature", o.curvature,
                  "clumps: the ellipsoid's curvature at the contact (the article) or the pebble's (PFC)")
      ->check(CLI::IsMember({"ellipsoid", "pebble"}))
      ->capture_default_str();
  two->add_option("--out", o.out_dir, "directory for the history CSV and summary JSON");
  two->add_flag("--json", o.json, "print the summary as JSON");
  two->add_flag("--no-progress", o.no_progress, "no progress line on stderr (shown for runs of a million steps or more)");
  add_field_option(two, flags, fields, "timestep", o.timestep, "largest timestep")->capture_default_str();
  add_field_option(two, flags, fields, "overlap", o.overlap,
                   "overlap at the end of the approach (the article: 5 um; a 400 kPa triaxial: 12 um median)")
      ->capture_default_str();
  add_input_options(two, paths);
  return two;
}

CLI::App* add_validate_command(CLI::App& app, ValidateOptions& o, Paths& paths) {
  auto* validate = app.add_subcommand("validate", "all particles in both conventions; figures in --out");
  validate->add_option("--out", o.out_dir, "directory for validation.json and the PNG figures")->capture_default_str();
  validate->add_flag("--json", o.json, "print the report as JSON");
  validate->add_flag("--no-plots", o.no_plots, "skip the PNG figures");
  add_kernel_option(validate, o.kernel);
  add_field_option(validate, twoparticle_flags(), experiments::twoparticle_config_fields(), "timestep", o.timestep,
                   "largest timestep")
      ->capture_default_str();
  add_input_options(validate, paths);
  return validate;
}

int run_twoparticle_command(const Paths& paths, const TwoParticleOptions& o) {
  return with_flag_names(twoparticle_flags(), [&] { return run_twoparticle(paths, o); });
}

int run_validate_command(const Paths& paths, const ValidateOptions& o) {
  return with_flag_names(twoparticle_flags(), [&] { return run_validate(paths, o); });
}

}  // namespace hertzmorph::cli
