// Scene queries for the analysis (contact samples, unbalanced force), the friction switch of a
// triaxial test, and the save/restore of the whole dynamic state for checkpoints.
#include <cmath>
#include <fmt/format.h>

#include "engine/scene.h"
#include "hertzmorph/input_error.h"

namespace hertzmorph::engine {
namespace {

using Json = nlohmann::json;

Json vec(const Eigen::Vector3d& v) { return Json::array({v.x(), v.y(), v.z()}); }
Eigen::Vector3d vec(const Json& j) { return {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()}; }

template <class T, class F>
Json column(const std::vector<T>& values, F&& to_json) {
  Json out = Json::array();
  for (const T& v : values) out.push_back(to_json(v));
  return out;
}

template <class T, class F>
void read_column(const Json& j, const char* name, std::size_t expected, std::vector<T>& out, F&& from_json) {
  const Json& values = j.at(name);
  if (values.size() != expected)
    throw EngineError(fmt::format("checkpoint: bodies.{} has {} entries, expected {}", name, values.size(), expected));
  out.resize(expected);
  for (std::size_t i = 0; i < expected; ++i) out[i] = from_json(values[i]);
}

}  // namespace

std::vector<ContactSample> Scene::contact_samples() const {
  std::vector<ContactSample> samples;
  samples.reserve(contacts_.size());
  for (const ContactRecord& c : contacts_) {
    if (!c.active) continue;
    ContactSample s;
    s.a = c.wall >= 0 ? -1 : static_cast<std::int32_t>(c.a);
    s.b = static_cast<std::int32_t>(c.b);
    s.wall = c.wall;
    s.normal = c.axes.normal;
    s.point = c.contact_point;
    s.force = c.axes.to_global(c.model->getForce());
    s.normal_force = s.force.dot(s.normal);
    s.shear_force = (s.force - s.normal_force * s.normal).norm();
    s.overlap = -c.gap;
    if (index_.effective_radius != 0) {
      const plugin::PropertyValue value = c.model->getProperty(index_.effective_radius);
      if (const auto* r = std::get_if<double>(&value)) s.effective_radius = *r;
    }
    samples.push_back(s);
  }
  return samples;
}

double Scene::unbalanced_force_ratio() const {
  if (forced_contacts_ == 0 || free_bodies_ == 0 || contact_force_sum_ <= 0.0) return 0.0;
  return (body_force_sum_ / static_cast<double>(free_bodies_)) /
         (contact_force_sum_ / static_cast<double>(forced_contacts_));
}

void Scene::set_particle_friction(double friction) {
  require("friction", friction, friction_range());
  for (io::Material& material : materials_) material.friction = friction;
  for (ContactRecord& c : contacts_)
    if (c.wall < 0 && c.model->setProperty(index_.friction, friction)) c.needs_validate = true;
}

Json Scene::save_state() const {
  Json b;
  b["aspect_ratio"] = column(bodies.shape, [](const ShapeParameters& s) { return s.aspect_ratio; });
  b["sphericity_index"] = column(bodies.shape, [](const ShapeParameters& s) { return s.sphericity_index; });
  b["equivalent_diameter"] = column(bodies.shape, [](const ShapeParameters& s) { return s.equivalent_diameter; });
  b["semi_axes"] = column(bodies.axes, [](const SemiAxes& a) { return Json::array({a.a, a.b, a.c}); });
  b["bounding_radius"] = bodies.bounding_radius;
  b["clump"] = bodies.clump;
  b["material"] = bodies.material;
  b["position"] = column(bodies.position, [](const Eigen::Vector3d& v) { return vec(v); });
  b["orientation"] = column(bodies.orientation, [](const Eigen::Quaterniond& q) {
    return Json::array({q.w(), q.x(), q.y(), q.z()});
  });
  b["velocity"] = column(bodies.velocity, [](const Eigen::Vector3d& v) { return vec(v); });
  b["angular_momentum"] = column(bodies.angular_momentum, [](const Eigen::Vector3d& v) { return vec(v); });
  b["force"] = column(bodies.force, [](const Eigen::Vector3d& v) { return vec(v); });
  b["torque"] = column(bodies.torque, [](const Eigen::Vector3d& v) { return vec(v); });
  b["mass"] = bodies.mass;
  b["inverse_mass"] = bodies.inverse_mass;
  b["inertia"] = column(bodies.inertia, [](const Eigen::Vector3d& v) { return vec(v); });
  b["fixity"] = bodies.fixity;
  b["prescribed_velocity"] = column(bodies.prescribed_velocity, [](const Eigen::Vector3d& v) { return vec(v); });
  b["prescribed_angular_velocity"] =
      column(bodies.prescribed_angular_velocity, [](const Eigen::Vector3d& v) { return vec(v); });

  Json w = Json::array();
  for (const Wall& wall : walls)
    w.push_back({{"point", vec(wall.point)},
                 {"normal", vec(wall.normal)},
                 {"velocity", vec(wall.velocity)},
                 {"friction", wall.friction},
                 {"young_modulus", wall.young_modulus},
                 {"poisson_ratio", wall.poisson_ratio},
                 {"servo",
                  {{"enabled", wall.servo.enabled},
                   {"target_stress", wall.servo.target_stress},
                   {"area", wall.servo.area},
                   {"gain", wall.servo.gain},
                   {"max_speed", wall.servo.max_speed}}},
                 {"force", vec(wall.force)},
                 {"elastic_force", vec(wall.elastic_force)},
                 {"normal_stiffness", wall.normal_stiffness}});

  Json c = Json::array();
  for (const ContactRecord& r : contacts_)
    c.push_back({{"a", r.a},
                 {"b", r.b},
                 {"wall", r.wall},
                 {"pebble_a", r.pebble_a},
                 {"pebble_b", r.pebble_b},
                 {"axes", Json::array({vec(r.axes.normal), vec(r.axes.shear_s), vec(r.axes.shear_t)})},
                 {"lambda", r.lambda},
                 {"gap", r.gap},
                 {"contact_point", vec(r.contact_point)},
                 {"active", r.active},
                 {"seen", r.seen},
                 {"model", r.model->archive()}});

  Json materials = Json::array();
  for (const io::Material& material : materials_) materials.push_back(io::material_json(material));
  return {{"material", io::material_json(materials_.front())},
          {"materials", materials},
          {"convention", std::string(convention_name(convention_))},
          {"settings",
           {{"gravity", vec(settings.gravity)},
            {"local_damping", settings.local_damping},
            {"energy_tracking", settings.energy_tracking},
            {"detection_margin", settings.detection_margin},
            {"overlap_limit", settings.overlap_limit},
            {"pebble_curvature", settings.pebble_curvature}}},
          {"time", time_},
          {"steps", steps_},
          {"passes", passes_},
          {"retired_dashpot_energy", retired_dashpot_energy_},
          {"retired_slip_energy", retired_slip_energy_},
          {"unbalanced", Json::array({body_force_sum_, contact_force_sum_, free_bodies_, forced_contacts_})},
          {"clump_templates", clumps.size()},
          {"bodies", b},
          {"walls", w},
          {"contacts", c}};
}

void Scene::restore_state(const Json& state) {
  try {
    if (state.at("convention").get<std::string>() != convention_name(convention_))
      throw EngineError(fmt::format("checkpoint: convention '{}' differs from this scene's '{}'",
                                    state.at("convention").get<std::string>(), convention_name(convention_)));
    if (state.at("clump_templates").get<std::size_t>() != clumps.size())
      throw EngineError("checkpoint: the number of clump templates differs from this scene's");
    // "materials" (all of them, [0] the scene's own) since per-body materials; older checkpoints
    // have the one "material".
    std::vector<io::Material> materials;
    if (state.contains("materials")) {
      for (const Json& m : state.at("materials")) materials.push_back(io::material_from_json(m));
      if (materials.empty()) throw EngineError("checkpoint: 'materials' is empty");
    } else {
      materials.push_back(io::material_from_json(state.at("material")));
    }

    const Json& s = state.at("settings");
    SceneSettings restored_settings;
    restored_settings.gravity = vec(s.at("gravity"));
    restored_settings.local_damping = s.at("local_damping");
    restored_settings.energy_tracking = s.at("energy_tracking");
    restored_settings.detection_margin = s.at("detection_margin");
    restored_settings.overlap_limit = s.at("overlap_limit");
    restored_settings.pebble_curvature = s.at("pebble_curvature");

    const Json& b = state.at("bodies");
    const std::size_t n = b.at("position").size();
    Bodies restored;
    auto number = [](const Json& j) { return j.get<double>(); };
    auto vector3 = [](const Json& j) { return vec(j); };
    std::vector<double> aspect, sphericity, diameter;
    read_column(b, "aspect_ratio", n, aspect, number);
    read_column(b, "sphericity_index", n, sphericity, number);
    read_column(b, "equivalent_diameter", n, diameter, number);
    restored.shape.resize(n);
    for (std::size_t i = 0; i < n; ++i) restored.shape[i] = {aspect[i], sphericity[i], diameter[i]};
    read_column(b, "semi_axes", n, restored.axes,
                [](const Json& j) { return SemiAxes{j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()}; });
    read_column(b, "bounding_radius", n, restored.bounding_radius, number);
    read_column(b, "clump", n, restored.clump, [](const Json& j) { return j.get<std::int32_t>(); });
    if (b.contains("material"))
      read_column(b, "material", n, restored.material, [](const Json& j) { return j.get<std::uint32_t>(); });
    else
      restored.material.assign(n, 0);
    read_column(b, "position", n, restored.position, vector3);
    read_column(b, "orientation", n, restored.orientation, [](const Json& j) {
      return Eigen::Quaterniond(j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>(), j.at(3).get<double>());
    });
    read_column(b, "velocity", n, restored.velocity, vector3);
    read_column(b, "angular_momentum", n, restored.angular_momentum, vector3);
    read_column(b, "force", n, restored.force, vector3);
    read_column(b, "torque", n, restored.torque, vector3);
    read_column(b, "mass", n, restored.mass, number);
    read_column(b, "inverse_mass", n, restored.inverse_mass, number);
    read_column(b, "inertia", n, restored.inertia, vector3);
    read_column(b, "fixity", n, restored.fixity, [](const Json& j) { return j.get<std::uint8_t>(); });
    read_column(b, "prescribed_velocity", n, restored.prescribed_velocity, vector3);
    read_column(b, "prescribed_angular_velocity", n, restored.prescribed_angular_velocity, vector3);
    for (std::size_t i = 0; i < n; ++i)
      if (restored.material[i] >= materials.size())
        throw EngineError(fmt::format("checkpoint: body {} refers to material {}; the checkpoint has {}", i,
                                      restored.material[i], materials.size()));
    for (std::size_t i = 0; i < n; ++i)
      if (restored.clump[i] >= static_cast<std::int32_t>(clumps.size()))
        throw EngineError(fmt::format("checkpoint: body {} refers to clump template {}, which this scene lacks", i,
                                      restored.clump[i]));

    std::vector<Wall> restored_walls;
    for (const Json& w : state.at("walls")) {
      Wall wall;
      wall.point = vec(w.at("point"));
      wall.normal = vec(w.at("normal"));
      wall.velocity = vec(w.at("velocity"));
      wall.friction = w.at("friction");
      wall.young_modulus = w.at("young_modulus");
      wall.poisson_ratio = w.at("poisson_ratio");
      const Json& servo = w.at("servo");
      wall.servo.enabled = servo.at("enabled");
      wall.servo.target_stress = servo.at("target_stress");
      wall.servo.area = servo.at("area");
      wall.servo.gain = servo.at("gain");
      wall.servo.max_speed = servo.at("max_speed");
      wall.force = vec(w.at("force"));
      wall.elastic_force = vec(w.at("elastic_force"));
      wall.normal_stiffness = w.at("normal_stiffness");
      restored_walls.push_back(wall);
    }

    std::vector<ContactRecord> restored_contacts;
    for (const Json& c : state.at("contacts")) {
      ContactRecord r;
      r.a = c.at("a");
      r.b = c.at("b");
      r.wall = c.at("wall");
      r.pebble_a = c.at("pebble_a");
      r.pebble_b = c.at("pebble_b");
      if (r.a >= n || r.b >= n || r.wall >= static_cast<std::int32_t>(restored_walls.size()))
        throw EngineError(fmt::format("checkpoint: a contact refers to body {} / {} or wall {}, beyond the scene", r.a,
                                      r.b, r.wall));
      const Json& axes = c.at("axes");
      r.axes.normal = vec(axes.at(0));
      r.axes.shear_s = vec(axes.at(1));
      r.axes.shear_t = vec(axes.at(2));
      r.lambda = c.at("lambda");
      r.gap = c.at("gap");
      r.contact_point = vec(c.at("contact_point"));
      r.active = c.at("active");
      r.seen = c.at("seen");
      r.model = host::make_contact_model(prototype_);
      r.model->restore(c.at("model").get<std::string>());
      restored_contacts.push_back(std::move(r));
    }

    // Everything read: commit.
    materials_ = std::move(materials);
    settings = restored_settings;
    bodies = std::move(restored);
    walls = std::move(restored_walls);
    contacts_ = std::move(restored_contacts);
    time_ = state.at("time");
    steps_ = state.at("steps");
    passes_ = state.at("passes");
    retired_dashpot_energy_ = state.at("retired_dashpot_energy");
    retired_slip_energy_ = state.at("retired_slip_energy");
    const Json& u = state.at("unbalanced");
    body_force_sum_ = u.at(0);
    contact_force_sum_ = u.at(1);
    free_bodies_ = u.at(2);
    forced_contacts_ = u.at(3);
  } catch (const Json::exception& e) {
    throw EngineError(fmt::format("checkpoint: the scene state is malformed ({})", e.what()));
  } catch (const InputError& e) {
    throw EngineError(fmt::format("checkpoint: a contact model's archive is refused ({})", e.what()));
  }
  rebuild_lookup();
}

}  // namespace hertzmorph::engine
