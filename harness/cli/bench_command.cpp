#include "cli/bench_command.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fmt/format.h>
#include <iostream>
#include <thread>

#include "engine/contact_table.h"
#include "engine/parallel.h"
#include "experiments/bed.h"
#include "experiments/bench_suite.h"
#include "hertzmorph/input_error.h"
#include "host/plugin_library.h"
#include "io/atomic_file.h"
#include "io/inputs.h"
#include "export/lammps_data.h"
#include "io/plot_script.h"
#include "io/run_directory.h"
#include "revision.h"
#include "version.h"

namespace hertzmorph::cli {
namespace {

// $XDG_CACHE_HOME/hertzmorph, else $HOME/.cache/hertzmorph, else /tmp/hertzmorph-cache.
std::string default_cache_directory() {
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg != nullptr && xdg[0] != '\0')
    return std::string(xdg) + "/hertzmorph";
  if (const char* home = std::getenv("HOME"); home != nullptr && home[0] != '\0')
    return std::string(home) + "/.cache/hertzmorph";
  return "/tmp/hertzmorph-cache";
}

const FlagTable& bed_flags() {
  static const FlagTable flags = {{"particles", "--particles"}, {"box_width", "--box"}, {"timestep", "--dt"},
                                  {"steps", "--steps"},         {"repeat", "--repeat"},  {"threads", "--threads"},
                                  {"exceed_budget", "--exceed-budget"}};
  return flags;
}

int run_bed(const Paths& paths, const BedOptions& o) {
  const io::ShapeLibrary library = load_library(paths);
  const Material material = load_material(paths);
  experiments::BedConfig config;
  config.shape_name = o.shape;
  config.shape = library.find(o.shape);
  const experiments::ConfigFields& fields = experiments::bed_config_fields();
  config.particles = o.particles;  // each checked when parsed, and again by the experiment
  config.box_width = o.box;
  config.timestep = o.timestep;
  config.seed = o.seed;
  config.convention = *parse_convention(o.convention);  // one of the choices: checked when parsed
  experiments::require_field(fields, "steps", static_cast<double>(o.steps));
  experiments::require_field(fields, "threads", o.threads);
  experiments::require_field(fields, "repeat", o.repeat);
  experiments::check_bed_work(config, o.steps, o.repeat, !o.export_lammps.empty(), o.exceed_budget);

  // The outputs' places before any work (a bed of 10^5 bodies takes minutes to build): the cache
  // directory, and the folder and name of the LAMMPS export.
  const std::string cache = o.cache_dir.empty() ? default_cache_directory() : o.cache_dir;
  io::check_writable_directory(cache, "--cache");
  if (!o.export_lammps.empty()) {
    std::error_code ec;
    if (std::filesystem::is_directory(o.export_lammps, ec))
      throw InputError("--export-lammps " + o.export_lammps + ": is a directory; give the data file's name");
    const std::string folder = std::filesystem::path(o.export_lammps).parent_path().string();
    io::check_writable_directory(folder.empty() ? "." : folder, "--export-lammps");
  }
  const auto plugin_library = load_plugin(paths);
  const host::PluginLibrary& plugin = *plugin_library;
  const host::ModelPtr prototype = plugin.create_checked_instance();
  bool built = false;
  experiments::BedBuildReport report;
  if (!o.json) fmt::print(stderr, "bench bed: preparing the settled bed (cached in {}) ...\n", cache);
  const nlohmann::json state = experiments::cached_bed_state(*prototype, material, config, cache, built, report);
  if (!o.export_lammps.empty()) {
    engine::Scene scene(*prototype, material, config.convention);
    experiments::restore_bed(scene, state);
    double top = 0.0;
    for (std::size_t i = 0; i < scene.bodies.size(); ++i)
      top = std::max(top, scene.bodies.position[i].z() + scene.bodies.bounding_radius[i]);
    // The box: the walls' planes at the sides and floor, twice the bed's height above (open top).
    // Spheres: stock LAMMPS's format (bench/peers/); ellipsoids: hertzmorph-lmp's (lammps/).
    const Eigen::Vector3d box(config.box_width, config.box_width, 2.0 * top);
    const io::LammpsFlavour flavour =
        semi_axes_eq5(config.shape).is_sphere() ? io::LammpsFlavour::granular : io::LammpsFlavour::hertzmorph;
    const std::string what = fmt::format("{} {} particles, seed {}, box {} m", scene.bodies.size(), o.shape,
                                         config.seed, config.box_width);
    io::write_file_atomically(o.export_lammps,
                              io::lammps_data(scene.bodies, Eigen::Vector3d::Zero(), box,
                                              fmt::format("hertzmorph {} settled bed, {}", kVersion, what), flavour));
    // The reference for a peer's run of the same steps (lammps/tests/bed.py): the exported state
    // (bodies and walls, no contact history: a data file carries none) stepped --steps steps at
    // 1 g without local damping; its kinetic energy (translation + rotation), its contacts' strain
    // energy and its active contacts in the title. The bed has one material, so every body's density is the material's.
    engine::Scene after(*prototype, material, config.convention);
    for (std::size_t i = 0; i < scene.bodies.size(); ++i) {
      const std::size_t k = after.bodies.add(scene.bodies.shape[i], material.density, scene.bodies.position[i],
                                             scene.bodies.orientation[i], scene.bodies.material[i]);
      after.bodies.velocity[k] = scene.bodies.velocity[i];
      after.bodies.angular_momentum[k] = scene.bodies.angular_momentum[i];
    }
    after.walls = scene.walls;
    after.settings.threads = o.threads;
    after.settings.specialise = !o.no_skips;
    after.settings.kernel = *engine::parse_kernel(o.kernel);
    after.settings.gravity = scene.settings.gravity;
    after.settings.energy_tracking = true;  // its contacts' strain energy, for the peer's pe
    after.initialise(config.timestep);
    for (std::uint64_t k = 0; k < o.steps; ++k) after.step(config.timestep);
    std::size_t body_contacts = 0, wall_contacts = 0;
    for (const engine::ContactRecord& c : after.contacts())
      if (c.active) ++(c.wall >= 0 ? wall_contacts : body_contacts);
    io::write_file_atomically(
        o.export_lammps + ".after",
        io::lammps_data(after.bodies, Eigen::Vector3d::Zero(), box,
                        fmt::format("hertzmorph {} settled bed after {} steps of {:.17g} s, {}: kinetic_energy {:.17g} J "
                                    "strain_energy {:.17g} J body_contacts {} wall_contacts {}",
                                    kVersion, o.steps, config.timestep, what, after.kinetic_energy(),
                                    after.strain_energy(), body_contacts, wall_contacts),
                        flavour));
    if (!o.json) fmt::print(stderr, "bench bed: wrote {} and {}.after\n", o.export_lammps, o.export_lammps);
  }
  engine::SceneSettings settings;
  settings.threads = o.threads;
  settings.specialise = !o.no_skips;
  settings.kernel = *engine::parse_kernel(o.kernel);  // one of the choices: checked when parsed
  const engine::ContactKernel kernel = engine::ContactTable::kernel_for(*prototype, config.convention, settings.kernel);
  const experiments::BedTiming t =
      experiments::time_bed(*prototype, material, config, state, o.steps, o.repeat, settings);
  // The threads the steps ran on (0 asks for every core, at most one per 256 bodies).
  const int threads = engine::threads_for(o.threads, t.particles);
  const double contacts_per_particle = static_cast<double>(t.contacts) / static_cast<double>(t.particles);
  const double coordination = 2.0 * static_cast<double>(t.body_contacts) / static_cast<double>(t.particles);
  if (o.json) {
    const nlohmann::json out = {
        {"benchmark", "bed"},
        {"version", kVersion},
        {"revision", kRevision},
        {"plugin", plugin.identity().to_json()},
        {"shape", o.shape},
        {"aspect_ratio", config.shape.aspect_ratio},
        {"sphericity", config.shape.sphericity_index},
        {"equivalent_diameter", config.shape.equivalent_diameter},
        {"particles", t.particles},
        {"steps", o.steps},
        {"timestep", config.timestep},
        {"box_width", config.box_width},
        {"seed", config.seed},
        {"convention", o.convention},
        {"threads", threads},
        {"threads_requested", o.threads},
        {"deterministic", true},
        {"specialised_kernels", settings.specialise},
        {"kernel", engine::kernel_name(kernel)},
        {"kernel_version", engine::kernel_version(kernel)},
        {"hardware_threads", std::thread::hardware_concurrency()},
        {"contacts", t.contacts},
        {"body_contacts", t.body_contacts},
        {"wall_contacts", t.wall_contacts},
        {"contacts_per_particle", contacts_per_particle},
        {"coordination_number", coordination},
        {"repetitions", t.seconds},
        {"wall_seconds", t.median_seconds},
        {"particle_steps_per_second", t.particle_steps_per_second},
        {"neighbour_list_rebuilds", t.neighbour_list_rebuilds},
        {"contact_updates", t.contact_updates},
        {"stage_seconds", {{"detect", t.stage_seconds.detect}, {"update", t.stage_seconds.update},
                           {"accumulate", t.stage_seconds.accumulate}, {"integrate", t.stage_seconds.integrate}}},
        {"thread_busy_seconds", {{"detect", t.stage_seconds.detect_busy}, {"update", t.stage_seconds.update_busy},
                                 {"integrate", t.stage_seconds.integrate_busy}}},
        {"max_speed_at_end", t.max_speed},
        {"bed", {{"built_now", built}, {"fall_steps", report.fall_steps}, {"settle_steps", report.settle_steps},
                 {"unbalanced_force_ratio", report.unbalanced_force_ratio}, {"height", report.height},
                 {"build_seconds", report.seconds}}},
        {"material", material_json(material)}};
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  fmt::print("bench bed: {} ({}), {} particles in a {:.4g} mm box, bed height {:.4g} mm ({} in {:.1f} s; {} + {} "
             "settling steps)\n",
             o.shape, o.convention, t.particles, 1e3 * config.box_width, 1e3 * report.height,
             built ? "built" : "cached, built", report.seconds, report.fall_steps, report.settle_steps);
  fmt::print("  contacts per particle {:.3f} ({} body-body, {} body-wall; coordination number {:.3f})\n",
             contacts_per_particle, t.body_contacts, t.wall_contacts, coordination);
  std::string each;
  for (double s : t.seconds) each += fmt::format(" {:.4f}", s);
  fmt::print("  {} steps of {:.3g} s on {} thread{}, {} kernel: wall seconds {:.4f} (median of {}:{})\n", o.steps,
             config.timestep, threads, threads == 1 ? "" : "s", engine::kernel_name(kernel), t.median_seconds,
             t.seconds.size(), each);
  fmt::print("  particle_steps_per_second {:.4g}\n", t.particle_steps_per_second);
  // Each stage's share and its cost per contact update (staged contacts, summed over the steps).
  const double updates = static_cast<double>(std::max<std::uint64_t>(1, t.contact_updates));
  const engine::Scene::StageSeconds& s = t.stage_seconds;
  fmt::print("  stages (medians): detect {:.4f} s, update {:.4f} s, accumulate {:.4f} s, integrate {:.4f} s; per "
             "contact update ({:.3g} per particle-step): {:.0f}, {:.0f}, {:.0f}, {:.0f} ns\n",
             s.detect, s.update, s.accumulate, s.integrate,
             updates / (static_cast<double>(t.particles) * static_cast<double>(o.steps)), 1e9 * s.detect / updates,
             1e9 * s.update / updates, 1e9 * s.accumulate / updates, 1e9 * s.integrate / updates);
  // Each thread's busy time in each stage's parallel loops: a stage's wall time less its busiest
  // thread's is its serial part and its threads' waits at the loops' ends (the accumulate stage is serial).
  auto per_thread = [](const std::vector<double>& busy) {
    std::string text;
    for (double b : busy) text += fmt::format("{}{:.4f}", text.empty() ? "" : " + ", b);
    return text.empty() ? std::string("-") : text;
  };
  fmt::print("  threads' busy seconds: detect {}, update {}, integrate {}\n", per_thread(s.detect_busy),
             per_thread(s.update_busy), per_thread(s.integrate_busy));
  return 0;
}

std::string machine_description() {
  std::string model;
  if (std::FILE* f = std::fopen("/proc/cpuinfo", "r")) {
    char line[512];
    while (std::fgets(line, sizeof line, f) != nullptr) {
      const std::string text(line);
      if (text.rfind("model name", 0) == 0) {
        model = text.substr(text.find(':') + 2);
        if (!model.empty() && model.back() == '\n') model.pop_back();
        break;
      }
    }
    std::fclose(f);
  }
  return fmt::format("{} ({} hardware threads)", model.empty() ? "unknown CPU" : model, std::thread::hardware_concurrency());
}

int run_suite(const Paths& paths, const SuiteOptions& o) {
  experiments::BenchSuiteConfig config;
  config.sections = o.sections;
  config.repeat = o.repeat;  // checked when parsed and by the suite
  config.scratch_directory = std::filesystem::temp_directory_path().string();
  experiments::check_bench_sections(o.sections);  // before anything is written
  const auto plugin_library = load_plugin(paths);
  const host::PluginLibrary& plugin = *plugin_library;
  const host::ModelPtr prototype = plugin.create_checked_instance();
  io::check_writable_directory(o.out_dir, "--out");  // before any work
  fmt::print(stderr, "bench suite: sections");
  for (const auto& s : o.sections) fmt::print(stderr, " {}", s);
  fmt::print(stderr, ", {} repetitions each ...\n", config.repeat);
  nlohmann::ordered_json out;
  out["benchmark"] = "suite";
  out["version"] = kVersion;
  out["revision"] = kRevision;
  out["plugin"] = plugin.identity().to_json();
  out["machine"] = machine_description();
  out["build"] = "Release, one thread";
  out["repeat"] = config.repeat;
  out["sections"] = o.sections;
  out["results"] = experiments::run_bench_suite(*prototype, config);
  const std::string path = o.out_dir + "/bench.json";
  io::write_file_atomically(path, out.dump(2) + "\n");
  fmt::print("bench suite: wrote {}\n", path);
  for (const auto& [section, seconds] : out["results"]["section_seconds"].items())
    fmt::print("  {:<9} {:.1f} s\n", section, seconds.get<double>());
  if (!o.no_plots) {
    if (io::run_plot_script("plot_bench.py", {path, o.out_dir}, false))
      fmt::print("  figures: {}/bench_*.png\n", o.out_dir);
    else
      fmt::print(stderr, "warning: the figures were not made (scripts/plot_bench.py needs Python with matplotlib)\n");
  }
  return 0;
}

}  // namespace

CLI::App* add_bench_command(CLI::App& app, BenchOptions& options, Paths& paths) {
  auto* bench = app.add_subcommand("bench", "benchmarks: the settled bed (bench bed) and the error-against-cost suite (bench suite)");
  bench->require_subcommand(1);
  auto* bed = bench->add_subcommand("bed", "particle-steps per second of a settled bed under gravity in a box with five walls");
  options.bed_command = bed;
  BedOptions& o = options.bed;
  const FlagTable& flags = bed_flags();
  const experiments::ConfigFields& fields = experiments::bed_config_fields();
  bed->add_option("--shape", o.shape, "particle name from data/shapes.json (P1-P5, S1-S5)")->capture_default_str();
  add_field_option(bed, flags, fields, "particles", o.particles, "number of bodies")->capture_default_str();
  add_field_option(bed, flags, fields, "steps", o.steps, "timed steps")->capture_default_str();
  add_field_option(bed, flags, fields, "threads", o.threads,
                   "threads for detection and forces (results do not depend on it)")
      ->capture_default_str();
  bed->add_flag("--deterministic", o.deterministic,
                "results independent of the thread count (always so: forces are summed in contact order)");
  add_field_option(bed, flags, fields, "repeat", o.repeat, "timed repetitions from the same bed; the median is reported")
      ->capture_default_str();
  add_field_option(bed, flags, fields, "box_width", o.box, "side of the square floor")->capture_default_str();
  add_field_option(bed, flags, fields, "timestep", o.timestep, "timestep")->capture_default_str();
  bed->add_option("--seed", o.seed, "seed of the bed's lattice jitter and orientations")->capture_default_str();
  add_convention_option(bed, o.convention);
  add_kernel_option(bed, o.kernel);
  bed->add_option("--cache", o.cache_dir, "directory for settled beds (default $XDG_CACHE_HOME/hertzmorph or ~/.cache/hertzmorph)");
  bed->add_flag("--exceed-budget", o.exceed_budget,
                "run even past the work budget (bodies x steps of the build and the timing: docs/reliability.md)");
  bed->add_flag("--no-skips", o.no_skips, "run the general kernels even where the scene allows specialised ones");
  bed->add_flag("--json", o.json, "print the result as JSON");
  bed->add_option("--export-lammps", o.export_lammps,
                  "also write the settled bed as a LAMMPS data file (spheres: stock LAMMPS; ellipsoids: hertzmorph-lmp), "
                  "and FILE.after, the bed after --steps steps (stepped once more for it)");
  add_input_options(bed, paths);
  auto* suite = bench->add_subcommand("suite", "error against run time (Pareto fronts): impacts, narrow phase, geometry, triaxial");
  options.suite_command = suite;
  SuiteOptions& so = options.suite;
  suite->add_option("--out", so.out_dir, "directory for bench.json and the PNG fronts")->capture_default_str();
  suite->add_option("--sections", so.sections, "which sections (impacts narrow geometry triaxial)")->delimiter(',');
  add_field_option(suite, flags, fields, "repeat", so.repeat, "timed repetitions per point; medians are reported")
      ->capture_default_str();
  suite->add_flag("--no-plots", so.no_plots, "skip the PNG figures");
  return bench;
}

int run_bench_command(const Paths& paths, const BenchOptions& options) {
  return with_flag_names(bed_flags(), [&] {
    if (*options.bed_command) return run_bed(paths, options.bed);
    if (*options.suite_command) return run_suite(paths, options.suite);
    return kExitBadInput;
  });
}

}  // namespace hertzmorph::cli
