#include "experiments/triaxial_history.h"

#include <fmt/format.h>
#include <type_traits>

#include "analysis/micromechanics.h"
#include "engine/scene.h"
#include "experiments/triaxial_internal.h"
#include "experiments/triaxial_state.h"

namespace hertzmorph::experiments::triaxial_detail {
namespace {

// Every column once, in the file's order, with its name: the only list of them. column(name,
// value) is called for each; Row is TriaxialHistoryRow, const or not.
template <class Row, class Column>
constexpr void for_each_column(Row& row, Column&& column) {
  column("step", row.step);
  column("time", row.time);
  column("stage", row.stage);
  column("axial_strain", row.axial_strain);
  column("volumetric_strain", row.volumetric_strain);
  column("sigma_xx_wall", row.sigma_xx_wall);
  column("sigma_yy_wall", row.sigma_yy_wall);
  column("sigma_zz_wall", row.sigma_zz_wall);
  column("sigma1_wall", row.sigma1_wall);
  column("sigma3_wall", row.sigma3_wall);
  column("sigma1_contact", row.sigma1_contact);
  column("sigma3_contact", row.sigma3_contact);
  column("mean_stress", row.mean_stress);
  column("deviatoric_stress", row.deviatoric_stress);
  column("stress_ratio", row.stress_ratio);
  column("porosity", row.porosity);
  column("coordination_number", row.coordination_number);
  column("fabric_xx", row.fabric_xx);
  column("fabric_yy", row.fabric_yy);
  column("fabric_zz", row.fabric_zz);
  column("fabric_xz", row.fabric_xz);
  column("fabric_anisotropy", row.fabric_anisotropy);
  column("mean_normal_force", row.mean_normal_force);
  column("mean_tangential_force", row.mean_tangential_force);
  column("strong_contact_fraction", row.strong_contact_fraction);
  column("stress_concentration_factor", row.stress_concentration_factor);
  column("kinetic_energy", row.kinetic_energy);
  column("unbalanced_force_ratio", row.unbalanced_force_ratio);
  column("inertial_number", row.inertial_number);
  column("box_x", row.box_x);
  column("box_y", row.box_y);
  column("box_z", row.box_z);
  column("contacts", row.contacts);
}

constexpr std::size_t counted_columns() {
  const TriaxialHistoryRow row{};
  std::size_t count = 0;
  for_each_column(row, [&count](const char*, const auto&) { ++count; });
  return count;
}
static_assert(counted_columns() == kHistoryColumns, "kHistoryColumns must count the columns of for_each_column");

template <class Value>
constexpr bool is_stage_column = std::is_same_v<std::decay_t<Value>, int>;  // the only int column

constexpr std::size_t stage_column_index() {
  const TriaxialHistoryRow row{};
  std::size_t k = 0, stage = kHistoryColumns;
  for_each_column(row, [&](const char*, const auto& value) {
    if constexpr (is_stage_column<decltype(value)>) stage = k;
    ++k;
  });
  return stage;
}
static_assert(stage_column_index() == kStageColumn, "kStageColumn must be the index of the stage column");

}  // namespace

const std::array<const char*, kHistoryColumns>& history_column_names() {
  static const std::array<const char*, kHistoryColumns> names = [] {
    std::array<const char*, kHistoryColumns> out{};
    std::size_t k = 0;
    const TriaxialHistoryRow row{};
    for_each_column(row, [&](const char* name, const auto&) { out[k++] = name; });
    return out;
  }();
  return names;
}

HistoryValues history_row_values(const TriaxialHistoryRow& row) {
  HistoryValues values{};
  std::size_t k = 0;
  for_each_column(row, [&](const char*, const auto& value) { values[k++] = static_cast<double>(value); });
  return values;
}

TriaxialHistoryRow history_row_from_values(const HistoryValues& values) {
  TriaxialHistoryRow row;
  std::size_t k = 0;
  for_each_column(row, [&](const char*, auto& value) { value = static_cast<std::decay_t<decltype(value)>>(values[k++]); });
  return row;
}

void to_json(nlohmann::json& j, const TriaxialHistoryRow& row) { j = history_row_values(row); }

std::string history_csv(const std::vector<TriaxialHistoryRow>& rows, const std::string& provenance) {
  std::string out = provenance;
  const auto& names = history_column_names();
  for (std::size_t k = 0; k < names.size(); ++k) out += (k ? "," : "") + std::string(names[k]);
  out += "\n";
  for (const TriaxialHistoryRow& row : rows) {
    bool first = true;
    for_each_column(row, [&](const char*, const auto& value) {
      if (!first) out += ",";
      first = false;
      if constexpr (is_stage_column<decltype(value)>)
        out += kStageNames[value];
      else
        out += fmt::format("{:.10g}", value);
    });
    out += "\n";
  }
  return out;
}

TriaxialHistoryRow measure_history_row(const engine::Scene& scene, const DriverState& d, double inertial_number) {
  const std::vector<engine::ContactSample> contacts = scene.contact_samples();
  const std::vector<engine::ContactSample> pairs = analysis::load_bearing_pairs(contacts);
  const Eigen::Vector3d box = box_size(scene);
  const double volume = box.prod();
  const Eigen::Vector3d wall = wall_stresses(scene);
  // In a periodic cell, the minimum-image branch vectors' sum (the positions' differences would
  // take a pair across a face for one across the whole cell).
  const Eigen::Matrix3d stress = scene.cell ? analysis::love_weber_stress(contacts, volume)
                                            : analysis::average_stress(contacts, scene.bodies.position, volume);
  const Eigen::Matrix3d fabric = analysis::fabric_tensor(pairs);  // Eq 27
  const analysis::ForceStatistics forces = analysis::force_statistics(pairs);
  const double sigma1 = wall.z(), sigma3 = 0.5 * (wall.x() + wall.y());
  const double p = analysis::mean_stress_eq30(sigma1, sigma3), q = analysis::deviatoric_stress_eq31(sigma1, sigma3);
  const bool shearing = d.stage >= kShearing;
  TriaxialHistoryRow row;
  row.step = static_cast<double>(scene.steps());
  row.time = scene.time();
  row.stage = d.stage;
  row.axial_strain = shearing ? (d.height0 - box.z()) / d.height0 : 0.0;
  row.volumetric_strain = shearing ? (d.volume0 - volume) / d.volume0 : 0.0;
  row.sigma_xx_wall = wall.x();
  row.sigma_yy_wall = wall.y();
  row.sigma_zz_wall = wall.z();
  row.sigma1_wall = sigma1;
  row.sigma3_wall = sigma3;
  row.sigma1_contact = stress(2, 2);
  row.sigma3_contact = 0.5 * (stress(0, 0) + stress(1, 1));
  row.mean_stress = p;
  row.deviatoric_stress = q;
  row.stress_ratio = p > 0.0 ? q / p : 0.0;
  row.porosity = 1.0 - d.solid_volume / volume;
  row.coordination_number = analysis::coordination_number(pairs.size(), scene.bodies.size());
  row.fabric_xx = fabric(0, 0);
  row.fabric_yy = fabric(1, 1);
  row.fabric_zz = fabric(2, 2);
  row.fabric_xz = fabric(0, 2);
  row.fabric_anisotropy = analysis::fabric_anisotropy_xz(pairs);  // Eqs 28-29
  row.mean_normal_force = forces.mean_normal_force;
  row.mean_tangential_force = forces.mean_tangential_force;
  row.strong_contact_fraction = forces.strong_fraction;
  row.stress_concentration_factor = forces.stress_concentration_factor;  // Eq 33
  row.kinetic_energy = scene.kinetic_energy();
  row.unbalanced_force_ratio = scene.unbalanced_force_ratio();
  row.inertial_number = inertial_number;
  row.box_x = box.x();
  row.box_y = box.y();
  row.box_z = box.z();
  row.contacts = static_cast<double>(pairs.size());
  return row;
}

}  // namespace hertzmorph::experiments::triaxial_detail
