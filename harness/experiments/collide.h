// `harness collide`: a two-body impact through the engine and the loaded plugin, for
// verification against the Hertz closed forms and for users.
//
// Set-up: body B (or a fixed wall, the plane z = 0 with normal +z) below; body A above, with a
// gap of initial_gap between their lowest and highest points along z, moving toward B at
// `speed` with the impact angle measured from -z (0 = head on, tangential part along +x).
// B is free and at rest. The run ends when the bodies have parted (or at max_time).
#pragma once

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "engine/contact_kernel.h"
#include "experiments/config_fields.h"
#include "hertzmorph/contact_model_mechanical.h"
#include "hertzmorph/ellipsoid.h"
#include "hertzmorph/force_law.h"
#include "io/inputs.h"

namespace hertzmorph::experiments {

// The configuration's checked numbers by field name (experiments/config_fields.h).
const ConfigFields& collide_config_fields();

// The command line's and Python's defaults beyond CollideConfig's own: the bodies (a library
// particle), and the pebbles per clump when the geometry is clumps.
inline constexpr const char* kCollideDefaultBody = "P1";
inline constexpr int kCollideDefaultSpheres = 10;

struct CollideConfig {
  std::string name_a = "custom", name_b = "custom";
  ShapeParameters a{1.0, 1.0, 0.0063};
  std::optional<ShapeParameters> b = ShapeParameters{1.0, 1.0, 0.0063};  // nullopt: a fixed flat wall
  Eigen::Quaterniond rotation_a = Eigen::Quaterniond::Identity();
  Eigen::Quaterniond rotation_b = Eigen::Quaterniond::Identity();
  Eigen::Vector3d spin_a = Eigen::Vector3d::Zero();  // rad/s
  Eigen::Vector3d spin_b = Eigen::Vector3d::Zero();
  double speed = 1.0;          // m/s, relative approach speed of the centres
  double angle = 0.0;          // degrees from the normal
  Material material;       // Table 1 by default
  // Each body's own material (a mixed pair; a contact takes its two ends'), else `material`.
  std::optional<Material> material_a, material_b;
  Convention convention = Convention::paper;
  engine::ContactKernel kernel = engine::kDefaultKernel;  // the contact-law kernel asked for
  double timestep = 0.0;       // s; 0: automatic (min of 0.2 x the Rayleigh estimate, t_H / 200)
  double initial_gap = 0.0;    // m; 0: 1e-3 x the shortest semi-axis
  double wall_young_modulus = 0.0;  // Pa; 0: the wall has the particles' material (1e30: rigid)
  bool energy_tracking = true;
  int clump_spheres = 0;       // > 0: both bodies are bubble-packed clumps of this many pebbles
  bool pebble_curvature = false;  // clumps: the pebble's curvature (PFC) instead of the ellipsoid's
  std::string vtu_directory;   // if set: ParaView snapshots (bodies_NNNN.vtu, contacts_NNNN.vtu, collide.pvd)
  int vtu_frames = 50;         // snapshots over the run
};

struct CollideResult {
  CollideConfig config;
  engine::ContactKernel kernel = engine::kDefaultKernel;  // the kernel that ran
  double timestep = 0.0;
  std::uint64_t steps = 0;
  double contact_duration = 0.0;  // s, from the first to the last active step
  double max_overlap = 0.0;       // m
  double max_normal_force = 0.0;  // N
  double restitution_normal = 0.0;
  double restitution_tangential = 0.0;  // NaN-free: 0 when there is no tangential approach
  Eigen::Vector3d contact_normal = Eigen::Vector3d::UnitZ();  // at first contact, from B to A
  Eigen::Vector3d rebound_angular_velocity_a = Eigen::Vector3d::Zero();
  Eigen::Vector3d rebound_angular_velocity_b = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_a_after = Eigen::Vector3d::Zero(), velocity_b_after = Eigen::Vector3d::Zero();
  double energy_initial = 0.0, energy_final = 0.0, energy_dashpot = 0.0, energy_slip = 0.0;  // J
  Eigen::Vector3d momentum_initial = Eigen::Vector3d::Zero(), momentum_final = Eigen::Vector3d::Zero();
  Eigen::Vector3d angular_momentum_initial = Eigen::Vector3d::Zero(), angular_momentum_final = Eigen::Vector3d::Zero();
  double mass_a = 0.0, mass_b = 0.0;
  double timestep_recommended = 0.0;  // s, 0.2 x the Rayleigh estimate with the off-centre reduction
  std::vector<std::string> warnings;  // e.g. a user timestep above the recommended one
};

CollideResult run_collide(const plugin::ContactModelMechanical& prototype, const CollideConfig& config);

nlohmann::ordered_json collide_json(const CollideResult& result);

}  // namespace hertzmorph::experiments
