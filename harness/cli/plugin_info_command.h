// `harness plugin-info`: the loaded plugin's name, versions, hash, properties and energies.
#pragma once

#include <CLI/CLI.hpp>

#include "cli/common.h"

namespace hertzmorph::cli {

struct PluginInfoOptions {
  bool json = false;
};

CLI::App* add_plugin_info_command(CLI::App& app, PluginInfoOptions& options);
int run_plugin_info_command(const Paths& paths, const PluginInfoOptions& options);

}  // namespace hertzmorph::cli
