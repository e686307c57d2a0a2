#include "experiments/triaxial.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <limits>
#include <numeric>

#include "analysis/micromechanics.h"
#include "engine/scene.h"
#include "engine/timestep.h"
#include "hertzmorph/input_error.h"
#include "io/atomic_file.h"
#include "io/checkpoint.h"
#include "io/input_file.h"
#include "io/progress.h"
#include "export/vtu.h"
#include "version.h"

namespace hertzmorph::experiments {
namespace {

using Json = nlohmann::json;
using OrderedJson = nlohmann::ordered_json;

// Walls: the six faces of the box, normals into the sample.
enum WallIndex { kXMin = 0, kXMax, kYMin, kYMax, kZMin, kZMax };
// Wall w's normal, pointing into the box: +x, -x, +y, -y, +z, -z for WallIndex 0..5.
Eigen::Vector3d wall_normal(int w) { return (w % 2 == 0 ? 1.0 : -1.0) * Eigen::Vector3d::Unit(w / 2); }
enum Stage { kCompaction = 0, kIsotropic = 1, kShearing = 2, kDone = 3 };
const char* const kStageNames[] = {"compaction", "isotropic", "shearing", "done"};
// The whole run's step budget: at most this many steps (preparation caps plus shearing).
constexpr double kMaxTriaxialSteps = 1e9;
constexpr int kSnapshots = 6;                 // 0, 5, ..., 25 % axial strain (of the final strain, in sixths)
constexpr std::uint64_t kCheckEvery = 100;    // steps between equilibrium checks
constexpr std::uint64_t kMinStageSteps = 2000;
constexpr std::uint64_t kPreparationRowEvery = 2000;
constexpr double kWallTolerance = 5e-3;       // a preparation stage needs every wall within this of the target

// The history columns (SI units; stresses compressive > 0, strains compressive > 0).
const std::vector<std::string> kColumns = {
    "step", "time", "stage", "axial_strain", "volumetric_strain", "sigma_xx_wall", "sigma_yy_wall", "sigma_zz_wall",
    "sigma1_wall", "sigma3_wall", "sigma1_contact", "sigma3_contact", "mean_stress", "deviatoric_stress",
    "stress_ratio", "porosity", "coordination_number", "fabric_xx", "fabric_yy", "fabric_zz", "fabric_xz",
    "fabric_anisotropy", "mean_normal_force", "mean_tangential_force", "strong_contact_fraction",
    "stress_concentration_factor", "kinetic_energy", "unbalanced_force_ratio", "inertial_number", "box_x", "box_y",
    "box_z", "contacts"};
std::size_t column(const char* name) {
  return static_cast<std::size_t>(std::find(kColumns.begin(), kColumns.end(), name) - kColumns.begin());
}

struct StageRecord {
  std::string name, ended_by;  // ended_by: equilibrium, porosity, cap
  std::uint64_t steps = 0;
  double unbalanced_force_ratio = 0.0, porosity = 0.0, mean_stress = 0.0;
};

// Everything the driver needs to continue a run, beyond the scene (saved in checkpoints).
struct DriverState {
  int stage = kCompaction;
  std::uint64_t stage_steps = 0;
  double timestep = 0.0;
  double solid_volume = 0.0;
  double mean_diameter = 0.0;
  double porosity_initial = 0.0;
  double box_initial = 0.0;
  double height0 = 0.0, volume0 = 0.0;  // at the start of shearing
  double closing_speed = 0.0;           // m/s, the rate the height closes at
  double next_output = 0.0;             // axial strain of the next history row
  int next_snapshot = 0;
  double wall_time = 0.0;               // s, summed over sessions
  double lateral_error_max = 0.0, lateral_wall_error_max = 0.0, inertial_number_max = 0.0, stress_agreement_max = 0.0;
  std::vector<StageRecord> stages;
  std::vector<std::vector<double>> rows;
  std::vector<std::pair<double, double>> fabric;  // (axial strain, Delta) at the snapshots
  std::vector<io::PvdEntry> frames;
};

Json to_json(const DriverState& d) {
  Json stages = Json::array();
  for (const StageRecord& s : d.stages)
    stages.push_back({{"name", s.name}, {"ended_by", s.ended_by}, {"steps", s.steps},
                      {"unbalanced_force_ratio", s.unbalanced_force_ratio}, {"porosity", s.porosity},
                      {"mean_stress", s.mean_stress}});
  Json frames = Json::array();
  for (const io::PvdEntry& f : d.frames) frames.push_back({{"time", f.time}, {"file", f.file}, {"part", f.part}});
  return {{"stage", d.stage}, {"stage_steps", d.stage_steps}, {"timestep", d.timestep},
          {"solid_volume", d.solid_volume}, {"mean_diameter", d.mean_diameter},
          {"porosity_initial", d.porosity_initial}, {"box_initial", d.box_initial}, {"height0", d.height0},
          {"volume0", d.volume0}, {"closing_speed", d.closing_speed}, {"next_output", d.next_output},
          {"next_snapshot", d.next_snapshot}, {"wall_time", d.wall_time},
          {"lateral_error_max", d.lateral_error_max}, {"lateral_wall_error_max", d.lateral_wall_error_max},
          {"inertial_number_max", d.inertial_number_max},
          {"stress_agreement_max", d.stress_agreement_max}, {"stages", stages}, {"rows", d.rows},
          {"fabric", d.fabric}, {"frames", frames}};
}

// A restored driver state is checked as strictly as a new run's (a hand-made checkpoint with a
// recomputed checksum must not carry a stage index out of range, a negative step count or a
// non-finite value): every field has its type and range, and each refusal is an InputError naming
// the field, the value and the range.
DriverState driver_from_json(const Json& j) {
  const std::string where = "checkpoint driver state: ";
  auto number = [&](const Json& v, const std::string& key, const Range& range) {
    if (!v.is_number())
      throw InputError(where + key + " must be a number in " + range.to_string() + ", got " +
                       (v.is_structured() ? std::string("a JSON ") + v.type_name() : v.dump()));
    return require(where + key, v.get<double>(), range);
  };
  auto count = [&](const Json& v, const std::string& key, double high) -> std::uint64_t {
    if (!v.is_number_integer() || (v.is_number_integer() && !v.is_number_unsigned() && v.get<std::int64_t>() < 0))
      throw InputError(where + key + " must be an integer in [0, " + format_number(high) + "], got " +
                       (v.is_structured() ? std::string("a JSON ") + v.type_name() : v.dump()));
    const std::uint64_t value = v.get<std::uint64_t>();
    if (static_cast<double>(value) > high)
      throw InputError(where + key + " = " + std::to_string(value) + " is out of range; valid range is [0, " +
                       format_number(high) + "]");
    return value;
  };
  try {
    DriverState d;
    d.stage = static_cast<int>(count(j.at("stage"), "stage", kShearing));  // a finished run has no checkpoint
    d.stage_steps = count(j.at("stage_steps"), "stage_steps", kMaxTriaxialSteps);
    d.timestep = number(j.at("timestep"), "timestep", open_closed(0.0, 1.0, "s"));
    d.solid_volume = number(j.at("solid_volume"), "solid_volume", positive("m^3"));
    d.mean_diameter = number(j.at("mean_diameter"), "mean_diameter", positive("m"));
    d.porosity_initial = number(j.at("porosity_initial"), "porosity_initial", open_open(0.0, 1.0));
    d.box_initial = number(j.at("box_initial"), "box_initial", positive("m"));
    d.height0 = number(j.at("height0"), "height0", non_negative("m"));
    d.volume0 = number(j.at("volume0"), "volume0", non_negative("m^3"));
    d.closing_speed = number(j.at("closing_speed"), "closing_speed", non_negative("m/s"));
    if (d.stage == kShearing && !(d.height0 > 0.0 && d.volume0 > 0.0 && d.closing_speed > 0.0))
      throw InputError(where + "shearing needs height0, volume0 and closing_speed > 0");
    d.next_output = number(j.at("next_output"), "next_output", non_negative());
    d.next_snapshot = static_cast<int>(count(j.at("next_snapshot"), "next_snapshot", kSnapshots));
    d.wall_time = number(j.at("wall_time"), "wall_time", non_negative("s"));
    d.lateral_error_max = number(j.at("lateral_error_max"), "lateral_error_max", non_negative());
    d.lateral_wall_error_max = number(j.at("lateral_wall_error_max"), "lateral_wall_error_max", non_negative());
    d.inertial_number_max = number(j.at("inertial_number_max"), "inertial_number_max", non_negative());
    d.stress_agreement_max = number(j.at("stress_agreement_max"), "stress_agreement_max", non_negative());
    const Json& stages = j.at("stages");
    if (!stages.is_array() || stages.size() > static_cast<std::size_t>(d.stage))
      throw InputError(where + "stages must be an array of the stages finished before stage " + std::to_string(d.stage));
    for (const Json& st : stages) {
      StageRecord record{st.at("name"), st.at("ended_by"), count(st.at("steps"), "stages[].steps", kMaxTriaxialSteps),
                         number(st.at("unbalanced_force_ratio"), "stages[].unbalanced_force_ratio", non_negative()),
                         number(st.at("porosity"), "stages[].porosity", closed_closed(0.0, 1.0)),
                         number(st.at("mean_stress"), "stages[].mean_stress", any_finite("Pa"))};
      d.stages.push_back(record);
    }
    const Json& rows = j.at("rows");
    if (!rows.is_array()) throw InputError(where + "rows must be an array");
    for (std::size_t r = 0; r < rows.size(); ++r) {
      const Json& row = rows[r];
      if (!row.is_array() || row.size() != kColumns.size())
        throw InputError(where + "rows[" + std::to_string(r) + "] must hold " + std::to_string(kColumns.size()) + " numbers");
      std::vector<double> values;
      for (std::size_t k = 0; k < row.size(); ++k)
        values.push_back(number(row[k], "rows[" + std::to_string(r) + "][" + kColumns[k] + "]",
                                kColumns[k] == "stage" ? closed_closed(0.0, kDone) : any_finite()));
      if (values[column("stage")] != std::floor(values[column("stage")]))
        throw InputError(where + "rows[" + std::to_string(r) + "][stage] must be a stage index 0-3");
      d.rows.push_back(std::move(values));
    }
    for (const Json& f : j.at("fabric")) {
      if (!f.is_array() || f.size() != 2) throw InputError(where + "fabric entries must be [axial strain, value]");
      d.fabric.emplace_back(number(f[0], "fabric[][0]", any_finite()), number(f[1], "fabric[][1]", any_finite()));
    }
    for (const Json& f : j.at("frames")) {
      const std::string file = f.at("file");
      if (file.empty() || file.find('/') != std::string::npos || file.find("..") != std::string::npos)
        throw InputError(where + "frames[].file '" + file + "' must be a file name in vtu/");
      d.frames.push_back({number(f.at("time"), "frames[].time", non_negative("s")), file,
                          static_cast<int>(count(f.at("part"), "frames[].part", 1))});
    }
    return d;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(where + e.what());
  }
}

const char* scale_name(TriaxialScale s) { return s == TriaxialScale::quick ? "quick" : "paper"; }
const char* loading_name(LoadingControl l) {
  return l == LoadingControl::inertial_number ? "loading_value" : l == LoadingControl::strain_rate ? "strain_rate" : "wall_speed";
}

Eigen::Vector3d box_size(const engine::Scene& scene) {
  return {scene.walls[kXMax].point.x() - scene.walls[kXMin].point.x(),
          scene.walls[kYMax].point.y() - scene.walls[kYMin].point.y(),
          scene.walls[kZMax].point.z() - scene.walls[kZMin].point.z()};
}

void update_wall_areas(engine::Scene& scene) {
  const Eigen::Vector3d box = box_size(scene);
  scene.walls[kXMin].servo.area = scene.walls[kXMax].servo.area = box.y() * box.z();
  scene.walls[kYMin].servo.area = scene.walls[kYMax].servo.area = box.x() * box.z();
  scene.walls[kZMin].servo.area = scene.walls[kZMax].servo.area = box.x() * box.y();
}

Eigen::Vector3d wall_stresses(const engine::Scene& scene) {
  return {0.5 * (engine::wall_stress(scene.walls[kXMin]) + engine::wall_stress(scene.walls[kXMax])),
          0.5 * (engine::wall_stress(scene.walls[kYMin]) + engine::wall_stress(scene.walls[kYMax])),
          0.5 * (engine::wall_stress(scene.walls[kZMin]) + engine::wall_stress(scene.walls[kZMax]))};
}

std::size_t default_particles(const TriaxialConfig& c, double mean_volume) {
  if (c.particles > 0) return c.particles;
  if (c.scale == TriaxialScale::quick) return 500;
  return static_cast<std::size_t>(std::lround((1.0 - c.target_porosity) * std::pow(c.paper_box, 3) / mean_volume));
}

std::uint64_t stage_cap(const TriaxialConfig& c) {
  return c.max_stage_steps > 0 ? c.max_stage_steps : (c.scale == TriaxialScale::quick ? 40000 : 150000);
}

// One history row from the scene as it stands.
std::vector<double> measure(const engine::Scene& scene, const DriverState& d, double inertial_number) {
  const std::vector<engine::ContactSample> contacts = scene.contact_samples();
  const std::vector<engine::ContactSample> pairs = analysis::load_bearing_pairs(contacts);
  const Eigen::Vector3d box = box_size(scene);
  const double volume = box.prod();
  const Eigen::Vector3d wall = wall_stresses(scene);
  const Eigen::Matrix3d stress = analysis::average_stress(contacts, scene.bodies.position, volume);
  const Eigen::Matrix3d fabric = analysis::fabric_tensor(pairs);  // Eq 27
  const analysis::ForceStatistics forces = analysis::force_statistics(pairs);
  const double sigma1 = wall.z(), sigma3 = 0.5 * (wall.x() + wall.y());
  const double p = analysis::mean_stress_eq30(sigma1, sigma3), q = analysis::deviatoric_stress_eq31(sigma1, sigma3);
  const bool shearing = d.stage >= kShearing;
  std::vector<double> row(kColumns.size(), 0.0);
  auto set = [&](const char* name, double value) { row[column(name)] = value; };
  set("step", static_cast<double>(scene.steps()));
  set("time", scene.time());
  set("stage", d.stage);
  set("axial_strain", shearing ? (d.height0 - box.z()) / d.height0 : 0.0);
  set("volumetric_strain", shearing ? (d.volume0 - volume) / d.volume0 : 0.0);
  set("sigma_xx_wall", wall.x());
  set("sigma_yy_wall", wall.y());
  set("sigma_zz_wall", wall.z());
  set("sigma1_wall", sigma1);
  set("sigma3_wall", sigma3);
  set("sigma1_contact", stress(2, 2));
  set("sigma3_contact", 0.5 * (stress(0, 0) + stress(1, 1)));
  set("mean_stress", p);
  set("deviatoric_stress", q);
  set("stress_ratio", p > 0.0 ? q / p : 0.0);
  set("porosity", 1.0 - d.solid_volume / volume);
  set("coordination_number", analysis::coordination_number(pairs.size(), scene.bodies.size()));
  set("fabric_xx", fabric(0, 0));
  set("fabric_yy", fabric(1, 1));
  set("fabric_zz", fabric(2, 2));
  set("fabric_xz", fabric(0, 2));
  set("fabric_anisotropy", analysis::fabric_anisotropy_xz(pairs));  // Eqs 28-29
  set("mean_normal_force", forces.mean_normal_force);
  set("mean_tangential_force", forces.mean_tangential_force);
  set("strong_contact_fraction", forces.strong_fraction);
  set("stress_concentration_factor", forces.stress_concentration_factor);  // Eq 33
  set("kinetic_energy", scene.kinetic_energy());
  set("unbalanced_force_ratio", scene.unbalanced_force_ratio());
  set("inertial_number", inertial_number);
  set("box_x", box.x());
  set("box_y", box.y());
  set("box_z", box.z());
  set("contacts", static_cast<double>(pairs.size()));
  return row;
}

// The first line of every CSV the run writes: what made it (all inputs are in summary.json).
std::string provenance(const TriaxialConfig& c) {
  return fmt::format("# hertzmorph {}, harness triaxial, sample {}, seed {}, convention {}, geometry {}, scale {}; "
                     "SI units; every input in summary.json\n",
                     kVersion, c.sample, c.seed, convention_name(c.convention),
                     c.clump_spheres > 0 ? fmt::format("clump({})", c.clump_spheres) : std::string("exact"),
                     scale_name(c.scale));
}

std::string history_csv(const DriverState& d, const TriaxialConfig& c) {
  std::string out = provenance(c);
  for (std::size_t k = 0; k < kColumns.size(); ++k) out += (k ? "," : "") + kColumns[k];
  out += "\n";
  for (const auto& row : d.rows) {
    for (std::size_t k = 0; k < row.size(); ++k) {
      if (k) out += ",";
      out += kColumns[k] == "stage" ? std::string(kStageNames[static_cast<int>(row[k])]) : fmt::format("{:.10g}", row[k]);
    }
    out += "\n";
  }
  return out;
}

std::string contacts_csv(const engine::Scene& scene, const TriaxialConfig& c) {
  std::string out = provenance(c) + "body_1,body_2,x1,y1,z1,x2,y2,z2,nx,ny,nz,normal_force,tangential_force,overlap,effective_radius\n";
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

class TriaxialRun {
 public:
  TriaxialRun(const plugin::ContactModelMechanical& prototype, const TriaxialConfig& config)
      : config_(config), scene_(prototype, config.material, config.convention), progress_(config.progress) {}

  // Builds the loose sample (generation) and the walls.
  void generate();
  // Replaces the generated state with a checkpoint's.
  void restore(const Json& checkpoint);
  TriaxialOutcome run(const std::atomic<bool>* interrupt);
  // Who this run is (io/run_directory.h): what decides its results, without where it is written
  // or how often it checkpoints; the plugin without its path; the number of bodies.
  Json identity() const;
  // Writes run.json (a new run's identity) into the run directory.
  void write_identity() const;

 private:
  void begin_stage(int stage);
  void end_stage(const std::string& ended_by);
  bool preparation_done(std::string& why);
  void record_row();
  void snapshot(int index);
  void write_checkpoint();
  void write_outputs();
  OrderedJson summary() const;
  double inertial_number() const;
  double axial_strain() const { return (driver_.height0 - box_size(scene_).z()) / driver_.height0; }
  std::string path(const std::string& name) const { return config_.out_dir + "/" + name; }

  TriaxialConfig config_;
  engine::Scene scene_;
  DriverState driver_;
  io::Progress progress_;
  std::vector<std::size_t> kind_of_;
};

void TriaxialRun::generate() {
  double mean_volume = 0.0, mean_diameter = 0.0, total_fraction = 0.0;
  for (const ParticleKind& k : config_.kinds) {
    mean_volume += k.number_fraction * volume(semi_axes_eq5(k.shape));
    mean_diameter += k.number_fraction * k.shape.equivalent_diameter;
    total_fraction += k.number_fraction;
  }
  mean_volume /= total_fraction;
  mean_diameter /= total_fraction;
  const std::size_t count = default_particles(config_, mean_volume);
  const double solid = static_cast<double>(count) * mean_volume;
  const double side = std::cbrt(solid / config_.initial_solid_fraction);
  RandomPackConfig pack;
  pack.kinds = config_.kinds;
  pack.count = count;
  pack.box_min = Eigen::Vector3d::Zero();
  pack.box_max = Eigen::Vector3d::Constant(side);
  pack.density = config_.material.density;
  pack.seed = config_.seed;
  kind_of_ = random_pack(scene_.bodies, pack);
  // Kinds with a material of their own: one scene material each, which their bodies refer to (a
  // contact takes its two ends' materials).
  std::vector<std::uint32_t> kind_material(config_.kinds.size(), 0);
  for (std::size_t k = 0; k < config_.kinds.size(); ++k)
    if (config_.kinds[k].material) kind_material[k] = scene_.add_material(*config_.kinds[k].material);
  for (std::size_t i = 0; i < scene_.bodies.size(); ++i) scene_.bodies.material[i] = kind_material[kind_of_[i]];
  if (config_.clump_spheres > 0)
    for (std::size_t i = 0; i < scene_.bodies.size(); ++i) scene_.make_clump(i, config_.clump_spheres);
  double solid_volume = 0.0;
  for (std::size_t i = 0; i < scene_.bodies.size(); ++i) solid_volume += volume(scene_.bodies.axes[i]);

  for (int w = 0; w < 6; ++w) {
    engine::Wall wall;
    wall.normal = wall_normal(w);
    wall.point = (w % 2 == 0) ? Eigen::Vector3d::Zero() : Eigen::Vector3d::Constant(side);
    wall.friction = 0.0;  // frictionless walls
    wall.servo.gain = config_.servo_gain;
    scene_.walls.push_back(wall);
  }

  // Timestep: the smallest of the kinds' Rayleigh estimates with the off-centre factor.
  double dt = config_.timestep;
  if (dt <= 0.0) {
    dt = std::numeric_limits<double>::infinity();
    for (const ParticleKind& k : config_.kinds)
      dt = std::min(dt, engine::estimate_timestep(semi_axes_eq5(k.shape), k.material ? *k.material : config_.material,
                                                  config_.timestep_safety)
                            .recommended());
  }
  driver_.timestep = dt;
  driver_.solid_volume = solid_volume;
  driver_.mean_diameter = mean_diameter;
  driver_.box_initial = side;
  driver_.porosity_initial = 1.0 - solid_volume / std::pow(side, 3);
  scene_.settings.detection_margin = 0.05;
  scene_.settings.threads = config_.threads;
  scene_.set_particle_friction(config_.generation_friction);
  begin_stage(kCompaction);
  scene_.initialise(dt);
  record_row();
}

void TriaxialRun::restore(const Json& checkpoint) {
  driver_ = driver_from_json(checkpoint.at("driver"));
  scene_.restore_state(checkpoint.at("scene"));
  scene_.settings.threads = config_.threads;
  // The driver's walls: exactly six, +x, -x, +y, -y, +z, -z in that order (WallIndex), as generate() made them.
  if (scene_.walls.size() != 6)
    throw InputError(fmt::format("checkpoint scene state: {} walls; a triaxial run has six (+x, -x, +y, -y, +z, -z)",
                                 scene_.walls.size()));
  for (int w = 0; w < 6; ++w)
    if (scene_.walls[w].normal != wall_normal(w))
      throw InputError(fmt::format("checkpoint scene state: walls[{}] has the normal ({}, {}, {}); the triaxial run's "
                                   "walls are +x, -x, +y, -y, +z, -z in that order",
                                   w, scene_.walls[w].normal.x(), scene_.walls[w].normal.y(), scene_.walls[w].normal.z()));
  // The restored bodies, as strictly as generated ones: positive finite semi-axes and mass, finite
  // poses and velocities; and the driver's stage must fit the scene's step count.
  const engine::Bodies& b = scene_.bodies;
  for (std::size_t i = 0; i < b.size(); ++i) {
    const SemiAxes& a = b.axes[i];
    const bool axes_ok = std::isfinite(a.a) && std::isfinite(a.b) && std::isfinite(a.c) && a.a > 0.0 && a.b > 0.0 && a.c > 0.0;
    if (!axes_ok || !(std::isfinite(b.mass[i]) && b.mass[i] > 0.0) || !b.position[i].allFinite() ||
        !b.velocity[i].allFinite() || !b.angular_momentum[i].allFinite())
      throw InputError(fmt::format("checkpoint scene state: body {} has semi-axes ({}, {}, {}) m, mass {} kg or a "
                                   "non-finite position or velocity; semi-axes and mass must be finite and > 0",
                                   i, a.a, a.b, a.c, b.mass[i]));
  }
  if (driver_.stage_steps > scene_.steps())
    throw InputError(fmt::format("checkpoint: the stage has {} steps but the scene only {}", driver_.stage_steps,
                                 scene_.steps()));
}

// Walls for each stage: servo on all six (preparation) or on the four lateral ones (shearing).
void TriaxialRun::begin_stage(int stage) {
  scene_.begin_cycles();  // PFC validates every contact at the start of a run of cycles
  driver_.stage = stage;
  driver_.stage_steps = 0;
  const double dt = driver_.timestep;
  update_wall_areas(scene_);
  if (stage == kCompaction || stage == kIsotropic) {
    scene_.settings.local_damping = config_.preparation_local_damping;
    // A wall may cross a tenth of the loose box in 10,000 steps.
    const double max_speed = 0.1 * driver_.box_initial / (1.0e4 * dt);
    for (engine::Wall& w : scene_.walls) {
      w.servo.enabled = true;
      w.servo.target_stress = config_.confining_pressure;
      w.servo.max_speed = max_speed;
    }
    if (stage == kIsotropic) scene_.set_particle_friction(config_.material.friction);
  } else if (stage == kShearing) {
    scene_.settings.local_damping = config_.shearing_local_damping;
    const Eigen::Vector3d box = box_size(scene_);
    driver_.height0 = box.z();
    driver_.volume0 = box.prod();
    const double rho = config_.material.density, p = config_.confining_pressure;
    const double rate = config_.loading == LoadingControl::inertial_number
                            ? config_.loading_value / (driver_.mean_diameter * std::sqrt(rho / p))  // I = rate d sqrt(rho/p)
                        : config_.loading == LoadingControl::strain_rate ? config_.loading_value
                                                                         : config_.loading_value / driver_.height0;
    driver_.closing_speed = rate * driver_.height0;
    for (int w = kXMin; w <= kYMax; ++w) scene_.walls[w].servo.max_speed = std::max(10.0 * driver_.closing_speed, 1e-3);
    for (int w : {kZMin, kZMax}) {
      scene_.walls[w].servo.enabled = false;
      scene_.walls[w].velocity = 0.5 * driver_.closing_speed * scene_.walls[w].normal;
    }
    driver_.next_output = 0.0;
    driver_.next_snapshot = 0;
  }
}

void TriaxialRun::end_stage(const std::string& ended_by) {
  const std::vector<double> row = measure(scene_, driver_, 0.0);
  driver_.stages.push_back({kStageNames[driver_.stage], ended_by, driver_.stage_steps, scene_.unbalanced_force_ratio(),
                            row[column("porosity")], row[column("mean_stress")]});
  if (driver_.rows.empty() || driver_.rows.back()[column("step")] != row[column("step")]) driver_.rows.push_back(row);
}

bool TriaxialRun::preparation_done(std::string& why) {
  if (driver_.stage_steps % kCheckEvery != 0) return false;
  if (driver_.stage_steps >= stage_cap(config_)) {
    why = "cap";
    return true;
  }
  if (driver_.stage_steps < kMinStageSteps) return false;
  if (driver_.stage == kCompaction) {
    const double porosity = 1.0 - driver_.solid_volume / box_size(scene_).prod();
    if (porosity <= config_.target_porosity) {
      why = "porosity";
      return true;
    }
  }
  if (scene_.unbalanced_force_ratio() >= config_.equilibrium_ratio) return false;
  for (const engine::Wall& w : scene_.walls)
    if (std::abs(engine::wall_elastic_stress(w) / config_.confining_pressure - 1.0) > kWallTolerance) return false;
  why = "equilibrium";
  return true;
}

double TriaxialRun::inertial_number() const {
  if (driver_.stage != kShearing) return 0.0;
  const double p = std::max(analysis::mean_stress_eq30(wall_stresses(scene_).z(), config_.confining_pressure), 1.0);
  return driver_.closing_speed / box_size(scene_).z() * driver_.mean_diameter * std::sqrt(config_.material.density / p);
}

void TriaxialRun::record_row() { driver_.rows.push_back(measure(scene_, driver_, inertial_number())); }

void TriaxialRun::snapshot(int index) {
  const double strain = axial_strain();
  driver_.fabric.push_back({strain, analysis::fabric_anisotropy_xz(analysis::load_bearing_pairs(scene_.contact_samples()))});
  if (index == 0) io::write_file_atomically(path("contacts_start.csv"), contacts_csv(scene_, config_));
  if (index == kSnapshots - 1) io::write_file_atomically(path("contacts_end.csv"), contacts_csv(scene_, config_));
  if (!config_.vtu) return;
  io::ensure_directory(path("vtu"));
  const std::string stem = fmt::format("{:02d}.vtu", static_cast<int>(std::lround(100.0 * config_.final_axial_strain * index / (kSnapshots - 1))));
  io::write_bodies_vtu(path("vtu/bodies_" + stem), scene_);
  io::write_contacts_vtu(path("vtu/contacts_" + stem), scene_);
  driver_.frames.push_back({scene_.time(), "bodies_" + stem, 0});
  driver_.frames.push_back({scene_.time(), "contacts_" + stem, 1});
  io::write_pvd(path("vtu/triaxial.pvd"), driver_.frames);
}

Json TriaxialRun::identity() const {
  Json id = triaxial_config_json(config_);
  for (const char* volatile_key : {"out_dir", "checkpoint_interval", "vtu", "plots"}) id.erase(volatile_key);
  if (id.at("plugin").is_object()) id["plugin"].erase("path");
  id["bodies"] = scene_.bodies.size();
  return id;
}

void TriaxialRun::write_identity() const {
  const Json id = identity();
  io::write_file_atomically(path("run.json"),
                            Json{{"run_id", fmt::format("{:016x}", io::fnv1a64(id.dump()))}, {"identity", id}}.dump(2) + "\n");
}

void TriaxialRun::write_checkpoint() {
  Json payload = {{"kind", "triaxial"}, {"config", triaxial_config_json(config_)}, {"driver", to_json(driver_)},
                  {"scene", scene_.save_state()}, {"identity", identity()}};
  io::write_checkpoint(path("checkpoint.hmc"), payload);
  io::write_file_atomically(path("history.csv"), history_csv(driver_, config_));
}

TriaxialOutcome TriaxialRun::run(const std::atomic<bool>* interrupt) {
  io::ensure_directory(config_.out_dir);
  const auto session_start = std::chrono::steady_clock::now();
  auto last_checkpoint = session_start;
  const double wall_time_before = driver_.wall_time;
  const double dt = driver_.timestep;
  const std::uint64_t cap = stage_cap(config_);
  TriaxialOutcome outcome;
  outcome.out_dir = config_.out_dir;
  while (driver_.stage != kDone) {
    const auto now = std::chrono::steady_clock::now();
    driver_.wall_time = wall_time_before + std::chrono::duration<double>(now - session_start).count();
    if ((interrupt != nullptr && interrupt->load()) || (config_.stop_at_step > 0 && scene_.steps() == config_.stop_at_step)) {
      progress_.finish();
      write_checkpoint();
      return outcome;  // not completed
    }
    if (config_.checkpoint_interval > 0.0 &&
        std::chrono::duration<double>(now - last_checkpoint).count() > config_.checkpoint_interval) {
      write_checkpoint();
      last_checkpoint = now;
    }
    update_wall_areas(scene_);
    scene_.step(dt);
    ++driver_.stage_steps;
    if (driver_.stage != kShearing) {
      std::string why;
      if (driver_.stage_steps % kPreparationRowEvery == 0) record_row();
      if (driver_.stage_steps % kCheckEvery == 0)
        progress_.update(kStageNames[driver_.stage], static_cast<double>(driver_.stage_steps) / static_cast<double>(cap),
                         fmt::format("ratio {:.2e} p {:.4g} kPa", scene_.unbalanced_force_ratio(),
                                     wall_stresses(scene_).mean() / 1e3));
      if (preparation_done(why)) {
        end_stage(why);
        begin_stage(driver_.stage + 1);
      }
      continue;
    }
    // Shearing.
    const double strain = axial_strain();
    // Every step: sigma_3 (the mean of the four lateral walls, what enters p and q) and each wall.
    double lateral_sum = 0.0;
    for (int w = kXMin; w <= kYMax; ++w) {
      const double stress = engine::wall_stress(scene_.walls[w]);
      lateral_sum += stress;
      driver_.lateral_wall_error_max =
          std::max(driver_.lateral_wall_error_max, std::abs(stress / config_.confining_pressure - 1.0));
    }
    driver_.lateral_error_max =
        std::max(driver_.lateral_error_max, std::abs(0.25 * lateral_sum / config_.confining_pressure - 1.0));
    if (strain >= driver_.next_output || strain >= config_.final_axial_strain) {
      record_row();
      const std::vector<double>& row = driver_.rows.back();
      driver_.inertial_number_max = std::max(driver_.inertial_number_max, row[column("inertial_number")]);
      // Wall against contact stress, where the walls carry load (a gas has none: no ratio).
      for (const auto& [w, c] : {std::pair{"sigma1_wall", "sigma1_contact"}, std::pair{"sigma3_wall", "sigma3_contact"}})
        if (row[column(w)] > 0.01 * config_.confining_pressure)
          driver_.stress_agreement_max =
              std::max(driver_.stress_agreement_max, std::abs(row[column(c)] / row[column(w)] - 1.0));
      driver_.next_output += config_.output_interval;
      progress_.update("shearing", strain / config_.final_axial_strain,
                       fmt::format("strain {:.2f}% q {:.4g} kPa", 100.0 * strain, row[column("deviatoric_stress")] / 1e3));
    }
    while (driver_.next_snapshot < kSnapshots &&
           strain >= config_.final_axial_strain * driver_.next_snapshot / (kSnapshots - 1) - 1e-12)
      snapshot(driver_.next_snapshot++);
    if (strain >= config_.final_axial_strain) driver_.stage = kDone;
  }
  progress_.finish();
  driver_.wall_time = wall_time_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - session_start).count();
  write_outputs();
  std::error_code ignored;
  std::filesystem::remove(path("checkpoint.hmc"), ignored);
  outcome.completed = true;
  outcome.summary = summary();
  return outcome;
}

OrderedJson TriaxialRun::summary() const {
  const std::size_t strain_col = column("axial_strain"), q_col = column("deviatoric_stress");
  std::vector<const std::vector<double>*> shear_rows;
  for (const auto& row : driver_.rows)
    if (row[column("stage")] == kShearing || row[column("stage")] == kDone) shear_rows.push_back(&row);
  double peak_q = 0.0, peak_strain = 0.0;
  std::vector<double> ratio, kmor, strong, force, porosity_window;
  for (const auto* row : shear_rows) {
    if ((*row)[q_col] > peak_q) {
      peak_q = (*row)[q_col];
      peak_strain = (*row)[strain_col];
    }
    // Critical state: the last 5 % of axial strain.
    if ((*row)[strain_col] >= config_.final_axial_strain - 0.05 - 1e-12) {
      ratio.push_back((*row)[column("stress_ratio")]);
      kmor.push_back((*row)[column("stress_concentration_factor")]);
      strong.push_back((*row)[column("strong_contact_fraction")]);
      force.push_back((*row)[column("mean_normal_force")]);
      porosity_window.push_back((*row)[column("porosity")]);
    }
  }
  double shear_start_porosity = 0.0;
  for (const auto& s : driver_.stages)
    if (s.name == "isotropic") shear_start_porosity = s.porosity;
  const double compaction_porosity = driver_.stages.empty() ? 0.0 : driver_.stages.front().porosity;

  const OrderedJson kinds = triaxial_config_json(config_).at("kinds");
  OrderedJson fabric = OrderedJson::array();
  for (const auto& [strain, value] : driver_.fabric) fabric.push_back({{"axial_strain", strain}, {"value", value}});
  OrderedJson stages = OrderedJson::array();
  for (const StageRecord& s : driver_.stages)
    stages.push_back({{"name", s.name}, {"ended_by", s.ended_by}, {"steps", s.steps},
                      {"unbalanced_force_ratio", s.unbalanced_force_ratio}, {"porosity", s.porosity},
                      {"mean_stress", s.mean_stress}});
  // Force CDFs of the sheared sample.
  const std::vector<engine::ContactSample> pairs = analysis::load_bearing_pairs(scene_.contact_samples());
  std::vector<double> normal, tangential;
  for (const auto& c : pairs) {
    normal.push_back(c.normal_force);
    tangential.push_back(c.shear_force);
  }
  auto cdf_json = [](const std::vector<analysis::CdfPoint>& cdf) {
    OrderedJson out = OrderedJson::array();
    for (const auto& p : cdf) out.push_back({p.value, p.probability});
    return out;
  };
  Eigen::Vector3d shear_box = Eigen::Vector3d::Zero();
  for (const auto* row : shear_rows) {
    shear_box = {(*row)[column("box_x")], (*row)[column("box_y")], (*row)[column("box_z")]};
    break;
  }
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
                 {"porosity_target_reached", compaction_porosity <= config_.target_porosity}};
  s["confining_pressure"] = config_.confining_pressure;
  s["peak"] = {{"deviatoric_stress", peak_q}, {"axial_strain", peak_strain}};
  s["critical_state_ratio"] = mean(ratio);
  s["critical_state_window"] = {config_.final_axial_strain - 0.05, config_.final_axial_strain};
  s["stress_concentration_factor"] = mean(kmor);
  s["strong_contact_fraction"] = mean(strong);
  s["mean_contact_force"] = mean(force);
  s["porosity_critical_state"] = mean(porosity_window);
  s["fabric_anisotropy"] = fabric;
  s["lateral_stress_error_max"] = driver_.lateral_error_max;            // sigma_3, every step of shearing
  s["lateral_wall_stress_error_max"] = driver_.lateral_wall_error_max;  // the worst single lateral wall
  s["wall_contact_stress_difference_max"] = driver_.stress_agreement_max;
  s["inertial_number_max"] = driver_.inertial_number_max;
  s["loading"] = {{"closing_speed", driver_.closing_speed},
                  {"strain_rate_initial", driver_.height0 > 0.0 ? driver_.closing_speed / driver_.height0 : 0.0}};
  s["contact_force_cdf"] = {{"normal", cdf_json(analysis::empirical_cdf(normal))},
                            {"tangential", cdf_json(analysis::empirical_cdf(tangential))}};
  s["stages"] = stages;
  s["timestep"] = driver_.timestep;
  if (const double critical = scene_.critical_timestep(); std::isfinite(critical))
    s["critical_timestep_contacts"] = critical;  // absent when nothing touches
  s["steps"] = scene_.steps();
  s["simulated_time"] = scene_.time();
  s["wall_time"] = driver_.wall_time;
  s["threads"] = config_.threads;  // of this (last) session; results do not depend on it
  // A fingerprint of the final state (every body, wall and contact, bit for bit): equal for two
  // runs exactly when they ended in the same state, e.g. a resumed run and an uninterrupted one.
  s["state_checksum"] = fmt::format("{:016x}", io::fnv1a64(scene_.save_state().dump()));
  s["inputs"] = triaxial_config_json(config_);
  s["hertzmorph_version"] = kVersion;
  s["plugin"] = config_.plugin;
  return s;
}

void TriaxialRun::write_outputs() {
  io::write_file_atomically(path("history.csv"), history_csv(driver_, config_));
  io::write_file_atomically(path("summary.json"), summary().dump(2) + "\n");
}

// An estimate of the shearing stage's steps made before the run: the box height at the target
// porosity and the automatic (or given) timestep; a compacted sample is within a few per cent.
double shearing_steps_estimate(const TriaxialConfig& c, double& dt, double& height) {
  double mean_volume = 0.0, mean_diameter = 0.0, total = 0.0;
  dt = c.timestep > 0.0 ? c.timestep : std::numeric_limits<double>::infinity();
  for (const ParticleKind& k : c.kinds) {
    const SemiAxes axes = semi_axes_eq5(k.shape);
    mean_volume += k.number_fraction * volume(axes);
    mean_diameter += k.number_fraction * k.shape.equivalent_diameter;
    total += k.number_fraction;
    if (c.timestep <= 0.0)
      dt = std::min(dt, engine::estimate_timestep(axes, k.material ? *k.material : c.material, c.timestep_safety).recommended());
  }
  mean_volume /= total;
  mean_diameter /= total;
  const double count = c.particles > 0 ? static_cast<double>(c.particles)
                       : c.scale == TriaxialScale::quick
                           ? 500.0
                           : (1.0 - c.target_porosity) * std::pow(c.paper_box, 3) / mean_volume;
  height = std::cbrt(count * mean_volume / (1.0 - c.target_porosity));
  const double rate = c.loading == LoadingControl::inertial_number
                          ? c.loading_value / (mean_diameter * std::sqrt(c.material.density / c.confining_pressure))
                      : c.loading == LoadingControl::strain_rate ? c.loading_value
                                                                 : c.loading_value / height;
  return c.final_axial_strain / (rate * dt);
}

}  // namespace

