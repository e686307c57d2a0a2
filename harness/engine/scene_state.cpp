// Scene queries for the analysis (contact samples, unbalanced force), the friction switch of a
// triaxial test, and the save/restore of the whole dynamic state for checkpoints.
#include <cmath>
#include <cstdint>
#include <limits>
#include <fmt/format.h>
#include <set>
#include <string>
#include <string_view>
#include <tuple>

#include "engine/scene.h"
#include "hertzmorph/input_error.h"
#include "hertzmorph/material.h"
#include "material/material_json.h"

namespace hertzmorph::engine {
namespace {

using Json = nlohmann::json;

Json vec(const Eigen::Vector3d& v) { return Json::array({v.x(), v.y(), v.z()}); }

template <class T, class F>
Json column(const std::vector<T>& values, F&& to_json) {
  Json out = Json::array();
  for (const T& v : values) out.push_back(to_json(v));
  return out;
}

// A restored state is read as strictly as a new one is built: every value with its JSON type and
// its range (a hand-made checkpoint with a recomputed checksum passes the file's checks), and
// every refusal an InputError naming the field, the value and the range. Nothing is converted
// with nlohmann's get<integer>, which is a static_cast (undefined for 1e300 or -5.5) or wraps
// (-1 as an unsigned count).
constexpr const char* kWhere = "checkpoint scene state: ";

std::string got(const Json& j) { return j.is_structured() ? std::string("a JSON ") + j.type_name() : j.dump(); }

// `what` and `index` name the field, built only for a message: "walls[].normal" and 4 are
// "walls[4].normal", "bodies.mass" and 2 "bodies.mass[2]" (index npos: a scalar).
std::string field(std::string_view what, std::size_t index) {
  std::string out(what);
  if (index == std::string::npos) return out;
  const std::size_t slot = out.find("[]");
  if (slot == std::string::npos) return fmt::format("{}[{}]", out, index);
  return out.insert(slot + 1, std::to_string(index));
}

double real(const Json& j, std::string_view what, const Range& range = any_finite(), std::size_t index = std::string::npos) {
  if (!j.is_number())
    throw InputError(fmt::format("{}{} must be a number in {}, got {}", kWhere, field(what, index), range.to_string(), got(j)));
  const double value = j.get<double>();
  if (!range.contains(value)) throw_out_of_range(kWhere + field(what, index), value, range);
  return value;
}

// An integer in [low, high] (a JSON integer: 3.0 or 1e300 is not a count).
template <class T>
T integer(const Json& j, std::string_view what, std::int64_t low, std::uint64_t high, std::size_t index = std::string::npos) {
  const auto refuse = [&] {
    return InputError(fmt::format("{}{} must be an integer in [{}, {}], got {}", kWhere, field(what, index), low, high, got(j)));
  };
  if (!j.is_number_integer()) throw refuse();
  if (j.is_number_unsigned()) {
    const std::uint64_t value = j.get<std::uint64_t>();
    if (value > high || (low > 0 && value < static_cast<std::uint64_t>(low))) throw refuse();
    return static_cast<T>(value);
  }
  const std::int64_t value = j.get<std::int64_t>();
  if (value < low || (value >= 0 && static_cast<std::uint64_t>(value) > high)) throw refuse();
  return static_cast<T>(value);
}

bool boolean(const Json& j, std::string_view what, std::size_t index = std::string::npos) {
  if (!j.is_boolean()) throw InputError(fmt::format("{}{} must be true or false, got {}", kWhere, field(what, index), got(j)));
  return j.get<bool>();
}

const Json& array(const Json& j, std::string_view what, std::size_t size, std::size_t index = std::string::npos) {
  if (!j.is_array() || j.size() != size)
    throw InputError(fmt::format("{}{} must be an array of {}, got {}", kWhere, field(what, index), size,
                                 j.is_array() ? fmt::format("{} entries", j.size()) : got(j)));
  return j;
}

Eigen::Vector3d vector3(const Json& j, std::string_view what, const Range& range = any_finite(),
                        std::size_t index = std::string::npos) {
  const Json& v = array(j, what, 3, index);
  return {real(v[0], what, range, index), real(v[1], what, range, index), real(v[2], what, range, index)};
}

// A unit vector (a wall's normal, a contact's axes): finite, of length 1 to 1e-6.
Eigen::Vector3d unit3(const Json& j, std::string_view what, std::size_t index = std::string::npos) {
  const Eigen::Vector3d v = vector3(j, what, any_finite(), index);
  if (!(std::abs(v.norm() - 1.0) <= 1e-6))
    throw InputError(fmt::format("{}{} = ({}, {}, {}) must be a unit vector", kWhere, field(what, index),
                                 format_number(v.x()), format_number(v.y()), format_number(v.z())));
  return v;
}

std::string text(const Json& j, std::string_view what, std::size_t index = std::string::npos) {
  if (!j.is_string()) throw InputError(fmt::format("{}{} must be a string, got {}", kWhere, field(what, index), got(j)));
  return j.get<std::string>();
}

// bodies.<name>: an array of one entry per body, each read by from_json(entry, name, index).
template <class T, class F>
void read_column(const Json& j, const char* name, std::size_t expected, std::vector<T>& out, F&& from_json) {
  const Json& values = j.at(name);
  if (!values.is_array() || values.size() != expected)
    throw InputError(fmt::format("{}bodies.{} must be an array of {} entries (one per body), got {}", kWhere, name,
                                 expected, values.is_array() ? fmt::format("{} entries", values.size()) : got(values)));
  out.resize(expected);
  const std::string what = std::string("bodies.") + name;
  for (std::size_t i = 0; i < expected; ++i) out[i] = from_json(values[i], what, i);
}

// The limits of a scene's contact keys (scene.cpp: 20 bits per end, walls counted down from the
// top, 12 bits per pebble), checked there before each force computation.
constexpr std::size_t kMaxBodies = kMaxKeyBodies;  // the contact keys (engine/contact_table.h)
constexpr std::int64_t kMaxPebbleIndex = (std::int64_t(1) << 12) - 3;

}  // namespace

std::vector<ContactSample> Scene::contact_samples() const {
  std::vector<ContactSample> samples;
  contact_samples(samples);
  return samples;
}

void Scene::contact_samples(std::vector<ContactSample>& samples) const {
  samples.clear();
  samples.reserve(table_.records().size());
  for (const ContactRecord& c : table_.records()) {
    if (!c.active) continue;
    ContactSample s;
    s.a = c.wall >= 0 ? -1 : static_cast<std::int32_t>(c.a);
    s.b = static_cast<std::int32_t>(c.b);
    s.wall = c.wall;
    s.normal = c.axes.normal;
    s.point = c.contact_point;
    s.force = c.force;
    s.normal_force = s.force.dot(s.normal);
    s.shear_force = (s.force - s.normal_force * s.normal).norm();
    s.overlap = -c.gap;
    s.effective_radius = table_.effective_radius(c);
    // From end 1's centre to end 2's image nearest it (the one the contact was found with), or from
    // a wall's contact point to the body's centre.
    s.branch = c.wall >= 0 ? Eigen::Vector3d(bodies.position[c.b] - c.contact_point)
                           : Eigen::Vector3d(image_of(c.b, c.a) - bodies.position[c.a]);
    samples.push_back(s);
  }
}

double Scene::unbalanced_force_ratio() const {
  settle_body_sums();
  settle_contact_sums();
  if (forced_contacts_ == 0 || free_bodies_ == 0 || contact_force_sum_ <= 0.0) return 0.0;
  return (body_force_sum_ / static_cast<double>(free_bodies_)) /
         (contact_force_sum_ / static_cast<double>(forced_contacts_));
}

void Scene::set_particle_friction(double friction) {
  require("friction", friction, friction_range());
  for (Material& material : materials_) material.friction = friction;
  table_.set_body_friction(friction);
}

Json Scene::save_state() const {
  settle_body_sums();
  settle_contact_sums();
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

  // The fast kernel's contacts carry no local axes: they are saved in a frame of their plane, and
  // their exact shear history and force (global axes) beside, which the frame would round.
  const bool fast = table_.kernel() == ContactKernel::fast;
  Json c = Json::array();
  for (const ContactRecord& r : table_.records()) {
    const plugin::LocalAxes axes = table_.axes(r);
    c.push_back({{"a", r.a},
                 {"b", r.b},
                 {"wall", r.wall},
                 {"pebble_a", r.pebble_a},
                 {"pebble_b", r.pebble_b},
                 {"axes", Json::array({vec(axes.normal), vec(axes.shear_s), vec(axes.shear_t)})},
                 {"lambda", r.lambda},
                 {"gap", r.gap},
                 {"contact_point", vec(r.contact_point)},
                 {"local_force", vec(table_.local_force(r))},
                 {"active", r.active},
                 {"seen", r.seen},
                 {"model", table_.model(r).archive()}});
    if (fast) c.back()["fast"] = {{"shear_force", vec(table_.fast_shear_force(r))}, {"force", vec(r.force)}};
  }

  Json materials = Json::array();
  for (const Material& material : materials_) materials.push_back(material_json(material));
  Json state = {{"material", material_json(materials_.front())},
          {"materials", materials},
          {"convention", std::string(convention_name(convention_))},
          {"settings",
           {{"gravity", vec(settings.gravity)},
            {"local_damping", settings.local_damping},
            {"energy_tracking", settings.energy_tracking},
            {"detection_margin", settings.detection_margin},
            {"pebble_margin", settings.pebble_margin},
            {"overlap_limit", settings.overlap_limit},
            {"pebble_curvature", settings.pebble_curvature}}},
          {"time", time_},
          {"steps", steps_},
          {"passes", passes_},
          {"retired_dashpot_energy", table_.retired_dashpot_energy()},
          {"retired_slip_energy", table_.retired_slip_energy()},
          {"unbalanced", Json::array({body_force_sum_, contact_force_sum_, free_bodies_, forced_contacts_})},
          {"clump_templates", clumps.size()},
          {"bodies", b},
          {"walls", w},
          {"contacts", c}};
  // Only under the fast kernel: a reference kernel's state is what it was (old checkpoints restore as now).
  if (fast) state["kernel"] = {{"name", kernel_name(ContactKernel::fast)}, {"version", kFastKernelVersion}};
  // Only with a cell: a scene without one saves what it saved before (old checkpoints restore as now).
  if (cell) state["cell"] = {{"lengths", vec(cell->lengths)}, {"strain_rate", vec(cell->strain_rate)}};
  return state;
}

void Scene::restore_state(const Json& state) {
  try {
    if (!state.is_object()) throw InputError(std::string(kWhere) + "must be a JSON object, got " + got(state));
    const std::string convention = text(state.at("convention"), "convention");
    if (convention != convention_name(convention_))
      throw InputError(fmt::format("{}convention '{}' differs from this scene's '{}'", kWhere, convention,
                                   convention_name(convention_)));
    if (integer<std::size_t>(state.at("clump_templates"), "clump_templates", 0, ~std::uint64_t(0)) != clumps.size())
      throw InputError(fmt::format("{}clump_templates = {} differs from this scene's {}", kWhere,
                                   state.at("clump_templates").dump(), clumps.size()));
    // "materials" (all of them, [0] the scene's own) since per-body materials; older checkpoints
    // have the one "material". Each with every key of material_json, in its range.
    auto material = [&](const Json& m, std::size_t index) {
      const std::string where = kWhere + field("materials", index);
      if (!m.is_object()) throw InputError(where + " must be a JSON object, got " + got(m));
      for (const char* key : {"young_modulus", "poisson_ratio", "density", "friction", "normal_damping_ratio",
                              "shear_damping_ratio"})
        if (!m.contains(key)) throw InputError(where + ": " + key + " is missing");
      return material_from_object(m, where);
    };
    std::vector<Material> materials;
    if (state.contains("materials")) {
      const Json& list = state.at("materials");
      if (!list.is_array() || list.empty())
        throw InputError(std::string(kWhere) + "materials must be a non-empty array, got " + got(list));
      for (std::size_t k = 0; k < list.size(); ++k) materials.push_back(material(list[k], k));
    } else {
      materials.push_back(material(state.at("material"), std::string::npos));
    }

    const Json& s = state.at("settings");
    SceneSettings restored_settings;
    restored_settings.gravity = vector3(s.at("gravity"), "settings.gravity");
    restored_settings.local_damping = real(s.at("local_damping"), "settings.local_damping", closed_open(0.0, 1.0));
    restored_settings.energy_tracking = boolean(s.at("energy_tracking"), "settings.energy_tracking");
    restored_settings.detection_margin = real(s.at("detection_margin"), "settings.detection_margin", non_negative());
    // Absent from checkpoints before it: those runs used detection_margin for pebbles too.
    restored_settings.pebble_margin = s.contains("pebble_margin")
                                          ? real(s.at("pebble_margin"), "settings.pebble_margin", non_negative())
                                          : restored_settings.detection_margin;
    restored_settings.overlap_limit = real(s.at("overlap_limit"), "settings.overlap_limit", positive());
    restored_settings.pebble_curvature = boolean(s.at("pebble_curvature"), "settings.pebble_curvature");
    restored_settings.kernel = settings.kernel;  // the host's choice of path, not part of the state
    // A state continues only on the trajectories it was written on: the fast kernel's under it (of
    // its version), the reference kernels' (pfc, batch: the same bits) under either of them.
    const ContactKernel running = ContactTable::kernel_for(table_.prototype(), convention_, settings.kernel);
    std::string written = "pfc or batch";
    if (state.contains("kernel")) {
      const Json& k = state.at("kernel");
      if (!k.is_object()) throw InputError(std::string(kWhere) + "kernel must be a JSON object, got " + got(k));
      const std::string name = text(k.at("name"), "kernel.name");
      if (name != kernel_name(ContactKernel::fast))
        throw InputError(fmt::format("{}kernel.name = '{}' is unknown; valid value is fast (absent: pfc or batch)",
                                     kWhere, name));
      const int version = integer<int>(k.at("version"), "kernel.version", 1, 1000000);
      if (version != kFastKernelVersion)
        throw InputError(fmt::format("{}written by the fast kernel version {}; this build's fast kernel is version {} "
                                     "(a state continues only on the trajectories it was written on)",
                                     kWhere, version, kFastKernelVersion));
      written = "fast";
    }
    if ((written == "fast") != (running == ContactKernel::fast))
      throw InputError(fmt::format("{}written under kernel {}, and this run's kernel is {}: a state continues only "
                                   "under the kernel it was written with (kernel {})",
                                   kWhere, written, kernel_name(running), written));

    const Json& b = state.at("bodies");
    if (!b.is_object()) throw InputError(std::string(kWhere) + "bodies must be a JSON object, got " + got(b));
    if (!b.at("position").is_array())
      throw InputError(std::string(kWhere) + "bodies.position must be an array, got " + got(b.at("position")));
    const std::size_t n = b.at("position").size();
    if (n > kMaxBodies)
      throw InputError(fmt::format("{}{} bodies; a scene holds at most {}", kWhere, n, kMaxBodies));
    Bodies restored;
    auto number = [](const Range& range) {
      return [range](const Json& j, std::string_view what, std::size_t i) { return real(j, what, range, i); };
    };
    auto vector = [](const Range& range) {
      return [range](const Json& j, std::string_view what, std::size_t i) { return vector3(j, what, range, i); };
    };
    std::vector<double> aspect, sphericity, diameter;
    read_column(b, "aspect_ratio", n, aspect, number(any_finite()));
    read_column(b, "sphericity_index", n, sphericity, number(any_finite()));
    read_column(b, "equivalent_diameter", n, diameter, number(any_finite()));
    restored.shape.resize(n);
    for (std::size_t i = 0; i < n; ++i) restored.shape[i] = {aspect[i], sphericity[i], diameter[i]};
    read_column(b, "semi_axes", n, restored.axes, [](const Json& j, std::string_view what, std::size_t i) {
      const Eigen::Vector3d v = vector3(j, what, positive("m"), i);
      return SemiAxes{v.x(), v.y(), v.z()};
    });
    read_column(b, "bounding_radius", n, restored.bounding_radius, number(positive("m")));
    read_column(b, "clump", n, restored.clump, [&](const Json& j, std::string_view what, std::size_t i) {
      const std::int32_t clump = integer<std::int32_t>(j, what, -1, std::numeric_limits<std::int32_t>::max(), i);
      if (clump >= static_cast<std::int64_t>(clumps.size()))
        throw InputError(fmt::format("{}{} = {}: this scene has {} clump templates", kWhere, field(what, i), clump,
                                     clumps.size()));
      return clump;
    });
    if (b.contains("material"))
      read_column(b, "material", n, restored.material, [&](const Json& j, std::string_view what, std::size_t i) {
        return integer<std::uint32_t>(j, what, 0, materials.size() - 1, i);
      });
    else
      restored.material.assign(n, 0);
    read_column(b, "position", n, restored.position, vector(any_finite("m")));
    read_column(b, "orientation", n, restored.orientation, [](const Json& j, std::string_view what, std::size_t i) {
      const Json& v = array(j, what, 4, i);
      const Eigen::Quaterniond q(real(v[0], what, any_finite(), i), real(v[1], what, any_finite(), i),
                                 real(v[2], what, any_finite(), i), real(v[3], what, any_finite(), i));
      if (!(std::abs(q.norm() - 1.0) <= 1e-6))
        throw InputError(fmt::format("{}{} must be a unit quaternion, its norm is {}", kWhere, field(what, i),
                                     format_number(q.norm())));
      return q;
    });
    read_column(b, "velocity", n, restored.velocity, vector(any_finite("m/s")));
    read_column(b, "angular_momentum", n, restored.angular_momentum, vector(any_finite("kg m^2/s")));
    read_column(b, "force", n, restored.force, vector(any_finite("N")));
    read_column(b, "torque", n, restored.torque, vector(any_finite("N m")));
    read_column(b, "mass", n, restored.mass, number(positive("kg")));
    read_column(b, "inverse_mass", n, restored.inverse_mass, number(non_negative("1/kg")));
    read_column(b, "inertia", n, restored.inertia, vector(positive("kg m^2")));
    read_column(b, "fixity", n, restored.fixity, [](const Json& j, std::string_view what, std::size_t i) {
      return integer<std::uint8_t>(j, what, 0, kFixAll, i);
    });
    read_column(b, "prescribed_velocity", n, restored.prescribed_velocity, vector(any_finite("m/s")));
    read_column(b, "prescribed_angular_velocity", n, restored.prescribed_angular_velocity, vector(any_finite("rad/s")));
    // Each body's shape as a new body's (Bodies::add): valid for Eq 5, whose semi-axes it has, its
    // bounding radius the longest of them, and a clump's template made for those semi-axes.
    for (std::size_t i = 0; i < n; ++i) {
      const SemiAxes eq5 = semi_axes_eq5(restored.shape[i]);  // InputError naming the bad parameter
      const SemiAxes& a = restored.axes[i];
      auto close = [](double x, double y) { return std::abs(x - y) <= 1e-12 * std::abs(y); };
      if (!close(a.a, eq5.a) || !close(a.b, eq5.b) || !close(a.c, eq5.c) ||
          !close(restored.bounding_radius[i], a.longest()))
        throw InputError(fmt::format("{}body {}: semi-axes ({}, {}, {}) m and bounding radius {} m do not match its "
                                     "shape (Eq 5: ({}, {}, {}) m)", kWhere, i, format_number(a.a), format_number(a.b),
                                     format_number(a.c), format_number(restored.bounding_radius[i]),
                                     format_number(eq5.a), format_number(eq5.b), format_number(eq5.c)));
      if (restored.clump[i] >= 0) {
        const SemiAxes& t = clumps[static_cast<std::size_t>(restored.clump[i])].axes;
        if (t.a != a.a || t.b != a.b || t.c != a.c)
          throw InputError(fmt::format("{}body {}: clump template {} is made for other semi-axes", kWhere, i,
                                       restored.clump[i]));
      }
    }

    const Json& wall_list = state.at("walls");
    if (!wall_list.is_array() || wall_list.size() > kMaxWalls)
      throw InputError(fmt::format("{}walls must be an array of at most {} walls, got {}", kWhere, kMaxWalls,
                                   wall_list.is_array() ? fmt::format("{} entries", wall_list.size()) : got(wall_list)));
    std::vector<Wall> restored_walls;
    for (std::size_t k = 0; k < wall_list.size(); ++k) {
      const Json& w = wall_list[k];
      Wall wall;
      wall.point = vector3(w.at("point"), "walls[].point", any_finite("m"), k);
      wall.normal = unit3(w.at("normal"), "walls[].normal", k);
      wall.velocity = vector3(w.at("velocity"), "walls[].velocity", any_finite("m/s"), k);
      wall.friction = real(w.at("friction"), "walls[].friction", friction_range(), k);
      wall.young_modulus = real(w.at("young_modulus"), "walls[].young_modulus", non_negative("Pa"), k);
      // < 0: the particles' material (Wall::poisson_ratio); else Table 1's range.
      wall.poisson_ratio = real(w.at("poisson_ratio"), "walls[].poisson_ratio", any_finite(), k);
      if (wall.poisson_ratio >= 0.0) real(w.at("poisson_ratio"), "walls[].poisson_ratio", poisson_ratio_range(), k);
      const Json& servo = w.at("servo");
      wall.servo.enabled = boolean(servo.at("enabled"), "walls[].servo.enabled", k);
      wall.servo.target_stress = real(servo.at("target_stress"), "walls[].servo.target_stress", any_finite("Pa"), k);
      wall.servo.area = real(servo.at("area"), "walls[].servo.area", non_negative("m^2"), k);
      wall.servo.gain = real(servo.at("gain"), "walls[].servo.gain", non_negative(), k);
      wall.servo.max_speed = real(servo.at("max_speed"), "walls[].servo.max_speed", non_negative("m/s"), k);
      wall.force = vector3(w.at("force"), "walls[].force", any_finite("N"), k);
      wall.elastic_force = vector3(w.at("elastic_force"), "walls[].elastic_force", any_finite("N"), k);
      wall.normal_stiffness = real(w.at("normal_stiffness"), "walls[].normal_stiffness", non_negative("N/m"), k);
      restored_walls.push_back(wall);
    }

    // The periodic cell, when the state has one ("cell" absent: none): lengths > 0, a finite strain
    // rate, and no walls (a periodic scene has none; Scene::cell).
    std::optional<PeriodicCell> restored_cell;
    if (state.contains("cell")) {
      const Json& j = state.at("cell");
      if (!j.is_object()) throw InputError(std::string(kWhere) + "cell must be a JSON object, got " + got(j));
      PeriodicCell periodic;
      periodic.lengths = vector3(j.at("lengths"), "cell.lengths", positive("m"));
      periodic.strain_rate = vector3(j.at("strain_rate"), "cell.strain_rate", any_finite("1/s"));
      if (!restored_walls.empty())
        throw InputError(fmt::format("{}cell with {} walls: a periodic scene has none (valid: 0 walls)", kWhere,
                                     restored_walls.size()));
      restored_cell = periodic;
    }

    const Json& contact_list = state.at("contacts");
    if (!contact_list.is_array())
      throw InputError(std::string(kWhere) + "contacts must be an array, got " + got(contact_list));
    std::vector<ContactRecord> restored_contacts;
    std::set<std::tuple<std::int32_t, std::uint32_t, std::uint32_t, std::int32_t, std::int32_t>> keys;
    // A pebble index of body `body`: -1 (the whole body) for an exact ellipsoid, else one of its
    // clump template's pebbles.
    auto pebble = [&](const Json& j, std::string_view what, std::size_t k, std::uint32_t body) {
      const std::int32_t value = integer<std::int32_t>(j.at(what), fmt::format("contacts[].{}", what), -1, kMaxPebbleIndex, k);
      const std::int32_t clump = restored.clump[body];
      const std::int64_t high =
          clump < 0 ? -1 : static_cast<std::int64_t>(clumps[static_cast<std::size_t>(clump)].pebbles.size()) - 1;
      if (value > high)
        throw InputError(fmt::format("{}contacts[{}].{} = {}: body {} has {}", kWhere, k, what, value, body,
                                     clump < 0 ? std::string("no pebbles (an exact ellipsoid: -1)")
                                               : fmt::format("pebbles 0 to {}", high)));
      return value;
    };
    std::vector<Eigen::Vector3d> fast_history;  // per contact, under the fast kernel
    for (std::size_t k = 0; k < contact_list.size(); ++k) {
      const Json& c = contact_list[k];
      if (!c.is_object()) throw InputError(fmt::format("{}contacts[{}] must be a JSON object, got {}", kWhere, k, got(c)));
      ContactRecord r;
      if (n == 0) throw InputError(fmt::format("{}contacts[{}] in a scene without bodies", kWhere, k));
      r.a = integer<std::uint32_t>(c.at("a"), "contacts[].a", 0, n - 1, k);
      r.b = integer<std::uint32_t>(c.at("b"), "contacts[].b", 0, n - 1, k);
      r.wall = integer<std::int32_t>(c.at("wall"), "contacts[].wall", -1,
                                     restored_walls.empty() ? 0 : restored_walls.size() - 1, k);
      if (r.wall >= static_cast<std::int32_t>(restored_walls.size()))
        throw InputError(fmt::format("{}contacts[{}].wall = {}: the scene has no walls", kWhere, k, r.wall));
      // A wall contact has the body at both ends (Scene::find_or_create); a body pair two bodies.
      if (r.wall >= 0 ? r.a != r.b : r.a >= r.b)
        throw InputError(fmt::format("{}contacts[{}]: ends {} and {} with wall {} (a wall contact has its body at both "
                                     "ends, a pair two bodies in increasing order)", kWhere, k, r.a, r.b, r.wall));
      r.pebble_a = r.wall >= 0 ? integer<std::int32_t>(c.at("pebble_a"), "contacts[].pebble_a", -1, 0, k)
                               : pebble(c, "pebble_a", k, r.a);
      if (r.wall >= 0 && r.pebble_a != -1)
        throw InputError(fmt::format("{}contacts[{}].pebble_a must be -1 for a wall contact", kWhere, k));
      r.pebble_b = pebble(c, "pebble_b", k, r.b);
      if (!keys.insert({r.wall, r.wall >= 0 ? 0u : r.a, r.b, r.pebble_a, r.pebble_b}).second)
        throw InputError(fmt::format("{}contacts[{}] repeats the contact of ends {} and {} (wall {})", kWhere, k, r.a,
                                     r.b, r.wall));
      const Json& axes = array(c.at("axes"), "contacts[].axes", 3, k);
      r.axes.normal = unit3(axes[0], "contacts[].axes", k);
      r.axes.shear_s = unit3(axes[1], "contacts[].axes", k);
      r.axes.shear_t = unit3(axes[2], "contacts[].axes", k);
      r.lambda = real(c.at("lambda"), "contacts[].lambda", closed_closed(0.0, 1.0), k);
      r.gap = real(c.at("gap"), "contacts[].gap", any_finite("m"), k);
      r.contact_point = vector3(c.at("contact_point"), "contacts[].contact_point", any_finite("m"), k);
      r.active = boolean(c.at("active"), "contacts[].active", k);
      r.seen = integer<std::uint64_t>(c.at("seen"), "contacts[].seen", 0, ~std::uint64_t(0), k);
      r.model = host::make_contact_model(table_.prototype());
      const std::string archive = text(c.at("model"), "contacts[].model", k);
      try {
        r.model->restore(archive);
      } catch (const InputError& e) {
        throw InputError(fmt::format("{}contacts[{}]: the contact model refuses its archive ({})", kWhere, k, e.what()));
      }
      // The last update's force (local axes), which the model's archive does not hold (its Hertz
      // force is a result, not history); a state written before it was saved: the archive's part.
      r.local_force = c.contains("local_force")
                          ? vector3(c.at("local_force"), "contacts[].local_force", any_finite("N"), k)
                          : r.model->getForce();
      r.force = r.axes.to_global(r.local_force);
      if (written == "fast") {  // the exact history and force, which the frame above rounds
        const Json& f = c.at("fast");
        fast_history.push_back(vector3(f.at("shear_force"), "contacts[].fast.shear_force", any_finite("N"), k));
        r.force = vector3(f.at("force"), "contacts[].fast.force", any_finite("N"), k);
      }
      restored_contacts.push_back(std::move(r));
    }

    const double time = real(state.at("time"), "time", non_negative("s"));
    const std::uint64_t steps = integer<std::uint64_t>(state.at("steps"), "steps", 0, ~std::uint64_t(0));
    const std::uint64_t passes = integer<std::uint64_t>(state.at("passes"), "passes", 0, ~std::uint64_t(0));
    const double retired_dashpot = real(state.at("retired_dashpot_energy"), "retired_dashpot_energy", any_finite("J"));
    const double retired_slip = real(state.at("retired_slip_energy"), "retired_slip_energy", any_finite("J"));
    const Json& u = array(state.at("unbalanced"), "unbalanced", 4);
    const double body_force_sum = real(u[0], "unbalanced[0] (body force sum)", non_negative("N"));
    const double contact_force_sum = real(u[1], "unbalanced[1] (contact force sum)", non_negative("N"));
    const std::size_t free_bodies = integer<std::size_t>(u[2], "unbalanced[2] (free bodies)", 0, n);
    const std::size_t forced_contacts =
        integer<std::size_t>(u[3], "unbalanced[3] (forced contacts)", 0, ~std::uint64_t(0));

    // Everything read and checked: commit.
    materials_ = std::move(materials);
    settings = restored_settings;
    bodies = std::move(restored);
    walls = std::move(restored_walls);
    cell = restored_cell;
    table_.clear();
    table_.select_kernel(settings.kernel);
    table_.records() = std::move(restored_contacts);
    time_ = time;
    steps_ = steps;
    passes_ = passes;
    table_.set_retired_energies(retired_dashpot, retired_slip);
    body_force_sum_ = body_force_sum;
    body_sums_pending_ = false;
    contact_force_sum_ = contact_force_sum;
    contact_sums_pending_ = false;
    free_bodies_ = free_bodies;
    forced_contacts_ = forced_contacts;
    rebuild_lookup();
    for (std::size_t k = 0; k < fast_history.size(); ++k)
      table_.set_fast_shear_force(table_.records()[k], fast_history[k]);
  } catch (const Json::exception& e) {  // a missing key
    throw InputError(fmt::format("{}malformed ({})", kWhere, e.what()));
  }
}

}  // namespace hertzmorph::engine
