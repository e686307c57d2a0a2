#include "cli/common.h"

#include "cli/number.h"

#include <cctype>
#include <cstdlib>

#include "experiments/twoparticle.h"
#include "hertzmorph/ellipsoid.h"
#include "hertzmorph/force_law.h"

namespace hertzmorph::cli {

io::ShapeLibrary load_library(const Paths& paths) {
  return io::load_shapes(paths.shapes.empty() ? io::default_data_directory() + "/shapes.json" : paths.shapes);
}

Material load_material(const Paths& paths) {
  return paths.material.empty() ? Material{} : io::load_material(paths.material);
}

std::unique_ptr<host::PluginLibrary> load_plugin(const Paths& paths) {
  return std::make_unique<host::PluginLibrary>(paths.model.empty() ? host::default_plugin_path() : paths.model);
}

void add_input_options(CLI::App* command, Paths& paths) {
  command->add_option("--shapes", paths.shapes, "shape library (default: data/shapes.json)");
  command->add_option("--material", paths.material, "material JSON (missing keys take Table 1)");
}

CLI::Option* add_kernel_option(CLI::App* command, std::string& kernel) {
  return command
      ->add_option("--kernel", kernel,
                   "contact-law kernel: fast (the plugin's fast law, shear history in global axes: the reference's "
                   "physics to rounding), or a reference kernel, batch (the plugin's batch law) or pfc (PFC's "
                   "per-contact calls), bit-identical to each other; one the plugin lacks falls back fast -> batch "
                   "-> pfc; outputs name the kernel used")
      ->check(CLI::IsMember({"batch", "fast", "pfc"}))
      ->capture_default_str();
}

CLI::Option* add_convention_option(CLI::App* command, std::string& convention) {
  std::vector<std::string> choices;
  const std::string list = kConventionChoices;  // "paper, hertz, elliptic"
  for (std::size_t start = 0; start < list.size();) {
    const std::size_t end = list.find(',', start);
    choices.push_back(list.substr(start, end == std::string::npos ? std::string::npos : end - start));
    start = end == std::string::npos ? list.size() : list.find_first_not_of(' ', end + 1);
  }
  return command->add_option("--convention", convention, "effective-radius convention (docs/model.md)")
      ->check(CLI::IsMember(choices))
      ->capture_default_str();
}

Eigen::Quaterniond parse_rotations(const std::string& option, const std::vector<std::string>& specs) {
  std::vector<experiments::Turn> turns;
  for (const std::string& spec : specs) {
    const std::size_t colon = spec.find(':');
    const std::string axis = spec.substr(0, colon);
    if (colon == std::string::npos || (axis != "x" && axis != "y" && axis != "z"))
      throw InputError(option + " = '" + spec + "' must be AXIS:DEG with AXIS one of x, y, z (e.g. y:90)");
    turns.push_back({axis[0], real_in_option(option, spec, spec.substr(colon + 1))});
  }
  return experiments::compose_turns(turns, option);  // the range in degrees, then radians
}

std::string file_safe(std::string name) {
  for (char& ch : name)
    if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '-' || ch == '_' || ch == '.')) ch = '_';
  return name;
}

const char* flag_of(const FlagTable& flags, std::string_view field) {
  for (const FlagOfField& entry : flags)
    if (field == entry.field) return entry.flag;
  return nullptr;
}

CLI::Validator range_validator(const Range& range) {
  return CLI::Validator(
      [range](std::string& text) {
        double value = 0.0;  // read by the one parser (cli/number.h): the value checked is the value used
        if (auto why = parse_real(text, value)) return quote_text(text) + " " + *why;
        if (range.contains(value)) return std::string();
        return quote_text(text) + experiments::out_of_range_detail(value, range);
      },
      "", "range");
}

}  // namespace hertzmorph::cli