const ConfigFields& triaxial_config_fields() {
  static const ConfigFields fields = {
      {"particles", closed_closed(0.0, 1.0e5)},  // 0: from the scale
      {"paper_box", open_closed(0.0, 10.0, "m")},
      {"generation_friction", friction_range()},
      {"confining_pressure", open_closed(0.0, 1.0e9, "Pa")},
      {"target_porosity", open_open(0.0, 1.0)},
      {"initial_solid_fraction", closed_closed(0.01, 0.3)},
      {"inertial_number", open_closed(0.0, 1.0e3)},
      {"strain_rate", open_closed(0.0, 1.0e3, "1/s")},
      {"wall_speed", open_closed(0.0, 1.0e3, "m/s")},
      {"final_axial_strain", open_closed(0.0, 0.5)},
      {"output_interval", open_closed(0.0, 0.1)},
      {"equilibrium_ratio", open_closed(0.0, 1.0)},
      {"preparation_local_damping", closed_open(0.0, 1.0)},
      {"shearing_local_damping", closed_open(0.0, 1.0)},
      {"timestep_safety", open_closed(0.0, 1.0)},
      {"timestep", closed_closed(0.0, 1.0, "s (0: automatic)")},
      {"servo_gain", open_open(0.0, 1.0)},
      {"clump_spheres", closed_closed(1.0, 4000.0)},  // when the bodies are clumps (0: exact ellipsoids)
      {"checkpoint_interval", any_finite("s (<= 0: only on interrupt)")},
      {"max_stage_steps", closed_closed(0.0, kMaxTriaxialSteps / 4.0)},  // 0: the scale's cap
      {"threads", closed_closed(1.0, 256.0)},
  };
  return fields;
}

