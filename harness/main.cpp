// harness: the reference host. Parses the command line, checks it, runs one experiment.
// No physics here. Exit codes: 0 success, 1 a validation failed or a run broke, 2 bad input.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fmt/format.h>
#include <iostream>
#include <optional>

#include "cli/bench_command.h"
#include "cli/triaxial_command.h"
#include "experiments/collide.h"
#include "experiments/twoparticle.h"
#include "engine/scene.h"
#include "experiments/validate.h"
#include "hertzmorph/input_error.h"
#include "host/plugin_library.h"
#include "io/atomic_file.h"
#include "io/inputs.h"
#include "io/plot_script.h"
#include "io/run_directory.h"
#include "io/stop.h"
#include "version.h"

#ifndef HERTZMORPH_SOURCE_DIR
#define HERTZMORPH_SOURCE_DIR "."
#endif

namespace hm = hertzmorph;

namespace {

constexpr int kExitFailed = 1;
constexpr int kExitBadInput = 2;

struct CommonOptions {
  std::string model_path;
  std::string shapes_path;
  std::string material_path;
  double timestep = 1e-8;
};

hm::io::ShapeLibrary load_library(const CommonOptions& common) {
  const std::string path = common.shapes_path.empty() ? hm::io::default_data_directory() + "/shapes.json" : common.shapes_path;
  return hm::io::load_shapes(path);
}

hm::io::Material load_material(const CommonOptions& common) {
  if (common.material_path.empty()) return hm::io::Material{};  // Table 1
  return hm::io::load_material(common.material_path);
}

std::unique_ptr<hm::host::PluginLibrary> load_plugin(const CommonOptions& common) {
  const std::string path = common.model_path.empty() ? hm::host::default_plugin_path() : common.model_path;
  return std::make_unique<hm::host::PluginLibrary>(path);
}

int run_plugin_info(const CommonOptions& common, bool json) {
  const auto library = load_plugin(common);
  const hm::host::ModelPtr prototype = library->create_checked_instance();
  const auto names = hm::plugin::split_names(prototype->getProperties());
  if (json) {
    nlohmann::json properties = nlohmann::json::array();
    for (unsigned i = 1; i <= names.size(); ++i)
      properties.push_back({{"index", i}, {"name", names[i - 1]}, {"read_only", prototype->getPropertyReadOnly(i)}});
    const nlohmann::json out = {{"path", library->path()},
                                {"name", library->name()},
                                {"hash", library->identity().hash},
                                {"model", prototype->getName()},
                                {"major_version", library->major_version()},
                                {"minor_version", library->minor_version()},
                                {"properties", properties},
                                {"energies", hm::plugin::split_names(prototype->getEnergies())}};
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  fmt::print("plugin   {}\nname     {}\nmodel    {}\nversion  {}.{}\n", library->path(), library->name(),
             prototype->getName(), library->major_version(), library->minor_version());
  fmt::print("properties (1-based index, ro = read-only):\n");
  for (unsigned i = 1; i <= names.size(); ++i)
    fmt::print("  {:>2}  {:<24}{}\n", i, names[i - 1], prototype->getPropertyReadOnly(i) ? " ro" : "");
  fmt::print("energies: {}\n", prototype->getEnergies());
  return 0;
}

void write_outputs(const std::string& directory, const std::string& stem, const nlohmann::ordered_json& summary,
                   const std::string* csv) {
  hm::io::ensure_directory(directory);
  if (csv != nullptr) hm::io::write_file_atomically(directory + "/" + stem + "_history.csv", *csv);
  hm::io::write_file_atomically(directory + "/" + stem + ".json", summary.dump(2) + "\n");
}

void print_twoparticle(const hm::experiments::TwoParticleResult& r) {
  const auto& c = r.config;
  fmt::print("two-particle test: {} (Omega {:.4g}, S {:.4g}, D_e {:.4g} mm), convention '{}'\n", c.shape_name,
             c.shape.aspect_ratio, c.shape.sphericity_index, c.shape.equivalent_diameter * 1e3,
             hm::convention_name(c.convention));
  fmt::print("  semi-axes a, b, c = {:.5f}, {:.5f}, {:.5f} mm; mass {:.5g} kg; Wadell sphericity {:.4f}\n",
             r.axes.a * 1e3, r.axes.b * 1e3, r.axes.c * 1e3, r.mass, r.wadell_sphericity);
  fmt::print("  overlap {:.6g} um (measured {:.9g} um), R_m {:.6g} mm (theory {:.6g} mm), dt {:.3g} s, {} + {} steps\n",
             c.overlap_target * 1e6, r.overlap_measured * 1e6, r.effective_radius_dem * 1e3,
             r.effective_radius_theory * 1e3, r.timestep, r.normal_steps, r.shear_steps);
  fmt::print("  {:<28} {:>14} {:>14} {:>11}\n", "force", "DEM / N", "theory / N", "rel. error");
  auto row = [](const char* name, const hm::experiments::Comparison& cmp) {
    fmt::print("  {:<28} {:>14.8g} {:>14.8g} {:>11.3e}\n", name, cmp.dem, cmp.theory, cmp.rel_error);
  };
  row("normal Hertz (Eq 15)", r.hertz);
  row("normal dashpot (Eq 19)", r.normal_dashpot);
  row("tangential elastic (Eq 23)", r.shear_elastic);
  row("tangential dashpot (Eq 26)", r.shear_dashpot);
  fmt::print("  max relative error {:.3e} (tolerance {}): {}\n", r.max_rel_error, r.tolerance,
             r.passed ? "PASSED" : "FAILED");
}

// "P3", "OMEGA,S,DE" or (for body b only) "wall".
std::optional<hm::ShapeParameters> parse_body_spec(const std::string& option, const std::string& spec,
                                                    const CommonOptions& common, bool wall_allowed) {
  if (wall_allowed && spec == "wall") return std::nullopt;
  if (spec.find(',') != std::string::npos) {
    double values[3];
    std::size_t start = 0;
    for (int k = 0; k < 3; ++k) {
      const std::size_t end = spec.find(',', start);
      const std::string piece = spec.substr(start, end == std::string::npos ? std::string::npos : end - start);
      if ((k < 2 && end == std::string::npos) || (k == 2 && end != std::string::npos))
        throw hm::InputError(option + " = '" + spec + "' must be OMEGA,S,DE (three numbers)");
      try {
        std::size_t used = 0;
        values[k] = std::stod(piece, &used);
        if (used != piece.size()) throw std::invalid_argument(piece);
      } catch (const std::logic_error&) {
        throw hm::InputError(option + " = '" + spec + "': '" + piece + "' is not a number");
      }
      start = end + 1;
    }
    const hm::ShapeParameters shape{hm::require(option + " aspect ratio", values[0], hm::aspect_ratio_range()),
                                    hm::require(option + " sphericity", values[1], hm::sphericity_index_range()),
                                    hm::require(option + " equivalent diameter", values[2], hm::equivalent_diameter_range())};
    return shape;
  }
  return load_library(common).find(spec);
}

// Repeatable AXIS:DEG rotations about global x, y or z, applied in the order given.
Eigen::Quaterniond parse_rotations(const std::string& option, const std::vector<std::string>& specs) {
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  for (const std::string& spec : specs) {
    const std::size_t colon = spec.find(':');
    const std::string axis = spec.substr(0, colon);
    if (colon == std::string::npos || (axis != "x" && axis != "y" && axis != "z"))
      throw hm::InputError(option + " = '" + spec + "' must be AXIS:DEG with AXIS one of x, y, z (e.g. y:90)");
    double degrees = 0.0;
    try {
      std::size_t used = 0;
      degrees = std::stod(spec.substr(colon + 1), &used);
      if (used != spec.size() - colon - 1) throw std::invalid_argument(spec);
    } catch (const std::logic_error&) {
      throw hm::InputError(option + " = '" + spec + "': the angle is not a number");
    }
    hm::require(option + " angle", degrees, hm::any_finite("degrees"));
    const Eigen::Vector3d unit = axis == "x" ? Eigen::Vector3d::UnitX() : axis == "y" ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitZ();
    q = Eigen::Quaterniond(Eigen::AngleAxisd(degrees * hm::kPi / 180.0, unit)) * q;
  }
  return q;
}

Eigen::Vector3d parse_vector(const std::string& option, const std::vector<double>& values) {
  if (values.empty()) return Eigen::Vector3d::Zero();
  if (values.size() != 3) throw hm::InputError(option + " needs three numbers X,Y,Z (rad/s)");
  for (double v : values) hm::require(option, v, hm::any_finite("rad/s"));
  return {values[0], values[1], values[2]};
}

// A name safe to put into a file name: letters, digits, '-', '_' and '.'; others become '_'.
std::string file_safe(std::string name) {
  for (char& ch : name)
    if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '-' || ch == '_' || ch == '.')) ch = '_';
  return name;
}

