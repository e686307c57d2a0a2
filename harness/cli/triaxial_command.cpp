#include "cli/triaxial_command.h"

#include <atomic>
#include <csignal>
#include <filesystem>
#include <fmt/format.h>
#include <iostream>

#include "experiments/campaign.h"
#include "experiments/triaxial.h"
#include "geometry/clump.h"
#include "hertzmorph/input_error.h"
#include "host/plugin_library.h"
#include "io/inputs.h"
#include "io/plot_script.h"
#include "io/run_directory.h"
#include "io/stop.h"

namespace hertzmorph::cli {
namespace {


void print_summary(const nlohmann::ordered_json& s, const std::string& out_dir) {
  const auto& sample = s["sample"];
  fmt::print("triaxial {}: {} particles, seed {}, box {:.4g} x {:.4g} x {:.4g} mm at the start of shearing\n",
             sample["name"].get<std::string>(), sample["particles"].get<std::size_t>(), sample["seed"].get<std::uint64_t>(),
             1e3 * sample["box"][0].get<double>(), 1e3 * sample["box"][1].get<double>(), 1e3 * sample["box"][2].get<double>());
  fmt::print("  porosity: generated {:.4f}, compacted {:.4f} (target {:.2f}{}), at shearing {:.4f}\n",
             sample["porosity_generation"].get<double>(), sample["porosity_after_compaction"].get<double>(),
             sample["porosity_target"].get<double>(), sample["porosity_target_reached"].get<bool>() ? ", reached" : ", not reached",
             sample["porosity_initial"].get<double>());
  if (sample["boundary"] == "walls") {
    auto shown = [](const nlohmann::ordered_json& v) { return v.is_null() ? std::string("-") : fmt::format("{:.4f}", v.get<double>()); };
    fmt::print("  porosity one particle length inside the walls: {} at shearing, {} at the end (whole box {:.4f})\n",
               shown(sample["porosity_interior_initial"]), shown(sample["porosity_interior_final"]),
               sample["porosity_final"].get<double>());
  }
  for (const auto& stage : s["stages"])
    fmt::print("  {:<11} {:>7} steps, ended by {:<11} unbalanced ratio {:.2e}, p {:.4g} kPa\n",
               stage["name"].get<std::string>(), stage["steps"].get<std::uint64_t>(), stage["ended_by"].get<std::string>(),
               stage["unbalanced_force_ratio"].get<double>(), stage["mean_stress"].get<double>() / 1e3);
  fmt::print("  peak q {:.4g} kPa at axial strain {:.2f} %\n", s["peak"]["deviatoric_stress"].get<double>() / 1e3,
             100.0 * s["peak"]["axial_strain"].get<double>());
  fmt::print("  critical state ratio M {:.4f} (mean q/p over axial strain {:.0f}-{:.0f} %)\n",
             s["critical_state_ratio"].get<double>(), 100.0 * s["critical_state_window"][0].get<double>(),
             100.0 * s["critical_state_window"][1].get<double>());
  const auto& critical = s["critical_state"];
  fmt::print("  over that window d(q/p)/d eps_a {:.3g}, d eps_v/d eps_a {:.3g}: {}\n",
             critical["stress_ratio_slope"].get<double>(), critical["volumetric_strain_slope"].get<double>(),
             critical["levelled"].get<bool>() ? "levelled off (a critical state)"
                                              : "not levelled off (shear further: a larger --strain, up to 0.5)");
  fmt::print("  K_mor (Eq 33) {:.3f}, strong contacts {:.1f} %, mean normal contact force {:.4g} N\n",
             s["stress_concentration_factor"].get<double>(), 100.0 * s["strong_contact_fraction"].get<double>(),
             s["mean_contact_force"].get<double>());
  std::string fabric;
  for (const auto& f : s["fabric_anisotropy"])
    fabric += fmt::format(" {:.0f}%: {:.4f}", 100.0 * f["axial_strain"].get<double>(), f["value"].get<double>());
  fmt::print("  fabric anisotropy (Eq 29){}\n", fabric);
  if (s["lateral_wall_stress_error_max"].is_null())  // a periodic cell: no walls
    fmt::print("  sigma_11, sigma_22 error max {:.3f} % (periodic cell), inertial number max {:.3g}\n",
               100.0 * s["lateral_stress_error_max"].get<double>(), s["inertial_number_max"].get<double>());
  else
    fmt::print("  sigma_3 error max {:.3f} % (worst single wall {:.3f} %), wall - contact stress difference max {:.3f} %, "
               "inertial number max {:.3g}\n",
               100.0 * s["lateral_stress_error_max"].get<double>(), 100.0 * s["lateral_wall_stress_error_max"].get<double>(),
               100.0 * s["wall_contact_stress_difference_max"].get<double>(), s["inertial_number_max"].get<double>());
  fmt::print("  dt {:.4g} s, {} steps, {:.4g} s simulated, wall time {:.1f} s\n", s["timestep"].get<double>(),
             s["steps"].get<std::uint64_t>(), s["simulated_time"].get<double>(), s["wall_time"].get<double>());
  fmt::print("wrote {}/summary.json, history.csv, contacts_start.csv, contacts_end.csv\n", out_dir);
}

// The two flags of a triaxial run that go past a refusal, on `triaxial` and on `campaign` (which
// passes them to its runs).
void add_budget_flags(CLI::App* command, bool& exceed_budget, bool& accept_unconfined) {
  command->add_flag("--exceed-budget", exceed_budget,
                    "run even past the work budgets (bodies x steps, history rows, checkpoint bytes: docs/reliability.md)");
  command->add_flag("--accept-unconfined", accept_unconfined,
                    "finish with warnings when the sample does not reach the confining pressure or the servo error "
                    "passes its bound (else exit 1 with a diagnosis)");
}


}  // namespace

CLI::App* add_triaxial_command(CLI::App& app, TriaxialOptions& o, Paths& paths) {
  auto* t = app.add_subcommand("triaxial", "drained triaxial compression of an ellipsoid assembly (Section 4)");
  o.sample_option = t->add_option("--sample", o.sample, "sample from data/shapes.json (Shape1-5, Size1-5, P1-P5, ...)")
                        ->capture_default_str();
  add_ranged_option(t, "--omega", o.omega, aspect_ratio_range(), "custom particle: aspect ratio");
  add_ranged_option(t, "--sphericity", o.sphericity, sphericity_index_range(), "custom particle: sphericity index S = ab/c^2");
  add_ranged_option(t, "--de", o.diameter, equivalent_diameter_range(), "custom particle: equivalent diameter");
  t->add_option("--mix", o.mix, "a mix of particles: JSON file {name, particles: [{shape | aspect_ratio, sphericity, "
                                 "equivalent_diameter; number_fraction}]}");
  t->add_option("--scale", o.scale, "quick: 500 particles; paper: what fills the article's 70 mm cell when jammed (porosity 0.36)")
      ->check(CLI::IsMember({"quick", "paper"}))
      ->capture_default_str();
  t->add_option("--boundary", o.boundary,
                "periodic: a stress-controlled periodic cell, no walls (the article's domain); walls: six servo walls")
      ->check(CLI::IsMember({"walls", "periodic"}))
      ->capture_default_str();
  const FlagTable& flags = triaxial_flags();
  const experiments::ConfigFields& fields = experiments::triaxial_config_fields();
  add_field_option(t, flags, fields, "particles", o.particles, "number of particles (0: from the scale)")->capture_default_str();
  t->add_option("--seed", o.seed, "random seed of the sample")->capture_default_str();
  o.out_option = t->add_option("--out", o.out_dir, "output directory (default: triaxial_<sample>); it must not hold another run");
  t->add_flag("--overwrite", o.overwrite, "replace the run already in --out (its files are removed first)");
  add_convention_option(t, o.convention);
  o.kernel_option = add_kernel_option(t, o.kernel);
  t->add_option("--geometry", o.geometry, "exact ellipsoids or bubble-packed clumps (the article's PFC way)")
      ->check(CLI::IsMember({"exact", "clump"}))
      ->capture_default_str();
  add_field_option(t, flags, fields, "clump_spheres", o.spheres, "pebbles per clump (--geometry clump)")->capture_default_str();
  add_field_option(t, flags, fields, "confining_pressure", o.confining_pressure, "confining stress")->capture_default_str();
  add_field_option(t, flags, fields, "generation_friction", o.prep_friction,
                   "particle friction while compacting (0: the densest jammed sample; the article: 0.1); then the "
                   "material's for the isotropic stage and shearing")
      ->capture_default_str();
  o.target_porosity_option =
      add_field_option(t, flags, fields, "target_porosity", o.target_porosity,
                       "compaction target (default: the sample's; reported if not reached)")
          ->capture_default_str();
  add_field_option(t, flags, fields, "final_axial_strain", o.final_strain, "final axial strain")->capture_default_str();
  auto* inertial = add_field_option(t, flags, fields, "inertial_number", o.inertial_number,
                                    "loading: inertial number I = rate D_e sqrt(rho/p) (default 5e-4)");
  auto* rate = add_field_option(t, flags, fields, "strain_rate", o.strain_rate, "loading: initial axial strain rate");
  auto* speed = add_field_option(t, flags, fields, "wall_speed", o.wall_speed,
                                 "loading: closing speed of the platens (the article: 0.002 m/s)");
  inertial->excludes(rate)->excludes(speed);
  rate->excludes(speed);
  add_field_option(t, flags, fields, "output_interval", o.output_interval, "axial strain between history rows")
      ->capture_default_str();
  add_field_option(t, flags, fields, "equilibrium_ratio", o.equilibrium_ratio,
                   "unbalanced-force ratio that ends a preparation stage")
      ->capture_default_str();
  add_field_option(t, flags, fields, "max_stage_steps", o.max_stage_steps,
                   "step cap per preparation stage (0: 40,000 quick, 150,000 paper)")
      ->capture_default_str();
  add_field_option(t, flags, fields, "shearing_local_damping", o.shearing_local_damping,
                   "Cundall local damping while shearing")
      ->capture_default_str();
  add_field_option(t, flags, fields, "timestep", o.timestep, "timestep (0: 0.3 x the Rayleigh estimate)")->capture_default_str();
  add_field_option(t, flags, fields, "checkpoint_interval", o.checkpoint_interval, "wall time between checkpoints")
      ->capture_default_str();
  t->add_option("--stop-at-step", o.stop_at_step, "write a checkpoint at this step and stop (exit 130), to split a run")
      ->capture_default_str();
  o.resume_option =
      t->add_option("--resume", o.resume, "continue the run in this directory from its checkpoint (other options ignored)");
  add_budget_flags(t, o.exceed_budget, o.accept_unconfined);
  t->add_flag("--no-vtu", o.no_vtu, "skip the VTU snapshots");
  t->add_flag("--no-plots", o.no_plots, "skip the PNG figures");
  t->add_flag("--no-progress", o.no_progress, "no progress line on stderr");
  add_field_option(t, flags, fields, "threads", o.threads, "engine threads, 0: automatic (every core, at most one per 256 bodies; results do not depend on it)")->capture_default_str();
  add_input_options(t, paths);
  return t;
}

namespace {


int run_triaxial(const Paths& paths, const TriaxialOptions& o);

}  // namespace

int run_triaxial_command(const Paths& paths, const TriaxialOptions& o) {
  return with_flag_names(triaxial_flags(), [&] { return run_triaxial(paths, o); });
}

namespace {

int run_triaxial(const Paths& paths, const TriaxialOptions& o) {
  io::enable_cooperative_stop();  // from here a signal is honoured with a checkpoint (io/stop.h)
  const auto library = load_plugin(paths);
  const host::ModelPtr prototype = library->create_checked_instance();
  const int threads = o.threads;  // checked when parsed
  experiments::TriaxialOutcome outcome;
  experiments::TriaxialConfig config;
  const bool resuming = o.resume_option != nullptr && o.resume_option->count() > 0;
  if (resuming && o.resume.empty()) throw InputError("--resume: the directory name is empty; give the run's output directory");
  if (o.out_option != nullptr && o.out_option->count() > 0 && o.out_dir.empty())
    throw InputError("--out: the directory name is empty; give a directory");
  io::RunLock lock;  // the run directory's, held until the run ends (io/run_directory.h)
  if (resuming) {
    std::error_code ec;
    if (std::filesystem::is_directory(o.resume, ec)) {
      io::check_writable_directory(o.resume, "--resume");
      lock = io::lock_run_directory(o.resume, "--resume", "a run");  // two processes must not step one run
    }
    outcome = experiments::resume_triaxial(*prototype, o.resume, io::stop_flag(), o.stop_at_step, !o.no_progress,
                                           threads, library->identity().to_json(),
                                           o.kernel_option != nullptr && o.kernel_option->count() > 0
                                               ? std::optional<engine::ContactKernel>(*engine::parse_kernel(o.kernel))
                                               : std::nullopt);
    config.out_dir = o.resume;
  } else {
    config = triaxial_config(paths, o, library->identity().to_json());
    experiments::check_triaxial_config(config);
    lock = io::claim_run_directory(config.out_dir, o.out_dir.empty() ? "the output directory (default of --out)" : "--out",
                            o.overwrite, triaxial_run_files());
    fmt::print("triaxial {}: scale {}, seed {}, convention {}, geometry {}; output in {}\n", config.sample, o.scale,
               config.seed, o.convention, o.geometry, config.out_dir);
    std::fflush(stdout);
    outcome = experiments::run_triaxial(*prototype, config, io::stop_flag());
  }
  if (!outcome.completed) {
    std::cerr << "interrupted: checkpoint written to " << outcome.out_dir << "/checkpoint.hmc; continue with 'harness "
              << "triaxial --resume " << outcome.out_dir << "'\n";
    return kExitInterrupted;
  }
  print_summary(outcome.summary, outcome.out_dir);
  for (const auto& stage : outcome.summary["stages"]) {
    const double p = stage["mean_stress"].get<double>(), target = outcome.summary["confining_pressure"].get<double>();
    if (stage["ended_by"] == "cap" && std::abs(p / target - 1.0) > 0.01)
      std::cerr << fmt::format("warning: the {} stage ended on its step cap at p = {:.4g} kPa, not the confining {:.4g} kPa; "
                               "raise --max-stage-steps\n",
                               stage["name"].get<std::string>(), p / 1e3, target / 1e3);
  }
  const double lateral = outcome.summary["lateral_stress_error_max"].get<double>();
  if (lateral > experiments::kServoErrorBound)  // only with --accept-unconfined: else the run stopped
    std::cerr << fmt::format("warning: the lateral stress strayed {:.3g} % from the confining pressure while shearing "
                             "(bound {:.0f} %): q, p and M are not those of a confined sample\n",
                             100.0 * lateral, 100.0 * experiments::kServoErrorBound);
  const double inertial = outcome.summary["inertial_number_max"].get<double>();
  if (inertial > 1e-3)
    std::cerr << fmt::format("warning: the inertial number reached {:.3g} > 1e-3: the shearing was not quasi-static\n",
                             inertial);
  if (outcome.summary["inputs"]["plots"].get<bool>() &&
      !io::run_plot_script("plot_triaxial.py", {outcome.out_dir}, false))
    std::cerr << "warning: figures not made (needs python3 with matplotlib and scripts/plot_triaxial.py)\n";
  return 0;
}

}  // namespace

// The campaign's options: its own fields and those it passes to every run.
const FlagTable& campaign_flags() {
  static const FlagTable flags = {{"replicates", "--replicates"},     {"jobs", "--jobs"},
                                  {"particles", "--particles"},       {"final_axial_strain", "--strain"},
                                  {"clump_spheres", "--spheres"},     {"max_stage_steps", "--max-stage-steps"},
                                  {"generation_friction", "--prep-friction"}, {"threads", "--threads"},
                                  {"exceed_budget", "--exceed-budget"},       {"check_confinement", "--accept-unconfined"}};
  return flags;
}

CLI::App* add_campaign_command(CLI::App& app, CampaignOptions& o, Paths& paths) {
  auto* c = app.add_subcommand("campaign", "Shape1-5 and Size1-5 triaxial tests with replicates, against the article");
  const FlagTable& flags = campaign_flags();
  const experiments::ConfigFields& own = experiments::campaign_config_fields();
  const experiments::ConfigFields& run = experiments::triaxial_config_fields();
  c->add_option("--scale", o.scale, "quick or paper")->check(CLI::IsMember({"quick", "paper"}))->capture_default_str();
  add_field_option(c, flags, own, "replicates", o.replicates, "independent samples per sample name")->capture_default_str();
  add_field_option(c, flags, own, "jobs", o.jobs, "runs at once (0: one per core)")->capture_default_str();
  c->add_option("--seed", o.seed, "base seed; each run's seed is derived from it, the sample and the replicate")
      ->capture_default_str();
  c->add_option("--out", o.out_dir, "output directory")->capture_default_str();
  add_convention_option(c, o.convention);
  add_kernel_option(c, o.kernel);
  c->add_option("--geometry", o.geometry, "exact or clump")->check(CLI::IsMember({"exact", "clump"}))->capture_default_str();
  add_field_option(c, flags, run, "clump_spheres", o.spheres, "pebbles per clump")->capture_default_str();
  c->add_option("--clump-ridge-angle", o.clump_ridge_angle,
                "degrees, 0 < angle < 180: each sample's clumps get the fewest pebbles whose neighbours meet at a ridge "
                "of at least this angle (PFC's bubble-pack smoothness; replaces --spheres; 0: use --spheres)")
      ->capture_default_str();
  add_field_option(c, flags, run, "final_axial_strain", o.final_strain, "final axial strain")->capture_default_str();
  add_field_option(c, flags, run, "particles", o.particles, "particles per sample (0: from the scale)")->capture_default_str();
  add_field_option(c, flags, run, "max_stage_steps", o.max_stage_steps, "step cap per preparation stage (0: the scale's)")
      ->capture_default_str();
  c->add_option("--boundary", o.boundary, "periodic (a stress-controlled periodic cell) or walls (six servo walls)")
      ->check(CLI::IsMember({"walls", "periodic"}))
      ->capture_default_str();
  add_field_option(c, flags, run, "generation_friction", o.prep_friction,
                   "particle friction while compacting (0: the densest samples; the article: 0.1)")
      ->capture_default_str();
  add_field_option(c, flags, run, "threads", o.threads, "engine threads of each run (0: the cores shared among the runs at once)")
      ->capture_default_str();
  c->add_option("--samples", o.samples, "run only these samples (comma-separated, e.g. Shape1,Shape5; default all ten)")
      ->delimiter(',');
  add_budget_flags(c, o.exceed_budget, o.accept_unconfined);
  c->add_flag("--no-plots", o.no_plots, "skip the PNG figures");
  c->add_flag("--report-only", o.report_only, "run nothing: the table and figures from the runs already in --out");
  add_input_options(c, paths);
  return c;
}

namespace {

int run_campaign(const Paths& paths, const CampaignOptions& o, const char* self) {
  io::enable_cooperative_stop();  // a signal stops the campaign after its runs checkpointed
  experiments::CampaignConfig config;
  config.scale = o.scale;
  config.replicates = static_cast<int>(experiments::require_field(experiments::campaign_config_fields(), "replicates", o.replicates));
  config.jobs = static_cast<int>(experiments::require_field(experiments::campaign_config_fields(), "jobs", o.jobs));
  config.seed = o.seed;
  config.out_dir = o.out_dir;
  config.convention = o.convention;
  config.kernel = o.kernel;
  config.clump_spheres = o.geometry == "clump" ? o.spheres : 0;
  if (o.clump_ridge_angle != 0.0) {
    require("--clump-ridge-angle", o.clump_ridge_angle, open_open(0.0, 180.0, "degrees"));
    if (o.geometry != "clump") throw InputError("--clump-ridge-angle needs --geometry clump");
    config.clump_ridge_angle = o.clump_ridge_angle;
  }
  config.final_axial_strain = o.final_strain;
  config.max_stage_steps = o.max_stage_steps;
  config.particles = o.particles;
  config.threads = o.threads;
  config.boundary = o.boundary;
  config.prep_friction = o.prep_friction;
  config.exceed_budget = o.exceed_budget;
  config.accept_unconfined = o.accept_unconfined;
  experiments::check_campaign_samples(o.samples);
  config.samples = o.samples;
  config.harness = self;
  config.paths = {paths.model, paths.shapes, paths.material};
  // Everything a run will be given is checked before the first one starts: the library, the
  // material, the plugin and each sample's configuration (ranges and step budget).
  const io::ShapeLibrary shapes = load_library(paths);
  const Material material = load_material(paths);
  if (!o.report_only) (void)load_plugin(paths)->create_checked_instance();
  struct {
    int runs = 0;
    double body_steps = 0.0, checkpoint_bytes = 0.0;
  } total;
  for (std::size_t k = 0; k < experiments::campaign_samples().size(); ++k) {
    const std::string& name = experiments::campaign_samples()[k];
    if (!experiments::campaign_selects(config, name)) continue;  // not run: not checked
    const io::SampleDefinition* sample = shapes.find_sample(name);
    if (sample == nullptr) throw InputError("the shape library has no sample '" + name + "'");
    experiments::TriaxialConfig run = library_sample_config(shapes, name, "campaign sample");
    run.scale = o.scale == "paper" ? experiments::TriaxialScale::paper : experiments::TriaxialScale::quick;
    run.particles = config.particles;
    run.seed = experiments::campaign_seed(config.seed, k, 0);
    run.material = material;
    run.convention = *parse_convention(config.convention);
    if (config.clump_ridge_angle > 0.0)  // the same count for every size of a shape: the angle is scale-free
      config.clump_spheres_of[name] =
          geometry::pebbles_for_ridge_angle(semi_axes_eq5(run.kinds.at(0).shape), config.clump_ridge_angle);
    run.clump_spheres = experiments::sample_clump_spheres(config, name);
    run.final_axial_strain = config.final_axial_strain;
    run.max_stage_steps = config.max_stage_steps;
    run.boundary = config.boundary == "walls" ? experiments::TriaxialBoundary::walls : experiments::TriaxialBoundary::periodic;
    run.generation_friction = config.prep_friction;
    run.exceed_budget = config.exceed_budget;
    run.check_confinement = !config.accept_unconfined;
    experiments::check_triaxial_config(run);
    const experiments::WorkEstimate work = experiments::triaxial_work(run);
    // A sample defined exactly as an earlier one (Size3 = Shape3) shares its runs.
    for (std::size_t j = 0; j < k; ++j) {
      if (!experiments::campaign_selects(config, experiments::campaign_samples()[j])) continue;  // not run
      const io::SampleDefinition* earlier = shapes.find_sample(experiments::campaign_samples()[j]);
      const ShapeParameters a = shapes.find(sample->particle), b = shapes.find(earlier->particle);
      if (a.aspect_ratio == b.aspect_ratio && a.sphericity_index == b.sphericity_index &&
          a.equivalent_diameter == b.equivalent_diameter && sample->box == earlier->box &&
          sample->porosity_target == earlier->porosity_target) {
        config.same_as[name] = experiments::campaign_samples()[j];
        break;
      }
    }
    if (config.same_as.count(name) > 0) continue;  // its runs are the earlier sample's
    total.runs += config.replicates;
    total.body_steps += config.replicates * work.body_steps();
    total.checkpoint_bytes += config.replicates * work.checkpoint_bytes;
  }
  // The campaign's total work (experiments/work_budget.h), printed before anything runs.
  if (!o.report_only) {
    fmt::print("campaign: {} run{}, about {} body-steps in all (the budget of a campaign: {}); a checkpoint of each about {} bytes together\n",
               total.runs, total.runs == 1 ? "" : "s", experiments::format_amount(total.body_steps), experiments::format_amount(experiments::kMaxTotalBodySteps),
               experiments::format_amount(total.checkpoint_bytes));
    std::fflush(stdout);
    if (!(total.body_steps <= experiments::kMaxTotalBodySteps) && !config.exceed_budget)
      throw experiments::FieldMessageError(fmt::format(
          "campaign: {} runs would take about {} body-steps together, beyond the budget of {} for a campaign "
          "(docs/reliability.md); run fewer (@{{replicates}}, --samples) or smaller ones (@{{particles}}, --scale quick), "
          "or give @{{exceed_budget}} to run it anyway",
          total.runs, experiments::format_amount(total.body_steps), experiments::format_amount(experiments::kMaxTotalBodySteps)));
  }
  // The campaign's directory belongs to one live campaign (io/run_directory.h): a second one into it
  // is refused before it writes anything; the lock is held until the report is written.
  io::check_writable_directory(config.out_dir, "campaign --out");
  const io::RunLock lock = io::lock_run_directory(config.out_dir, "campaign --out", "a campaign");
  const experiments::CampaignReport report =
      o.report_only ? experiments::campaign_report(config) : experiments::run_campaign(config);
  if (report.interrupted) {
    std::cerr << "campaign interrupted by " << io::stop_signal_name() << ": the running runs wrote their checkpoints; "
              << "run the same command again to continue\n";
    return kExitInterrupted;
  }
  std::cout << report.markdown;
  fmt::print("wrote {}/campaign.md and campaign.json ({} of {} runs completed)\n", config.out_dir, report.completed,
             report.runs);
  if (!o.no_plots && !io::run_plot_script("plot_campaign.py", {config.out_dir}, false))
    std::cerr << "warning: figures not made (needs python3 with matplotlib and scripts/plot_campaign.py)\n";
  return report.completed == report.runs ? 0 : 1;
}

}  // namespace

int run_campaign_command(const Paths& paths, const CampaignOptions& o, const char* self) {
  return with_flag_names(campaign_flags(), [&] { return run_campaign(paths, o, self); });
}

}  // namespace hertzmorph::cli
