// The command line of `harness bench`: `bench bed` (the settled-bed throughput benchmark) and the
// suite of error-against-cost measurements (`bench suite`).
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/contact_kernel.h"
#include "cli/common.h"

namespace hertzmorph::cli {

struct BedOptions {
  std::string shape = "P3", convention = "paper", kernel = engine::kernel_name(engine::kDefaultKernel), cache_dir, export_lammps;
  std::size_t particles = 1000;
  std::uint64_t steps = 5000, seed = 1;
  int threads = 0, repeat = 1;  // threads 0: automatic (engine::threads_for)
  double box = 0.100, timestep = 1.0e-6;
  bool json = false, deterministic = false, no_skips = false, exceed_budget = false;
};

struct SuiteOptions {
  std::string out_dir = "bench_results";
  std::vector<std::string> sections{"impacts", "narrow", "geometry", "triaxial"};
  int repeat = 3;
  bool no_plots = false;
};

struct BenchOptions {
  BedOptions bed;
  SuiteOptions suite;
  CLI::App* bed_command = nullptr;
  CLI::App* suite_command = nullptr;
};

CLI::App* add_bench_command(CLI::App& app, BenchOptions& options, Paths& paths);
// Exit codes as main's: 0 done, 1 a run broke, 2 bad input.
int run_bench_command(const Paths& paths, const BenchOptions& options);

}  // namespace hertzmorph::cli
