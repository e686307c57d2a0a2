#include "scene.h"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/contact_kernel.h"
#include "engine/scene.h"
#include "export/vtu.h"
#include "hertzmorph/input_error.h"
#include "host/plugin_library.h"
#include "io/inputs.h"
#include "law.h"
#include "material/material_json.h"

namespace py = pybind11;

namespace hertzmorph::python {
namespace {

Eigen::Vector3d vector_of(const std::vector<double>& v, const std::string& name, const char* unit) {
  if (v.size() != 3) throw InputError(name + " needs three numbers (x, y, z), " + unit);
  for (double x : v) require(name, x, any_finite(unit));
  return {v[0], v[1], v[2]};
}

class PythonScene;

// The owner of a view into a scene's body arrays (the numpy array's base): it keeps the scene
// alive and counts itself, so that whatever would move those arrays (a body added, a state
// restored) is refused while a view could still read the old memory.
struct ViewGuard {
  ViewGuard(PythonScene& s, py::object o);
  ~ViewGuard();
  ViewGuard(const ViewGuard&) = delete;
  ViewGuard& operator=(const ViewGuard&) = delete;
  PythonScene* scene;
  py::object owner;  // the _Scene
};

// A scene with the plugin it was made with (the prototype must outlive every contact's model).
class PythonScene {
 public:
  PythonScene(const std::string& model, const py::object& material, const std::string& convention,
              const std::string& kernel, int threads)
      : library_(std::make_unique<host::PluginLibrary>(model.empty() ? host::default_plugin_path() : model)),
        prototype_(library_->create_checked_instance()),
        scene_(std::make_unique<engine::Scene>(*prototype_, material_of(material), convention_of(convention))) {
    if (!kernel.empty()) {
      const auto k = engine::parse_kernel(kernel);
      if (!k) throw InputError("kernel = '" + kernel + "' is unknown; valid values are " + std::string(engine::kKernelChoices));
      scene_->settings.kernel = *k;
    }
    if (threads < 0 || threads > 256)
      throw InputError("threads = " + std::to_string(threads) + " is out of range; valid range is [0, 256]");
    scene_->settings.threads = threads;
  }

  static Material material_of(const py::object& material) {
    if (material.is_none()) return Material{};
    if (py::isinstance<py::str>(material)) return io::load_material(material.cast<std::string>());
    const std::string text = py::module_::import("json").attr("dumps")(material).cast<std::string>();
    return material_from_json(nlohmann::json::parse(text));
  }

  std::size_t add_body(const py::object& shape, const std::vector<double>& position, const std::vector<double>& orientation,
                       std::optional<double> density) {
    ShapeParameters s;
    if (py::isinstance<py::str>(shape)) {
      if (!shapes_) shapes_ = io::load_shapes(io::default_data_directory() + "/shapes.json");  // read once
      s = shapes_->find(shape.cast<std::string>());
    } else {
      const auto v = shape.cast<std::vector<double>>();
      if (v.size() != 3) throw InputError("shape must be a particle's name or (Omega, S, D_e)");
      s = {require("shape aspect ratio", v[0], aspect_ratio_range()), require("shape sphericity", v[1], sphericity_index_range()),
           require("shape equivalent diameter", v[2], equivalent_diameter_range())};
    }
    (void)semi_axes_eq5(s);
    refuse_if_viewed("add_body");
    if (orientation.size() != 4) throw InputError("orientation needs four numbers (w, x, y, z)");
    Eigen::Quaterniond q(orientation[0], orientation[1], orientation[2], orientation[3]);
    for (double x : orientation) require("orientation", x, any_finite(""));
    const double norm = q.norm();
    if (!(norm > 0.5 && norm < 2.0))
      throw InputError("orientation has norm " + format_number(norm) + ": give a unit quaternion (w, x, y, z)");
    // Bodies::add normalises it (once: as the engine's own scenes, so that a state round-trips bit for bit).
    const double rho = density ? require("density", *density, positive("kg/m^3")) : scene_->material().density;
    changed_ = true;
    return scene_->bodies.add(s, rho, vector_of(position, "position", "m"), q);
  }

