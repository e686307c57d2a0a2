#include "experiments/twoparticle.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "engine/contact_table.h"
#include "geometry/clump.h"
#include "geometry/ellipsoid_contact.h"
#include "hertzmorph/elliptic_hertz.h"
#include "hertzmorph/input_error.h"
#include "hertzmorph/run_error.h"
#include "hertzmorph/material.h"
#include "host/contact_axes.h"
#include "host/plugin_library.h"
#include "io/progress.h"
#include "revision.h"
#include "version.h"

namespace hertzmorph::experiments {

const ConfigFields& twoparticle_config_fields() {
  static const ConfigFields fields = {{"timestep", open_closed(0.0, 1e-3, "s")},
                                      {"spheres", closed_closed(1.0, 1000.0)},
                                      {"overlap", open_closed(0.0, 1.0, "m (and less than half the shortest semi-axis)")}};
  return fields;
}

namespace {

constexpr double kMaxTwoParticleSteps = 1e8;  // both stages together; far below INT_MAX
constexpr int kProgressMinSteps = 1000000;      // about a second and more: shown
constexpr int kProgressEvery = 4096;            // steps between progress updates

double get_number(const plugin::ContactModelMechanical& model, const char* name) {
  const unsigned index = model.getPropertyIndex(name);
  if (index == 0)
    throw RunError(fmt::format("the loaded contact model '{}' has no property '{}'", model.getName(), name));
  return std::get<double>(model.getProperty(index));
}

Eigen::Vector2d get_shear(const plugin::ContactModelMechanical& model, const char* name) {
  const auto value = std::get<Eigen::Vector3d>(model.getProperty(model.getPropertyIndex(name)));
  return value.tail<2>();
}

Comparison compare(double dem, double theory) {
  Comparison c{dem, theory, 0.0};
  if (theory != 0.0) c.rel_error = std::abs(dem - theory) / std::abs(theory);
  else c.rel_error = dem == 0.0 ? 0.0 : std::numeric_limits<double>::infinity();
  return c;
}

// Rotation (body -> global) that puts the body's longest axis along global z.
Eigen::Matrix3d long_axis_up(const SemiAxes& axes) {
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  if (axes.c >= axes.a && axes.c >= axes.b) return r;
  if (axes.b >= axes.a) {  // body y -> global z
    r << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  } else {  // body x -> global z
    r << 0, 0, -1, 0, 1, 0, 1, 0, 0;
  }
  return r;
}

void check_config(const TwoParticleConfig& c) {
  check_shape(c.shape);
  if (c.geometry == TwoParticleGeometry::clump) require_field(twoparticle_config_fields(), "spheres", c.spheres);
  require_field(twoparticle_config_fields(), "overlap", c.overlap_target);
  require("normal_velocity", c.normal_velocity, positive("m/s"));
  require("shear_displacement", c.shear_displacement, non_negative("m"));
  require("shear_velocity", c.shear_velocity, positive("m/s"));
  require("initial_gap", c.initial_gap, non_negative("m"));
  require_field(twoparticle_config_fields(), "timestep", c.timestep);
  // The step budget, before anything runs (the counts below are then safe to convert to int).
  const double approach = c.initial_gap + c.overlap_target;
  const double normal_steps = approach / (c.normal_velocity * c.timestep);
  const double shear_steps = c.shear_displacement > 0.0 ? c.shear_displacement / (c.shear_velocity * c.timestep) : 0.0;
  if (!(normal_steps + shear_steps <= kMaxTwoParticleSteps))
    throw ConfigFieldError("timestep", c.timestep,
                           fmt::format(" s: the two-particle test would take about {:.3g} steps (an approach of {:.4g} m "
                                 "at {:.4g} m/s and a shear of {:.4g} m at {:.4g} m/s), more than its budget of {:.0e} "
                                 "steps; raise it to at least {:.3g} s",
                                 normal_steps + shear_steps, approach, c.normal_velocity,
                                 c.shear_displacement, c.shear_velocity, kMaxTwoParticleSteps,
                                 c.timestep * (normal_steps + shear_steps) / kMaxTwoParticleSteps));
  require("young_modulus", c.material.young_modulus, young_modulus_range());
  require("poisson_ratio", c.material.poisson_ratio, poisson_ratio_range());
  require("density", c.material.density, density_range());
  require("friction", c.material.friction, friction_range());
  require("normal_damping_ratio", c.material.normal_damping_ratio, damping_ratio_range());
  require("shear_damping_ratio", c.material.shear_damping_ratio, damping_ratio_range());
}

// The body-frame point of a turned ellipsoid whose outward normal is the global direction d.
Eigen::Vector3d support_point_body(const SemiAxes& axes, const Eigen::Matrix3d& rotation, const Eigen::Vector3d& d) {
  return support_point(axes, rotation.transpose() * d);
}

Eigen::Matrix3d body_rotation(const SemiAxes& axes, const Eigen::Quaterniond& turn) {
  return turn.toRotationMatrix() * long_axis_up(axes);
}

}  // namespace

TwoParticleTheory twoparticle_theory(const TwoParticleConfig& config) {
  const SemiAxes axes = semi_axes_eq5(config.shape);
  TwoParticleTheory t;
  t.lower_point_body = support_point_body(axes, body_rotation(axes, config.rotation_lower), Eigen::Vector3d::UnitZ());
  t.upper_point_body = support_point_body(axes, body_rotation(axes, config.rotation_upper), -Eigen::Vector3d::UnitZ());
  t.curvature_sum_lower = principal_curvatures(axes, t.lower_point_body).sum();
  t.curvature_sum_upper = principal_curvatures(axes, t.upper_point_body).sum();
  t.effective_radius = effective_radius_eq13(t.curvature_sum_lower, t.curvature_sum_upper);
  double elliptic_force = 0.0;
  if (config.convention == Convention::elliptic) {
    // The relative curvature in the global x, y axes of the tangent plane at the contact.
    const Eigen::Matrix3d rl = body_rotation(axes, config.rotation_lower).transpose();
    const Eigen::Matrix3d ru = body_rotation(axes, config.rotation_upper).transpose();
    const Eigen::Vector2d ab = elliptic::half_principal(
        elliptic::curvature_tensor(axes, t.lower_point_body, rl * Eigen::Vector3d::UnitX(), rl * Eigen::Vector3d::UnitY()) +
        elliptic::curvature_tensor(axes, t.upper_point_body, ru * Eigen::Vector3d::UnitX(), ru * Eigen::Vector3d::UnitY()));
    const elliptic::EllipticContact contact = elliptic::hertz_force(
        effective_young_modulus_eq14({config.material.young_modulus, config.material.poisson_ratio},
                                     {config.material.young_modulus, config.material.poisson_ratio}),
        ab.x(), ab.y(), config.overlap_target);
    t.effective_radius = 2.0 * contact.equivalent_radius;
    elliptic_force = contact.force;
  }
  const double body_mass = mass(axes, config.material.density);
  const double effective_mass = effective_mass_eq18(body_mass, body_mass);
  const ElasticMaterial material{config.material.young_modulus, config.material.poisson_ratio};
  const double e_e = effective_young_modulus_eq14(material, material);
  const EffectiveShear shear = effective_shear_eq22(material, material);
  t.hertz_force = config.convention == Convention::elliptic
                      ? elliptic_force
                      : hertz_normal_force_eq15(config.convention, e_e, t.effective_radius, config.overlap_target);
  const double k_n = normal_stiffness_eq18(e_e, t.effective_radius, config.overlap_target);
  t.normal_dashpot_force =
      normal_dashpot_force_eq19(config.material.normal_damping_ratio, effective_mass, k_n, config.normal_velocity);
  const double k_s = shear_stiffness_eq21(shear.shear_modulus, shear.poisson_ratio, t.effective_radius, t.hertz_force);
  t.shear_elastic_force = shear_force_total_eq23(k_s, config.shear_displacement, config.material.friction, t.hertz_force);
  t.shear_dashpot_force =
      shear_dashpot_force_eq26(config.material.shear_damping_ratio, effective_mass, k_s, config.shear_velocity);
  return t;
}

TwoParticleResult run_twoparticle(const plugin::ContactModelMechanical& prototype, const TwoParticleConfig& config) {
  check_config(config);
  TwoParticleResult result;
  result.config = config;
  result.axes = semi_axes_eq5(config.shape);
  result.mass = mass(result.axes, config.material.density);
  result.wadell_sphericity = wadell_sphericity(result.axes);
  const SemiAxes& axes = result.axes;
  if (config.overlap_target >= 0.5 * axes.shortest())
    throw ConfigFieldError("overlap", config.overlap_target,
                           out_of_range_detail(config.overlap_target,
                                               open_open(0.0, 0.5 * axes.shortest(), "m (half the shortest semi-axis)")));

  // Poses: the lower body (end 1) fixed at the origin, the upper (end 2) above it.
  // Each body's long axis along z, then its turn; the upper body's lowest point sits
  // initial_gap above the lower body's highest point.
  geometry::EllipsoidPose lower{Eigen::Vector3d::Zero(), body_rotation(axes, config.rotation_lower), axes};
  geometry::EllipsoidPose upper{Eigen::Vector3d::Zero(), body_rotation(axes, config.rotation_upper), axes};
  const Eigen::Vector3d lower_top = lower.rotation * support_point_body(axes, lower.rotation, Eigen::Vector3d::UnitZ());
  const Eigen::Vector3d upper_bottom = upper.rotation * support_point_body(axes, upper.rotation, -Eigen::Vector3d::UnitZ());
  upper.position = lower_top - upper_bottom + Eigen::Vector3d(0.0, 0.0, config.initial_gap);
  const double start_height = upper.position.z();
  const double start_x = upper.position.x();

  // Whole steps per stage, each no longer than config.timestep.
  const double approach = config.initial_gap + config.overlap_target;
  result.normal_steps = std::max(1, static_cast<int>(std::ceil(approach / (config.normal_velocity * config.timestep) - 1e-9)));
  const double dt_normal = approach / (config.normal_velocity * result.normal_steps);
  result.shear_steps =
      config.shear_displacement > 0.0
          ? std::max(1, static_cast<int>(std::ceil(config.shear_displacement / (config.shear_velocity * config.timestep) - 1e-9)))
          : 0;
  const double dt_shear =
      result.shear_steps > 0 ? config.shear_displacement / (config.shear_velocity * result.shear_steps) : dt_normal;
  result.timestep = dt_normal;

  const double effective_mass = effective_mass_eq18(result.mass, result.mass);
  const double detection_margin = 0.05 * axes.shortest();  // a contact exists while gap < this
  const bool clump = config.geometry == TwoParticleGeometry::clump;
  geometry::ClumpTemplate pack;
  if (clump) {
    pack = geometry::bubble_pack(axes, config.spheres);
    result.clump_surface_error_max = pack.surface_error_max;
    result.clump_surface_error_mean = pack.surface_error_mean;
  }

  // The contacts: the exact pair, or one per pebble pair (lower pebble, upper pebble), keyed as the
  // scene keys them (end 1 the lower body 0, end 2 the upper body 1). The table runs PFC's lifecycle:
  // created (clone + properties) when the gap drops below the margin and validated with its first
  // state, forceDisplacementLaw while active, deleted when the pair parts.
  engine::ContactTable table(prototype, config.convention, config.kernel);
  std::vector<std::int32_t> no_pair_slots, no_wall_slots;  // the scene's maps, unused here
  std::uint64_t pass = 0;
  double lambda = 0.5;
  double time = 0.0;
  double friction = 0.0;  // frictionless approach, as in the article

  struct PairGeometry {
    double gap;
    Eigen::Vector3d normal;       // from the lower body to the upper
    Eigen::Vector3d point_lower;  // surface point handed to the model, lower body's frame
    Eigen::Vector3d point_upper;
    double pebble_lower = 0.0, pebble_upper = 0.0;  // pebble radii (clumps)
  };
  const bool shapes_in_model = !(clump && config.pebble_curvature);
  // The frames the results are reported in: each contact's local axes. The fast kernel carries none,
  // so here each contact's are carried as the reference kernels carry them (from its first normal,
  // transported with it, replaced past the table's hand-over angle; no spin here, so no twist).
  result.kernel = table.kernel();
  const bool carry_frames = result.kernel == engine::ContactKernel::fast;
  std::map<std::uint64_t, plugin::LocalAxes> frames;
  auto frame_of = [&](const engine::ContactRecord& c) -> const plugin::LocalAxes& {
    return carry_frames ? frames.at(engine::key_of(c)) : c.axes;
  };

  // Detect: the contact of a pebble pair (or the exact pair) staged for this step's update.
  auto advance = [&](int pebble_lower, int pebble_upper, const PairGeometry& g, const Eigen::Vector3d& relative_velocity) {
    const std::uint64_t key = engine::pair_key(0, 1, pebble_lower, pebble_upper);
    engine::ContactRecord* c = table.find(key);
    if (c == nullptr) {
      if (g.gap >= detection_margin) return;
      engine::ContactProperties p;
      p.young_modulus_1 = p.young_modulus_2 = config.material.young_modulus;
      p.poisson_ratio_1 = p.poisson_ratio_2 = config.material.poisson_ratio;
      p.friction = friction;
      p.normal_damping_ratio = config.material.normal_damping_ratio;
      p.shear_damping_ratio = config.material.shear_damping_ratio;
      if (shapes_in_model) p.shape_1 = p.shape_2 = &config.shape;
      c = &table.create(key, 0, 1, -1, pebble_lower, pebble_upper, p, g.normal);
      ++result.contacts_created;
      if (carry_frames) frames[key] = host::initial_axes(g.normal);
    } else if (carry_frames) {
      plugin::LocalAxes& frame = frames.at(key);
      frame = c->active && frame.normal.dot(g.normal) < engine::ContactTable::kAxesReplacementCosine
                  ? host::initial_axes(g.normal)
                  : host::transport_axes(frame, g.normal);
    }
    if (g.gap < detection_margin) c->seen = pass;  // else it is deleted at the end of the step
    engine::ContactGeometry staged;
    staged.motion.normal = g.normal;
    staged.motion.relative_velocity = relative_velocity;
    staged.motion.effective_mass = effective_mass;
    const bool pebble_curvature = clump && config.pebble_curvature;
    staged.has_end_1 = staged.has_point_1 = staged.has_point_2 = true;
    staged.end_1 = {&axes, g.point_lower, &lower.rotation, pebble_curvature ? g.pebble_lower : 0.0};
    staged.end_2 = {&axes, g.point_upper, &upper.rotation, pebble_curvature ? g.pebble_upper : 0.0};
    // The contact point is not tracked here (nothing reads it: no torques on prescribed poses).
    table.stage(static_cast<std::size_t>(c - table.records().data()), g.gap, Eigen::Vector3d::Zero(), staged);
  };

  // The contacts in key order (the order of the pebble pairs), whatever order they were made in.
  auto by_key = [&]() {
    std::vector<const engine::ContactRecord*> sorted;
    for (const engine::ContactRecord& c : table.records()) sorted.push_back(&c);
    std::sort(sorted.begin(), sorted.end(), [](const engine::ContactRecord* x, const engine::ContactRecord* y) {
      return engine::key_of(*x) < engine::key_of(*y);
    });
    return sorted;
  };

  // Totals over the contacts: scalar sums of the normal parts, the vector sum of the shear parts.
  struct Totals {
    double hertz = 0.0, normal_dashpot = 0.0, effective_radius = 0.0, normal_stiffness = 0.0, shear_stiffness = 0.0;
    Eigen::Vector3d shear = Eigen::Vector3d::Zero(), shear_dashpot = Eigen::Vector3d::Zero();
    int active = 0;
  };
  auto totals = [&]() {
    Totals t;
    double strongest = -1.0;
    for (const engine::ContactRecord* c : by_key()) {
      if (!c->active) continue;
      const plugin::ContactModelMechanical& m = table.model(*c);
      const plugin::LocalAxes local = table.axes(*c);  // the axes of the model's shear components
      const double hertz = get_number(m, "hertz_force");
      t.hertz += hertz;
      t.normal_dashpot += get_number(m, "normal_dashpot_force");
      const Eigen::Vector2d s = get_shear(m, "shear_force"), d = get_shear(m, "shear_dashpot_force");
      t.shear += s.x() * local.shear_s + s.y() * local.shear_t;
      t.shear_dashpot += d.x() * local.shear_s + d.y() * local.shear_t;
      t.normal_stiffness += get_number(m, "normal_stiffness");
      t.shear_stiffness += get_number(m, "shear_stiffness");
      if (hertz > strongest) {
        strongest = hertz;
        t.effective_radius = get_number(m, "effective_radius");
      }
      ++t.active;
    }
    return t;
  };

  double smallest_gap = 0.0;  // this step's: the exact pair's, or the closest pebble pair's
  auto step = [&](int stage, const Eigen::Vector3d& relative_velocity, double dt) {
    ++pass;
    smallest_gap = std::numeric_limits<double>::infinity();
    if (!clump) {
      const geometry::EllipsoidContact contact = geometry::ellipsoid_contact(lower, upper, lambda);
      if (contact.status != geometry::ContactStatus::ok)
        throw RunError(fmt::format("narrow phase failed at t = {:.9g} s (stage {}): {}", time, stage,
                                             contact.status == geometry::ContactStatus::no_solution
                                                 ? "the normal line misses a body"
                                                 : "the Perram-Wertheim iteration did not converge"));
      lambda = contact.lambda;
      smallest_gap = contact.gap;
      advance(-1, -1, {contact.gap, contact.normal, contact.surface_point_a_body, contact.surface_point_b_body},
              relative_velocity);
    } else {
      for (int i = 0; i < static_cast<int>(pack.pebbles.size()); ++i) {
        const geometry::Pebble& pi = pack.pebbles[i];
        const Eigen::Vector3d ci = lower.position + lower.rotation * pi.centre;
        for (int j = 0; j < static_cast<int>(pack.pebbles.size()); ++j) {
          const geometry::Pebble& pj = pack.pebbles[j];
          const Eigen::Vector3d d = upper.position + upper.rotation * pj.centre - ci;
          const double distance = d.norm();
          const double gap = distance - pi.radius - pj.radius;
          smallest_gap = std::min(smallest_gap, gap);
          if (gap >= detection_margin && table.index_of(engine::pair_key(0, 1, i, j)) < 0) continue;
          const Eigen::Vector3d n = d / distance;
          const Eigen::Vector3d n_lower = lower.rotation.transpose() * n, n_upper = -(upper.rotation.transpose() * n);
          const PairGeometry g{gap, n, geometry::pebble_surface_point(axes, pi, n_lower, config.pebble_curvature),
                               geometry::pebble_surface_point(axes, pj, n_upper, config.pebble_curvature), pi.radius,
                               pj.radius};
          advance(i, j, g, relative_velocity);
        }
      }
    }
    table.update_staged(dt, false, pass, 1);  // the law of every staged contact
    const std::size_t before = table.records().size();
    table.remove_stale(pass - 1, no_pair_slots, no_wall_slots);  // pairs no longer near (or parted this step): deleted
    result.contacts_deleted += static_cast<int>(before - table.records().size());
    if (config.record_history && !table.records().empty()) {
      const Totals t = totals();
      const engine::ContactRecord& first = *by_key().front();
      const Eigen::Vector3d& s_axis = frame_of(first).shear_s;
      const Eigen::Vector3d& t_axis = frame_of(first).shear_t;
      result.history.push_back({time, stage, upper.position.x(), upper.position.z(),
                                smallest_gap, t.effective_radius,
                                t.hertz, t.normal_dashpot, t.shear.dot(s_axis), t.shear.dot(t_axis),
                                t.shear_dashpot.dot(s_axis), t.shear_dashpot.dot(t_axis), t.normal_stiffness,
                                t.shear_stiffness});
    }
  };

  // Progress every kProgressEvery steps (a clock read each time): on a log, a line per 10 %.
  io::Progress progress(config.progress && result.normal_steps + result.shear_steps >= kProgressMinSteps);
  const auto show = [&](const char* stage, int k, int steps) {
    if (k % kProgressEvery == 0 || k == steps)
      progress.update(stage, static_cast<double>(k) / steps, fmt::format("step {} of {}", k, steps));
  };

  // Stage 0: approach along the normal at normal_velocity until the overlap is overlap_target.
  show("approach", 0, result.normal_steps);
  step(0, Eigen::Vector3d::Zero(), dt_normal);
  const Eigen::Vector3d approach_velocity(0.0, 0.0, -config.normal_velocity);
  for (int k = 1; k <= result.normal_steps; ++k) {
    show("approach", k, result.normal_steps);
    time = k * dt_normal;
    upper.position.z() = k == result.normal_steps ? start_height - approach : start_height - config.normal_velocity * time;
    step(0, approach_velocity, dt_normal);
  }
  const Totals at_end_of_approach = totals();
  if (at_end_of_approach.active == 0)
    throw RunError(fmt::format(
        "two-particle test: no contact formed during the approach (the closest surfaces stayed {:.4g} m apart{})",
        smallest_gap, clump ? "; the clumps do not reach the ellipsoids' surface there: try another --spheres (an odd number puts a pebble at the middle)" : ""));
  result.contacts_at_overlap = at_end_of_approach.active;
  result.overlap_measured = -geometry::ellipsoid_contact(lower, upper, lambda).gap;
  result.effective_radius_dem = at_end_of_approach.effective_radius;
  const double hertz_dem = at_end_of_approach.hertz;
  const double normal_dashpot_dem = at_end_of_approach.normal_dashpot;

  // Stage 1: friction on, normal displacement held, tangential motion at shear_velocity.
  friction = config.material.friction;
  table.set_body_friction(friction);  // each model validated again before its next law call
  const Eigen::Vector3d shear_velocity(config.shear_velocity, 0.0, 0.0);
  const double stage_start = time;
  for (int k = 1; k <= result.shear_steps; ++k) {
    show("shear", k, result.shear_steps);
    time = stage_start + k * dt_shear;
    upper.position.x() =
        start_x + (k == result.shear_steps ? config.shear_displacement : config.shear_velocity * k * dt_shear);
    step(1, shear_velocity, dt_shear);
  }
  progress.finish();
  const Totals at_end = totals();
  if (at_end.active == 0) throw RunError("two-particle test: the contact opened during the tangential stage");
  const double shear_elastic_dem = at_end.shear.norm();
  const double shear_dashpot_dem = result.shear_steps > 0 ? at_end.shear_dashpot.norm() : 0.0;

  const TwoParticleTheory theory = twoparticle_theory(config);
  result.theory = theory;
  result.effective_radius_theory = theory.effective_radius;
  result.hertz = compare(hertz_dem, theory.hertz_force);
  result.normal_dashpot = compare(normal_dashpot_dem, theory.normal_dashpot_force);
  result.shear_elastic = compare(shear_elastic_dem, theory.shear_elastic_force);
  result.shear_dashpot = compare(shear_dashpot_dem, result.shear_steps > 0 ? theory.shear_dashpot_force : 0.0);
  result.max_rel_error = std::max({result.hertz.rel_error, result.normal_dashpot.rel_error,
                                   result.shear_elastic.rel_error, result.shear_dashpot.rel_error});
  result.passed = result.max_rel_error <= result.tolerance;
  return result;
}

std::string history_csv(const TwoParticleResult& result) {
  std::ostringstream out;
  out << "# hertzmorph twoparticle history; shape " << result.config.shape_name << ", convention "
      << convention_name(result.config.convention) << "; SI units\n";
  out << "time,stage,upper_x,upper_z,gap,effective_radius,hertz_force,normal_dashpot_force,shear_force_s,"
         "shear_force_t,shear_dashpot_force_s,shear_dashpot_force_t,normal_stiffness,shear_stiffness\n";
  for (const HistoryRow& r : result.history) {
    out << fmt::format("{:.9e},{},{:.12e},{:.12e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e}\n",
                       r.time, r.stage, r.upper_x, r.upper_z, r.gap, r.effective_radius, r.hertz_force,
                       r.normal_dashpot_force, r.shear_force_s, r.shear_force_t, r.shear_dashpot_s, r.shear_dashpot_t,
                       r.normal_stiffness, r.shear_stiffness);
  }
  return out.str();
}

}  // namespace hertzmorph::experiments

