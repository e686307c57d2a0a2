#include "experiments/collide.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "engine/scene.h"
#include "engine/timestep.h"
#include "hertzmorph/input_error.h"
#include "hertzmorph/material.h"
#include "io/atomic_file.h"
#include "export/vtu.h"
#include "revision.h"
#include "version.h"

namespace hertzmorph::experiments {

const ConfigFields& collide_config_fields() {
  static const ConfigFields fields = {{"speed", positive("m/s")},
                                      {"angle", closed_open(0.0, 90.0, "degrees")},
                                      {"timestep", closed_open(0.0, 1e-2, "s (0: automatic)")},
                                      {"clump_spheres", closed_closed(1.0, 1000.0)}};
  return fields;
}

namespace {

Eigen::Vector3d total_angular_momentum(const engine::Bodies& bodies) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < bodies.size(); ++i)
    sum += bodies.angular_momentum[i] + bodies.position[i].cross(bodies.mass[i] * bodies.velocity[i]);
  return sum;
}

Eigen::Vector3d total_momentum(const engine::Bodies& bodies) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < bodies.size(); ++i) sum += bodies.mass[i] * bodies.velocity[i];
  return sum;
}

}  // namespace

CollideResult run_collide(const plugin::ContactModelMechanical& prototype, const CollideConfig& config) {
  check_shape(config.a);
  if (config.b) check_shape(*config.b);
  const ConfigFields& fields = collide_config_fields();
  require_field(fields, "speed", config.speed);
  require_field(fields, "angle", config.angle);
  require_field(fields, "timestep", config.timestep);
  if (config.clump_spheres > 0) require_field(fields, "clump_spheres", config.clump_spheres);
  require("initial_gap", config.initial_gap, non_negative("m"));
  for (double s : {config.spin_a.x(), config.spin_a.y(), config.spin_a.z(), config.spin_b.x(), config.spin_b.y(),
                   config.spin_b.z()})
    require("spin", s, any_finite("rad/s"));

  // The narrow phase is verified down to aspect 0.2 (tests); below 1e-3 the semi-axes' squares
  // span more than the precision it needs.
  for (const ShapeParameters* shape : {&config.a, config.b ? &*config.b : nullptr}) {
    if (shape == nullptr) continue;
    const SemiAxes s = semi_axes_eq5(*shape);
    if (s.shortest() < 1e-3 * s.longest())
      throw InputError(fmt::format("body shape Omega = {:.4g}, S = {:.4g} has semi-axes {:.4g}, {:.4g}, {:.4g} m: the "
                                   "shortest is below 1e-3 of the longest, outside what the narrow phase supports",
                                   shape->aspect_ratio, shape->sphericity_index, s.a, s.b, s.c));
  }
  CollideResult result;
  result.config = config;
  engine::Scene scene(prototype, config.material, config.convention);
  scene.settings.energy_tracking = config.energy_tracking;
  scene.settings.kernel = config.kernel;
  engine::Bodies& bodies = scene.bodies;
  // Each body's material: its own (a scene material of its own) or the run's (the scene's, index 0).
  const Material material_a = config.material_a.value_or(config.material);
  const Material material_b = config.material_b.value_or(config.material);
  const std::uint32_t index_a = config.material_a ? scene.add_material(material_a) : 0;
  const std::uint32_t index_b = config.material_b ? scene.add_material(material_b) : 0;

  const SemiAxes axes_a = semi_axes_eq5(config.a);
  const double gap = config.initial_gap > 0.0 ? config.initial_gap : 1e-3 * axes_a.shortest();
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  double top_of_b = 0.0;
  std::size_t b = 0;
  const bool wall = !config.b.has_value();
  if (!wall) {
    b = bodies.add(*config.b, material_b.density, Eigen::Vector3d::Zero(), config.rotation_b, index_b);
    top_of_b = half_width(bodies.axes[b], config.rotation_b.conjugate() * up);
  } else {
    engine::Wall floor;
    scene.walls.push_back(floor);
    scene.walls.back().friction = config.material.friction;
    scene.walls.back().young_modulus = config.wall_young_modulus;
  }
  const std::size_t a = bodies.add(config.a, material_a.density,
                                   Eigen::Vector3d(0.0, 0.0, top_of_b + half_width(axes_a, config.rotation_a.conjugate() * up) + gap),
                                   config.rotation_a, index_a);
  const double angle = config.angle * kPi / 180.0;
  bodies.velocity[a] = config.speed * Eigen::Vector3d(std::sin(angle), 0.0, -std::cos(angle));
  bodies.set_angular_velocity(a, config.spin_a);
  if (!wall) bodies.set_angular_velocity(b, config.spin_b);
  if (config.clump_spheres > 0) {
    scene.settings.pebble_curvature = config.pebble_curvature;
    scene.make_clump(a, config.clump_spheres);
    if (!wall) scene.make_clump(b, config.clump_spheres);
  }
  result.mass_a = bodies.mass[a];
  result.mass_b = wall ? INFINITY : bodies.mass[b];

  // Timestep: 0.2 x the Rayleigh estimate with the off-centre reduction (the smaller of the two
  // bodies'), and 200 steps in the Hertz contact time of two spheres of the shortest semi-axes
  // (an estimate: side contacts of elongated bodies are stiffer and shorter).
  double dt = config.timestep;
  engine::TimestepEstimate estimate = engine::estimate_timestep(axes_a, material_a);
  if (!wall) {
    const engine::TimestepEstimate other = engine::estimate_timestep(bodies.axes[b], material_b);
    if (other.critical < estimate.critical) estimate = other;
  }
  result.timestep_recommended = estimate.recommended();
  if (dt > estimate.recommended())
    result.warnings.push_back(fmt::format(
        "--dt {:.4g} s is {:.3g} times the recommended timestep {:.4g} s (0.2 x the Rayleigh estimate {:.4g} s "
        "reduced {:.3g}x for off-centre contacts)",
        dt, dt / estimate.recommended(), estimate.recommended(), estimate.rayleigh, std::sqrt(estimate.mass_factor)));
  if (dt == 0.0) {
    const double r_a = axes_a.shortest();
    const double r_b = wall ? INFINITY : bodies.axes[b].shortest();
    const double r_star = wall ? r_a : r_a * r_b / (r_a + r_b);
    const ElasticMaterial ma{material_a.young_modulus, material_a.poisson_ratio};
    const ElasticMaterial mb = wall ? ma : ElasticMaterial{material_b.young_modulus, material_b.poisson_ratio};
    const double t_hertz = engine::hertz_contact_time(effective_mass_eq18(result.mass_a, result.mass_b), r_star,
                                                      effective_young_modulus_eq14(ma, mb), config.speed);
    dt = std::min(estimate.recommended(), t_hertz / 200.0);
    if (!(dt > 0.0 && dt < 1e-2))
      throw InputError(fmt::format("the automatic timestep is {:.4g} s, outside (0, 0.01) s: check young_modulus "
                                   "({:.4g} Pa), density ({:.4g} kg/m^3), --velocity ({:.4g} m/s) and the body sizes",
                                   dt, config.material.young_modulus, config.material.density, config.speed));
  }
  result.timestep = dt;
  // Refuse runs that cannot work: a body moving further than its contact margin in one step would
  // skip contacts; more than 1e8 steps would not finish.
  const double margin = scene.settings.detection_margin * (wall ? axes_a.shortest() : std::min(axes_a.shortest(), bodies.axes[b].shortest()));
  const double reach_per_step = (config.speed + config.spin_a.norm() * axes_a.longest() +
                                 (wall ? 0.0 : config.spin_b.norm() * bodies.axes[b].longest())) * dt;
  if (reach_per_step > margin)
    throw ConfigFieldError("speed", config.speed,
                           fmt::format(" m/s (with the spins) moves a body {:.4g} m per step of {:.4g} s, more than its "
                                       "contact margin {:.4g} m: lower it or the timestep",
                                       reach_per_step, dt, margin));
  const double expected_steps = (gap / (config.speed * std::cos(angle)) + 400.0 * dt) / dt;
  if (!(expected_steps < 1e8))
    throw ConfigFieldError("speed", config.speed,
                           fmt::format(" m/s: the run would take about {:.3g} steps (more than 1e8): the approach {:.4g} m at "
                                       "{:.4g} m/s normal speed with a timestep of {:.4g} s; raise it, lower the angle or "
                                       "raise the timestep",
                                       expected_steps, gap, config.speed * std::cos(angle), dt));

  result.energy_initial = scene.kinetic_energy();
  result.momentum_initial = total_momentum(bodies);
  result.angular_momentum_initial = total_angular_momentum(bodies);
  const Eigen::Vector3d relative_before = bodies.velocity[a] - (wall ? Eigen::Vector3d::Zero() : bodies.velocity[b]);

  scene.initialise(dt);
  std::vector<io::PvdEntry> frames;
  const auto snapshot = [&]() {
    if (config.vtu_directory.empty()) return;
    const std::string stem = fmt::format("{:04d}.vtu", frames.size() / 2);
    io::write_bodies_vtu(config.vtu_directory + "/bodies_" + stem, scene);
    io::write_contacts_vtu(config.vtu_directory + "/contacts_" + stem, scene);
    frames.push_back({scene.time(), "bodies_" + stem, 0});
    frames.push_back({scene.time(), "contacts_" + stem, 1});
  };
  if (!config.vtu_directory.empty()) io::ensure_directory(config.vtu_directory);
  snapshot();
  // Time to close the gap, then a generous bound on the contact (10x the slowest Hertz estimate).
  const double max_time = 4.0 * gap / (config.speed * std::cos(angle)) + 1e6 * dt;
  double first_contact = -1.0, last_contact = -1.0;
  bool parted = false;
  // Snapshots: evenly over the expected run (approach plus twice the Hertz contact time).
  const double expected = gap / (config.speed * std::cos(angle)) + 2.0 * 200.0 * dt;
  const std::uint64_t every = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(expected / dt / std::max(1, config.vtu_frames)));
  while (scene.time() < max_time) {
    scene.step(dt);
    if (scene.steps() % every == 0) snapshot();
    bool touching = false;
    double normal_force = 0.0;  // summed over the pair's contacts (several for clumps)
    for (const engine::ContactRecord& c : scene.contacts()) {
      if (!c.active) continue;
      touching = true;
      if (first_contact < 0.0) {
        first_contact = scene.time();
        result.contact_normal = c.axes.normal;  // from end 1 (B or the wall) to end 2 (A)
      }
      result.max_overlap = std::max(result.max_overlap, -c.gap);
      normal_force += scene.contact_table().local_force(c).x();
    }
    result.max_normal_force = std::max(result.max_normal_force, normal_force);
    if (touching) last_contact = scene.time();
    // Parted: no contact force (no active contact) and the centres separating along the first
    // normal. Waiting for the bodies to leave the detection margin instead made slow or grazing
    // impacts run out of time ("still in contact") long after the contact had ended.
    if (first_contact >= 0.0 && !touching) {
      const Eigen::Vector3d relative = bodies.velocity[a] - (wall ? Eigen::Vector3d::Zero() : bodies.velocity[b]);
      if (relative.dot(result.contact_normal) > 0.0) {
        parted = true;
        break;
      }
    }
  }
  if (first_contact < 0.0)
    throw engine::EngineError(fmt::format("collide: the bodies never touched within {:.3g} s", max_time));
  if (!parted)
    throw engine::EngineError(fmt::format("collide: the bodies were still in contact after {:.3g} s", max_time));
  snapshot();
  if (!config.vtu_directory.empty()) io::write_pvd(config.vtu_directory + "/collide.pvd", frames);
  result.steps = scene.steps();
  result.contact_duration = last_contact - first_contact + dt;
  const Eigen::Vector3d relative_after = bodies.velocity[a] - (wall ? Eigen::Vector3d::Zero() : bodies.velocity[b]);
  // Normal: along the first contact normal (the body pair's end 1 is B, end 2 is A: the normal
  // points from B to A, so the approach velocity has a negative component along it).
  const Eigen::Vector3d n = result.contact_normal;
  result.restitution_normal = -relative_after.dot(n) / relative_before.dot(n);
  const Eigen::Vector3d tangential_before = relative_before - relative_before.dot(n) * n;
  if (tangential_before.norm() > 1e-12 * config.speed) {
    const Eigen::Vector3d t = tangential_before.normalized();
    result.restitution_tangential = relative_after.dot(t) / tangential_before.norm();
  }
  result.velocity_a_after = bodies.velocity[a];
  result.rebound_angular_velocity_a = bodies.angular_velocity(a);
  if (!wall) {
    result.velocity_b_after = bodies.velocity[b];
    result.rebound_angular_velocity_b = bodies.angular_velocity(b);
  }
  result.energy_final = scene.kinetic_energy();
  result.energy_dashpot = scene.dashpot_energy();
  result.energy_slip = scene.slip_energy();
  result.momentum_final = total_momentum(bodies);
  result.angular_momentum_final = total_angular_momentum(bodies);
  result.kernel = scene.kernel();
  return result;
}