const char* loading_field(LoadingControl loading) {
  return loading == LoadingControl::inertial_number ? "inertial_number"
         : loading == LoadingControl::strain_rate   ? "strain_rate"
                                                    : "wall_speed";
}

void check_triaxial_config(const TriaxialConfig& c) {
  if (c.kinds.empty()) throw InputError("triaxial: the sample has no particle kinds");
  for (const ParticleKind& k : c.kinds) {
    (void)semi_axes_eq5(k.shape);  // checks aspect ratio, sphericity and diameter
    require("number_fraction", k.number_fraction, Range{0.0, 1.0, false, true, ""});
  }
  const ConfigFields& f = triaxial_config_fields();
  require_field(f, "particles", static_cast<double>(c.particles));
  require_field(f, "paper_box", c.paper_box);
  require_field(f, "generation_friction", c.generation_friction);
  require_field(f, "confining_pressure", c.confining_pressure);
  require_field(f, "target_porosity", c.target_porosity);
  require_field(f, "initial_solid_fraction", c.initial_solid_fraction);
  require_field(f, loading_field(c.loading), c.loading_value);
  require_field(f, "final_axial_strain", c.final_axial_strain);
  require_field(f, "output_interval", c.output_interval);
  require_field(f, "equilibrium_ratio", c.equilibrium_ratio);
  require_field(f, "preparation_local_damping", c.preparation_local_damping);
  require_field(f, "shearing_local_damping", c.shearing_local_damping);
  require_field(f, "timestep_safety", c.timestep_safety);
  require_field(f, "timestep", c.timestep);
  require_field(f, "servo_gain", c.servo_gain);
  if (c.clump_spheres != 0) require_field(f, "clump_spheres", static_cast<double>(c.clump_spheres));
  require_field(f, "checkpoint_interval", c.checkpoint_interval);
  require_field(f, "max_stage_steps", static_cast<double>(c.max_stage_steps));
  require_field(f, "threads", c.threads);
  // The budget, before anything runs: what cannot finish is refused with the estimate.
  double dt = 0.0, height = 0.0;
  const double shearing = shearing_steps_estimate(c, dt, height);
  const double preparation = 2.0 * static_cast<double>(stage_cap(c));
  if (!(shearing + preparation <= kMaxTriaxialSteps))
    throw ConfigFieldError(
        loading_field(c.loading), c.loading_value,
        fmt::format(": shearing to an axial strain of {} would take about {:.3g} steps of {:.3g} s (a sample about {:.3g} m "
                    "high), beyond the run's budget of {:.0e} steps; raise it (or the timestep, or lower the final strain)",
                    format_number(c.final_axial_strain), shearing, dt, height, kMaxTriaxialSteps));
}

