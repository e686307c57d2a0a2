#include "triaxial.h"

#include <pybind11/stl.h>

#include <atomic>
#include <optional>
#include <regex>
#include <string>

#include "cli/triaxial_command.h"
#include "experiments/triaxial.h"
#include "hertzmorph/input_error.h"
#include "host/plugin_library.h"
#include "io/run_directory.h"
#include "law.h"

namespace py = pybind11;

namespace hertzmorph::python {
namespace {

// The command line's option names in a message, as this module's keywords: the options whose
// keyword differs, and otherwise the flag without its dashes ("--prep-friction" -> "prep_friction").
std::string python_names(const std::string& message) {
  static const std::regex flag("--([a-z][a-z-]*)");
  std::string out;
  auto begin = std::sregex_iterator(message.begin(), message.end(), flag);
  std::size_t last = 0;
  for (auto it = begin; it != std::sregex_iterator(); ++it) {
    const std::string name = (*it)[1].str();
    std::string keyword = name == "omega" ? "aspect_ratio" : name == "de" ? "equivalent_diameter" : name == "dt" ? "timestep"
                          : name == "no-vtu" ? "vtu" : name == "no-plots" ? "plots" : name;
    for (char& c : keyword)
      if (c == '-') c = '_';
    out += message.substr(last, static_cast<std::size_t>(it->position()) - last) + keyword;
    last = static_cast<std::size_t>(it->position() + it->length());
  }
  return out + message.substr(last);
}

// The configuration's field names in the experiment's messages, as keywords (cli::triaxial_flags).
template <typename Body>
auto with_python_names(Body&& body) -> decltype(body()) {
  try {
    return cli::with_flag_names(cli::triaxial_flags(), body);
  } catch (const InputError& e) {
    throw InputError(python_names(e.what()));
  }
}

template <typename T>
T number_of(const py::handle& value, const std::string& key) {
  try {
    return value.cast<T>();
  } catch (const py::cast_error&) {
    throw InputError(key + " = " + py::str(value).cast<std::string>() + ": not a number of the kind it takes");
  }
}

std::uint64_t count_of(const py::handle& value, const std::string& key) {
  const auto n = number_of<long long>(value, key);
  if (n < 0) throw InputError(key + " = " + std::to_string(n) + " is negative; valid range is [0, inf)");
  return static_cast<std::uint64_t>(n);
}

// The keywords a caller gave, onto the command line's options (cli::TriaxialOptions: its defaults).
void apply(cli::TriaxialOptions& o, const py::dict& options) {
  for (const auto& [key_handle, value] : options) {
    const std::string key = key_handle.cast<std::string>();
    if (key == "sample") {
      o.sample = value.cast<std::string>();
      o.sample_given = true;
    } else if (key == "mix") o.mix = value.cast<std::string>();
    else if (key == "aspect_ratio") o.omega = number_of<double>(value, key);
    else if (key == "sphericity") o.sphericity = number_of<double>(value, key);
    else if (key == "equivalent_diameter") o.diameter = number_of<double>(value, key);
    else if (key == "scale") o.scale = value.cast<std::string>();
    else if (key == "boundary") o.boundary = value.cast<std::string>();
    else if (key == "particles") o.particles = static_cast<std::size_t>(count_of(value, key));
    else if (key == "seed") o.seed = count_of(value, key);
    else if (key == "out") o.out_dir = value.cast<std::string>();
    else if (key == "overwrite") o.overwrite = value.cast<bool>();
    else if (key == "convention") o.convention = value.cast<std::string>();
    else if (key == "kernel") o.kernel = value.cast<std::string>();
    else if (key == "geometry") o.geometry = value.cast<std::string>();
    else if (key == "spheres") o.spheres = static_cast<int>(count_of(value, key));
    else if (key == "confining_pressure") o.confining_pressure = number_of<double>(value, key);
    else if (key == "prep_friction") o.prep_friction = number_of<double>(value, key);
    else if (key == "target_porosity") {
      o.target_porosity = number_of<double>(value, key);
      o.target_porosity_given = true;
    } else if (key == "strain") o.final_strain = number_of<double>(value, key);
    else if (key == "inertial_number") o.inertial_number = number_of<double>(value, key);
    else if (key == "strain_rate") o.strain_rate = number_of<double>(value, key);
    else if (key == "wall_speed") o.wall_speed = number_of<double>(value, key);
    else if (key == "output_interval") o.output_interval = number_of<double>(value, key);
    else if (key == "equilibrium_ratio") o.equilibrium_ratio = number_of<double>(value, key);
    else if (key == "max_stage_steps") o.max_stage_steps = count_of(value, key);
    else if (key == "shearing_local_damping") o.shearing_local_damping = number_of<double>(value, key);
    else if (key == "timestep") o.timestep = number_of<double>(value, key);
    else if (key == "checkpoint_interval") o.checkpoint_interval = number_of<double>(value, key);
    else if (key == "stop_at_step") o.stop_at_step = count_of(value, key);
    else if (key == "threads") o.threads = static_cast<int>(count_of(value, key));
    else if (key == "vtu") o.no_vtu = !value.cast<bool>();
    else if (key == "plots") o.no_plots = !value.cast<bool>();
    else if (key == "exceed_budget") o.exceed_budget = value.cast<bool>();
    else if (key == "accept_unconfined") o.accept_unconfined = value.cast<bool>();
    else
      throw InputError("triaxial: unknown keyword '" + key + "' (docs/python.md lists them: the options of `harness triaxial`)");
  }
  // What the command line's parser checks before the configuration does.
  require_choice("scale", o.scale, {"quick", "paper"});
  require_choice("boundary", o.boundary, {"walls", "periodic"});
  require_choice("geometry", o.geometry, {"exact", "clump"});
  convention_of(o.convention);
  if (!engine::parse_kernel(o.kernel))
    throw InputError("kernel = '" + o.kernel + "' is unknown; valid values are " + std::string(engine::kKernelChoices));
  if (o.threads > 256) throw InputError("threads = " + std::to_string(o.threads) + " is out of range; valid range is [0, 256]");
  if ((o.inertial_number ? 1 : 0) + (o.strain_rate ? 1 : 0) + (o.wall_speed ? 1 : 0) > 1)
    throw InputError("inertial_number, strain_rate and wall_speed exclude each other: give one loading");
}

// Runs `run` (a triaxial run or its continuation) with the GIL released. Every progress report
// comes back here with the GIL: a pending Ctrl-C (PyErr_CheckSignals) or an exception of the
// callback stops the run at its next step with a checkpoint, and is raised once it has returned.
py::dict run_in_python(const std::function<experiments::TriaxialOutcome(const std::atomic<bool>*, io::ProgressListener)>& run,
                       const py::object& callback) {
  std::atomic<bool> stop{false};
  std::optional<py::error_already_set> raised;
  const io::ProgressListener listener = [&](const io::ProgressReport& r) {
    py::gil_scoped_acquire gil;
    if (raised) return;
    try {
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();  // Ctrl-C since the last report
      if (!callback.is_none()) {
        py::dict report;
        report["stage"] = r.stage;
        report["fraction"] = r.fraction;
        report["detail"] = r.detail;
        report["elapsed_seconds"] = r.elapsed_seconds;
        report["eta_seconds"] = r.eta_seconds < 0.0 ? py::object(py::none()) : py::object(py::float_(r.eta_seconds));
        callback(report);
        if (PyErr_CheckSignals() != 0) throw py::error_already_set();  // one the callback raised
      }
    } catch (py::error_already_set& e) {
      raised.emplace(std::move(e));
      stop = true;
    }
  };
  experiments::TriaxialOutcome outcome;
  {
    py::gil_scoped_release release;
    outcome = run(&stop, listener);
  }
  if (raised) {
    if (!raised->matches(PyExc_KeyboardInterrupt)) throw std::move(*raised);  // the callback's own
    raised.reset();
    const std::string message = "triaxial interrupted: checkpoint written to " + outcome.out_dir +
                                "/checkpoint.hmc; continue with hertzmorph.resume_triaxial('" + outcome.out_dir + "')";
    PyErr_SetString(PyExc_KeyboardInterrupt, message.c_str());
    throw py::error_already_set();
  }
  py::dict result;
  result["completed"] = outcome.completed;
  result["out"] = outcome.out_dir;
  if (outcome.completed)
    result["summary"] = py::module_::import("json").attr("loads")(outcome.summary.dump());
  return result;
}

}  // namespace

void bind_triaxial(py::module_& m) {
  m.def("_triaxial", [](const std::string& model, const std::string& shapes, const std::string& material,
                        const py::dict& options, const py::object& callback, bool progress) {
    cli::TriaxialOptions o;  // the command line's defaults
    apply(o, options);
    o.no_progress = !progress;
    const host::PluginLibrary library(model.empty() ? host::default_plugin_path() : model);
    const host::ModelPtr prototype = library.create_checked_instance();
    const cli::Paths paths{model, shapes, material};
    experiments::TriaxialConfig config = with_python_names([&] {
      experiments::TriaxialConfig c = cli::triaxial_config(paths, o, library.identity().to_json());
      experiments::check_triaxial_config(c);
      return c;
    });
    const io::RunLock lock = io::claim_run_directory(
        config.out_dir, o.out_dir.empty() ? "the output directory (default of out)" : "out", o.overwrite,
        cli::triaxial_run_files());
    return run_in_python(
        [&](const std::atomic<bool>* stop, io::ProgressListener listener) {
          config.progress_listener = std::move(listener);
          return experiments::run_triaxial(*prototype, config, stop);
        },
        callback);
  });
  m.def("_resume_triaxial", [](const std::string& model, const std::string& out, std::optional<int> threads,
                               const std::string& kernel, std::uint64_t stop_at_step, const py::object& callback,
                               bool progress) {
    if (out.empty()) throw InputError("out: the directory name is empty; give the run's output directory");
    if (threads && (*threads < 0 || *threads > 256))
      throw InputError("threads = " + std::to_string(*threads) + " is out of range; valid range is [0, 256]");
    std::optional<engine::ContactKernel> chosen;
    if (!kernel.empty()) {
      chosen = engine::parse_kernel(kernel);
      if (!chosen) throw InputError("kernel = '" + kernel + "' is unknown; valid values are " + std::string(engine::kKernelChoices));
    }
    const host::PluginLibrary library(model.empty() ? host::default_plugin_path() : model);
    const host::ModelPtr prototype = library.create_checked_instance();
    io::check_writable_directory(out, "out");
    const io::RunLock lock = io::lock_run_directory(out, "out", "a run");  // two processes must not step one run
    return run_in_python(
        [&](const std::atomic<bool>* stop, io::ProgressListener listener) {
          return experiments::resume_triaxial(*prototype, out, stop, stop_at_step, progress, threads.value_or(0),
                                              library.identity().to_json(), chosen, std::move(listener));
        },
        callback);
  });
}

}  // namespace hertzmorph::python
