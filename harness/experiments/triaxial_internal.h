// The internals of `harness triaxial` that its source files share: the box's wall layout, the
// stages, the run's constants and a few helpers. Not for other code: the API is triaxial.h.
//
// The files: triaxial_config.cpp (the configuration, its JSON and checks, mix files),
// triaxial_history.{h,cpp} (the history row and history.csv), triaxial_state.{h,cpp} (the driver's
// state and its checkpoint JSON), triaxial_run.{h,cpp} (the stages and the run loop),
// triaxial_output.cpp (snapshots, contacts CSVs, summary.json) and triaxial.cpp (run and resume).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "experiments/triaxial.h"

namespace hertzmorph::engine {
class Scene;
struct ContactSample;
}

namespace hertzmorph::experiments {

namespace triaxial_detail {

using Json = nlohmann::json;
using OrderedJson = nlohmann::ordered_json;

// Walls: the six faces of the box, normals into the sample.
enum WallIndex { kXMin = 0, kXMax, kYMin, kYMax, kZMin, kZMax };
// Wall w's normal, pointing into the box: +x, -x, +y, -y, +z, -z for WallIndex 0..5.
inline Eigen::Vector3d wall_normal(int w) { return (w % 2 == 0 ? 1.0 : -1.0) * Eigen::Vector3d::Unit(w / 2); }

enum Stage { kCompaction = 0, kIsotropic = 1, kShearing = 2, kDone = 3 };
inline constexpr const char* kStageNames[] = {"compaction", "isotropic", "shearing", "done"};

// The whole run's step budget: at most this many steps (preparation caps plus shearing).
inline constexpr double kMaxTriaxialSteps = 1e9;
inline constexpr int kSnapshots = 6;               // 0, 5, ..., 25 % axial strain (of the final strain, in sixths)
inline constexpr std::uint64_t kCheckEvery = 100;  // steps between equilibrium checks
inline constexpr std::uint64_t kMinStageSteps = 2000;
inline constexpr std::uint64_t kPreparationRowEvery = 2000;
inline constexpr double kWallTolerance = 5e-3;     // a preparation stage needs every wall within this of the target

// The configuration's name of an enum value (the tables above).
template <class Enum>
std::string json_name(Enum value) {
  return Json(value).get<std::string>();
}

// The box (m) between the opposite walls, each wall's servo area from it (m^2), and the mean
// stress of each pair of walls (Pa, compressive > 0): x, y, z. With a periodic cell (the
// periodic boundary): the cell's lengths, nothing (no walls), and the diagonal of the contacts'
// Love-Weber stress over the cell volume.
Eigen::Vector3d box_size(const engine::Scene& scene);
void update_wall_areas(engine::Scene& scene);
Eigen::Vector3d wall_stresses(const engine::Scene& scene);

// The periodic cell's servo (the periodic boundary; PFC's periodic servo, YADE's
// PeriTriaxController), the cell analogue of the wall servo (engine/walls.h). After each step (the
// rates of the next one, saved with the cell in checkpoints), for each servoed axis k:
//   rate_k = alpha (sigma_kk - sigma_target) / (M_k dt),  clamped to |rate_k| <= max_rate,
// with sigma the contacts' Love-Weber stress (compression > 0) and M_k = (1/V) sum_c k_c (l_c,k n_c,k)^2
// the affine stiffness of sigma_kk against the strain of axis k (a strain d eps_k of the cell maps
// every branch vector affinely and closes contact c by l_k n_k d eps_k), k_c = 3/2 F_n / overlap
// the Hertzian tangent stiffness of the contact. So one step takes the fraction alpha of the error
// off (the bodies are mapped with the cell, the overlaps change at once), the analogue of the
// wall's alpha A / (k_sum dt). Stable for alpha < 1.2 with the cross-coupling of the axes (an
// isotropic fabric's K D^-1 has eigenvalues 2/3 and 5/3); the non-affine relaxation only
// lowers the true stiffness. With no contact on an axis yet (M_k = 0) the cell closes at max_rate.
// sigma includes the normal dashpot forces (the samples do not separate them); their feedback
// through the rate is alpha 2 beta / (omega dt) ~ 0.1 at the default damping ratio 0.02.
struct CellStress {
  Eigen::Matrix3d stress = Eigen::Matrix3d::Zero();       // Pa, Love-Weber, symmetrised, compression > 0
  Eigen::Vector3d stiffness = Eigen::Vector3d::Zero();    // Pa, M_k
};
CellStress cell_stress(const engine::Scene& scene);
// The same with the contact samples in `samples` (its storage reused from step to step).
CellStress cell_stress(const engine::Scene& scene, std::vector<engine::ContactSample>& samples);

// The porosity away from the walls: of the region one particle length (the largest bounding
// diameter of the bodies) inside every wall, sampled on a grid of a quarter of the smallest
// semi-axis (analysis/porosity.h; about 1e-3 of sampling error at 500 bodies); none when the box is
// too small to hold such a region. In a periodic cell, which has no walls, the cell's porosity.
std::optional<double> interior_porosity(const engine::Scene& scene, double solid_volume);

// The porosity the `paper` scale sizes its sample by: the count is what fills the article's cell
// (paper_box, 70 mm) once jammed, (1 - n) L^3 / mean body volume. 0.36 is the random close packing
// of spheres (Scott & Kilgour 1969; our dense Shape1 reaches 0.362); ellipsoids pack denser (dense
// Shape5 0.340), so their cell ends up to about 1 % shorter than 70 mm, and a looser preparation
// (friction 0.1) a few per cent longer. The summary records the cell reached. (The article's
// porosity of 0.25, target_porosity, is below any jammed packing of these shapes: docs/validation.md.)
inline constexpr double kPaperSizingPorosity = 0.36;

// The number of bodies a run generates (the configured one, else the scale's; as a real number
// before rounding for estimates), and the step cap of each preparation stage (the configured one,
// else the scale's).
double default_particle_count(const TriaxialConfig& c, double mean_volume);
std::size_t default_particles(const TriaxialConfig& c, double mean_volume);
std::uint64_t stage_cap(const TriaxialConfig& c);

// The first line of every CSV the run writes: what made it (all inputs are in summary.json).
std::string provenance(const TriaxialConfig& c);

// A finished run's last files: history.csv, then summary.json (whose presence says "finished").
void write_final_files(const std::string& out_dir, const std::string& history, const std::string& summary);

}  // namespace triaxial_detail
}  // namespace hertzmorph::experiments