nlohmann::ordered_json triaxial_config_json(const TriaxialConfig& c) {
  OrderedJson kinds = OrderedJson::array();
  for (const ParticleKind& k : c.kinds) {
    kinds.push_back({{"name", k.name}, {"aspect_ratio", k.shape.aspect_ratio}, {"sphericity", k.shape.sphericity_index},
                     {"equivalent_diameter", k.shape.equivalent_diameter}, {"number_fraction", k.number_fraction}});
    if (k.material) kinds.back()["material"] = material_json(*k.material);
  }
  return {{"sample", c.sample},
          {"kinds", kinds},
          {"scale", scale_name(c.scale)},
          {"particles", c.particles},
          {"paper_box", c.paper_box},
          {"seed", c.seed},
          {"material", material_json(c.material)},
          {"convention", std::string(convention_name(c.convention))},
          {"geometry", c.clump_spheres > 0 ? "clump" : "exact"},
          {"clump_spheres", c.clump_spheres},
          {"generation_friction", c.generation_friction},
          {"confining_pressure", c.confining_pressure},
          {"target_porosity", c.target_porosity},
          {"initial_solid_fraction", c.initial_solid_fraction},
          {"loading", loading_name(c.loading)},
          {"loading_value", c.loading_value},
          {"final_axial_strain", c.final_axial_strain},
          {"output_interval", c.output_interval},
          {"equilibrium_ratio", c.equilibrium_ratio},
          {"max_stage_steps", c.max_stage_steps},
          {"preparation_local_damping", c.preparation_local_damping},
          {"shearing_local_damping", c.shearing_local_damping},
          {"timestep_safety", c.timestep_safety},
          {"timestep", c.timestep},
          {"servo_gain", c.servo_gain},
          {"out_dir", c.out_dir},
          {"vtu", c.vtu},
          {"plots", c.plots},
          {"checkpoint_interval", c.checkpoint_interval},
          {"plugin", c.plugin}};
}

