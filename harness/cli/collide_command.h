// `harness collide`: a two-body (or body-on-wall) impact against the Hertz closed forms.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "cli/common.h"

namespace hertzmorph::cli {

struct CollideOptions {
  std::string a = "P1", b = "P1", convention = "paper";
  double speed = 1.0, angle = 0.0, timestep = 0.0;
  std::string vtu_directory, geometry = "exact", curvature = "ellipsoid";
  int spheres = 10;
  std::vector<std::string> rotate_a, rotate_b;
  std::vector<double> spin_a, spin_b;
  std::string material_a, material_b;  // material files of each body (default: --material)
  bool json = false;
};

CLI::App* add_collide_command(CLI::App& app, CollideOptions& options, Paths& paths);
int run_collide_command(const Paths& paths, const CollideOptions& options);

}  // namespace hertzmorph::cli