int run_twoparticle_command(const CommonOptions& common, const std::string& shape_name, bool shape_given,
                            const std::optional<double>& omega, const std::optional<double>& sphericity,
                            const std::optional<double>& diameter, const std::string& convention,
                            const std::vector<std::string>& rotate_lower, const std::vector<std::string>& rotate_upper,
                            const std::string& geometry, int spheres, const std::string& curvature,
                            const std::string& out_dir, bool json) {
  if (!out_dir.empty()) hm::io::check_writable_directory(out_dir, "--out");  // before any work
  hm::experiments::TwoParticleConfig config;
  config.geometry = geometry == "clump" ? hm::experiments::TwoParticleGeometry::clump : hm::experiments::TwoParticleGeometry::exact;
  config.spheres = static_cast<int>(hm::require("--spheres", spheres, hm::closed_closed(1.0, 1000.0)));
  config.pebble_curvature = curvature == "pebble";
  config.rotation_lower = parse_rotations("--rotate-lower", rotate_lower);
  config.rotation_upper = parse_rotations("--rotate-upper", rotate_upper);
  const int custom = omega.has_value() + sphericity.has_value() + diameter.has_value();
  if (custom != 0 && custom != 3)
    throw hm::InputError("a custom particle needs all three of --omega, --sphericity and --de");
  if (custom == 3 && shape_given)
    throw hm::InputError("--shape " + shape_name + " and --omega/--sphericity/--de both name the particle; give one");
  if (custom == 3) {
    config.shape_name = "custom";
    config.shape = {hm::require("--omega", *omega, hm::aspect_ratio_range()),
                    hm::require("--sphericity", *sphericity, hm::sphericity_index_range()),
                    hm::require("--de", *diameter, hm::equivalent_diameter_range())};
  } else {
    config.shape_name = shape_name;
    config.shape = load_library(common).find(shape_name);
  }
  config.convention = *hm::parse_convention(convention);
  config.material = load_material(common);
  config.timestep = common.timestep;  // checked by the experiment
  const auto library = load_plugin(common);
  const hm::host::ModelPtr prototype = library->create_checked_instance();
  const auto result = hm::experiments::run_twoparticle(*prototype, config);
  nlohmann::ordered_json summary = hm::experiments::summary_json(result);
  summary["run"]["plugin"] = library->identity().to_json();
  if (!out_dir.empty()) {
    const std::string csv = hm::experiments::history_csv(result);
    write_outputs(out_dir, "twoparticle_" + file_safe(config.shape_name) + "_" + convention, summary, &csv);
  }
  if (json) std::cout << summary.dump(2) << "\n";
  else print_twoparticle(result);
  if (!json && !out_dir.empty())
    fmt::print("  wrote {}/twoparticle_{}_{}.json and _history.csv\n", out_dir, file_safe(config.shape_name), convention);
  return result.passed ? 0 : kExitFailed;
}

