// `harness twoparticle` (the article's two-particle validation, Section 3.1) and `harness
// validate` (all particles in both conventions, with figures).
#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

#include "engine/contact_kernel.h"
#include "cli/common.h"
#include "experiments/twoparticle.h"

namespace hertzmorph::cli {

struct TwoParticleOptions {
  std::string shape = "P3", convention = "paper", kernel = engine::kernel_name(engine::kDefaultKernel), out_dir, geometry = "exact", curvature = "ellipsoid";
  std::optional<double> omega, sphericity, diameter;
  std::vector<std::string> rotate_lower, rotate_upper;
  // The experiment's defaults (experiments/twoparticle.h), the one place they are written.
  int spheres = experiments::TwoParticleConfig{}.spheres;
  double timestep = experiments::TwoParticleConfig{}.timestep, overlap = experiments::TwoParticleConfig{}.overlap_target;
  bool json = false, no_progress = false;
  CLI::Option* shape_option = nullptr;
};

struct ValidateOptions {
  std::string out_dir = "validation", kernel = engine::kernel_name(engine::kDefaultKernel);
  double timestep = experiments::TwoParticleConfig{}.timestep;
  bool json = false, no_plots = false;
};

CLI::App* add_twoparticle_command(CLI::App& app, TwoParticleOptions& options, Paths& paths);
CLI::App* add_validate_command(CLI::App& app, ValidateOptions& options, Paths& paths);
// 0 passed, 1 a comparison failed, exceptions for bad input (main.cpp maps them to exit codes).
int run_twoparticle_command(const Paths& paths, const TwoParticleOptions& options);
int run_validate_command(const Paths& paths, const ValidateOptions& options);

}  // namespace hertzmorph::cli