  std::size_t add_wall(const std::vector<double>& point, const std::vector<double>& normal, const std::vector<double>& velocity,
                       double friction, std::optional<double> young_modulus, std::optional<double> poisson_ratio) {
    engine::Wall w;
    w.point = vector_of(point, "point", "m");
    const Eigen::Vector3d n = vector_of(normal, "normal", "");
    if (!(n.norm() > 0.0)) throw InputError("normal = (0, 0, 0): give the wall's normal, pointing into the domain");
    w.normal = n.normalized();
    w.velocity = vector_of(velocity, "velocity", "m/s");
    w.friction = require("friction", friction, friction_range());
    if (young_modulus) w.young_modulus = require("young_modulus", *young_modulus, young_modulus_range());
    if (poisson_ratio) w.poisson_ratio = require("poisson_ratio", *poisson_ratio, poisson_ratio_range());
    scene_->walls.push_back(w);
    changed_ = true;
    return scene_->walls.size() - 1;
  }

  std::size_t body(long long i) const {
    if (i < 0 || static_cast<std::size_t>(i) >= scene_->bodies.size())
      throw InputError("body = " + std::to_string(i) + " is out of range; valid range is [0, " +
                       std::to_string(scene_->bodies.size()) + ")");
    return static_cast<std::size_t>(i);
  }

  engine::Wall& wall(long long j) {
    if (j < 0 || static_cast<std::size_t>(j) >= scene_->walls.size())
      throw InputError("wall = " + std::to_string(j) + " is out of range; valid range is [0, " +
                       std::to_string(scene_->walls.size()) + ")");
    return scene_->walls[static_cast<std::size_t>(j)];
  }

  // n steps of dt, the GIL released; a pending Ctrl-C is looked for every 50 ms and stops the loop
  // at the next step boundary (the scene as after that step) with KeyboardInterrupt.
  void step(long long n, double dt) {
    if (n < 0) throw InputError("n = " + std::to_string(n) + " is negative; valid range is [0, inf)");
    require("dt", dt, positive("s"));
    bool interrupted = false;
    {
      py::gil_scoped_release release;
      if (changed_ || !initialised_) {
        scene_->initialise(dt);
        initialised_ = true;
        changed_ = false;
      }
      auto last = std::chrono::steady_clock::now();
      for (long long k = 0; k < n; ++k) {
        scene_->step(dt);
        const auto now = std::chrono::steady_clock::now();
        if (now - last >= std::chrono::milliseconds(50)) {
          last = now;
          py::gil_scoped_acquire gil;
          if (PyErr_CheckSignals() != 0) {
            interrupted = true;
            break;
          }
        }
      }
    }
    if (interrupted) throw py::error_already_set();
  }

  // Arrays that move when the bodies' vectors grow or are replaced cannot be touched while views
  // into them live (each view's base is a ViewGuard).
  void refuse_if_viewed(const char* what) const {
    if (live_views_ == 0) return;
    throw InputError(std::string(what) + ": " + std::to_string(live_views_) +
                     " array view(s) of this scene's positions, velocities, angular momenta or forces still exist, and "
                     "this would move the memory they read; delete them (or keep .copy()s) first");
  }

  // A read-only (N, 3) view of a body field: no copy; it follows the scene as it steps.
  static py::array view(const py::object& self, std::vector<Eigen::Vector3d> engine::Bodies::*field) {
    auto& s = self.cast<PythonScene&>();
    static_assert(sizeof(Eigen::Vector3d) == 3 * sizeof(double), "Vector3d rows are three packed doubles");
    std::vector<Eigen::Vector3d>& v = s.scene_->bodies.*field;
    py::object guard = py::cast(new ViewGuard(s, self), py::return_value_policy::take_ownership);
    py::array a(py::dtype::of<double>(), {static_cast<py::ssize_t>(v.size()), py::ssize_t{3}},
                {static_cast<py::ssize_t>(sizeof(Eigen::Vector3d)), static_cast<py::ssize_t>(sizeof(double))},
                v.empty() ? nullptr : v.front().data(), guard);
    a.attr("flags").attr("writeable") = false;  // the engine's state: set it through the setters
    return a;
  }

