#include "cli/plugin_info_command.h"

#include <fmt/format.h>
#include <iostream>
#include <nlohmann/json.hpp>

namespace hertzmorph::cli {

CLI::App* add_plugin_info_command(CLI::App& app, PluginInfoOptions& o) {
  auto* info = app.add_subcommand("plugin-info", "print the loaded plugin's name, versions and properties");
  info->add_flag("--json", o.json, "print JSON");
  return info;
}

int run_plugin_info_command(const Paths& paths, const PluginInfoOptions& o) {
  const auto library = load_plugin(paths);
  const host::ModelPtr prototype = library->create_checked_instance();
  const auto names = plugin::split_names(prototype->getProperties());
  if (o.json) {
    nlohmann::json properties = nlohmann::json::array();
    for (unsigned i = 1; i <= names.size(); ++i)
      properties.push_back({{"index", i}, {"name", names[i - 1]}, {"read_only", prototype->getPropertyReadOnly(i)}});
    const nlohmann::json out = {{"path", library->path()},
                                {"name", library->name()},
                                {"hash", library->identity().hash},
                                {"model", prototype->getName()},
                                {"major_version", library->major_version()},
                                {"minor_version", library->minor_version()},
                                {"properties", properties},
                                {"energies", plugin::split_names(prototype->getEnergies())}};
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  fmt::print("plugin   {}\nname     {}\nmodel    {}\nversion  {}.{}\n", library->path(), library->name(),
             prototype->getName(), library->major_version(), library->minor_version());
  fmt::print("properties (1-based index, ro = read-only):\n");
  for (unsigned i = 1; i <= names.size(); ++i)
    fmt::print("  {:>2}  {:<24}{}\n", i, names[i - 1], prototype->getPropertyReadOnly(i) ? " ro" : "");
  fmt::print("energies: {}\n", prototype->getEnergies());
  return 0;
}

}  // namespace hertzmorph::cli
