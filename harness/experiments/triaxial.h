// `harness triaxial`: drained triaxial compression of an ellipsoid assembly (Section 4 of the
// article) with the engine and the loaded plugin, and the sample-scale analysis.
//
// Stages (docs/validation.md):
//   generation   random loose packing in a cube (experiments/random_pack.h), solid fraction 0.2;
//   compaction   six frictionless servo walls bring the isotropic stress to the confining stress,
//                particle friction = the generation friction (0.1), local damping on; ends at
//                equilibrium (unbalanced-force ratio below the threshold, every wall within
//                0.5 % of the target) or when the porosity reaches the target;
//   isotropic    particle friction raised to the shearing value (0.3); held at the confining
//                stress until equilibrium again;
//   shearing     top and bottom walls approach at a constant speed, lateral walls servo-held at
//                the confining stress, to the final axial strain.
// Each stage has a step cap; a stage that ends on its cap says so in the summary (not an error).
#pragma once

#include <atomic>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "engine/contact_kernel.h"
#include "io/progress.h"
#include "experiments/config_fields.h"
#include "experiments/random_pack.h"
#include "experiments/work_budget.h"
#include "hertzmorph/contact_model_mechanical.h"
#include "hertzmorph/force_law.h"
#include "io/inputs.h"

namespace hertzmorph::experiments {

enum class TriaxialScale { quick, paper };
enum class LoadingControl { inertial_number, strain_rate, wall_speed };
// How the sample is confined: six servo walls (the article's box), or a stress-controlled periodic
// cell (issue 13: no walls, the cell's strain rates servoed on the contacts' Love-Weber stress).
enum class TriaxialBoundary { walls, periodic };

// Their names in the configuration JSON (triaxial_config_json). Reading a name that is not in a
// table gives its first entry (nlohmann's rule; the reader before these tables did the same:
// anything but "paper" is quick; triaxial_config_from_json checks that "loading" is a string). The
// inertial-number control is written "loading_value" (sic): runs and campaigns on disk carry it.
NLOHMANN_JSON_SERIALIZE_ENUM(TriaxialScale, {{TriaxialScale::quick, "quick"}, {TriaxialScale::paper, "paper"}})
NLOHMANN_JSON_SERIALIZE_ENUM(LoadingControl, {{LoadingControl::inertial_number, "loading_value"},
                                              {LoadingControl::strain_rate, "strain_rate"},
                                              {LoadingControl::wall_speed, "wall_speed"}})
NLOHMANN_JSON_SERIALIZE_ENUM(TriaxialBoundary, {{TriaxialBoundary::walls, "walls"}, {TriaxialBoundary::periodic, "periodic"}})

struct TriaxialConfig {
  std::string sample = "Shape3";        // a name from shapes.json, "custom" or a mix's name
  std::vector<ParticleKind> kinds;      // what the sample is made of
  TriaxialScale scale = TriaxialScale::quick;
  std::size_t particles = 0;            // 0: 500 (quick) or what fills the paper cell when jammed (paper)
  double paper_box = 0.070;             // m, the article's cell (a cube)
  std::uint64_t seed = 1;
  Material material;                // Table 1; its friction is the shearing friction
  Convention convention = Convention::paper;
  int clump_spheres = 0;                // > 0: bodies are bubble-packed clumps of this many pebbles
  double generation_friction = 0.1;
  double confining_pressure = 4.0e5;    // Pa
  double target_porosity = 0.25;
  double initial_solid_fraction = 0.2;  // of the loose random packing
  LoadingControl loading = LoadingControl::inertial_number;
  double loading_value = 5.0e-4;        // I, or 1/s, or m/s (the rate the height closes at)
  double final_axial_strain = 0.25;
  double output_interval = 0.0025;      // axial strain between history rows while shearing
  double equilibrium_ratio = 1.0e-5;    // unbalanced-force ratio that ends a preparation stage
  std::uint64_t max_stage_steps = 0;    // per preparation stage; 0: 40,000 (quick) or 150,000 (paper)
  double preparation_local_damping = 0.7;
  double shearing_local_damping = 0.0;
  double timestep_safety = 0.3;         // dt = this x the Rayleigh estimate with the off-centre factor
  double timestep = 0.0;                // s; 0: automatic
  double servo_gain = 0.5;
  // periodic (the default: the article's periodic domain, no wall layers) or walls (six servo
  // walls). Saved as "boundary"; a configuration or checkpoint without the key (from before the
  // periodic cell) reads as walls, the only boundary there was.
  TriaxialBoundary boundary = TriaxialBoundary::periodic;
  // Output.
  std::string out_dir = "triaxial";
  bool vtu = true;
  bool plots = true;
  bool progress = true;
  // Told the progress as the run goes, shown or not (Python's callback, which also polls for
  // Ctrl-C); called from the run's thread. Not saved.
  io::ProgressListener progress_listener;
  double checkpoint_interval = 300.0;   // s of wall time between checkpoints (<= 0: only on interrupt)
  // > 0: at this step the run writes a checkpoint and returns as if interrupted (to split a long
  // run across batch jobs, and for the bit-for-bit resume test). Not saved: a resumed run goes on.
  std::uint64_t stop_at_step = 0;
  // Engine threads, 0: every core (results do not depend on it). Not saved: a resumed run takes its own.
  int threads = 0;
  // The contact-law path (engine/contact_kernel.h; results do not depend on it). Not saved either.
  engine::ContactKernel kernel = engine::kDefaultKernel;
  // Past the work budgets (experiments/work_budget.h: body-steps, history rows, checkpoint bytes),
  // asked for explicitly (--exceed-budget). Not saved: the budgets are checked before a new run.
  bool exceed_budget = false;
  // A sample that did not reach the confining pressure, or whose servo let the lateral stress stray
  // past its bound while shearing, ends the run with exit 1 (RunError) and a diagnosis instead of
  // results; false (--accept-unconfined) finishes it with warnings. Saved as "check_confinement"
  // (a configuration without it, from before the check, reads as true).
  bool check_confinement = true;
  // The loaded plugin's identity (host::PluginIdentity::to_json: path, name, version, hash), or
  // null. Recorded in the checkpoint and the summary; a resume with another plugin is refused.
  nlohmann::json plugin;
};

// Results that mean nothing end the run (RunError) unless TriaxialConfig::check_confinement is off:
// the mean stress at the end of the isotropic stage further than this from the confining pressure
// (a sample that never reached it: --confining-pressure 1 Pa gave p = -2.4e-5 kPa and M = -0.111),
inline constexpr double kConfinementTolerance = 0.05;
// and the lateral stress straying further than this from it while shearing (lateral_stress_error_max;
// every documented run stays within 2 %: docs/validation.md).
inline constexpr double kServoErrorBound = 0.10;

// The sample definitions the article uses (shapes.json names) and a mix file's contents become
// kinds; these check the numbers and name the parameter on error (hertzmorph::InputError; a number
// of the configuration out of its range or beyond the step budget: ConfigFieldError, by the field
// names of triaxial_config_fields(), which are the keys of triaxial_config_json).
const ConfigFields& triaxial_config_fields();
// new_run: also what only a run about to be generated must meet (a periodic cell large enough for
// its particles, check_periodic_size); a configuration read back from a checkpoint is not held to
// rules added after it was written.
void check_triaxial_config(const TriaxialConfig& config, bool new_run = true);

// A timestep read from a checkpoint (`field` names it in messages), checked as a run's own would
// be: at most the critical timestep of every particle kind (the Rayleigh estimate), and small
// enough steps that the run fits its step budget. InputError naming the field otherwise (a
// checkpoint with 1e-300 s ran on into "contact force 1e293").
void check_restored_timestep(const TriaxialConfig& config, double timestep, const std::string& field);
// The number of bodies a new run of this configuration generates: `particles` when set, else 500
// (quick) or what fills paper_box^3 once jammed at porosity 0.36 (paper).
std::size_t triaxial_particle_count(const TriaxialConfig& config);
// What a new run of this configuration will cost (experiments/work_budget.h), before any work.
WorkEstimate triaxial_work(const TriaxialConfig& config);
nlohmann::ordered_json triaxial_config_json(const TriaxialConfig& config);
TriaxialConfig triaxial_config_from_json(const nlohmann::json& j);

// A mix file: {"name": "...", "particles": [{"shape": "P3", "number_fraction": 0.5},
//   {"aspect_ratio": 0.5, "sphericity": 0.25, "equivalent_diameter": 0.005, "number_fraction": 0.5}]}
std::vector<ParticleKind> load_mix(const std::string& path, const io::ShapeLibrary& shapes, std::string& name);

struct TriaxialOutcome {
  bool completed = false;    // reached the final strain (false: interrupted, checkpoint written)
  std::string out_dir;
  nlohmann::ordered_json summary;  // when completed
};

// resume_triaxial's `kernel`: nullopt continues under the kernel the checkpoint was written with
// (fast, or batch for a reference state); a kernel of the other family is refused by name.
// Runs (or, with resume = true, continues from out_dir/checkpoint.hmc) a triaxial test, writing
// history.csv, summary.json, contacts_*.csv, VTU snapshots and figures into config.out_dir.
// `interrupt` is polled every step: when set, a checkpoint is written and the run returns.
TriaxialOutcome run_triaxial(const plugin::ContactModelMechanical& prototype, const TriaxialConfig& config,
                             const std::atomic<bool>* interrupt = nullptr);
TriaxialOutcome resume_triaxial(const plugin::ContactModelMechanical& prototype, const std::string& out_dir,
                                const std::atomic<bool>* interrupt = nullptr, std::uint64_t stop_at_step = 0,
                                bool progress = true, int threads = 0, const nlohmann::json& plugin = nullptr,
                                std::optional<engine::ContactKernel> kernel = std::nullopt,
                                io::ProgressListener progress_listener = {});

}  // namespace hertzmorph::experiments
