// `harness campaign`: the article's ten samples (Shape1-5, Size1-5) with replicates, each a
// `harness triaxial` child process (run in parallel, one per core), then a table of the results
// (mean +- standard deviation over replicates) beside the article's Tables 2 and 3.
// A run whose summary.json exists is not run again and one with a checkpoint is resumed, so an
// interrupted campaign continues. A campaign holds its directory's lock (io/run_directory.h), refuses
// a replicate whose run is running, and its runs die with it (they checkpoint), even on SIGKILL. Two samples with the same definition (Size3 is Shape3: P3 at
// 6.30 mm in the same box) share their runs.
#pragma once

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/contact_kernel.h"
#include "experiments/config_fields.h"

namespace hertzmorph::experiments {

struct CampaignConfig {
  std::string scale = "quick";
  int replicates = 3;
  int jobs = 0;  // 0: std::thread::hardware_concurrency()
  std::uint64_t seed = 1;
  std::string out_dir = "campaign";
  std::string convention = "paper";
  std::string kernel = engine::kernel_name(engine::kDefaultKernel);  // each run's --kernel
  int clump_spheres = 0;               // > 0: every sample's bodies are clumps of this many pebbles
  // > 0 (degrees): clumps whose pebble count is each sample's fewest with this ridge angle between
  // neighbouring pebbles (geometry::pebbles_for_ridge_angle, PFC's bubble-pack smoothness), resolved
  // per sample into clump_spheres_of before the campaign runs; clump_spheres is then not used.
  double clump_ridge_angle = 0.0;
  std::map<std::string, int> clump_spheres_of;  // sample name -> pebbles (with clump_ridge_angle)
  double final_axial_strain = 0.25;
  std::uint64_t max_stage_steps = 0;
  std::size_t particles = 0;
  int threads = 0;                    // each run's --threads; 0: the cores shared among the runs at once
  std::string boundary = "periodic";  // each run's --boundary
  double prep_friction = 0.1;         // each run's --prep-friction (the article's generation friction)
  bool exceed_budget = false;         // each run's --exceed-budget (and the campaign's total budget lifted)
  bool accept_unconfined = false;     // each run's --accept-unconfined
  // The samples to run, a subset of campaign_samples() (check_campaign_samples); empty: all ten.
  std::vector<std::string> samples;
  std::string harness;  // the harness executable to run
  // Samples whose definition equals an earlier one's: name -> that earlier sample (its runs serve both).
  std::map<std::string, std::string> same_as;
  struct {
    std::string model, shapes, material;
  } paths;
};

// The campaign's own numbers (replicates, jobs); each run's are triaxial_config_fields().
const ConfigFields& campaign_config_fields();

// The pebbles per clump of a sample's runs (clump_spheres_of, else clump_spheres); 0: exact ellipsoids.
int sample_clump_spheres(const CampaignConfig& config, const std::string& sample);

// Shape1..Shape5, Size1..Size5.
const std::vector<std::string>& campaign_samples();

// The names in `samples` are campaign_samples() (InputError naming --samples and the valid names).
void check_campaign_samples(const std::vector<std::string>& samples);
// Whether the campaign runs sample name (an empty selection runs all).
bool campaign_selects(const CampaignConfig& config, const std::string& name);

// The seed of replicate r (0-based) of sample s (its index in campaign_samples()): a SplitMix64
// hash of the base seed, s and r, so that no two runs share a stream.
std::uint64_t campaign_seed(std::uint64_t base, std::size_t sample, int replicate);

struct CampaignReport {
  int runs = 0, completed = 0;
  nlohmann::ordered_json json;
  std::string markdown;
  bool interrupted = false;  // a stop signal ended it early (its runs checkpointed; rerun to continue)
};

// Runs what is missing, then aggregates everything found under out_dir.
CampaignReport run_campaign(const CampaignConfig& config);

// Aggregates out_dir/<sample>/rep<k>/summary.json (the part of run_campaign after the runs).
CampaignReport campaign_report(const CampaignConfig& config);

}  // namespace hertzmorph::experiments
