// `harness collide`: a two-body (or body-on-wall) impact against the Hertz closed forms.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "engine/contact_kernel.h"
#include "cli/common.h"
#include "experiments/collide.h"

namespace hertzmorph::cli {

struct CollideOptions {
  // The experiment's defaults (experiments/collide.h), the one place they are written.
  std::string a = experiments::kCollideDefaultBody, b = experiments::kCollideDefaultBody, convention = "paper", kernel = engine::kernel_name(engine::kDefaultKernel);
  double speed = experiments::CollideConfig{}.speed, angle = experiments::CollideConfig{}.angle,
         timestep = experiments::CollideConfig{}.timestep;
  std::string vtu_directory, geometry = "exact", curvature = "ellipsoid";
  int spheres = experiments::kCollideDefaultSpheres;
  std::vector<std::string> rotate_a, rotate_b;
  std::vector<double> spin_a, spin_b;
  std::string material_a, material_b;  // material files of each body (default: --material)
  bool json = false;
};

CLI::App* add_collide_command(CLI::App& app, CollideOptions& options, Paths& paths);
int run_collide_command(const Paths& paths, const CollideOptions& options);

}  // namespace hertzmorph::cli
