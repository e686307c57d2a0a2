// One triaxial run: the scene, the driver's state and the stages (triaxial.h describes them).
// triaxial_run.cpp makes and restores the sample and runs the stages; triaxial_output.cpp writes
// what the run leaves in its directory.
#pragma once

#include <atomic>
#include <cstddef>
#include <string>
#include <vector>

#include "engine/scene.h"
#include "experiments/triaxial_internal.h"
#include "experiments/triaxial_state.h"
#include "io/progress.h"

namespace hertzmorph::experiments::triaxial_detail {

class TriaxialRun {
 public:
  TriaxialRun(const plugin::ContactModelMechanical& prototype, const TriaxialConfig& config)
      : config_(config), scene_(prototype, config.material, config.convention), progress_(config.progress, config.progress_listener) {}

  // Builds the loose sample (generation) and the walls.
  void generate();
  // Replaces the generated state with a checkpoint's (checked: the driver's state, the six walls
  // in their layout, the bodies, the stage's steps within the scene's).
  void restore(const Json& checkpoint);
  // Runs the stages until the final strain (outputs written, checkpoint removed) or until
  // interrupted or stopped at config.stop_at_step (checkpoint written; not completed).
  TriaxialOutcome run(const std::atomic<bool>* interrupt);
  // Who this run is (io/run_directory.h): what decides its results, without where it is written
  // or how often it checkpoints; the plugin without its path; the number of bodies.
  Json identity() const;
  // Writes run.json (a new run's identity) into the run directory.
  void write_identity() const;
  // The steps the scene has taken (a restored run: the checkpoint's).
  std::uint64_t steps() const { return scene_.steps(); }

 private:
  void begin_stage(int stage);
  void end_stage(const std::string& ended_by);
  bool preparation_done(std::string& why);
  // RunError with a diagnosis when the isotropic stage ended away from the confining pressure, or
  // the servo let the lateral stress stray past kServoErrorBound while shearing (check_confinement).
  void check_confinement_reached();
  void check_servo_error();
  [[noreturn]] void stop_meaningless(const std::string& diagnosis);
  // One shearing step's bookkeeping after the step: the lateral stress errors, a history row when
  // due, the snapshots; ends the run at the final strain.
  void after_shearing_step();
  // The periodic boundary: the cell's strain rates for the coming step, from the forces of the
  // last one (CellStress in triaxial_internal.h: the servoed axes from the stress error, the axial
  // one while shearing at the loading speed). Called after each step and at a stage's start.
  void update_cell_servo();
  void update_cell_servo(const CellStress& stress);  // with the stress already measured
  void record_row();
  double inertial_number() const;
  double axial_strain() const { return (driver_.height0 - box_size(scene_).z()) / driver_.height0; }
  std::string path(const std::string& name) const { return config_.out_dir + "/" + name; }

  // Output (triaxial_output.cpp).
  void snapshot(int index);
  void write_shearing_start_data() const;
  void write_checkpoint();
  void write_outputs(const OrderedJson& summary);  // history.csv and summary.json
  OrderedJson summary() const;

  TriaxialConfig config_;
  engine::Scene scene_;
  DriverState driver_;
  io::Progress progress_;
  std::vector<std::size_t> kind_of_;
  // The cell's contact stress measured after the last step (run), and the samples' storage.
  CellStress step_stress_;
  std::vector<engine::ContactSample> samples_;
};

}  // namespace hertzmorph::experiments::triaxial_detail