TriaxialConfig triaxial_config_from_json(const nlohmann::json& j) {
  TriaxialConfig c;
  // Integer fields: a JSON integer in range (a double such as 1e300 would overflow the conversion).
  auto integer = [&](const char* key, double low, double high) {
    const nlohmann::json& v = j.at(key);
    if (!v.is_number_integer())
      throw InputError(fmt::format("triaxial configuration: {} must be an integer, got {}", key, v.dump()));
    const double value = v.is_number_unsigned() ? static_cast<double>(v.get<std::uint64_t>())
                                                : static_cast<double>(v.get<std::int64_t>());
    require(fmt::format("triaxial configuration: {}", key), value, closed_closed(low, high));
    return value;
  };
  try {
    integer("particles", 0.0, 1e5);
    integer("seed", 0.0, 1.8e19);
    integer("max_stage_steps", 0.0, 1e12);
    integer("clump_spheres", 0.0, 4000.0);
    c.sample = j.at("sample");
    for (const auto& k : j.at("kinds")) {
      c.kinds.push_back({k.at("name"), {k.at("aspect_ratio"), k.at("sphericity"), k.at("equivalent_diameter")},
                         k.at("number_fraction"), std::nullopt});
      if (k.contains("material")) c.kinds.back().material = material_from_json(k.at("material"));
    }
    c.scale = j.at("scale") == "paper" ? TriaxialScale::paper : TriaxialScale::quick;
    c.particles = j.at("particles");
    c.paper_box = j.at("paper_box");
    c.seed = j.at("seed");
    c.material = material_from_json(j.at("material"));
    const auto convention = parse_convention(j.at("convention").get<std::string>());
    if (!convention) throw InputError("triaxial configuration: unknown convention " + j.at("convention").dump());
    c.convention = *convention;
    c.clump_spheres = j.at("clump_spheres");
    c.generation_friction = j.at("generation_friction");
    c.confining_pressure = j.at("confining_pressure");
    c.target_porosity = j.at("target_porosity");
    c.initial_solid_fraction = j.at("initial_solid_fraction");
    const std::string loading = j.at("loading");
    c.loading = loading == "strain_rate" ? LoadingControl::strain_rate
                : loading == "wall_speed" ? LoadingControl::wall_speed
                                          : LoadingControl::inertial_number;
    c.loading_value = j.at("loading_value");
    c.final_axial_strain = j.at("final_axial_strain");
    c.output_interval = j.at("output_interval");
    c.equilibrium_ratio = j.at("equilibrium_ratio");
    c.max_stage_steps = j.at("max_stage_steps");
    c.preparation_local_damping = j.at("preparation_local_damping");
    c.shearing_local_damping = j.at("shearing_local_damping");
    c.timestep_safety = j.at("timestep_safety");
    c.timestep = j.at("timestep");
    c.servo_gain = j.at("servo_gain");
    c.out_dir = j.at("out_dir");
    c.vtu = j.at("vtu");
    c.plots = j.at("plots");
    c.checkpoint_interval = j.at("checkpoint_interval");
    if (j.contains("plugin")) {
      const nlohmann::json& plugin = j.at("plugin");
      if (!plugin.is_null() && !(plugin.is_object() && plugin.contains("name") && plugin.at("name").is_string() &&
                                 plugin.contains("version") && plugin.at("version").is_string() &&
                                 plugin.contains("hash") && plugin.at("hash").is_string()))
        throw InputError("triaxial configuration: plugin must be null or an object with name, version and hash strings");
      c.plugin = plugin;
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(fmt::format("triaxial configuration: {}", e.what()));
  }
  check_triaxial_config(c);
  return c;
}

std::vector<ParticleKind> load_mix(const std::string& path, const io::ShapeLibrary& shapes, std::string& name) {
  const std::string text = io::read_input_file(path, "mix file", io::kMaxJsonInputBytes);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw InputError("mix file " + path + " is not valid JSON: " + e.what());
  }
  if (!j.is_object() || !j.contains("particles") || !j["particles"].is_array() || j["particles"].empty())
    throw InputError("mix file " + path + " must hold an object with a non-empty 'particles' array");
  if (j.contains("name") && !j["name"].is_string()) throw InputError("mix file " + path + ": 'name' must be a string");
  name = j.contains("name") ? j["name"].get<std::string>() : std::filesystem::path(path).stem().string();
  std::vector<ParticleKind> kinds;
  double total = 0.0;
  for (std::size_t i = 0; i < j["particles"].size(); ++i) {
    const nlohmann::json& p = j["particles"][i];
    const std::string where = fmt::format("mix file {}: particles[{}]", path, i);
    if (!p.is_object()) throw InputError(where + " must be an object");
    auto number = [&](const char* key) {
      if (!p.contains(key) || !p[key].is_number())
        throw InputError(where + ": '" + key + "' must be a number");
      return p[key].get<double>();
    };
    ParticleKind k;
    if (p.contains("shape")) {
      if (!p["shape"].is_string()) throw InputError(where + ": 'shape' must be a name from the shape library");
      k.name = p["shape"].get<std::string>();
      k.shape = shapes.find(k.name);
    } else {
      k.name = fmt::format("kind{}", i + 1);
      k.shape = {number("aspect_ratio"), number("sphericity"), number("equivalent_diameter")};
    }
    k.number_fraction = require(where + ": number_fraction", number("number_fraction"), Range{0.0, 1.0, false, true, ""});
    // A material of its own: a material file's path (relative to the mix file) or an object with a
    // material file's keys (missing ones take Table 1).
    if (p.contains("material")) {
      const nlohmann::json& m = p["material"];
      if (m.is_string()) {
        std::filesystem::path file = m.get<std::string>();
        if (file.is_relative()) file = std::filesystem::path(path).parent_path() / file;
        k.material = io::load_material(file.string());
      } else {
        k.material = material_from_object(m, where + ": material");
      }
    }
    (void)semi_axes_eq5(k.shape);
    total += k.number_fraction;
    kinds.push_back(k);
  }
  if (std::abs(total - 1.0) > 1e-6)
    throw InputError(fmt::format("mix file {}: the number fractions sum to {}, not 1", path, total));
  return kinds;
}

