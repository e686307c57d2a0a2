// The triaxial driver's state: everything a run needs to continue beyond the scene, saved in a
// checkpoint as its "driver" object (checkpoint.hmc) and read back from it.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "experiments/triaxial_history.h"
#include "experiments/triaxial_internal.h"
#include "export/vtu.h"

namespace hertzmorph::experiments::triaxial_detail {

// A preparation stage as it ended.
struct StageRecord {
  std::string name;      // kStageNames
  std::string ended_by;  // equilibrium, porosity, cap
  std::uint64_t steps = 0;
  double unbalanced_force_ratio = 0.0;
  double porosity = 0.0;
  double mean_stress = 0.0;  // Pa, p of the walls
  // Of the interior region one particle length inside the walls (interior_porosity), or of the
  // periodic cell; none in checkpoints written before it (null in JSON).
  std::optional<double> porosity_interior;
};

// The same keys in the checkpoint (nlohmann::json) and in summary.json's "stages" (ordered_json:
// in this order).
template <class BasicJson>
void to_json(BasicJson& j, const StageRecord& s) {
  j = BasicJson{{"name", s.name},
                {"ended_by", s.ended_by},
                {"steps", s.steps},
                {"unbalanced_force_ratio", s.unbalanced_force_ratio},
                {"porosity", s.porosity},
                {"mean_stress", s.mean_stress}};
  // Absent, not null, where there was no interior region (a walled box too small for one): a
  // written null means a non-finite number (the checkpoint fuzzer's invariant).
  if (s.porosity_interior) j["porosity_interior"] = *s.porosity_interior;
}
// Checked: steps a non-negative integer within the budget, every number finite and in its range,
// refusals InputError (NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE's reader checks no range). A JSON
// error (a missing key, a name that is not a string) is left to from_json(DriverState), which
// turns it into an InputError.
void from_json(const nlohmann::json& j, StageRecord& s);

struct DriverState {
  int stage = kCompaction;  // Stage; a checkpoint holds 0-2 (a finished run has none)
  std::uint64_t stage_steps = 0;
  double timestep = 0.0;         // s
  double solid_volume = 0.0;     // m^3, of all bodies
  double mean_diameter = 0.0;    // m, number-weighted equivalent diameter
  double porosity_initial = 0.0;  // of the generated loose packing
  double box_initial = 0.0;      // m, the generated cube's side
  double height0 = 0.0, volume0 = 0.0;  // m, m^3, at the start of shearing
  double closing_speed = 0.0;    // m/s, the rate the height closes at
  double next_output = 0.0;      // axial strain of the next history row
  int next_snapshot = 0;         // 0..kSnapshots
  double wall_time = 0.0;        // s, summed over sessions
  // Running maxima over the shearing: |sigma_3 / confining - 1| (mean of the lateral walls, and
  // the worst single lateral wall), the inertial number, |contact / wall stress - 1|.
  double lateral_error_max = 0.0, lateral_wall_error_max = 0.0, inertial_number_max = 0.0, stress_agreement_max = 0.0;
  std::vector<StageRecord> stages;                // the stages finished so far
  std::vector<TriaxialHistoryRow> rows;           // history.csv
  std::vector<std::pair<double, double>> fabric;  // (axial strain, Delta) at the snapshots
  std::vector<io::PvdEntry> frames;               // vtu/triaxial.pvd
};

// The checkpoint's "driver" object. Its reader is as strict as a new run's checks (a hand-made
// checkpoint with a recomputed checksum must not carry a stage index out of range, a negative step
// count or a non-finite value): every field has its type and range, and each refusal is an
// InputError naming the field, the value and the range (from_json; a JSON error, such as a missing
// key, becomes an InputError too). Hand-written, not NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE: the
// macro's reader checks no range, takes a double for a count and a negative number for an unsigned
// one, and throws nlohmann's exceptions.
void to_json(nlohmann::json& j, const DriverState& d);
void from_json(const nlohmann::json& j, DriverState& d);

}  // namespace hertzmorph::experiments::triaxial_detail
