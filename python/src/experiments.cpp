#include "experiments.h"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <optional>
#include <string>
#include <vector>

#include "experiments/twoparticle.h"
#include "hertzmorph/input_error.h"
#include "host/plugin_library.h"
#include "io/inputs.h"

namespace py = pybind11;

namespace hertzmorph::python {
namespace {

std::vector<experiments::Turn> turns_of(const std::vector<std::string>& specs, const std::string& option) {
  std::vector<experiments::Turn> turns;
  for (const std::string& spec : specs) {
    const std::size_t colon = spec.find(':');
    if (colon != 1) throw InputError(option + " = '" + spec + "' must be AXIS:DEG with AXIS one of x, y, z (e.g. y:90)");
    std::size_t used = 0;
    double degrees = 0.0;
    try {
      degrees = std::stod(spec.substr(2), &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != spec.size() - 2)
      throw InputError(option + " = '" + spec + "': the angle must be a number of degrees");
    turns.push_back({spec[0], degrees});
  }
  return turns;
}

// The run's summary as Python objects: the JSON text the command line prints, read by Python's json.
py::object python_json(const nlohmann::ordered_json& j) { return py::module_::import("json").attr("loads")(j.dump()); }

}  // namespace

void bind_experiments(py::module_& m) {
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
        const auto parsed = parse_convention(convention);
        if (!parsed) throw InputError("convention = '" + convention + "' is unknown; valid values are " + kConventionChoices);
        c.convention = *parsed;
        const auto path = engine::parse_kernel(kernel);
        if (!path) throw InputError("kernel = '" + kernel + "' is unknown; valid values are batch, pfc");
        c.kernel = *path;
        if (geometry != "exact" && geometry != "clump")
          throw InputError("geometry = '" + geometry + "' is unknown; valid values are exact, clump");
        c.geometry = geometry == "clump" ? experiments::TwoParticleGeometry::clump : experiments::TwoParticleGeometry::exact;
        if (spheres) c.spheres = *spheres;
        if (curvature != "ellipsoid" && curvature != "pebble")
          throw InputError("curvature = '" + curvature + "' is unknown; valid values are ellipsoid, pebble");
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