TriaxialOutcome run_triaxial(const plugin::ContactModelMechanical& prototype, const TriaxialConfig& config,
                             const std::atomic<bool>* interrupt) {
  check_triaxial_config(config);
  io::ensure_directory(config.out_dir);
  TriaxialRun run(prototype, config);
  run.generate();
  run.write_identity();
  return run.run(interrupt);
}

TriaxialOutcome resume_triaxial(const plugin::ContactModelMechanical& prototype, const std::string& out_dir,
                                const std::atomic<bool>* interrupt, std::uint64_t stop_at_step, bool progress,
                                int threads, const nlohmann::json& plugin) {
  const Json checkpoint = io::read_checkpoint(out_dir + "/checkpoint.hmc");
  // Its shape before anything is read from it: an object of a triaxial run with its three parts.
  const bool triaxial = checkpoint.is_object() && checkpoint.contains("kind") && checkpoint.at("kind").is_string() &&
                        checkpoint.at("kind").get<std::string>() == "triaxial";
  if (!triaxial) throw InputError("checkpoint " + out_dir + "/checkpoint.hmc is not a triaxial run's");
  for (const char* part : {"config", "driver", "scene"})
    if (!checkpoint.contains(part) || !checkpoint.at(part).is_object())
      throw InputError(fmt::format("checkpoint {}/checkpoint.hmc: '{}' is missing or not an object", out_dir, part));
  TriaxialConfig config = triaxial_config_from_json(checkpoint.at("config"));
  if (!plugin.is_null() && !config.plugin.is_null()) {
    for (const char* key : {"name", "version", "hash"})
      if (plugin.value(key, "") != config.plugin.value(key, ""))
        throw InputError(fmt::format("checkpoint {}/checkpoint.hmc: the run began with the plugin {} (version {}, hash "
                                     "{}); this is {} (version {}, hash {}): resume with the plugin that began it "
                                     "(--model {})",
                                     out_dir, config.plugin.value("name", "?"), config.plugin.value("version", "?"),
                                     config.plugin.value("hash", "?"), plugin.value("name", "?"),
                                     plugin.value("version", "?"), plugin.value("hash", "?"),
                                     config.plugin.value("path", "?")));
  }
  if (!plugin.is_null()) config.plugin = plugin;  // the path it is loaded from now
  config.out_dir = out_dir;
  config.stop_at_step = stop_at_step;
  config.progress = progress;
  config.threads = threads;
  TriaxialRun run(prototype, config);
  run.generate();  // the same bodies and clump templates, then the saved state over them
  run.restore(checkpoint);
  // The checkpoint must be this directory's run's (io/run_directory.h): not one copied from
  // another run (another seed, sample, convention, particle count or plugin).
  const Json identity = run.identity();
  auto differences = [&](const Json& other) {
    std::string keys;
    for (auto it = identity.begin(); it != identity.end(); ++it)
      if (!other.is_object() || !other.contains(it.key()) || other.at(it.key()) != it.value())
        keys += (keys.empty() ? "" : ", ") + it.key();
    if (other.is_object())
      for (auto it = other.begin(); it != other.end(); ++it)
        if (!identity.contains(it.key())) keys += (keys.empty() ? "" : ", ") + it.key();
    return keys;
  };
  if (checkpoint.contains("identity")) {
    const std::string keys = differences(checkpoint.at("identity"));
    if (!keys.empty())
      throw InputError(fmt::format("checkpoint {}/checkpoint.hmc: its state does not match its own run identity ({}); "
                                   "the file was edited", out_dir, keys));
  }
  const std::string run_file = out_dir + "/run.json";
  std::error_code missing;
  if (std::filesystem::exists(run_file, missing)) {
    Json recorded;
    try {
      recorded = Json::parse(io::read_input_file(run_file, "run identity", io::kMaxJsonInputBytes)).at("identity");
    } catch (const nlohmann::json::exception& e) {
      throw InputError(fmt::format("run identity {}: not a run.json of hertzmorph ({})", run_file, e.what()));
    }
    const std::string keys = differences(recorded);
    if (!keys.empty())
      throw InputError(fmt::format("checkpoint {}/checkpoint.hmc belongs to another run than the directory's {} (they "
                                   "differ in: {}); a checkpoint resumes only in its own run's directory",
                                   out_dir, run_file, keys));
  } else {
    run.write_identity();  // a directory from before run.json, or a run moved on its own
  }
  return run.run(interrupt);
}

}  // namespace hertzmorph::experiments