int run_validate_command(const CommonOptions& common, const std::string& out_dir, bool json, bool plots) {
  hm::io::check_writable_directory(out_dir, "--out");  // before any work
  hm::experiments::TwoParticleConfig base;
  base.material = load_material(common);
  base.timestep = common.timestep;  // checked by the experiment
  const auto shapes = load_library(common);
  const auto library = load_plugin(common);
  const hm::host::ModelPtr prototype = library->create_checked_instance();
  const auto report = hm::experiments::run_validation(*prototype, shapes, base);
  nlohmann::ordered_json out = hm::experiments::validation_json(report, base);
  out["plugin"] = library->identity().to_json();
  if (json) std::cout << out.dump(2) << "\n";
  else std::cout << hm::experiments::validation_table(report);
  if (!out_dir.empty()) {
    hm::io::ensure_directory(out_dir);
    const std::string report_path = out_dir + "/validation.json";
    hm::io::write_file_atomically(report_path, out.dump(2) + "\n");
    if (!json) fmt::print("wrote {}\n", report_path);
    if (plots) {
      if (!hm::io::run_plot_script("plot_validation.py", {report_path, out_dir}, json))
        std::cerr << "warning: figures not made (needs python3 with matplotlib and scripts/plot_validation.py"
                  << "); the numbers are in " << report_path << "\n";
    }
  }
  return report.passed ? 0 : kExitFailed;
}

