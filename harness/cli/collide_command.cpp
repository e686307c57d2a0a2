#include "cli/collide_command.h"

#include <fmt/format.h>
#include <iostream>
#include <optional>

#include "cli/number.h"
#include "experiments/collide.h"
#include "hertzmorph/ellipsoid.h"
#include "io/run_directory.h"

namespace hertzmorph::cli {
namespace {

const FlagTable& collide_flags() {
  static const FlagTable flags = {
      {"speed", "--velocity"}, {"angle", "--angle"}, {"timestep", "--dt"}, {"clump_spheres", "--spheres"}};
  return flags;
}

// "P3", "OMEGA,S,DE" or (for body b only) "wall" (nullopt).
std::optional<ShapeParameters> parse_body_spec(const std::string& option, const std::string& spec, const Paths& paths,
                                               bool wall_allowed) {
  if (wall_allowed && spec == "wall") return std::nullopt;
  if (spec.find(',') == std::string::npos) return load_library(paths).find(spec);
  double values[3];
  std::size_t start = 0;
  for (int k = 0; k < 3; ++k) {
    const std::size_t end = spec.find(',', start);
    const std::string piece = spec.substr(start, end == std::string::npos ? std::string::npos : end - start);
    if ((k < 2 && end == std::string::npos) || (k == 2 && end != std::string::npos))
      throw InputError(option + " = '" + spec + "' must be OMEGA,S,DE (three numbers)");
    values[k] = real_in_option(option, spec, piece);
    start = end + 1;
  }
  return ShapeParameters{require(option + " aspect ratio", values[0], aspect_ratio_range()),
                         require(option + " sphericity", values[1], sphericity_index_range()),
                         require(option + " equivalent diameter", values[2], equivalent_diameter_range())};
}

Eigen::Vector3d parse_vector(const std::string& option, const std::vector<double>& values) {
  if (values.empty()) return Eigen::Vector3d::Zero();
  if (values.size() != 3) throw InputError(option + " needs three numbers X,Y,Z (rad/s)");
  for (double v : values) require(option, v, any_finite("rad/s"));
  return {values[0], values[1], values[2]};
}

int run_collide(const Paths& paths, const CollideOptions& o) {
  experiments::CollideConfig config;
  config.name_a = o.a;
  config.name_b = o.b;
  config.a = *parse_body_spec("--a", o.a, paths, false);
  config.b = parse_body_spec("--b", o.b, paths, true);
  if (!config.b && (!o.rotate_b.empty() || !o.spin_b.empty()))
    throw InputError("--b wall is a fixed flat wall: --rotate-b and --spin-b do not apply to it");
  config.rotation_a = parse_rotations("--rotate-a", o.rotate_a);
  config.rotation_b = parse_rotations("--rotate-b", o.rotate_b);
  config.spin_a = parse_vector("--spin-a", o.spin_a);
  config.spin_b = parse_vector("--spin-b", o.spin_b);
  config.speed = o.speed;  // these are checked when parsed and by the experiment
  config.angle = o.angle;
  config.timestep = o.timestep;
  config.convention = *parse_convention(o.convention);
  config.kernel = *engine::parse_kernel(o.kernel);
  config.material = load_material(paths);
  if (!o.material_a.empty()) config.material_a = io::load_material(o.material_a);
  if (!o.material_b.empty()) {
    if (!config.b) throw InputError("--material-b: --b wall has no body material (a wall takes body a's)");
    config.material_b = io::load_material(o.material_b);
  }
  if (!o.vtu_directory.empty()) io::check_writable_directory(o.vtu_directory, "--vtu");  // before any work
  const auto library = load_plugin(paths);
  const host::ModelPtr prototype = library->create_checked_instance();
  config.vtu_directory = o.vtu_directory;
  config.clump_spheres = o.geometry == "clump" ? o.spheres : 0;
  config.pebble_curvature = o.curvature == "pebble";
  const auto result = experiments::run_collide(*prototype, config);
  for (const std::string& warning : result.warnings) std::cerr << "warning: " << warning << "\n";
  auto out = experiments::collide_json(result);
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

CLI::App* add_collide_command(CLI::App& app, CollideOptions& o, Paths& paths) {
  auto* collide = app.add_subcommand("collide", "a two-body impact against the Hertz closed forms");
  const FlagTable& flags = collide_flags();
  const experiments::ConfigFields& fields = experiments::collide_config_fields();
  collide->add_option("--a", o.a, "moving body: P1-P5, S1-S5 or OMEGA,S,DE")->capture_default_str();
  collide->add_option("--b", o.b, "body at rest: P1-P5, S1-S5, OMEGA,S,DE or wall")->capture_default_str();
  add_field_option(collide, flags, fields, "speed", o.speed, "relative approach speed")->capture_default_str();
  add_field_option(collide, flags, fields, "angle", o.angle, "impact angle from the normal")->capture_default_str();
  collide->add_option("--rotate-a", o.rotate_a, "turn body a: AXIS:DEG about global x|y|z, DEG in [-360, 360] (repeatable)");
  collide->add_option("--rotate-b", o.rotate_b, "turn body b: AXIS:DEG (repeatable)");
  collide->add_option("--spin-a", o.spin_a, "angular velocity of a, X,Y,Z rad/s")->delimiter(',');
  collide->add_option("--spin-b", o.spin_b, "angular velocity of b, X,Y,Z rad/s")->delimiter(',');
  add_convention_option(collide, o.convention);
  add_kernel_option(collide, o.kernel);
  collide->add_option("--material-a", o.material_a,
                      "body a's own material JSON (a mixed pair; missing keys take Table 1; default --material)");
  collide->add_option("--material-b", o.material_b, "body b's own material JSON (default --material)");
  collide->add_flag("--json", o.json, "print the result as JSON");
  collide->add_option("--vtu", o.vtu_directory, "directory for ParaView snapshots (collide.pvd)");
  collide->add_option("--geometry", o.geometry, "exact ellipsoids or bubble-packed clumps")
      ->check(CLI::IsMember({"exact", "clump"}))
      ->capture_default_str();
  add_field_option(collide, flags, fields, "clump_spheres", o.spheres, "pebbles per clump (--geometry clump)")
      ->capture_default_str();
  collide->add_option("--curvature", o.curvature, "clumps: ellipsoid's curvature (the article) or pebble's (PFC)")
      ->check(CLI::IsMember({"ellipsoid", "pebble"}))
      ->capture_default_str();
  add_field_option(collide, flags, fields, "timestep", o.timestep, "timestep")->capture_default_str();
  add_input_options(collide, paths);
  return collide;
}

int run_collide_command(const Paths& paths, const CollideOptions& o) {
  return with_flag_names(collide_flags(), [&] { return run_collide(paths, o); });
}

}  // namespace hertzmorph::cli
