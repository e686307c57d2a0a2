// The benchmark bed of `harness bench bed`: bodies of one shape settled under gravity in a square
// box with a floor and four side walls (open top), then timed for a number of steps.
//
// Building (once per set of parameters, then cached as a scene state):
//   1. a loose lattice with spacing 1.05 x the bounding diameter, each body turned by a seeded
//      uniform random rotation and shifted by up to 2 % of the spacing;
//   2. fall at 10 g with local damping 0.5 until the pack is nearly still (unbalanced-force ratio
//      below 0.02), then settle at 1 g with local damping 0.7 until the ratio is below 1e-3 or for
//      20,000 steps (spheres without rolling resistance keep rolling slowly in the hollows);
//   3. velocities and spins set to zero.
// The timed run restores that state into a fresh scene (no local damping, the material's dashpots,
// 1 g) and steps it; the cache key holds every input of the build, so a changed input rebuilds.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "experiments/config_fields.h"
#include "experiments/work_budget.h"
#include "engine/scene.h"

namespace hertzmorph::experiments {

// The checked numbers of a bed and its timing by field name (experiments/config_fields.h).
const ConfigFields& bed_config_fields();

struct BedConfig {
  std::string shape_name = "P3";  // for the output only
  ShapeParameters shape{0.5, 0.25, 0.0063};
  std::size_t particles = 1000;
  double box_width = 0.100;   // m, the side of the square floor
  double timestep = 1.0e-6;   // s, for building and for the timed steps
  std::uint64_t seed = 1;
  Convention convention = Convention::paper;
  std::uint64_t max_settle_steps = 400000;  // of the fall; then the build fails with a diagnosis
  bool progress = true;  // while the bed is built: a progress line with an ETA on stderr
};

// Everything the built bed depends on (the cache key's contents).
nlohmann::json bed_key(const BedConfig& config, const Material& material, const std::string& model_name);

struct BedBuildReport {
  std::uint64_t fall_steps = 0, settle_steps = 0;
  double unbalanced_force_ratio = 0.0;
  double height = 0.0;  // m, the highest body's top
  double seconds = 0.0;  // wall time of the build
};

// Builds the settled bed in `scene` (which must be empty). Throws InputError for bad parameters
// (named, with their valid ranges) and EngineError when the bed does not settle.
BedBuildReport build_bed(engine::Scene& scene, const BedConfig& config);

// A bed's state into `scene`: beds are built on a reference kernel (batch), so that every kernel is
// timed from the same bed; the scene is left on that kernel (its settings.kernel), to be changed
// after (Scene::select_kernel, or settings.kernel before the next step).
void restore_bed(engine::Scene& scene, const nlohmann::json& state);

// The bed's state from the cache directory, building and storing it (atomically) when it is absent
// or was built from other inputs. `built` tells which happened.
nlohmann::json cached_bed_state(const plugin::ContactModelMechanical& prototype, const Material& material,
                                const BedConfig& config, const std::string& cache_directory, bool& built,
                                BedBuildReport& report);

struct BedTiming {
  std::size_t particles = 0;
  std::size_t contacts = 0, body_contacts = 0, wall_contacts = 0;  // active, at the end of the run
  std::vector<double> seconds;  // wall time of each repetition's stepping loop
  double median_seconds = 0.0;
  double particle_steps_per_second = 0.0;  // particles x steps / median_seconds
  std::uint64_t neighbour_list_rebuilds = 0;  // of the last repetition
  double max_speed = 0.0;  // m/s, largest body speed at the end of the last repetition
  // Each stage's wall seconds (medians over the repetitions) and the contact updates of a repetition
  // (contacts staged, summed over its steps): the stage costs per contact.
  engine::Scene::StageSeconds stage_seconds;
  std::uint64_t contact_updates = 0;
};

// The work of `bench bed` (experiments/work_budget.h): the build's fall and settling at their caps
// (a cached bed costs less) and `repeat` timings of `steps` steps, plus one more run of them for a
// LAMMPS export's after-state. Past kMaxTotalBodySteps it is refused unless `exceed_budget`, with the
// estimate and the step count that would fit (a FieldMessageError naming particles and steps).
WorkEstimate bed_work(const BedConfig& config, std::uint64_t steps, int repeat, bool export_after);
void check_bed_work(const BedConfig& config, std::uint64_t steps, int repeat, bool export_after, bool exceed_budget);

// Restores `state` into a fresh scene `repeat` times and times `steps` steps of each.
BedTiming time_bed(const plugin::ContactModelMechanical& prototype, const Material& material,
                   const BedConfig& config, const nlohmann::json& state, std::uint64_t steps, int repeat,
                   const engine::SceneSettings& settings);

}  // namespace hertzmorph::experiments