struct CollideOptions {
  std::string a = "P1", b = "P1", convention = "paper";
  double speed = 1.0, angle = 0.0, timestep = 0.0;
  std::string vtu_directory, geometry = "exact", curvature = "ellipsoid";
  int spheres = 10;
  std::vector<std::string> rotate_a, rotate_b;
  std::vector<double> spin_a, spin_b;
  std::string material_a, material_b;  // material files of each body (default: --material)
  bool json = false;
};

int run_collide_command(const CommonOptions& common, const CollideOptions& o) {
  hm::experiments::CollideConfig config;
  config.name_a = o.a;
  config.name_b = o.b;
  const auto a = parse_body_spec("--a", o.a, common, false);
  config.a = *a;
  config.b = parse_body_spec("--b", o.b, common, true);
  if (!config.b && (!o.rotate_b.empty() || !o.spin_b.empty()))
    throw hm::InputError("--b wall is a fixed flat wall: --rotate-b and --spin-b do not apply to it");
  config.rotation_a = parse_rotations("--rotate-a", o.rotate_a);
  config.rotation_b = parse_rotations("--rotate-b", o.rotate_b);
  config.spin_a = parse_vector("--spin-a", o.spin_a);
  config.spin_b = parse_vector("--spin-b", o.spin_b);
  config.speed = hm::require("--velocity", o.speed, hm::positive("m/s"));
  config.angle = hm::require("--angle", o.angle, hm::closed_open(0.0, 90.0, "degrees"));
  config.convention = *hm::parse_convention(o.convention);
  config.material = load_material(common);
  if (!o.material_a.empty()) config.material_a = hm::io::load_material(o.material_a);
  if (!o.material_b.empty()) {
    if (!config.b) throw hm::InputError("--material-b: --b wall has no body material (a wall takes body a's)");
    config.material_b = hm::io::load_material(o.material_b);
  }
  config.timestep = hm::require("--dt", o.timestep, hm::closed_open(0.0, 1e-2, "s (0 = automatic)"));
  if (!o.vtu_directory.empty()) hm::io::check_writable_directory(o.vtu_directory, "--vtu");  // before any work
  const auto library = load_plugin(common);
  const hm::host::ModelPtr prototype = library->create_checked_instance();
  config.vtu_directory = o.vtu_directory;
  config.clump_spheres = o.geometry == "clump" ? static_cast<int>(hm::require("--spheres", o.spheres, hm::closed_closed(1.0, 1000.0))) : 0;
  config.pebble_curvature = o.curvature == "pebble";
  const auto result = hm::experiments::run_collide(*prototype, config);
  for (const std::string& warning : result.warnings) std::cerr << "warning: " << warning << "\n";
  auto out = hm::experiments::collide_json(result);
  out["plugin"] = library->identity().to_json();
  if (o.json) {
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  fmt::print("collide: {} onto {} at {:.4g} m/s, {:.4g} deg from the normal, convention '{}'\n", o.a, o.b, o.speed,
             o.angle, o.convention);
  fmt::print("  dt {:.4g} s, {} steps\n", result.timestep, result.steps);
  fmt::print("  contact duration     {:.6g} s\n  max overlap          {:.6g} m\n  max normal force     {:.6g} N\n",
             result.contact_duration, result.max_overlap, result.max_normal_force);
  fmt::print("  restitution normal   {:.6g}\n  restitution tangent. {:.6g}\n", result.restitution_normal,
             result.restitution_tangential);
  fmt::print("  rebound spin a       ({:.6g}, {:.6g}, {:.6g}) rad/s\n", result.rebound_angular_velocity_a.x(),
             result.rebound_angular_velocity_a.y(), result.rebound_angular_velocity_a.z());
  fmt::print("  energy J: initial {:.6g}, final {:.6g}, dashpot {:.6g}, slip {:.6g}\n", result.energy_initial,
             result.energy_final, result.energy_dashpot, result.energy_slip);
  return 0;
}

}  // namespace

namespace {
int run_main(int argc, char** argv);
}  // namespace

