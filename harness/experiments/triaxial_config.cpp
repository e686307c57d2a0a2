// The triaxial configuration: its checked fields, its JSON both ways, the step budget, mix files.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <limits>

#include "engine/timestep.h"
#include "experiments/triaxial_internal.h"
#include "experiments/work_budget.h"
#include "hertzmorph/input_error.h"
#include "io/input_file.h"

namespace hertzmorph::experiments {

namespace triaxial_detail {

double default_particle_count(const TriaxialConfig& c, double mean_volume) {
  if (c.particles > 0) return static_cast<double>(c.particles);
  if (c.scale == TriaxialScale::quick) return 500.0;
  return (1.0 - kPaperSizingPorosity) * std::pow(c.paper_box, 3) / mean_volume;
}

std::size_t default_particles(const TriaxialConfig& c, double mean_volume) {
  return static_cast<std::size_t>(std::lround(default_particle_count(c, mean_volume)));
}

std::uint64_t stage_cap(const TriaxialConfig& c) {
  return c.max_stage_steps > 0 ? c.max_stage_steps : (c.scale == TriaxialScale::quick ? 40000 : 150000);
}

}  // namespace triaxial_detail

using namespace triaxial_detail;  // this file's: the constants and the helpers above

namespace {

// An estimate of the shearing stage's steps made before the run: the box height at the target
// porosity and the automatic (or given) timestep; a compacted sample is within a few per cent.
double shearing_steps_estimate(const TriaxialConfig& c, double& dt, double& height) {
  double mean_volume = 0.0, mean_diameter = 0.0, total = 0.0;
  dt = c.timestep > 0.0 ? c.timestep : std::numeric_limits<double>::infinity();
  for (const ParticleKind& k : c.kinds) {
    const SemiAxes axes = semi_axes_eq5(k.shape);
    mean_volume += k.number_fraction * volume(axes);
    mean_diameter += k.number_fraction * k.shape.equivalent_diameter;
    total += k.number_fraction;
    if (c.timestep <= 0.0)
      dt = std::min(dt, engine::estimate_timestep(axes, k.material ? *k.material : c.material, c.timestep_safety).recommended());
  }
  mean_volume /= total;
  mean_diameter /= total;
  const double count = default_particle_count(c, mean_volume);
  height = std::cbrt(count * mean_volume / (1.0 - kPaperSizingPorosity));  // a jammed sample's height
  const double rate = c.loading == LoadingControl::inertial_number
                          ? c.loading_value / (mean_diameter * std::sqrt(c.material.density / c.confining_pressure))
                      : c.loading == LoadingControl::strain_rate ? c.loading_value
                                                                 : c.loading_value / height;
  return c.final_axial_strain / (rate * dt);
}

// A periodic cell must stay at least twice the reach of its largest body on every axis, or a pair
// would meet two images of each other (the broad phase refuses it: engine/broad_phase.h):
// 2 (2 r + skin) <= L with r = 1.0125 c (the longest semi-axis c and its share of the run's
// detection margin) and the skin 0.1 r: 4.25 c; 4.3 c here. The cell is smallest along z at the
// end of shearing, and at least the side of the sample at the densest packing of ellipsoids (solid
// fraction 0.74, above any random packing's) times (1 - the final strain) there. Refused before anything runs, naming the particle count that would do.
void check_periodic_size(const TriaxialConfig& c) {
  double mean_volume = 0.0, total = 0.0, longest = 0.0;
  for (const ParticleKind& k : c.kinds) {
    const SemiAxes axes = semi_axes_eq5(k.shape);
    mean_volume += k.number_fraction * volume(axes);
    total += k.number_fraction;
    longest = std::max(longest, axes.longest());
  }
  mean_volume /= total;
  constexpr double kDensest = 0.74, kReach = 4.3;
  const double count = static_cast<double>(triaxial_particle_count(c));
  const double smallest = std::cbrt(count * mean_volume / kDensest) * (1.0 - c.final_axial_strain);
  const double needed = kReach * longest;
  if (smallest >= needed) return;
  const double fewest = std::ceil(kDensest * std::pow(needed / (1.0 - c.final_axial_strain), 3) / mean_volume);
  throw ConfigFieldError(
      "particles", count,
      fmt::format(": a periodic cell of {} bodies would be about {:.3g} m high at the final axial strain {} and at the "
                  "densest packing, shorter than the {:.3g} m (4.3 longest semi-axes) its minimum image needs; use at "
                  "least {:.0f} particles, a smaller final strain, or --boundary walls",
                  format_number(count), smallest, format_number(c.final_axial_strain), needed, fewest));
}

// The work budgets of a new run (experiments/work_budget.h), each refused with its estimate, the
// setting that would fit and the option that goes past it. The body count first: the paper scale's
// goes through the range of `particles`, as a count typed would.
const char* loading_field(LoadingControl loading);

void check_triaxial_work(const TriaxialConfig& c) {
  const WorkEstimate w = triaxial_work(c);
  const Range& particles = find_field(triaxial_config_fields(), "particles").range;
  if (c.particles == 0 && !particles.contains(w.bodies))
    throw ConfigFieldError(
        "particles", w.bodies,
        fmt::format(" (the {} scale of {}: what fills its {} m cell once jammed) is out of range; valid range is {}; "
                    "give @{{particles}} {} or fewer (a smaller cell of the same sample)",
                    c.scale == TriaxialScale::paper ? "paper" : "quick", c.sample, format_number(c.paper_box),
                    particles.to_string(), format_number(particles.high)));
  if (c.exceed_budget) return;
  const std::string past = "; or give @{exceed_budget} to run it anyway";
  if (!(w.body_steps() <= kMaxRunBodySteps)) {
    const double fit = std::floor(kMaxRunBodySteps / (w.elements_per_body * w.steps));
    throw ConfigFieldError(
        "particles", w.bodies,
        fmt::format(": the run would take about {} body-steps ({} bodies{} x about {} steps), beyond the budget of {} "
                    "for one run (docs/reliability.md); {} fit at these settings, or fewer steps do (a faster "
                    "@{{{}}}, a smaller @{{final_axial_strain}} or @{{max_stage_steps}}){}",
                    format_amount(w.body_steps()), format_amount(w.bodies),
                    w.elements_per_body > 1.0 ? fmt::format(" of {} pebbles", w.elements_per_body) : "",
                    format_amount(w.steps), format_amount(kMaxRunBodySteps),
                    fit >= 1.0 ? fmt::format("at most {} particles", format_amount(fit)) : std::string("no sample"),
                    loading_field(c.loading), past));
  }
  if (!(w.history_rows <= kMaxHistoryRows))
    throw ConfigFieldError(
        "output_interval", c.output_interval,
        fmt::format(": the history would hold about {} rows (one per {} of axial strain to {}, and each rewritten with "
                    "every checkpoint), beyond the budget of {} rows; valid is an interval of at least {:.3g}{}",
                    format_amount(w.history_rows), format_number(c.output_interval), format_number(c.final_axial_strain),
                    format_amount(kMaxHistoryRows), c.final_axial_strain / (0.5 * kMaxHistoryRows), past));
  if (!(w.checkpoint_bytes <= kMaxCheckpointBytes))
    throw ConfigFieldError("particles", w.bodies,
                           fmt::format(": a checkpoint would be about {} bytes, beyond the budget of {} bytes{}",
                                       format_amount(w.checkpoint_bytes), format_amount(kMaxCheckpointBytes), past));
  if (c.checkpoint_interval > 0.0 && !(w.checkpoint_bytes <= kMaxCheckpointBytesPerSecond * c.checkpoint_interval))
    throw ConfigFieldError(
        "checkpoint_interval", c.checkpoint_interval,
        fmt::format(" s: a checkpoint of about {} bytes every {} s of wall time is {} bytes per second, beyond the budget "
                    "of {} per second; valid is an interval of at least {:.3g} s, or 0 (a checkpoint only when "
                    "interrupted){}",
                    format_amount(w.checkpoint_bytes), format_number(c.checkpoint_interval),
                    format_amount(w.checkpoint_bytes / c.checkpoint_interval), format_amount(kMaxCheckpointBytesPerSecond),
                    w.checkpoint_bytes / kMaxCheckpointBytesPerSecond, past));
}

// An enum of the configuration by its name in the NLOHMANN_JSON_SERIALIZE_ENUM table (triaxial.h).
// The table's reader gives its first entry for a name it lacks; a name that does not read back as
// itself is refused instead, naming the key, the value and the valid names.
template <class Enum>
Enum checked_enum(const nlohmann::json& j, const char* key, const char* valid) {
  const nlohmann::json& v = j.at(key);
  const Enum value = v.is_string() ? v.get<Enum>() : Enum{};
  if (!v.is_string() || nlohmann::json(value) != v)
    throw InputError(fmt::format("triaxial configuration: {} must be {}, got {}", key, valid, v.dump()));
  return value;
}

// The configuration field (triaxial_config_fields) that holds the loading value.
const char* loading_field(LoadingControl loading) {
  return loading == LoadingControl::inertial_number ? "inertial_number"
         : loading == LoadingControl::strain_rate   ? "strain_rate"
                                                    : "wall_speed";
}

}  // namespace

const ConfigFields& triaxial_config_fields() {
  static const ConfigFields fields = {
      {"particles", closed_closed(0.0, 1.0e5)},  // 0: from the scale
      {"paper_box", open_closed(0.0, 10.0, "m")},
      {"generation_friction", friction_range()},
      {"confining_pressure", open_closed(0.0, 1.0e9, "Pa")},
      {"target_porosity", open_open(0.0, 1.0)},
      {"initial_solid_fraction", closed_closed(0.01, 0.3)},
      {"inertial_number", open_closed(0.0, 1.0e3)},
      {"strain_rate", open_closed(0.0, 1.0e3, "1/s")},
      {"wall_speed", open_closed(0.0, 1.0e3, "m/s")},
      {"final_axial_strain", open_closed(0.0, 0.5)},
      {"output_interval", open_closed(0.0, 0.1)},
      {"equilibrium_ratio", open_closed(0.0, 1.0)},
      {"preparation_local_damping", closed_open(0.0, 1.0)},
      {"shearing_local_damping", closed_open(0.0, 1.0)},
      {"timestep_safety", open_closed(0.0, 1.0)},
      {"timestep", closed_closed(0.0, 1.0, "s (0: automatic)")},
      {"servo_gain", open_open(0.0, 1.0)},
      {"clump_spheres", closed_closed(1.0, 4000.0)},  // when the bodies are clumps (0: exact ellipsoids)
      {"checkpoint_interval", any_finite("s (<= 0: only on interrupt)")},
      {"max_stage_steps", closed_closed(0.0, kMaxTriaxialSteps / 4.0)},  // 0: the scale's cap
      {"threads", closed_closed(0.0, 256.0, "(0: automatic, every core for scenes of 256 bodies per core)")},
  };
  return fields;
}

std::size_t triaxial_particle_count(const TriaxialConfig& c) {
  double mean_volume = 0.0, total = 0.0;
  for (const ParticleKind& k : c.kinds) {
    mean_volume += k.number_fraction * volume(semi_axes_eq5(k.shape));
    total += k.number_fraction;
  }
  if (!(total > 0.0 && mean_volume > 0.0)) return c.particles > 0 ? c.particles : (c.scale == TriaxialScale::quick ? 500 : 0);
  return default_particles(c, mean_volume / total);
}

WorkEstimate triaxial_work(const TriaxialConfig& c) {
  WorkEstimate w;
  double dt = 0.0, height = 0.0;
  const double shearing = shearing_steps_estimate(c, dt, height);
  const double preparation = 2.0 * static_cast<double>(stage_cap(c));
  w.bodies = static_cast<double>(triaxial_particle_count(c));
  w.elements_per_body = c.clump_spheres > 0 ? static_cast<double>(c.clump_spheres) : 1.0;
  w.steps = preparation + shearing;
  // A row per output interval of strain while shearing (at most one a step), one per
  // kPreparationRowEvery preparation steps, and one at the end of each stage.
  w.history_rows = std::min(c.final_axial_strain / c.output_interval + 1.0, shearing) +
                   preparation / static_cast<double>(kPreparationRowEvery) + 3.0;
  w.checkpoint_bytes = w.bodies * (c.clump_spheres > 0 ? kCheckpointBytesPerClumpBody : kCheckpointBytesPerBody) +
                       w.history_rows * kCheckpointBytesPerRow;
  return w;
}

void check_triaxial_config(const TriaxialConfig& c, bool new_run) {
  if (c.kinds.empty()) throw InputError("triaxial: the sample has no particle kinds");
  for (const ParticleKind& k : c.kinds) {
    (void)semi_axes_eq5(k.shape);  // checks aspect ratio, sphericity and diameter
    require("number_fraction", k.number_fraction, Range{0.0, 1.0, false, true, ""});
  }
  const ConfigFields& f = triaxial_config_fields();
  require_field(f, "particles", static_cast<double>(c.particles));
  require_field(f, "paper_box", c.paper_box);
  require_field(f, "generation_friction", c.generation_friction);
  require_field(f, "confining_pressure", c.confining_pressure);
  require_field(f, "target_porosity", c.target_porosity);
  require_field(f, "initial_solid_fraction", c.initial_solid_fraction);
  require_field(f, loading_field(c.loading), c.loading_value);
  require_field(f, "final_axial_strain", c.final_axial_strain);
  require_field(f, "output_interval", c.output_interval);
  require_field(f, "equilibrium_ratio", c.equilibrium_ratio);
  require_field(f, "preparation_local_damping", c.preparation_local_damping);
  require_field(f, "shearing_local_damping", c.shearing_local_damping);
  require_field(f, "timestep_safety", c.timestep_safety);
  require_field(f, "timestep", c.timestep);
  require_field(f, "servo_gain", c.servo_gain);
  if (c.clump_spheres != 0) require_field(f, "clump_spheres", static_cast<double>(c.clump_spheres));
  require_field(f, "checkpoint_interval", c.checkpoint_interval);
  require_field(f, "max_stage_steps", static_cast<double>(c.max_stage_steps));
  require_field(f, "threads", c.threads);
  if (new_run && c.boundary == TriaxialBoundary::periodic) check_periodic_size(c);
  // The budget, before anything runs: what cannot finish is refused with the estimate.
  double dt = 0.0, height = 0.0;
  const double shearing = shearing_steps_estimate(c, dt, height);
  const double preparation = 2.0 * static_cast<double>(stage_cap(c));
  if (!(shearing + preparation <= kMaxTriaxialSteps))
    throw ConfigFieldError(
        loading_field(c.loading), c.loading_value,
        fmt::format(": shearing to an axial strain of {} would take about {:.3g} steps of {:.3g} s (a sample about {:.3g} m "
                    "high), beyond the run's budget of {:.0e} steps; raise it (or the timestep, or lower the final strain)",
                    format_number(c.final_axial_strain), shearing, dt, height, kMaxTriaxialSteps));
  if (new_run) check_triaxial_work(c);  // then the work: bodies x steps, history rows, checkpoint bytes
}

void check_restored_timestep(const TriaxialConfig& c, double timestep, const std::string& field) {
  for (const ParticleKind& k : c.kinds) {
    const double critical = engine::estimate_timestep(semi_axes_eq5(k.shape), k.material ? *k.material : c.material, 1.0).critical;
    if (!(timestep <= critical))
      throw InputError(fmt::format("{} = {} s is above the critical timestep {:.4g} s of the particle {} (the Rayleigh "
                                   "estimate); valid range is (0, {:.4g}] s",
                                   field, format_number(timestep), critical, k.name, critical));
  }
  TriaxialConfig at_this_step = c;
  at_this_step.timestep = timestep;
  double dt = 0.0, height = 0.0;
  const double steps = shearing_steps_estimate(at_this_step, dt, height) + 2.0 * static_cast<double>(stage_cap(c));
  if (!(steps <= kMaxTriaxialSteps))
    throw InputError(fmt::format("{} = {} s: the run would take about {:.3g} steps, beyond its budget of {:.0e} steps; "
                                 "valid is a timestep of at least {:.3g} s",
                                 field, format_number(timestep), steps, kMaxTriaxialSteps,
                                 timestep * steps / kMaxTriaxialSteps));
}

// The keys in this order (ordered_json: summary.json's "inputs"), and triaxial_config_from_json
// reads them back. Both hand-written rather than NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE (which in this
// nlohmann version serves only nlohmann::json, not ordered_json): "geometry" is derived, the
// reader checks the integer fields as JSON integers in range before converting them (1e300 would
// overflow), checks the plugin's shape, and ends with check_triaxial_config's ranges.
nlohmann::ordered_json triaxial_config_json(const TriaxialConfig& c) {
  OrderedJson kinds = OrderedJson::array();
  for (const ParticleKind& k : c.kinds) {
    kinds.push_back({{"name", k.name}, {"aspect_ratio", k.shape.aspect_ratio}, {"sphericity", k.shape.sphericity_index},
                     {"equivalent_diameter", k.shape.equivalent_diameter}, {"number_fraction", k.number_fraction}});
    if (k.material) kinds.back()["material"] = material_json(*k.material);
  }
  return {{"sample", c.sample},
          {"kinds", kinds},
          {"scale", c.scale},
          {"particles", c.particles},
          {"paper_box", c.paper_box},
          {"seed", c.seed},
          {"material", material_json(c.material)},
          {"convention", std::string(convention_name(c.convention))},
          {"geometry", c.clump_spheres > 0 ? "clump" : "exact"},
          {"clump_spheres", c.clump_spheres},
          {"generation_friction", c.generation_friction},
          {"confining_pressure", c.confining_pressure},
          {"target_porosity", c.target_porosity},
          {"initial_solid_fraction", c.initial_solid_fraction},
          {"loading", c.loading},
          {"loading_value", c.loading_value},
          {"final_axial_strain", c.final_axial_strain},
          {"output_interval", c.output_interval},
          {"equilibrium_ratio", c.equilibrium_ratio},
          {"max_stage_steps", c.max_stage_steps},
          {"preparation_local_damping", c.preparation_local_damping},
          {"shearing_local_damping", c.shearing_local_damping},
          {"timestep_safety", c.timestep_safety},
          {"timestep", c.timestep},
          {"servo_gain", c.servo_gain},
          {"boundary", c.boundary},
          {"check_confinement", c.check_confinement},
          {"out_dir", c.out_dir},
          {"vtu", c.vtu},
          {"plots", c.plots},
          {"checkpoint_interval", c.checkpoint_interval},
          {"plugin", c.plugin}};
}

TriaxialConfig triaxial_config_from_json(const nlohmann::json& j) {
  TriaxialConfig c;
  // Integer fields: a JSON integer in range (a double such as 1e300 would overflow the conversion).
  auto integer = [&](const char* key, double low, double high) {
    const nlohmann::json& v = j.at(key);
    if (!v.is_number_integer())
      throw InputError(fmt::format("triaxial configuration: {} must be an integer, got {}", key, v.dump()));
    const double value = v.is_number_unsigned() ? static_cast<double>(v.get<std::uint64_t>())
                                                : static_cast<double>(v.get<std::int64_t>());
    require(fmt::format("triaxial configuration: {}", key), value, closed_closed(low, high));
    return value;
  };
  try {
    integer("particles", 0.0, 1e5);
    integer("seed", 0.0, 1.8e19);
    integer("max_stage_steps", 0.0, 1e12);
    integer("clump_spheres", 0.0, 4000.0);
    c.sample = j.at("sample");
    for (const auto& k : j.at("kinds")) {
      c.kinds.push_back({k.at("name"), {k.at("aspect_ratio"), k.at("sphericity"), k.at("equivalent_diameter")},
                         k.at("number_fraction"), std::nullopt});
      if (k.contains("material")) c.kinds.back().material = material_from_json(k.at("material"));
    }
    c.scale = checked_enum<TriaxialScale>(j, "scale", "\"quick\" or \"paper\"");
    c.particles = j.at("particles");
    c.paper_box = j.at("paper_box");
    c.seed = j.at("seed");
    c.material = material_from_json(j.at("material"));
    const auto convention = parse_convention(j.at("convention").get<std::string>());
    if (!convention) throw InputError("triaxial configuration: unknown convention " + j.at("convention").dump());
    c.convention = *convention;
    c.clump_spheres = j.at("clump_spheres");
    c.generation_friction = j.at("generation_friction");
    c.confining_pressure = j.at("confining_pressure");
    c.target_porosity = j.at("target_porosity");
    c.initial_solid_fraction = j.at("initial_solid_fraction");
    c.loading = checked_enum<LoadingControl>(j, "loading", "\"loading_value\", \"strain_rate\" or \"wall_speed\"");
    c.loading_value = j.at("loading_value");
    c.final_axial_strain = j.at("final_axial_strain");
    c.output_interval = j.at("output_interval");
    c.equilibrium_ratio = j.at("equilibrium_ratio");
    c.max_stage_steps = j.at("max_stage_steps");
    c.preparation_local_damping = j.at("preparation_local_damping");
    c.shearing_local_damping = j.at("shearing_local_damping");
    c.timestep_safety = j.at("timestep_safety");
    c.timestep = j.at("timestep");
    c.servo_gain = j.at("servo_gain");
    if (j.contains("boundary")) {  // absent (a run from before issue 13): walls
      c.boundary = checked_enum<TriaxialBoundary>(j, "boundary", "\"walls\" or \"periodic\"");
    } else {
      c.boundary = TriaxialBoundary::walls;
    }
    if (j.contains("check_confinement")) {  // absent (a run from before the check): checked
      if (!j.at("check_confinement").is_boolean())
        throw InputError("triaxial configuration: check_confinement must be true or false, got " + j.at("check_confinement").dump());
      c.check_confinement = j.at("check_confinement");
    }
    c.out_dir = j.at("out_dir");
    c.vtu = j.at("vtu");
    c.plots = j.at("plots");
    c.checkpoint_interval = j.at("checkpoint_interval");
    if (j.contains("plugin")) {
      const nlohmann::json& plugin = j.at("plugin");
      if (!plugin.is_null() && !(plugin.is_object() && plugin.contains("name") && plugin.at("name").is_string() &&
                                 plugin.contains("version") && plugin.at("version").is_string() &&
                                 plugin.contains("hash") && plugin.at("hash").is_string()))
        throw InputError("triaxial configuration: plugin must be null or an object with name, version and hash strings");
      c.plugin = plugin;
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(fmt::format("triaxial configuration: {}", e.what()));
  }
  check_triaxial_config(c, false);
  return c;
}

std::vector<ParticleKind> load_mix(const std::string& path, const io::ShapeLibrary& shapes, std::string& name) {
  const nlohmann::json j =
      io::parse_input_json(io::read_input_file(path, "mix file", io::kMaxJsonInputBytes), "mix file " + path);
  if (!j.is_object() || !j.contains("particles") || !j["particles"].is_array() || j["particles"].empty())
    throw InputError("mix file " + path + " must hold an object with a non-empty 'particles' array");
  io::require_known_keys(j, {"name", "description", "particles"}, "mix file " + path);
  if (j.contains("name") && !j["name"].is_string()) throw InputError("mix file " + path + ": 'name' must be a string");
  if (j.contains("description") && !j["description"].is_string())
    throw InputError("mix file " + path + ": 'description' must be a string");
  // The name becomes the sample's name and so part of the default output directory.
  name = io::require_safe_name(j.contains("name") ? j["name"].get<std::string>() : std::filesystem::path(path).stem().string(),
                               "mix file " + path + (j.contains("name") ? ", 'name'" : " (its file name, the sample's name)"));
  std::vector<ParticleKind> kinds;
  double total = 0.0;
  for (std::size_t i = 0; i < j["particles"].size(); ++i) {
    const nlohmann::json& p = j["particles"][i];
    const std::string where = fmt::format("mix file {}: particles[{}]", path, i);
    if (!p.is_object()) throw InputError(where + " must be an object");
    io::require_known_keys(p, {"shape", "aspect_ratio", "sphericity", "equivalent_diameter", "number_fraction", "material"},
                           where);
    auto number = [&](const char* key) {
      if (!p.contains(key) || !p[key].is_number())
        throw InputError(where + ": '" + key + "' must be a number");
      return p[key].get<double>();
    };
    ParticleKind k;
    if (p.contains("shape")) {
      if (!p["shape"].is_string()) throw InputError(where + ": 'shape' must be a name from the shape library");
      k.name = p["shape"].get<std::string>();
      k.shape = shapes.find(k.name);
    } else {
      k.name = fmt::format("kind{}", i + 1);
      k.shape = {number("aspect_ratio"), number("sphericity"), number("equivalent_diameter")};
    }
    k.number_fraction = require(where + ": number_fraction", number("number_fraction"), Range{0.0, 1.0, false, true, ""});
    // A material of its own: a material file's path (relative to the mix file) or an object with a
    // material file's keys (missing ones take Table 1).
    if (p.contains("material")) {
      const nlohmann::json& m = p["material"];
      if (m.is_string()) {
        std::filesystem::path file = m.get<std::string>();
        if (file.is_relative()) file = std::filesystem::path(path).parent_path() / file;
        k.material = io::load_material(file.string());
      } else {
        k.material = material_from_object(m, where + ": material");
      }
    }
    (void)semi_axes_eq5(k.shape);
    total += k.number_fraction;
    kinds.push_back(k);
  }
  if (std::abs(total - 1.0) > 1e-6)
    throw InputError(fmt::format("mix file {}: the number fractions sum to {}, not 1", path, total));
  return kinds;
}

}  // namespace hertzmorph::experiments
