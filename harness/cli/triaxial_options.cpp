// The configuration of a new triaxial run from the options of `harness triaxial` (triaxial_command.h):
// one conversion for the command line and for Python's hertzmorph.triaxial (python/src), so both
// take the same defaults (TriaxialOptions') and refuse the same inputs.
#include <string>

#include "cli/triaxial_command.h"
#include "experiments/campaign.h"
#include "hertzmorph/input_error.h"
#include "io/inputs.h"

namespace hertzmorph::cli {
namespace {

bool given(const CLI::Option* option, bool flag) { return flag || (option != nullptr && option->count() > 0); }

}  // namespace

// The options that set a field of the triaxial configuration (experiments/triaxial.h): --help
// shows each field's range, and errors about a field name the option.
const FlagTable& triaxial_flags() {
  static const FlagTable flags = {
      {"particles", "--particles"},
      {"generation_friction", "--prep-friction"},
      {"confining_pressure", "--confining-pressure"},
      {"target_porosity", "--target-porosity"},
      {"inertial_number", "--inertial-number"},
      {"strain_rate", "--strain-rate"},
      {"wall_speed", "--wall-speed"},
      {"final_axial_strain", "--strain"},
      {"output_interval", "--output-interval"},
      {"equilibrium_ratio", "--equilibrium-ratio"},
      {"shearing_local_damping", "--shearing-local-damping"},
      {"timestep", "--dt"},
      {"clump_spheres", "--spheres"},
      {"checkpoint_interval", "--checkpoint-interval"},
      {"max_stage_steps", "--max-stage-steps"},
      {"threads", "--threads"},
      {"exceed_budget", "--exceed-budget"},
      {"check_confinement", "--accept-unconfined"},
  };
  return flags;
}

// A sample of the shape library (a sample definition, or one particle by name) as a configuration
// with every other field at its default.
experiments::TriaxialConfig library_sample_config(const io::ShapeLibrary& shapes, const std::string& name,
                                                  const char* option) {
  experiments::TriaxialConfig config;
  config.sample = name;
  if (const io::SampleDefinition* sample = shapes.find_sample(name)) {
    config.kinds = {{sample->particle, shapes.find(sample->particle), 1.0, std::nullopt}};
    config.paper_box = sample->box;
    config.target_porosity = sample->porosity_target;
  } else if (shapes.particles.count(name) > 0) {
    config.kinds = {{name, shapes.find(name), 1.0, std::nullopt}};
  } else {
    std::string list;
    for (const auto& n : shapes.sample_names) list += (list.empty() ? "" : ", ") + n;
    for (const auto& n : shapes.names) list += ", " + n;
    throw InputError(std::string(option) + " '" + name + "' is unknown; valid samples are " + list);
  }
  return config;
}

io::RunFiles triaxial_run_files() {
  io::RunFiles run;
  run.markers = {"run.json", "checkpoint.hmc", "summary.json"};
  run.files = {"run.json", "checkpoint.hmc", "summary.json", "history.csv", "contacts_start.csv",
               "contacts_end.csv", "shearing_start.data", "fig8_stress_strain.png", "fig9_force_chains.png", "fig10_force_cdf.png",
               "fig11_contact_forces.png", "fig12_fabric.png", "stress_check.png"};
  run.subdirectories = {"vtu"};
  return run;
}

experiments::TriaxialConfig triaxial_config(const Paths& paths, const TriaxialOptions& o, const nlohmann::json& plugin) {
  experiments::TriaxialConfig config;
  const bool custom = o.omega || o.sphericity || o.diameter;
  if (custom && (!o.omega || !o.sphericity || !o.diameter))
    throw InputError("a custom particle needs all of --omega, --sphericity and --de");
  if (custom && !o.mix.empty()) throw InputError("--mix and a custom particle (--omega ...) exclude each other");
  if ((custom || !o.mix.empty()) && given(o.sample_option, o.sample_given))
    throw InputError("--sample names a library sample; leave it out with --mix or --omega/--sphericity/--de");
  const io::ShapeLibrary shapes = load_library(paths);
  if (!o.mix.empty()) {
    config.kinds = experiments::load_mix(o.mix, shapes, config.sample);
  } else if (custom) {
    config.sample = "custom";
    config.kinds = {{"custom", {*o.omega, *o.sphericity, *o.diameter}, 1.0, std::nullopt}};
  } else {
    config = library_sample_config(shapes, o.sample, "--sample");
  }
  config.scale = o.scale == "paper" ? experiments::TriaxialScale::paper : experiments::TriaxialScale::quick;
  config.particles = o.particles;
  config.seed = o.seed;
  config.boundary = o.boundary == "periodic" ? experiments::TriaxialBoundary::periodic : experiments::TriaxialBoundary::walls;
  config.material = load_material(paths);
  config.convention = *parse_convention(o.convention);
  config.clump_spheres = o.geometry == "clump" ? o.spheres : 0;
  config.confining_pressure = o.confining_pressure;
  config.generation_friction = o.prep_friction;
  if (given(o.target_porosity_option, o.target_porosity_given)) config.target_porosity = o.target_porosity;
  config.final_axial_strain = o.final_strain;
  if (o.strain_rate) {
    config.loading = experiments::LoadingControl::strain_rate;
    config.loading_value = *o.strain_rate;
  } else if (o.wall_speed) {
    config.loading = experiments::LoadingControl::wall_speed;
    config.loading_value = *o.wall_speed;
  } else if (o.inertial_number) {
    config.loading_value = *o.inertial_number;
  }
  config.output_interval = o.output_interval;
  config.equilibrium_ratio = o.equilibrium_ratio;
  config.max_stage_steps = o.max_stage_steps;
  config.shearing_local_damping = o.shearing_local_damping;
  config.timestep = o.timestep;
  config.checkpoint_interval = o.checkpoint_interval;
  config.stop_at_step = o.stop_at_step;
  config.threads = o.threads;  // checked when parsed
  config.kernel = *engine::parse_kernel(o.kernel);
  config.plugin = plugin;
  config.out_dir = o.out_dir.empty() ? "triaxial_" + config.sample : o.out_dir;
  config.vtu = !o.no_vtu;
  config.plots = !o.no_plots;
  config.progress = !o.no_progress;
  config.exceed_budget = o.exceed_budget;
  config.check_confinement = !o.accept_unconfined;
  return config;
}

}  // namespace hertzmorph::cli