// Every command ends here: a write to standard output that failed (a full disk, a closed pipe)
// turns a success into exit 1 with the message, so that lost output is never silent.
// Reliability class 7, for every option at once: an unsigned option refuses a negative value (CLI11
// would wrap -1 to 2^64 - 1, so `--seed -1` ran with seed 18446744073709551615) and a text option an
// empty string (`--material ''` ran with Table 1); CLI11 names the option in the error (exit 2).
void guard_options(CLI::App& app) {
  for (CLI::Option* option : app.get_options()) {
    const std::string type = option->get_type_name();
    if (type == "UINT") {
      option->check(CLI::Validator(
          [](std::string& value) {
            const auto first = value.find_first_not_of(" \t");
            return first != std::string::npos && value[first] == '-'
                       ? "'" + value + "' is negative; valid values are integers >= 0"
                       : std::string();
          },
          "", "non-negative"));
    } else if (type == "TEXT") {
      option->check(CLI::Validator(
          [](std::string& value) { return value.empty() ? std::string("an empty string is not a valid value") : std::string(); },
          "", "non-empty"));
    }
  }
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) guard_options(*sub);
}

int main(int argc, char** argv) {
  hm::io::install_stop_handlers();
  const int code = run_main(argc, argv);
  const std::string output_error = hm::io::standard_output_error();
  if (!output_error.empty()) {
    std::cerr << "error: " << output_error << "\n";
    return code == 0 ? kExitFailed : code;
  }
  return code;
}

