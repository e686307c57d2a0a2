#include "experiments.h"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <optional>
#include <string>
#include <vector>

#include "cli/number.h"
#include "experiments/collide.h"
#include "experiments/twoparticle.h"
#include "experiments/validate.h"
#include "hertzmorph/input_error.h"
#include "host/plugin_library.h"
#include "io/inputs.h"
#include "law.h"

namespace py = pybind11;

namespace hertzmorph::python {
namespace {

// A kernel by name (engine/contact_kernel.h; "": the default, the command line's), ValueError naming
// the choices otherwise.
engine::ContactKernel kernel_of(const std::string& kernel) {
  if (kernel.empty()) return engine::kDefaultKernel;
  const auto path = engine::parse_kernel(kernel);
  if (!path) throw InputError("kernel = '" + kernel + "' is unknown; valid values are " + std::string(engine::kKernelChoices));
  return *path;
}

// "AXIS:DEG" as the command line reads --rotate-*: the angle through its one number parser
// (harness/cli/number.h: decimal only, the whole text, no whitespace).
std::vector<experiments::Turn> turns_of(const std::vector<std::string>& specs, const std::string& option) {
  std::vector<experiments::Turn> turns;
  for (const std::string& spec : specs) {
    const std::size_t colon = spec.find(':');
    if (colon != 1) throw InputError(option + " = '" + spec + "' must be AXIS:DEG with AXIS one of x, y, z (e.g. y:90)");
    turns.push_back({spec[0], cli::real_in_option(option, spec, spec.substr(2))});
  }
  return turns;
}

// The run's summary as Python objects: the JSON text the command line prints, read by Python's json.
py::object python_json(const nlohmann::ordered_json& j) { return py::module_::import("json").attr("loads")(j.dump()); }

// A body as Python gives it: a library name, "wall" (where allowed: nullopt), or (Omega, S, D_e).
std::optional<ShapeParameters> body_of(const py::object& spec, const std::string& option, const io::ShapeLibrary& shapes,
                                       bool wall_allowed) {
  if (py::isinstance<py::str>(spec)) {
    const std::string name = spec.cast<std::string>();
    if (wall_allowed && name == "wall") return std::nullopt;
    return shapes.find(name);
  }
  const auto values = spec.cast<std::vector<double>>();
  if (values.size() != 3) throw InputError(option + " must be a particle's name, 'wall' (b only) or (Omega, S, D_e)");
  return ShapeParameters{require(option + " aspect ratio", values[0], aspect_ratio_range()),
                         require(option + " sphericity", values[1], sphericity_index_range()),
                         require(option + " equivalent diameter", values[2], equivalent_diameter_range())};
}

std::string name_of(const py::object& spec) {
  if (py::isinstance<py::str>(spec)) return spec.cast<std::string>();
  const auto v = spec.cast<std::vector<double>>();
  return v.size() == 3 ? format_number(v[0]) + "," + format_number(v[1]) + "," + format_number(v[2]) : "custom";
}

Eigen::Vector3d spin_of(const std::optional<std::vector<double>>& v, const std::string& option) {
  if (!v || v->empty()) return Eigen::Vector3d::Zero();
  if (v->size() != 3) throw InputError(option + " needs three numbers X, Y, Z (rad/s)");
  for (double x : *v) require(option, x, any_finite("rad/s"));
  return {(*v)[0], (*v)[1], (*v)[2]};
}

io::ShapeLibrary shapes_of(const std::string& shapes) {
  return io::load_shapes(shapes.empty() ? io::default_data_directory() + "/shapes.json" : shapes);
}

}  // namespace

void bind_experiments(py::module_& m) {
  m.def(
      "_collide",
      [](const std::string& model, const std::string& shapes, const std::string& material, const py::object& a,
         const py::object& b, std::optional<double> speed, std::optional<double> angle,
         const std::vector<std::string>& rotate_a, const std::vector<std::string>& rotate_b,
         std::optional<std::vector<double>> spin_a, std::optional<std::vector<double>> spin_b,
         const std::string& convention, const std::string& kernel, const std::string& material_a,
         const std::string& material_b, const std::string& geometry, std::optional<int> spheres,
         const std::string& curvature, std::optional<double> timestep, const std::string& vtu) {
        experiments::CollideConfig c;  // its defaults are the command line's
        const io::ShapeLibrary library_shapes = shapes_of(shapes);
        c.name_a = name_of(a);
        c.name_b = name_of(b);
        c.a = *body_of(a, "a", library_shapes, false);
        c.b = body_of(b, "b", library_shapes, true);
        if (!c.b && (!rotate_b.empty() || (spin_b && !spin_b->empty())))
          throw InputError("b = 'wall' is a fixed flat wall: rotate_b and spin_b do not apply to it");
        c.rotation_a = experiments::compose_turns(turns_of(rotate_a, "rotate_a"), "rotate_a");
        c.rotation_b = experiments::compose_turns(turns_of(rotate_b, "rotate_b"), "rotate_b");
        c.spin_a = spin_of(spin_a, "spin_a");
        c.spin_b = spin_of(spin_b, "spin_b");
        if (speed) c.speed = *speed;  // checked by the experiment
        if (angle) c.angle = *angle;
        if (timestep) c.timestep = *timestep;
        c.convention = convention_of(convention);
        c.kernel = kernel_of(kernel);
        c.material = material.empty() ? Material{} : io::load_material(material);
        if (!material_a.empty()) c.material_a = io::load_material(material_a);
        if (!material_b.empty()) {
          if (!c.b) throw InputError("material_b: b = 'wall' has no body material (a wall takes body a's)");
          c.material_b = io::load_material(material_b);
        }
        require_choice("geometry", geometry, {"exact", "clump"});
        require_choice("curvature", curvature, {"ellipsoid", "pebble"});
        c.clump_spheres = geometry == "clump" ? spheres.value_or(experiments::kCollideDefaultSpheres) : 0;
        c.pebble_curvature = curvature == "pebble";
        c.vtu_directory = vtu;
        const host::PluginLibrary library(model.empty() ? host::default_plugin_path() : model);
        const host::ModelPtr prototype = library.create_checked_instance();
        experiments::CollideResult result;
        {
          py::gil_scoped_release released;
          result = experiments::run_collide(*prototype, c);
        }
        nlohmann::ordered_json out = experiments::collide_json(result);
        out["plugin"] = library.identity().to_json();
        return python_json(out);
      },
      py::arg("model"), py::arg("shapes"), py::arg("material"), py::arg("a"), py::arg("b"), py::arg("speed"),
      py::arg("angle"), py::arg("rotate_a"), py::arg("rotate_b"), py::arg("spin_a"), py::arg("spin_b"),
      py::arg("convention"), py::arg("kernel"), py::arg("material_a"), py::arg("material_b"), py::arg("geometry"),
      py::arg("spheres"),
      py::arg("curvature"), py::arg("timestep"), py::arg("vtu"));
  m.def(
      "_validate",
      [](const std::string& model, const std::string& shapes, const std::string& material, std::optional<double> timestep,
         const std::string& kernel) {
        experiments::TwoParticleConfig base;
        base.kernel = kernel_of(kernel);
        base.material = material.empty() ? Material{} : io::load_material(material);
        if (timestep) base.timestep = *timestep;
        const io::ShapeLibrary library_shapes = shapes_of(shapes);
        const host::PluginLibrary library(model.empty() ? host::default_plugin_path() : model);
        const host::ModelPtr prototype = library.create_checked_instance();
        experiments::ValidationReport report;
        {
          py::gil_scoped_release released;
          report = experiments::run_validation(*prototype, library_shapes, base);
        }
        nlohmann::ordered_json out = experiments::validation_json(report, base);
        out["plugin"] = library.identity().to_json();
        return python_json(out);
      },
      py::arg("model"), py::arg("shapes"), py::arg("material"), py::arg("timestep"), py::arg("kernel"));
  m.def(
      "_twoparticle",
      [](const std::string& model, const std::string& shapes, const std::string& material, const std::string& shape,
         std::optional<double> aspect_ratio, std::optional<double> sphericity, std::optional<double> equivalent_diameter,
         const std::string& convention, const std::string& kernel, std::optional<double> timestep,
         std::optional<double> overlap, const std::string& geometry, std::optional<int> spheres,
         const std::string& curvature, const std::vector<std::string>& rotate_lower,
         const std::vector<std::string>& rotate_upper, bool progress) {
        experiments::TwoParticleConfig c;  // its defaults are the command line's
        const int custom = aspect_ratio.has_value() + sphericity.has_value() + equivalent_diameter.has_value();
        if (custom != 0 && custom != 3)
          throw InputError("a custom particle needs all three of aspect_ratio, sphericity and equivalent_diameter");
        if (custom == 3) {
          c.shape_name = "custom";
          c.shape = {*aspect_ratio, *sphericity, *equivalent_diameter};
          (void)semi_axes_eq5(c.shape);
        } else {
          c.shape_name = shape;
          c.shape = io::load_shapes(shapes.empty() ? io::default_data_directory() + "/shapes.json" : shapes).find(shape);
        }
        c.convention = convention_of(convention);
        c.kernel = kernel_of(kernel);
        require_choice("geometry", geometry, {"exact", "clump"});
        c.geometry = geometry == "clump" ? experiments::TwoParticleGeometry::clump : experiments::TwoParticleGeometry::exact;
        if (spheres) c.spheres = *spheres;
        require_choice("curvature", curvature, {"ellipsoid", "pebble"});
        c.pebble_curvature = curvature == "pebble";
        c.rotation_lower = experiments::compose_turns(turns_of(rotate_lower, "rotate_lower"), "rotate_lower");
        c.rotation_upper = experiments::compose_turns(turns_of(rotate_upper, "rotate_upper"), "rotate_upper");
        if (timestep) c.timestep = *timestep;  // the experiment checks every number
        if (overlap) c.overlap_target = *overlap;
        c.material = material.empty() ? Material{} : io::load_material(material);
        c.progress = progress;
        const host::PluginLibrary library(model.empty() ? host::default_plugin_path() : model);
        const host::ModelPtr prototype = library.create_checked_instance();
        experiments::TwoParticleResult result;
        {
          py::gil_scoped_release released;  // the run is C++ only
          result = experiments::run_twoparticle(*prototype, c);
        }
        nlohmann::ordered_json summary = experiments::summary_json(result);
        summary["run"]["plugin"] = library.identity().to_json();
        // The history's columns, for a structured array (hertzmorph/__init__.py).
        py::dict columns;
        const auto column = [&](const char* name, auto get) {
          py::array_t<double> a(result.history.size());
          auto v = a.mutable_unchecked<1>();
          for (std::size_t i = 0; i < result.history.size(); ++i) v(i) = get(result.history[i]);
          columns[name] = a;
        };
        using Row = experiments::HistoryRow;
        column("time", [](const Row& r) { return r.time; });
        column("stage", [](const Row& r) { return static_cast<double>(r.stage); });
        column("upper_x", [](const Row& r) { return r.upper_x; });
        column("upper_z", [](const Row& r) { return r.upper_z; });
        column("gap", [](const Row& r) { return r.gap; });
        column("effective_radius", [](const Row& r) { return r.effective_radius; });
        column("hertz_force", [](const Row& r) { return r.hertz_force; });
        column("normal_dashpot_force", [](const Row& r) { return r.normal_dashpot_force; });
        column("shear_force_s", [](const Row& r) { return r.shear_force_s; });
        column("shear_force_t", [](const Row& r) { return r.shear_force_t; });
        column("shear_dashpot_s", [](const Row& r) { return r.shear_dashpot_s; });
        column("shear_dashpot_t", [](const Row& r) { return r.shear_dashpot_t; });
        column("normal_stiffness", [](const Row& r) { return r.normal_stiffness; });
        column("shear_stiffness", [](const Row& r) { return r.shear_stiffness; });
        return py::make_tuple(python_json(summary), columns);
      },
      py::arg("model"), py::arg("shapes"), py::arg("material"), py::arg("shape"), py::arg("aspect_ratio"),
      py::arg("sphericity"), py::arg("equivalent_diameter"), py::arg("convention"), py::arg("kernel"),
      py::arg("timestep"), py::arg("overlap"), py::arg("geometry"), py::arg("spheres"), py::arg("curvature"),
      py::arg("rotate_lower"), py::arg("rotate_upper"), py::arg("progress"));
}

}  // namespace hertzmorph::python
