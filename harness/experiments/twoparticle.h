// The article's two-particle validation (Section 3.1), run through a loaded contact-model plugin.
//
// Two identical ellipsoids tip to tip along their long axes; the lower one fixed, the upper one
// moved along the normal at normal_velocity until the overlap is overlap_target (frictionless),
// then, with the normal displacement held, moved shear_displacement along the contact plane at
// shear_velocity (friction on). All other degrees of freedom are fixed. Each step the contact
// geometry comes from the bodies' actual poses (narrow phase), the forces from the plugin.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "engine/contact_kernel.h"
#include "experiments/config_fields.h"
#include "hertzmorph/contact_model_mechanical.h"
#include "hertzmorph/ellipsoid.h"
#include "hertzmorph/force_law.h"
#include "io/inputs.h"
#include <nlohmann/json.hpp>

namespace hertzmorph::experiments {

enum class TwoParticleGeometry { exact, clump };

// The configuration's checked numbers by field name (experiments/config_fields.h).
const ConfigFields& twoparticle_config_fields();

struct TwoParticleConfig {
  std::string shape_name = "custom";
  ShapeParameters shape{0.5, 0.25, 0.0063};
  Convention convention = Convention::paper;
  // The contact-law path (engine/contact_table.h): the plugin's batch law or PFC's per-contact calls.
  engine::ContactKernel kernel = engine::kDefaultKernel;
  Material material;                 // Table 1 by default
  double overlap_target = 5e-6;          // m
  double normal_velocity = 1.0;          // m/s
  double shear_displacement = 0.5e-6;    // m
  double shear_velocity = 0.5;           // m/s
  double initial_gap = 1e-6;             // m, the gap before the approach starts
  double timestep = 1e-8;                // s, upper bound; reduced so each stage has whole steps
  bool record_history = true;
  // A progress line on stderr (io/progress.h) for a run of kProgressMinSteps steps or more; a
  // shorter run (the default one takes 700) says nothing until its result.
  bool progress = false;
  // Turns applied (about global axes) to each body after its long axis is put along z; the
  // approach stays along z. Identity: tip to tip.
  Eigen::Quaterniond rotation_lower = Eigen::Quaterniond::Identity();
  Eigen::Quaterniond rotation_upper = Eigen::Quaterniond::Identity();
  // exact: the ellipsoids themselves (Perram-Wertheim); clump: each a bubble pack of `spheres`
  // pebbles (geometry/clump.h), every touching pebble pair a contact of its own.
  TwoParticleGeometry geometry = TwoParticleGeometry::exact;
  int spheres = 10;
  // Clumps only: true hands the model the pebble's curvature (PFC's default); false (the
  // article's way) the ellipsoid's curvature where the pebble's normal meets the ellipsoid.
  bool pebble_curvature = false;
};

struct Comparison {
  double dem = 0.0;
  double theory = 0.0;
  double rel_error = 0.0;  // |dem - theory| / |theory| (0 when both are 0)
};

struct HistoryRow {
  double time;            // s
  int stage;              // 0 normal approach, 1 tangential
  double upper_x, upper_z;  // m, upper body's centre
  double gap;             // m, from the narrow phase
  double effective_radius;  // m, R_m reported by the plugin
  double hertz_force, normal_dashpot_force;  // N
  double shear_force_s, shear_force_t;       // N, elastic, local axes
  double shear_dashpot_s, shear_dashpot_t;   // N
  double normal_stiffness, shear_stiffness;  // N/m
};

// The analytic values the test is compared with (Eqs 13, 15, 19, 23, 26), N and m, at the exact
// contact point: the lower body's highest point and the upper body's lowest (where the surface
// normals are +z and -z), which the set-up puts one above the other.
struct TwoParticleTheory {
  Eigen::Vector3d lower_point_body = Eigen::Vector3d::Zero();  // contact point, lower body's frame
  Eigen::Vector3d upper_point_body = Eigen::Vector3d::Zero();  // contact point, upper body's frame
  double curvature_sum_lower = 0.0, curvature_sum_upper = 0.0;  // 1/m, closed form there
  double effective_radius = 0.0;
  double hertz_force = 0.0;
  double normal_dashpot_force = 0.0;
  double shear_elastic_force = 0.0;
  double shear_dashpot_force = 0.0;
};
struct TwoParticleResult {
  TwoParticleConfig config;
  SemiAxes axes{0.0, 0.0, 0.0};
  double mass = 0.0;                 // kg, each body
  double wadell_sphericity = 0.0;
  double timestep = 0.0;             // s, actually used
  engine::ContactKernel kernel = engine::kDefaultKernel;  // the kernel that ran (the plugin may lack the one asked)
  int normal_steps = 0, shear_steps = 0;
  double overlap_measured = 0.0;     // m, narrow-phase overlap at the end of the approach
  double effective_radius_dem = 0.0;     // m, R_m from the plugin at the end of the approach
  double effective_radius_theory = 0.0;  // m, Eq 13 from the tip curvatures in closed form
  Comparison hertz, normal_dashpot, shear_elastic, shear_dashpot;
  TwoParticleTheory theory;          // the analytic values and the exact contact point
  double max_rel_error = 0.0;
  double tolerance = 0.05;
  bool passed = false;
  int contacts_created = 0, contacts_deleted = 0;
  int contacts_at_overlap = 0;        // active contacts at the end of the approach (clumps: pebble pairs)
  double clump_surface_error_max = 0.0, clump_surface_error_mean = 0.0;  // relative, clumps only
  std::vector<HistoryRow> history;
};

TwoParticleTheory twoparticle_theory(const TwoParticleConfig& config);

// A turn of a body about a global axis ('x', 'y' or 'z'), degrees in [-360, 360].
struct Turn {
  char axis;
  double degrees;
};
// The turns applied in order (each about the global axes, after the ones before), as
// TwoParticleConfig::rotation_lower / rotation_upper: the command line's --rotate-* and Python's
// rotate_lower / rotate_upper. InputError naming `option` for an axis or an angle out of range (the
// range is checked in degrees: 1e308 degrees was finite but inf in radians).
Eigen::Quaterniond compose_turns(const std::vector<Turn>& turns, const std::string& option);

// Runs the test with a fresh contact cloned from the plugin's prototype. Throws
// hertzmorph::InputError on bad configuration values, std::runtime_error if the narrow phase fails.
TwoParticleResult run_twoparticle(const plugin::ContactModelMechanical& prototype, const TwoParticleConfig& config);

std::string history_csv(const TwoParticleResult& result);

// The summary in the documented JSON form (README), SI units.
nlohmann::ordered_json summary_json(const TwoParticleResult& result);

}  // namespace hertzmorph::experiments