namespace {

int run_main(int argc, char** argv) {
  CLI::App app{"hertzmorph reference host: loads a PFC-style contact-model plugin and runs the article's tests"};
  app.set_version_flag("--version", std::string("hertzmorph ") + hm::kVersion);
  app.require_subcommand(1);
  app.fallthrough();  // --model may also follow the subcommand
  CommonOptions common;
  app.add_option("--model", common.model_path, "contact-model plugin to load (default: ../lib next to harness)");

  auto* info = app.add_subcommand("plugin-info", "print the loaded plugin's name, versions and properties");
  bool info_json = false;
  info->add_flag("--json", info_json, "print JSON");

  auto* two = app.add_subcommand("twoparticle", "the two-particle validation of Section 3.1");
  std::string shape_name = "P3", convention = "paper", out_dir;
  std::optional<double> omega, sphericity, diameter;
  bool two_json = false;
  auto* shape_option =
      two->add_option("--shape", shape_name, "particle name from data/shapes.json (P1-P5, S1-S5)")->capture_default_str();
  two->add_option("--omega", omega, "custom particle: aspect ratio Omega in (0, 1]");
  two->add_option("--sphericity", sphericity, "custom particle: sphericity index S = ab/c^2 in (0, 1]");
  two->add_option("--de", diameter, "custom particle: equivalent diameter D_e in m");
  two->add_option("--convention", convention, "effective-radius convention")
      ->check(CLI::IsMember({"paper", "hertz", "elliptic"}))
      ->capture_default_str();
  std::vector<std::string> rotate_lower, rotate_upper;
  two->add_option("--rotate-lower", rotate_lower, "turn the lower body: AXIS:DEG about global x|y|z (repeatable; y:90 lays it on its side)");
  two->add_option("--rotate-upper", rotate_upper, "turn the upper body: AXIS:DEG (repeatable)");
  std::string geometry = "exact", curvature = "ellipsoid";
  int spheres = 10;
  two->add_option("--geometry", geometry, "exact ellipsoids or bubble-packed clumps")
      ->check(CLI::IsMember({"exact", "clump"}))
      ->capture_default_str();
  two->add_option("--spheres", spheres, "pebbles per clump (--geometry clump)")->capture_default_str();
  two->add_option("--curvature", curvature, "clumps: the ellipsoid's curvature at the contact (the article) or the pebble's (PFC)")
      ->check(CLI::IsMember({"ellipsoid", "pebble"}))
      ->capture_default_str();
  two->add_option("--out", out_dir, "directory for the history CSV and summary JSON");
  two->add_flag("--json", two_json, "print the summary as JSON");

  auto* validate = app.add_subcommand("validate", "all particles in both conventions; figures in --out");
  std::string validate_out = "validation";
  bool validate_json = false, no_plots = false;
  validate->add_option("--out", validate_out, "directory for validation.json and the PNG figures")->capture_default_str();
  validate->add_flag("--json", validate_json, "print the report as JSON");
  validate->add_flag("--no-plots", no_plots, "skip the PNG figures");

  auto* collide = app.add_subcommand("collide", "a two-body impact against the Hertz closed forms");
  CollideOptions collide_options;
  collide->add_option("--a", collide_options.a, "moving body: P1-P5, S1-S5 or OMEGA,S,DE")->capture_default_str();
  collide->add_option("--b", collide_options.b, "body at rest: P1-P5, S1-S5, OMEGA,S,DE or wall")->capture_default_str();
  collide->add_option("--velocity", collide_options.speed, "relative approach speed, m/s")->capture_default_str();
  collide->add_option("--angle", collide_options.angle, "impact angle from the normal, degrees")->capture_default_str();
  collide->add_option("--rotate-a", collide_options.rotate_a, "turn body a: AXIS:DEG about global x|y|z (repeatable)");
  collide->add_option("--rotate-b", collide_options.rotate_b, "turn body b: AXIS:DEG (repeatable)");
  collide->add_option("--spin-a", collide_options.spin_a, "angular velocity of a, X,Y,Z rad/s")->delimiter(',');
  collide->add_option("--spin-b", collide_options.spin_b, "angular velocity of b, X,Y,Z rad/s")->delimiter(',');
  collide->add_option("--convention", collide_options.convention, "effective-radius convention")
      ->check(CLI::IsMember({"paper", "hertz", "elliptic"}))
      ->capture_default_str();
  collide->add_option("--material-a", collide_options.material_a,
                      "body a's own material JSON (a mixed pair; missing keys take Table 1; default --material)");
  collide->add_option("--material-b", collide_options.material_b, "body b's own material JSON (default --material)");
  collide->add_flag("--json", collide_options.json, "print the result as JSON");
  collide->add_option("--vtu", collide_options.vtu_directory, "directory for ParaView snapshots (collide.pvd)");
  collide->add_option("--geometry", collide_options.geometry, "exact ellipsoids or bubble-packed clumps")
      ->check(CLI::IsMember({"exact", "clump"}))
      ->capture_default_str();
  collide->add_option("--spheres", collide_options.spheres, "pebbles per clump (--geometry clump)")->capture_default_str();
  collide->add_option("--curvature", collide_options.curvature, "clumps: ellipsoid's curvature (the article) or pebble's (PFC)")
      ->check(CLI::IsMember({"ellipsoid", "pebble"}))
      ->capture_default_str();

  hm::cli::Paths triaxial_paths;
  hm::cli::TriaxialOptions triaxial_options;
  hm::cli::CampaignOptions campaign_options;
  auto* triaxial = hm::cli::add_triaxial_command(app, triaxial_options, triaxial_paths);
  auto* campaign = hm::cli::add_campaign_command(app, campaign_options, triaxial_paths);
  hm::cli::BenchOptions bench_options;
  auto* bench = hm::cli::add_bench_command(app, bench_options, triaxial_paths);

  for (CLI::App* sub : {two, validate, collide}) {
    sub->add_option("--shapes", common.shapes_path, "shape library (default: data/shapes.json)");
    sub->add_option("--material", common.material_path, "material JSON (missing keys take Table 1)");
  }
  for (CLI::App* sub : {two, validate})
    sub->add_option("--dt", common.timestep, "largest timestep in s")->capture_default_str();
  collide->add_option("--dt", collide_options.timestep, "timestep in s (0: automatic)")->capture_default_str();

  guard_options(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "error: " << e.what() << "\n" << "run 'harness --help' for usage\n";
    return kExitBadInput;
  }

  try {
    if (*info) return run_plugin_info(common, info_json);
    if (*two)
      return run_twoparticle_command(common, shape_name, shape_option->count() > 0, omega, sphericity, diameter,
                                     convention, rotate_lower, rotate_upper, geometry, spheres, curvature, out_dir,
                                     two_json);
    if (*validate) return run_validate_command(common, validate_out, validate_json, !no_plots);
    if (*collide) return run_collide_command(common, collide_options);
    triaxial_paths.model = common.model_path;
    if (*triaxial) return hm::cli::run_triaxial_command(triaxial_paths, triaxial_options);
    if (*bench) return hm::cli::run_bench_command(triaxial_paths, bench_options);
    if (*campaign) {
      std::error_code ec;
      const std::string self = std::filesystem::read_symlink("/proc/self/exe", ec).string();
      return hm::cli::run_campaign_command(triaxial_paths, campaign_options, ec ? argv[0] : self.c_str());
    }
  } catch (const hm::InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const hm::host::PluginError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const hm::engine::EngineError& e) {
    std::cerr << "error: the run stopped: " << e.what() << "\n";
    return kExitFailed;
  } catch (const hm::host::PluginCallError& e) {
    std::cerr << "error: the run stopped: " << e.what() << "\n";
    return kExitFailed;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitFailed;
  } catch (...) {
    std::cerr << "error: the run stopped on an exception that is not a std::exception\n";
    return kExitFailed;
  }
  return kExitBadInput;
}

}  // namespace