  py::array_t<double> rows(const std::vector<Eigen::Vector3d>& v) const {
    py::array_t<double> out({static_cast<py::ssize_t>(v.size()), py::ssize_t{3}});
    auto a = out.mutable_unchecked<2>();
    for (std::size_t i = 0; i < v.size(); ++i)
      for (int k = 0; k < 3; ++k) a(static_cast<py::ssize_t>(i), k) = v[i][k];
    return out;
  }

  std::unique_ptr<host::PluginLibrary> library_;
  host::ModelPtr prototype_;
  std::unique_ptr<engine::Scene> scene_;
  bool changed_ = false, initialised_ = false;
  int live_views_ = 0;  // ViewGuards alive
  std::optional<io::ShapeLibrary> shapes_;  // the shape library, read at the first body named from it
};

ViewGuard::ViewGuard(PythonScene& s, py::object o) : scene(&s), owner(std::move(o)) { ++scene->live_views_; }
ViewGuard::~ViewGuard() { --scene->live_views_; }

}  // namespace

void bind_scene(py::module_& m) {
  py::class_<ViewGuard>(m, "_ViewGuard");
  py::class_<PythonScene>(m, "_Scene")
      .def(py::init<const std::string&, const py::object&, const std::string&, const std::string&, int>())
      .def("add_body", &PythonScene::add_body)
      .def("add_wall", &PythonScene::add_wall)
      .def("step", &PythonScene::step)
      .def("set_gravity", [](PythonScene& s, const std::vector<double>& g) { s.scene_->settings.gravity = vector_of(g, "gravity", "m/s^2"); })
      .def("gravity", [](const PythonScene& s) { const auto& g = s.scene_->settings.gravity; return std::vector<double>{g.x(), g.y(), g.z()}; })
      .def("set_energy_tracking", [](PythonScene& s, bool on) { s.scene_->settings.energy_tracking = on; })
      .def("set_local_damping", [](PythonScene& s, double d) {
        if (!(d >= 0.0 && d < 1.0)) throw InputError("local_damping = " + format_number(d) + " is out of range; valid range is [0, 1)");
        s.scene_->settings.local_damping = d;
      })
      .def("set_velocity", [](PythonScene& s, long long i, const std::vector<double>& v) {
        s.scene_->bodies.velocity[s.body(i)] = vector_of(v, "velocity", "m/s");
      })
      .def("set_angular_momentum", [](PythonScene& s, long long i, const std::vector<double>& l) {
        s.scene_->bodies.angular_momentum[s.body(i)] = vector_of(l, "angular_momentum", "kg m^2/s");
      })
      .def("set_angular_velocity", [](PythonScene& s, long long i, const std::vector<double>& w) {
        s.scene_->bodies.set_angular_velocity(s.body(i), vector_of(w, "angular_velocity", "rad/s"));
      })
      .def("set_position", [](PythonScene& s, long long i, const std::vector<double>& x) {
        s.scene_->bodies.position[s.body(i)] = vector_of(x, "position", "m");
        s.changed_ = true;
      })
      .def("make_clump", [](PythonScene& s, long long i, int pebbles) {
        if (pebbles < 1 || pebbles > 4000)
          throw InputError("pebbles = " + std::to_string(pebbles) + " is out of range; valid range is [1, 4000]");
        s.scene_->make_clump(s.body(i), pebbles);
        s.changed_ = true;
      })
      .def("set_periodic_cell", [](PythonScene& s, const std::vector<double>& lengths, const std::vector<double>& rate) {
        engine::PeriodicCell cell;
        cell.lengths = vector_of(lengths, "lengths", "m");
        cell.strain_rate = vector_of(rate, "strain_rate", "1/s");
        engine::check_periodic_cell(cell);
        s.scene_->cell = cell;
        s.changed_ = true;
      })
      .def("set_cell_strain_rate", [](PythonScene& s, const std::vector<double>& rate) {
        if (!s.scene_->cell) throw InputError("strain_rate: the scene has no periodic cell (set_periodic_cell first)");
        s.scene_->cell->strain_rate = vector_of(rate, "strain_rate", "1/s");
        engine::check_periodic_cell(*s.scene_->cell);
      })
      .def("cell_lengths", [](const PythonScene& s) -> py::object {
        if (!s.scene_->cell) return py::none();
        const Eigen::Vector3d& l = s.scene_->cell->lengths;
        return py::make_tuple(l.x(), l.y(), l.z());
      })
      .def("branches", [](const PythonScene& s) {
        std::vector<Eigen::Vector3d> b;
        for (const engine::ContactSample& x : s.scene_->contact_samples()) b.push_back(x.branch);
        return s.rows(b);
      })
      .def("set_pebble_curvature", [](PythonScene& s, bool on) { s.scene_->settings.pebble_curvature = on; })
      .def("set_wall_velocity", [](PythonScene& s, long long j, const std::vector<double>& v) {
        s.wall(j).velocity = vector_of(v, "velocity", "m/s");
      })
      .def("set_wall_point", [](PythonScene& s, long long j, const std::vector<double>& p) {
        s.wall(j).point = vector_of(p, "point", "m");
        s.changed_ = true;
      })
      .def("set_wall_servo", [](PythonScene& s, long long j, std::optional<double> stress, double area, double gain,
                                double max_speed) {
        engine::Wall& w = s.wall(j);
        if (!stress) {
          w.servo.enabled = false;
          return;
        }
        w.servo.target_stress = require("stress", *stress, positive("Pa"));
        w.servo.area = require("area", area, positive("m^2"));
        w.servo.gain = require("gain", gain, open_open(0.0, 1.0, ""));
        w.servo.max_speed = require("max_speed", max_speed, positive("m/s"));
        w.servo.enabled = true;
      })
      .def("wall_stress", [](PythonScene& s, long long j) { return engine::wall_elastic_stress(s.wall(j)); })
      .def("wall_points", [](const PythonScene& s) {
        std::vector<Eigen::Vector3d> p;
        for (const engine::Wall& w : s.scene_->walls) p.push_back(w.point);
        return s.rows(p);
      })
      .def("size", [](const PythonScene& s) { return s.scene_->bodies.size(); })
      .def("position_view", [](const py::object& self) { return PythonScene::view(self, &engine::Bodies::position); })
      .def("velocity_view", [](const py::object& self) { return PythonScene::view(self, &engine::Bodies::velocity); })
      .def("angular_momentum_view",
           [](const py::object& self) { return PythonScene::view(self, &engine::Bodies::angular_momentum); })
      .def("force_view", [](const py::object& self) { return PythonScene::view(self, &engine::Bodies::force); })
      .def("torque_view", [](const py::object& self) { return PythonScene::view(self, &engine::Bodies::torque); })
      .def("positions", [](const PythonScene& s) { return s.rows(s.scene_->bodies.position); })
      .def("velocities", [](const PythonScene& s) { return s.rows(s.scene_->bodies.velocity); })
      .def("angular_momenta", [](const PythonScene& s) { return s.rows(s.scene_->bodies.angular_momentum); })
      .def("forces", [](const PythonScene& s) { return s.rows(s.scene_->bodies.force); })
      .def("torques", [](const PythonScene& s) { return s.rows(s.scene_->bodies.torque); })
      .def("angular_velocities", [](const PythonScene& s) {
        std::vector<Eigen::Vector3d> w(s.scene_->bodies.size());
        for (std::size_t i = 0; i < w.size(); ++i) w[i] = s.scene_->bodies.angular_velocity(i);
        return s.rows(w);
      })
      .def("orientations", [](const PythonScene& s) {
        const auto& q = s.scene_->bodies.orientation;
        py::array_t<double> out({static_cast<py::ssize_t>(q.size()), py::ssize_t{4}});
        auto a = out.mutable_unchecked<2>();
        for (std::size_t i = 0; i < q.size(); ++i) {
          const auto r = static_cast<py::ssize_t>(i);
          a(r, 0) = q[i].w();
          a(r, 1) = q[i].x();
          a(r, 2) = q[i].y();
          a(r, 3) = q[i].z();
        }
        return out;
      })
      .def("semi_axes", [](const PythonScene& s) {
        std::vector<Eigen::Vector3d> v;
        for (const SemiAxes& a : s.scene_->bodies.axes) v.emplace_back(a.a, a.b, a.c);
        return s.rows(v);
      })
      .def("contacts", [](const PythonScene& s) {
        const std::vector<engine::ContactSample> c = s.scene_->contact_samples();
        const auto n = static_cast<py::ssize_t>(c.size());
        py::array_t<std::int32_t> a(n), b(n), wall(n);
        py::array_t<double> overlap(n), normal_force(n), shear_force(n), radius(n);
        std::vector<Eigen::Vector3d> normal, point, force;
        for (py::ssize_t k = 0; k < n; ++k) {
          const engine::ContactSample& x = c[static_cast<std::size_t>(k)];
          a.mutable_at(k) = x.a;
          b.mutable_at(k) = x.b;
          wall.mutable_at(k) = x.wall;
          overlap.mutable_at(k) = x.overlap;
          normal_force.mutable_at(k) = x.normal_force;
          shear_force.mutable_at(k) = x.shear_force;
          radius.mutable_at(k) = x.effective_radius;
          normal.push_back(x.normal);
          point.push_back(x.point);
          force.push_back(x.force);
        }
        py::dict d;
        d["a"] = a;
        d["b"] = b;
        d["wall"] = wall;
        d["normal"] = s.rows(normal);
        d["point"] = s.rows(point);
        d["force"] = s.rows(force);
        d["normal_force"] = normal_force;
        d["shear_force"] = shear_force;
        d["overlap"] = overlap;
        d["effective_radius"] = radius;
        return d;
      })
      .def("wall_forces", [](const PythonScene& s) {
        std::vector<Eigen::Vector3d> f;
        for (const engine::Wall& w : s.scene_->walls) f.push_back(w.force);
        return s.rows(f);
      })
      .def("energies", [](const PythonScene& s) {
        py::dict d;
        d["kinetic"] = s.scene_->kinetic_energy();
        d["strain"] = s.scene_->strain_energy();
        d["dashpot"] = s.scene_->dashpot_energy();
        d["slip"] = s.scene_->slip_energy();
        return d;
      })
      .def("time", [](const PythonScene& s) { return s.scene_->time(); })
      .def("steps", [](const PythonScene& s) { return s.scene_->steps(); })
      .def("kernel", [](const PythonScene& s) { return std::string(engine::kernel_name(s.scene_->kernel())); })
      .def("critical_timestep", [](const PythonScene& s) { return s.scene_->critical_timestep(); })
      .def("plugin", [](const PythonScene& s) {
        return py::module_::import("json").attr("loads")(s.library_->identity().to_json().dump());
      })
      .def("save_state", [](const PythonScene& s) { return s.scene_->save_state().dump(); })
      .def("restore_state", [](PythonScene& s, const std::string& text) {
        nlohmann::json state;
        try {
          state = nlohmann::json::parse(text);
        } catch (const nlohmann::json::exception& e) {
          throw InputError(std::string("restore_state: the state is not JSON: ") + e.what());
        }
        s.refuse_if_viewed("restore_state");
        s.scene_->restore_state(state);
        s.initialised_ = true;  // a saved state carries its forces
        s.changed_ = false;
      })
      .def("write_vtu", [](const PythonScene& s, const std::string& path) { io::write_bodies_vtu(path, *s.scene_); });
}

}  // namespace hertzmorph::python
