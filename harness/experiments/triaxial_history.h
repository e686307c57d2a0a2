// One row of a triaxial run's history (history.csv, and the checkpoint's "rows"): the sample as it
// stands at one step. SI units; stresses and strains compressive > 0; walls: the mean of each
// pair of opposite walls; "contact" stresses: the Love-Weber average over the contacts
// (analysis/micromechanics.h); forces and fabric over the load-bearing body pairs. In a periodic
// cell (the periodic boundary) there are no walls: the "wall" columns hold the contacts'
// Love-Weber stress over the cell volume too, strains and porosity are the cell's, box_* its lengths.
#pragma once

#include <array>
#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace hertzmorph::engine {
class Scene;
}

namespace hertzmorph::experiments::triaxial_detail {

struct DriverState;

struct TriaxialHistoryRow {
  // Counts are held as doubles: the checkpoint stores a row as an array of numbers and its reader
  // accepts any finite value there (what the CSV then prints with {:.10g}).
  double step = 0.0;                       // the scene's step count
  double time = 0.0;                       // s, simulated
  int stage = 0;                           // Stage (triaxial_internal.h): 0 compaction ... 3 done
  double axial_strain = 0.0;               // (H0 - H) / H0 from the start of shearing; 0 before
  double volumetric_strain = 0.0;          // (V0 - V) / V0 from the start of shearing; 0 before
  double sigma_xx_wall = 0.0;              // Pa
  double sigma_yy_wall = 0.0;              // Pa
  double sigma_zz_wall = 0.0;              // Pa
  double sigma1_wall = 0.0;                // Pa, sigma_zz_wall
  double sigma3_wall = 0.0;                // Pa, (sigma_xx_wall + sigma_yy_wall) / 2
  double sigma1_contact = 0.0;             // Pa, zz of the contacts' average stress
  double sigma3_contact = 0.0;             // Pa, (xx + yy) / 2 of it
  double mean_stress = 0.0;                // Pa, p of the walls (Eq 30)
  double deviatoric_stress = 0.0;          // Pa, q of the walls (Eq 31)
  double stress_ratio = 0.0;               // q / p (0 while p <= 0)
  double porosity = 0.0;                   // 1 - solid volume / box volume
  double coordination_number = 0.0;        // 2 pairs / bodies
  double fabric_xx = 0.0;                  // fabric tensor (Eq 27)
  double fabric_yy = 0.0;
  double fabric_zz = 0.0;
  double fabric_xz = 0.0;
  double fabric_anisotropy = 0.0;          // x-z anisotropy (Eqs 28-29)
  double mean_normal_force = 0.0;          // N
  double mean_tangential_force = 0.0;      // N
  double strong_contact_fraction = 0.0;    // share of the pairs with F_n > <F_n>
  double stress_concentration_factor = 0.0;  // K_mor (Eq 33)
  double kinetic_energy = 0.0;             // J
  double unbalanced_force_ratio = 0.0;
  double inertial_number = 0.0;            // I of the shearing (0 before)
  double box_x = 0.0;                      // m
  double box_y = 0.0;                      // m
  double box_z = 0.0;                      // m
  double contacts = 0.0;                   // the load-bearing body pairs
};

// The columns of history.csv and of a checkpoint's row, in this order (the file format).
inline constexpr std::size_t kHistoryColumns = 33;
using HistoryValues = std::array<double, kHistoryColumns>;
const std::array<const char*, kHistoryColumns>& history_column_names();
inline constexpr std::size_t kStageColumn = 2;  // "stage": a stage index, printed by name

// The one place that maps the struct to the column order and back. history_row_from_values
// expects the stage column to hold an index 0-3 (the checkpoint reader checks that first).
HistoryValues history_row_values(const TriaxialHistoryRow& row);
TriaxialHistoryRow history_row_from_values(const HistoryValues& values);

// A checkpoint stores a row as an array of numbers in the column order (the reader, which checks
// each number, is in triaxial_state.cpp).
void to_json(nlohmann::json& j, const TriaxialHistoryRow& row);

// history.csv: the provenance line, the column names, one line per row (the stage by name).
std::string history_csv(const std::vector<TriaxialHistoryRow>& rows, const std::string& provenance);

// One row from the scene as it stands, with the driver's reference state (stage, solid volume,
// height and volume at the start of shearing).
TriaxialHistoryRow measure_history_row(const engine::Scene& scene, const DriverState& driver, double inertial_number);

}  // namespace hertzmorph::experiments::triaxial_detail