namespace hertzmorph::experiments {

nlohmann::ordered_json summary_json(const TwoParticleResult& r) {
  auto comparison = [](const Comparison& c) {
    return nlohmann::ordered_json{{"dem", c.dem}, {"theory", c.theory}, {"rel_error", c.rel_error}};
  };
  const TwoParticleConfig& c = r.config;
  return nlohmann::ordered_json{
      {"shape",
       {{"name", c.shape_name},
        {"aspect_ratio", c.shape.aspect_ratio},
        {"sphericity", c.shape.sphericity_index},
        {"equivalent_diameter", c.shape.equivalent_diameter},
        {"semi_axes", {r.axes.a, r.axes.b, r.axes.c}},
        {"wadell_sphericity", r.wadell_sphericity},
        {"mass", r.mass}}},
      {"convention", convention_name(c.convention)},
      {"orientation",
       {{"lower", {c.rotation_lower.w(), c.rotation_lower.x(), c.rotation_lower.y(), c.rotation_lower.z()}},
        {"upper", {c.rotation_upper.w(), c.rotation_upper.x(), c.rotation_upper.y(), c.rotation_upper.z()}},
        {"convention", "turn quaternions (w, x, y, z) applied after the long axis is put along z"}}},
      {"contact_point",
       {{"lower_body_frame", {r.theory.lower_point_body.x(), r.theory.lower_point_body.y(), r.theory.lower_point_body.z()}},
        {"upper_body_frame", {r.theory.upper_point_body.x(), r.theory.upper_point_body.y(), r.theory.upper_point_body.z()}},
        {"curvature_sum_lower", r.theory.curvature_sum_lower},
        {"curvature_sum_upper", r.theory.curvature_sum_upper}}},
      {"normal",
       {{"overlap", c.overlap_target},
        {"overlap_measured", r.overlap_measured},
        {"velocity", c.normal_velocity},
        {"R_m", r.effective_radius_dem},
        {"R_m_theory", r.effective_radius_theory},
        {"hertz", comparison(r.hertz)},
        {"dashpot", comparison(r.normal_dashpot)}}},
      {"tangential",
       {{"displacement", c.shear_displacement},
        {"velocity", c.shear_velocity},
        {"elastic", comparison(r.shear_elastic)},
        {"dashpot", comparison(r.shear_dashpot)}}},
      {"geometry",
       {{"kind", c.geometry == TwoParticleGeometry::clump ? "clump" : "exact"},
        {"spheres", c.geometry == TwoParticleGeometry::clump ? c.spheres : 0},
        {"curvature", c.geometry == TwoParticleGeometry::clump && c.pebble_curvature ? "pebble" : "ellipsoid"},
        {"surface_error_max", r.clump_surface_error_max},
        {"surface_error_mean", r.clump_surface_error_mean},
        {"contacts_at_overlap", r.contacts_at_overlap}}},
      {"max_rel_error", r.max_rel_error},
      {"tolerance", r.tolerance},
      {"passed", r.passed},
      {"material",
       {{"young_modulus", c.material.young_modulus},
        {"poisson_ratio", c.material.poisson_ratio},
        {"density", c.material.density},
        {"friction", c.material.friction},
        {"normal_damping_ratio", c.material.normal_damping_ratio},
        {"shear_damping_ratio", c.material.shear_damping_ratio}}},
      {"run",
       {{"timestep", r.timestep},
        {"normal_steps", r.normal_steps},
        {"shear_steps", r.shear_steps},
        {"initial_gap", c.initial_gap},
        {"contacts_created", r.contacts_created},
        {"kernel", engine::kernel_name(r.kernel)},
        {"kernel_version", engine::kernel_version(r.kernel)},
        {"hertzmorph_version", kVersion}, {"hertzmorph_revision", kRevision}}}};
}

Eigen::Quaterniond compose_turns(const std::vector<Turn>& turns, const std::string& option) {
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  for (const Turn& t : turns) {
    if (t.axis != 'x' && t.axis != 'y' && t.axis != 'z')
      throw InputError(option + ": axis '" + std::string(1, t.axis) + "' is unknown; valid axes are x, y, z");
    require(option + " angle", t.degrees, closed_closed(-360.0, 360.0, "degrees"));
    const Eigen::Vector3d unit = t.axis == 'x' ? Eigen::Vector3d::UnitX() : t.axis == 'y' ? Eigen::Vector3d::UnitY()
                                                                                          : Eigen::Vector3d::UnitZ();
    q = Eigen::Quaterniond(Eigen::AngleAxisd(t.degrees * kPi / 180.0, unit)) * q;
  }
  return q;
}

}  // namespace hertzmorph::experiments
