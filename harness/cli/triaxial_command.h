// The command line of `harness triaxial` and `harness campaign`: options, checks, and the run.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "engine/contact_kernel.h"
#include "experiments/triaxial.h"
#include "io/run_directory.h"
#include "cli/common.h"

namespace hertzmorph::cli {

struct TriaxialOptions {
  std::string sample = "Shape3", mix, scale = "quick", out_dir, convention = "paper", geometry = "exact", resume;
  std::string kernel = engine::kernel_name(engine::kDefaultKernel);
  CLI::Option* kernel_option = nullptr;  // given: --resume runs it; else the checkpoint's own kernel
  std::string boundary = "periodic";  // periodic or walls (TriaxialConfig::boundary)
  std::optional<double> omega, sphericity, diameter;
  std::optional<double> inertial_number, strain_rate, wall_speed;
  std::size_t particles = 0;
  std::uint64_t seed = 1;
  int spheres = 20, threads = 0;
  double prep_friction = 0.1, confining_pressure = 4.0e5, target_porosity = 0.25, final_strain = 0.25, output_interval = 0.0025;
  double equilibrium_ratio = 1.0e-5, timestep = 0.0, checkpoint_interval = 300.0, shearing_local_damping = 0.0;
  std::uint64_t max_stage_steps = 0, stop_at_step = 0;
  bool no_vtu = false, no_plots = false, no_progress = false, overwrite = false, exceed_budget = false, accept_unconfined = false;
  CLI::Option* sample_option = nullptr;
  CLI::Option* resume_option = nullptr;
  CLI::Option* out_option = nullptr;
  CLI::Option* target_porosity_option = nullptr;
  // Given without a parser (Python's hertzmorph.triaxial): --sample and --target-porosity were set.
  bool sample_given = false, target_porosity_given = false;
};

struct CampaignOptions {
  std::string scale = "quick", out_dir = "campaign", convention = "paper", geometry = "exact", boundary = "periodic";
  std::string kernel = engine::kernel_name(engine::kDefaultKernel);
  std::vector<std::string> samples;  // empty: all ten
  double prep_friction = 0.1;
  int replicates = 3, jobs = 0, spheres = 20, threads = 0;
  double clump_ridge_angle = 0.0;  // degrees; > 0: each sample's pebble count from it (--geometry clump)
  std::uint64_t seed = 1;
  double final_strain = 0.25;
  std::uint64_t max_stage_steps = 0;
  std::size_t particles = 0;
  bool no_plots = false, report_only = false, exceed_budget = false, accept_unconfined = false;
};

CLI::App* add_triaxial_command(CLI::App& app, TriaxialOptions& options, Paths& paths);

// A new run's configuration from the options (triaxial_options.cpp): the sample (a library sample,
// a mix or a custom particle), the scale and every field, `plugin` the loaded plugin's identity.
// Not checked yet (experiments::check_triaxial_config). InputError names the command's options.
experiments::TriaxialConfig triaxial_config(const Paths& paths, const TriaxialOptions& options,
                                            const nlohmann::json& plugin);
// What a triaxial run writes into its directory (experiments/triaxial_output.cpp,
// scripts/plot_triaxial.py): claimed by io::claim_run_directory.
io::RunFiles triaxial_run_files();
// The options that set a field of the configuration: --help shows each field's range, and errors
// about a field name the option (with_flag_names).
const FlagTable& triaxial_flags();
// A sample of the shape library (a sample definition, or one particle by name) as a configuration
// with every other field at its default; `option` names the input in the error for an unknown one.
experiments::TriaxialConfig library_sample_config(const io::ShapeLibrary& shapes, const std::string& name,
                                                  const char* option);
CLI::App* add_campaign_command(CLI::App& app, CampaignOptions& options, Paths& paths);

// Exit codes as main's: 0 done, 1 a run broke, 2 bad input, 130 interrupted (checkpoint written).
int run_triaxial_command(const Paths& paths, const TriaxialOptions& options);
int run_campaign_command(const Paths& paths, const CampaignOptions& options, const char* self);

}  // namespace hertzmorph::cli