nlohmann::ordered_json collide_json(const CollideResult& r) {
  auto vec = [](const Eigen::Vector3d& v) { return nlohmann::ordered_json{v.x(), v.y(), v.z()}; };
  auto body = [](const std::string& name, const ShapeParameters& s) {
    const SemiAxes axes = semi_axes_eq5(s);
    return nlohmann::ordered_json{{"name", name},
                                  {"aspect_ratio", s.aspect_ratio},
                                  {"sphericity", s.sphericity_index},
                                  {"equivalent_diameter", s.equivalent_diameter},
                                  {"semi_axes", {axes.a, axes.b, axes.c}}};
  };
  const CollideConfig& c = r.config;
  nlohmann::ordered_json out;
  out["a"] = body(c.name_a, c.a);
  out["b"] = c.b ? body(c.name_b, *c.b) : nlohmann::ordered_json{{"name", "wall"}};
  out["convention"] = convention_name(c.convention);
  out["velocity"] = c.speed;
  out["angle"] = c.angle;
  out["contact_duration"] = r.contact_duration;
  out["max_overlap"] = r.max_overlap;
  out["max_normal_force"] = r.max_normal_force;
  out["restitution_normal"] = r.restitution_normal;
  out["restitution_tangential"] = r.restitution_tangential;
  out["rebound_angular_velocity"] = {{"a", vec(r.rebound_angular_velocity_a)}, {"b", vec(r.rebound_angular_velocity_b)}};
  out["energy"] = {{"initial", r.energy_initial}, {"final", r.energy_final}, {"dashpot", r.energy_dashpot},
                   {"slip", r.energy_slip}};
  out["steps"] = r.steps;
  out["dt"] = r.timestep;
  out["dt_recommended"] = r.timestep_recommended;
  out["warnings"] = r.warnings;
  out["material"] = material_json(c.material);
  out["material_a"] = material_json(c.material_a.value_or(c.material));
  out["material_b"] = material_json(c.material_b.value_or(c.material));
  out["kernel"] = engine::kernel_name(r.kernel);
  out["kernel_version"] = engine::kernel_version(r.kernel);
  out["hertzmorph_version"] = kVersion;
  out["hertzmorph_revision"] = kRevision;
  return out;
}

}  // namespace hertzmorph::experiments
