// What a triaxial run writes into its directory: contacts_start.csv and contacts_end.csv, the VTU
// snapshots and their .pvd, history.csv, checkpoint.hmc, summary.json and, for exact geometry,
// shearing_start.data (the sample at the start of shearing as a LAMMPS data file).
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <stdexcept>
#include <system_error>
#include <numeric>
#include <optional>

#include "analysis/critical_state.h"
#include "analysis/micromechanics.h"
#include "experiments/triaxial_run.h"
#include "export/lammps_data.h"
#include "export/vtu.h"
#include "io/atomic_file.h"
#include "io/checkpoint.h"
#include "revision.h"
#include "version.h"

namespace hertzmorph::experiments::triaxial_detail {
namespace {

std::string contacts_csv(const engine::Scene& scene, const TriaxialConfig& config) {
  std::string out =
      provenance(config) + "body_1,body_2,x1,y1,z1,x2,y2,z2,nx,ny,nz,normal_force,tangential_force,overlap,effective_radius\n";
  for (const engine::ContactSample& c : analysis::load_bearing_pairs(scene.contact_samples())) {
    const Eigen::Vector3d& xa = scene.bodies.position[c.a];
    const Eigen::Vector3d& xb = scene.bodies.position[c.b];
    out += fmt::format("{},{},{:.8g},{:.8g},{:.8g},{:.8g},{:.8g},{:.8g},{:.8g},{:.8g},{:.8g},{:.8g},{:.8g},{:.8g},{:.8g}\n",
                       c.a, c.b, xa.x(), xa.y(), xa.z(), xb.x(), xb.y(), xb.z(), c.normal.x(), c.normal.y(),
                       c.normal.z(), c.normal_force, c.shear_force, c.overlap, c.effective_radius);
  }
  return out;
}

double mean(const std::vector<double>& v) {
  return v.empty() ? 0.0 : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

OrderedJson cdf_json(const std::vector<analysis::CdfPoint>& cdf) {
  OrderedJson out = OrderedJson::array();
  for (const auto& p : cdf) out.push_back({p.value, p.probability});
  return out;
}

}  // namespace

std::string provenance(const TriaxialConfig& c) {
  return fmt::format("# hertzmorph {}, harness triaxial, sample {}, seed {}, convention {}, geometry {}, scale {}; "
                     "SI units; every input in summary.json\n",
                     kVersion, c.sample, c.seed, convention_name(c.convention),
                     c.clump_spheres > 0 ? fmt::format("clump({})", c.clump_spheres) : std::string("exact"),
                     json_name(c.scale));
}

void TriaxialRun::snapshot(int index) {
  const double strain = axial_strain();
  driver_.fabric.push_back({strain, analysis::fabric_anisotropy_xz(analysis::load_bearing_pairs(scene_.contact_samples()))});
  if (index == 0) {
    io::write_file_atomically(path("contacts_start.csv"), contacts_csv(scene_, config_));
    write_shearing_start_data();
  }
  if (index == kSnapshots - 1) io::write_file_atomically(path("contacts_end.csv"), contacts_csv(scene_, config_));
  if (!config_.vtu) return;
  io::ensure_directory(path("vtu"));
  const std::string stem = fmt::format("{:02d}.vtu", static_cast<int>(std::lround(100.0 * config_.final_axial_strain * index / (kSnapshots - 1))));
  io::write_bodies_vtu(path("vtu/bodies_" + stem), scene_);
  io::write_contacts_vtu(path("vtu/contacts_" + stem), scene_);
  driver_.frames.push_back({scene_.time(), "bodies_" + stem, 0});
  driver_.frames.push_back({scene_.time(), "contacts_" + stem, 1});
  if (scene_.cell) {  // the cell's outline, part 2
    io::write_cell_vtu(path("vtu/cell_" + stem), *scene_.cell, scene_.time());
    driver_.frames.push_back({scene_.time(), "cell_" + stem, 2});
  }
  io::write_pvd(path("vtu/triaxial.pvd"), driver_.frames);
}

// The sample as it starts shearing, for a peer code to shear the very same packing
// (scripts/peer_triaxial.sh): stock LAMMPS (pair_style granular) for spheres, hertzmorph-lmp for
// ellipsoids. Positions, masses, velocities (and orientations); not the contacts' shear history.
// Clumps have no LAMMPS form here: nothing is written for them.
void TriaxialRun::write_shearing_start_data() const {
  if (config_.clump_spheres > 0) return;
  bool spheres = true;
  for (std::size_t i = 0; i < scene_.bodies.size(); ++i) spheres = spheres && scene_.bodies.axes[i].is_sphere();
  const Eigen::Vector3d low = scene_.cell ? Eigen::Vector3d::Zero()
                                          : Eigen::Vector3d(scene_.walls[kXMin].point.x(), scene_.walls[kYMin].point.y(),
                                                            scene_.walls[kZMin].point.z());
  const std::string title = fmt::format("hertzmorph {} triaxial {} seed {} at the start of shearing, {} boundary, step {}",
                                        kVersion, config_.sample, config_.seed, json_name(config_.boundary), scene_.steps());
  io::write_file_atomically(path("shearing_start.data"),
                            io::lammps_data(scene_.bodies, low, low + box_size(scene_), title,
                                            spheres ? io::LammpsFlavour::granular : io::LammpsFlavour::hertzmorph));
}

void TriaxialRun::write_checkpoint() {
  Json payload = {{"kind", "triaxial"}, {"config", triaxial_config_json(config_)}, {"driver", driver_},
                  {"scene", scene_.save_state()}, {"identity", identity()}};
  io::write_checkpoint(path("checkpoint.hmc"), payload);
  io::write_file_atomically(path("history.csv"), history_csv(driver_.rows, provenance(config_)));
}

void write_final_files(const std::string& out_dir, const std::string& history, const std::string& summary) {
  io::write_file_atomically(out_dir + "/history.csv", history);
  io::write_file_atomically(out_dir + "/summary.json", summary);
}

// A final write that fails (a full disk, a quota) must not lose a finished run, however short:
// the outputs' text is kept in a final checkpoint ("final": the summary and the history, with the
// run's config and identity), which `--resume` writes out. If even that cannot be written, the
// previous checkpoint (if any) is left as it was, and the message says which it is.
void TriaxialRun::write_outputs(const OrderedJson& summary) {
  const std::string history = history_csv(driver_.rows, provenance(config_));
  const std::string text = summary.dump(2) + "\n";
  try {
    write_final_files(config_.out_dir, history, text);
  } catch (const std::exception& failed) {
    const Json payload = {{"kind", "triaxial"},
                          {"config", triaxial_config_json(config_)},
                          {"identity", identity()},
                          {"final", {{"summary", text}, {"history", history}}}};
    try {
      io::write_checkpoint(path("checkpoint.hmc"), payload);
    } catch (const std::exception& also) {
      std::error_code ec;
      const bool older = std::filesystem::exists(path("checkpoint.hmc"), ec);
      throw std::runtime_error(fmt::format(
          "{}; the run finished, but its final checkpoint could not be written either ({}){}", failed.what(), also.what(),
          older ? fmt::format("; its last checkpoint is kept: 'harness triaxial --resume {}' runs it again from there",
                              config_.out_dir)
                : std::string("; the run's results are lost")));
    }
    throw std::runtime_error(fmt::format("{}; the run finished and its summary and history are kept in {}: once the "
                                         "cause is fixed, 'harness triaxial --resume {}' writes them",
                                         failed.what(), path("checkpoint.hmc"), config_.out_dir));
  }
}

// summary.json: the sample, the peak and critical state, the micromechanics at the end, the run's
// quality measures and every input. The keys in this order (ordered_json).
OrderedJson TriaxialRun::summary() const {
  std::vector<const TriaxialHistoryRow*> shear_rows;
  for (const TriaxialHistoryRow& row : driver_.rows)
    if (row.stage == kShearing || row.stage == kDone) shear_rows.push_back(&row);
  double peak_q = 0.0, peak_strain = 0.0;
  std::vector<double> axial, ratio, volumetric;
  for (const TriaxialHistoryRow* row : shear_rows) {
    if (row->deviatoric_stress > peak_q) {
      peak_q = row->deviatoric_stress;
      peak_strain = row->axial_strain;
    }
    axial.push_back(row->axial_strain);
    ratio.push_back(row->stress_ratio);
    volumetric.push_back(row->volumetric_strain);
  }
  // Critical state: the window of the last strain (analysis/critical_state.h), its means and slopes.
  const analysis::CriticalStateWindow critical =
      analysis::critical_state_window(axial, ratio, volumetric, config_.final_axial_strain);
  std::vector<double> kmor, strong, force, porosity_window;
  for (const TriaxialHistoryRow* row : shear_rows)
    if (row->axial_strain >= critical.begin - 1e-12) {
      kmor.push_back(row->stress_concentration_factor);
      strong.push_back(row->strong_contact_fraction);
      force.push_back(row->mean_normal_force);
      porosity_window.push_back(row->porosity);
    }
  double shear_start_porosity = 0.0;
  std::optional<double> shear_start_interior;
  for (const StageRecord& s : driver_.stages)
    if (s.name == "isotropic") {
      shear_start_porosity = s.porosity;
      shear_start_interior = s.porosity_interior;
    }
  auto optional_json = [](const std::optional<double>& v) { return v ? OrderedJson(*v) : OrderedJson(nullptr); };
  const double compaction_porosity = driver_.stages.empty() ? 0.0 : driver_.stages.front().porosity;

  const OrderedJson kinds = triaxial_config_json(config_).at("kinds");
  OrderedJson fabric = OrderedJson::array();
  for (const auto& [strain, value] : driver_.fabric) fabric.push_back({{"axial_strain", strain}, {"value", value}});
  // Force CDFs of the sheared sample.
  const std::vector<engine::ContactSample> pairs = analysis::load_bearing_pairs(scene_.contact_samples());
  std::vector<double> normal, tangential;
  for (const auto& c : pairs) {
    normal.push_back(c.normal_force);
    tangential.push_back(c.shear_force);
  }
  // The box at the start of shearing: the first shearing row's.
  Eigen::Vector3d shear_box = Eigen::Vector3d::Zero();
  if (!shear_rows.empty()) shear_box = {shear_rows.front()->box_x, shear_rows.front()->box_y, shear_rows.front()->box_z};
  OrderedJson s;
  s["sample"] = {{"name", config_.sample},
                 {"aspect_ratio", config_.kinds.front().shape.aspect_ratio},
                 {"sphericity", config_.kinds.front().shape.sphericity_index},
                 {"equivalent_diameter", config_.kinds.front().shape.equivalent_diameter},
                 {"kinds", kinds},
                 {"particles", scene_.bodies.size()},
                 {"seed", config_.seed},
                 {"box", {shear_box.x(), shear_box.y(), shear_box.z()}},
                 {"box_generation", driver_.box_initial},
                 {"porosity_initial", shear_start_porosity},
                 {"porosity_generation", driver_.porosity_initial},
                 {"porosity_after_compaction", compaction_porosity},
                 {"porosity_target", config_.target_porosity},
                 {"porosity_target_reached", compaction_porosity <= config_.target_porosity},
                 // Away from the walls (one particle length inside them; a periodic cell: the cell's),
                 // at the start of shearing and at the end, and the whole box's at the end.
                 {"porosity_interior_initial", optional_json(shear_start_interior)},
                 {"porosity_interior_final", optional_json(interior_porosity(scene_, driver_.solid_volume))},
                 {"porosity_final", 1.0 - driver_.solid_volume / box_size(scene_).prod()},
                 {"boundary", json_name(config_.boundary)}};
  s["confining_pressure"] = config_.confining_pressure;
  s["peak"] = {{"deviatoric_stress", peak_q}, {"axial_strain", peak_strain}};
  s["critical_state_ratio"] = critical.stress_ratio_mean;
  s["critical_state_window"] = {critical.begin, critical.end};
  // Whether q/p and the volume had levelled off over the window (the slopes per unit axial strain).
  s["critical_state"] = {{"stress_ratio_slope", critical.stress_ratio_slope},
                         {"volumetric_strain_slope", critical.volumetric_strain_slope},
                         {"rows", critical.rows},
                         {"levelled", critical.levelled},
                         {"levelled_if", fmt::format("|slope of q/p| x window <= {} x M and |d eps_v / d eps_a| <= {}",
                                                     analysis::kLevelledStressRatioDrift, analysis::kLevelledDilatancy)}};
  s["stress_concentration_factor"] = mean(kmor);
  s["strong_contact_fraction"] = mean(strong);
  s["mean_contact_force"] = mean(force);
  s["porosity_critical_state"] = mean(porosity_window);
  s["fabric_anisotropy"] = fabric;
  // Walls: sigma_3, every step of shearing; a periodic cell: the worse of sigma_11 and sigma_22.
  s["lateral_stress_error_max"] = driver_.lateral_error_max;
  // The worst single lateral wall, and the walls' stress against the contacts': null in a periodic
  // cell (no walls; its stresses are the contacts').
  s["lateral_wall_stress_error_max"] = scene_.cell ? OrderedJson(nullptr) : OrderedJson(driver_.lateral_wall_error_max);
  s["wall_contact_stress_difference_max"] =
      scene_.cell ? OrderedJson(nullptr) : OrderedJson(driver_.stress_agreement_max);
  s["inertial_number_max"] = driver_.inertial_number_max;
  s["loading"] = {{"closing_speed", driver_.closing_speed},
                  {"strain_rate_initial", driver_.height0 > 0.0 ? driver_.closing_speed / driver_.height0 : 0.0}};
  s["contact_force_cdf"] = {{"normal", cdf_json(analysis::empirical_cdf(normal))},
                            {"tangential", cdf_json(analysis::empirical_cdf(tangential))}};
  s["stages"] = driver_.stages;
  s["timestep"] = driver_.timestep;
  if (const double critical = scene_.critical_timestep(); std::isfinite(critical))
    s["critical_timestep_contacts"] = critical;  // absent when nothing touches
  s["steps"] = scene_.steps();
  s["simulated_time"] = scene_.time();
  s["wall_time"] = driver_.wall_time;
  s["threads"] = scene_.settings.threads;  // of this (last) session; results do not depend on it
  // The contact-law kernel and its version: the trajectory the results are on (pfc and batch: the
  // same bits; a run resumes only under the kernel family it began on).
  s["kernel"] = engine::kernel_name(scene_.kernel());
  s["kernel_version"] = engine::kernel_version(scene_.kernel());
  // A fingerprint of the final state (every body, wall and contact, bit for bit): equal for two
  // runs exactly when they ended in the same state, e.g. a resumed run and an uninterrupted one.
  s["state_checksum"] = fmt::format("{:016x}", io::fnv1a64(scene_.save_state().dump()));
  s["inputs"] = triaxial_config_json(config_);
  s["hertzmorph_version"] = kVersion;
  s["hertzmorph_revision"] = kRevision;
  s["plugin"] = config_.plugin;
  return s;
}

}  // namespace hertzmorph::experiments::triaxial_detail
