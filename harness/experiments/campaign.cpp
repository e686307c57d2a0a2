#include "experiments/campaign.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <fcntl.h>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <iostream>
#include <map>
#include <stdexcept>
#include <sys/wait.h>
#if defined(__linux__)
#include <sys/prctl.h>
#endif
#include <thread>
#include <unistd.h>

#include "hertzmorph/input_error.h"
#include "io/atomic_file.h"
#include "io/input_file.h"
#include "io/run_directory.h"
#include "io/stop.h"
#include "revision.h"
#include "version.h"

namespace hertzmorph::experiments {
namespace {

using OrderedJson = nlohmann::ordered_json;

// The article's published values (Table 2: M; Table 3: K_mor), in campaign_samples() order.
constexpr double kArticleM[10] = {1.25, 1.38, 1.45, 1.52, 1.60, 1.42, 1.44, 1.45, 1.47, 1.49};
constexpr double kArticleKmor[10] = {2.63, 5.24, 7.81, 10.33, 18.48, 4.71, 5.86, 7.81, 9.71, 11.00};

const std::string& canonical(const CampaignConfig& c, const std::string& sample) {
  const auto it = c.same_as.find(sample);
  return it == c.same_as.end() ? sample : it->second;
}

std::string run_dir(const CampaignConfig& c, const std::string& sample, int replicate) {
  return fmt::format("{}/{}/rep{}", c.out_dir, canonical(c, sample), replicate + 1);
}

std::vector<std::string> run_arguments(const CampaignConfig& c, std::size_t s, int r) {
  const std::string& sample = campaign_samples()[s];
  const std::string dir = run_dir(c, sample, r);
  // The cores shared among the runs at once (results do not depend on the thread count).
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const std::string threads =
      std::to_string(c.threads > 0 ? c.threads : std::max(1, cores / (c.jobs > 0 ? c.jobs : cores)));
  if (std::filesystem::exists(dir + "/checkpoint.hmc"))  // an interrupted run: continue it
    return {c.harness, "triaxial", "--resume", dir, "--no-progress", "--threads", threads};
  std::vector<std::string> a = {c.harness, "triaxial", "--sample", sample, "--scale", c.scale,
                                "--seed", std::to_string(campaign_seed(c.seed, s, r)), "--out", run_dir(c, sample, r),
                                "--convention", c.convention, "--kernel", c.kernel,
                                "--strain", fmt::format("{}", c.final_axial_strain),
                                "--boundary", c.boundary, "--prep-friction", fmt::format("{}", c.prep_friction),
                                "--no-vtu", "--no-plots", "--no-progress", "--overwrite", "--threads", threads};  // no checkpoint: a fresh run
  const int spheres = sample_clump_spheres(c, canonical(c, sample));
  if (spheres > 0) a.insert(a.end(), {"--geometry", "clump", "--spheres", std::to_string(spheres)});
  if (c.max_stage_steps > 0) a.insert(a.end(), {"--max-stage-steps", std::to_string(c.max_stage_steps)});
  if (c.exceed_budget) a.push_back("--exceed-budget");
  if (c.accept_unconfined) a.push_back("--accept-unconfined");
  if (c.particles > 0) a.insert(a.end(), {"--particles", std::to_string(c.particles)});
  if (!c.paths.model.empty()) a.insert(a.end(), {"--model", c.paths.model});
  if (!c.paths.shapes.empty()) a.insert(a.end(), {"--shapes", c.paths.shapes});
  if (!c.paths.material.empty()) a.insert(a.end(), {"--material", c.paths.material});
  return a;
}

// A finished run in the campaign's directory must be a run of this campaign's settings: continuing
// an old directory with other settings (a walled campaign with the periodic default, another
// preparation friction or strain) would mix them in one table under this campaign's header.
void check_finished_run(const CampaignConfig& c, const std::string& sample, const std::string& dir) {
  const std::string path = dir + "/summary.json";
  nlohmann::json inputs;
  std::string kernel;  // the run's kernel family: its trajectories (pfc and batch: the same)
  try {
    const nlohmann::json summary = nlohmann::json::parse(io::read_input_file(path, "run summary", io::kMaxJsonInputBytes));
    inputs = summary.at("inputs");
    kernel = summary.value("kernel", std::string("batch")) == "fast" ? "fast" : "pfc or batch";
  } catch (const nlohmann::json::exception&) {
    return;  // unreadable: the report leaves it out (campaign_report), the run is not repeated
  }
  const std::string boundary = inputs.value("boundary", std::string("walls"));  // absent: before the cell
  struct Setting {
    const char* name;
    std::string run, campaign;
  };
  const Setting settings[] = {
      {"boundary", boundary, c.boundary},
      {"preparation friction", fmt::format("{}", inputs.value("generation_friction", -1.0)), fmt::format("{}", c.prep_friction)},
      {"final axial strain", fmt::format("{}", inputs.value("final_axial_strain", -1.0)), fmt::format("{}", c.final_axial_strain)},
      {"scale", inputs.value("scale", std::string()), c.scale},
      {"convention", inputs.value("convention", std::string()), c.convention},
      {"pebbles per clump", fmt::format("{}", inputs.value("clump_spheres", -1)), fmt::format("{}", sample_clump_spheres(c, sample))},
      {"particles", fmt::format("{}", inputs.value("particles", std::size_t{0})), fmt::format("{}", c.particles)},
      {"confinement check", inputs.value("check_confinement", true) ? "on" : "off (--accept-unconfined)",
       c.accept_unconfined ? "off (--accept-unconfined)" : "on"},
      {"kernel", kernel, c.kernel == "fast" ? "fast" : "pfc or batch"},
  };
  for (const Setting& s : settings)
    if (s.run != s.campaign)
      throw InputError(fmt::format("campaign: {} is a run with {} {}, this campaign asks for {}; give another --out "
                                   "(a campaign directory holds the runs of one set of settings)",
                                   path, s.name, s.run, s.campaign));
}

// Starts a child with stdout and stderr in log_path; returns its pid. The child dies with the
// campaign however the campaign ends, SIGKILL included: the kernel sends it SIGTERM when the
// campaign exits (PR_SET_PDEATHSIG, kept across exec), and the run writes its checkpoint and stops,
// as on a campaign's own SIGTERM; a campaign that died before that was set is seen by the child
// (its parent changed) and the child does not start.
pid_t spawn(const std::vector<std::string>& arguments, const std::string& log_path) {
  const pid_t campaign = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("campaign: fork failed");
  if (pid == 0) {
#if defined(__linux__)
    if (::prctl(PR_SET_PDEATHSIG, SIGTERM) != 0 || ::getppid() != campaign) ::_exit(127);
#else
#error "campaign: a run must die with its campaign; this needs PR_SET_PDEATHSIG (Linux)"
#endif
    const int fd = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (fd >= 0) {
      ::dup2(fd, STDOUT_FILENO);
      ::dup2(fd, STDERR_FILENO);
      ::close(fd);
    }
    std::vector<char*> argv;
    for (const std::string& a : arguments) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}

struct Stats {
  double mean = 0.0, sd = 0.0;
  int n = 0;
};
Stats stats(const std::vector<double>& v) {
  Stats s;
  s.n = static_cast<int>(v.size());
  if (v.empty()) return s;
  for (double x : v) s.mean += x;
  s.mean /= s.n;
  if (s.n > 1) {
    for (double x : v) s.sd += (x - s.mean) * (x - s.mean);
    s.sd = std::sqrt(s.sd / (s.n - 1));
  }
  return s;
}
std::string pm(const Stats& s, const char* format) {
  if (s.n == 0) return "-";
  return fmt::format(fmt::runtime(std::string(format) + " ± " + format), s.mean, s.sd);
}

}  // namespace

const ConfigFields& campaign_config_fields() {
  static const ConfigFields fields = {{"replicates", closed_closed(1.0, 100.0)}, {"jobs", closed_closed(0.0, 256.0)}};
  return fields;
}

const std::vector<std::string>& campaign_samples() {
  static const std::vector<std::string> names = {"Shape1", "Shape2", "Shape3", "Shape4", "Shape5",
                                                 "Size1",  "Size2",  "Size3",  "Size4",  "Size5"};
  return names;
}

void check_campaign_samples(const std::vector<std::string>& samples) {
  for (const std::string& name : samples)
    if (std::find(campaign_samples().begin(), campaign_samples().end(), name) == campaign_samples().end()) {
      std::string valid;
      for (const std::string& n : campaign_samples()) valid += (valid.empty() ? "" : ", ") + n;
      throw InputError("--samples: '" + name + "' is not a campaign sample; valid samples are " + valid);
    }
}

int sample_clump_spheres(const CampaignConfig& config, const std::string& sample) {
  const auto it = config.clump_spheres_of.find(sample);
  return it != config.clump_spheres_of.end() ? it->second : config.clump_spheres;
}

bool campaign_selects(const CampaignConfig& config, const std::string& name) {
  return config.samples.empty() || std::find(config.samples.begin(), config.samples.end(), name) != config.samples.end();
}

std::uint64_t campaign_seed(std::uint64_t base, std::size_t sample, int replicate) {
  std::uint64_t z = base + 0x9E3779B97F4A7C15ULL * (1 + sample * 1000 + static_cast<std::uint64_t>(replicate));
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return (z ^ (z >> 31)) % 1000000000ULL + 1;  // short enough to type back on a command line
}

CampaignReport run_campaign(const CampaignConfig& config) {
  io::ensure_directory(config.out_dir);
  struct Job {
    std::size_t sample;
    int replicate;
  };
  std::vector<Job> todo;
  for (std::size_t s = 0; s < campaign_samples().size(); ++s) {
    if (!campaign_selects(config, campaign_samples()[s])) continue;
    if (canonical(config, campaign_samples()[s]) != campaign_samples()[s]) continue;  // shares another's runs
    for (int r = 0; r < config.replicates; ++r) {
      const std::string dir = run_dir(config, campaign_samples()[s], r);
      // A replicate whose run is running (a run started by hand, or left by another campaign) is
      // not started a second time beside it: the campaign refuses before it launches anything.
      if (const long holder = io::running_process(dir); holder != 0)
        throw InputError(fmt::format("campaign: {} replicate {} ({}) is running ({}); a campaign starts no run beside a "
                                     "running one: wait for it to end or stop it, then run the campaign again",
                                     campaign_samples()[s], r + 1, dir,
                                     holder > 0 ? fmt::format("process {}", holder) : std::string("its process id not yet written")));
      if (std::filesystem::exists(dir + "/summary.json"))
        check_finished_run(config, campaign_samples()[s], dir);  // before anything is launched
      else
        todo.push_back({s, r});
    }
  }
  const int jobs = config.jobs > 0 ? config.jobs : std::max(1u, std::thread::hardware_concurrency());
  std::map<pid_t, Job> running;
  std::size_t next = 0, finished = 0;
  const std::size_t total = todo.size();
  bool stopping = false;
  while (next < total || !running.empty()) {
    if (io::stop_requested() && !stopping) {
      // SIGINT, SIGTERM or SIGHUP (io/stop.h): launch nothing more; each running run gets SIGTERM
      // (a Ctrl-C reached them already), writes its checkpoint and exits; wait for all of them.
      stopping = true;
      next = total;
      for (const auto& [pid, job] : running) ::kill(pid, SIGTERM);
      std::cerr << fmt::format("campaign: {} received; waiting for {} running run(s) to write their checkpoints\n",
                               io::stop_signal_name(), running.size());
    }
    while (next < total && static_cast<int>(running.size()) < jobs) {
      const Job job = todo[next++];
      const std::string dir = run_dir(config, campaign_samples()[job.sample], job.replicate);
      io::ensure_directory(dir);
      running[spawn(run_arguments(config, job.sample, job.replicate), dir + "/log.txt")] = job;
    }
    int status = 0;
    const pid_t done = ::waitpid(-1, &status, 0);
    if (done < 0 && errno == EINTR) continue;  // a signal: the loop's head honours it
    if (done < 0) break;
    const auto it = running.find(done);
    if (it == running.end()) continue;
    ++finished;
    const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    // Exit 130 after the campaign's own SIGTERM: the run wrote its checkpoint and continues next time.
    const bool paused = stopping && WIFEXITED(status) && WEXITSTATUS(status) == 130;
    std::cerr << fmt::format("campaign: [{}/{}] {} replicate {} {}\n", finished, total, campaign_samples()[it->second.sample],
               it->second.replicate + 1,
               ok       ? "done"
               : paused ? std::string("interrupted (checkpoint written; it continues when the campaign is run again)")
                        : fmt::format("FAILED (exit {}; see its log.txt)", WIFEXITED(status) ? WEXITSTATUS(status) : -1));
    running.erase(it);
  }
  CampaignReport report = campaign_report(config);
  report.interrupted = stopping;
  return report;
}

CampaignReport campaign_report(const CampaignConfig& config) {
  CampaignReport report;
  OrderedJson samples = OrderedJson::array();
  std::string table =
      "| sample | Ω | S | D_e (mm) | particles | porosity at shearing | peak q (kPa) | axial strain at peak (%) | M | M "
      "(article) | levelled | K_mor | K_mor (article) | strong contacts (%) | mean F_n (N) | Δ at the end |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  std::vector<double> peak_means(campaign_samples().size(), 0.0);
  for (std::size_t s = 0; s < campaign_samples().size(); ++s) {
    const std::string& name = campaign_samples()[s];
    if (!campaign_selects(config, name)) continue;
    int levelled = 0;  // runs whose q/p and volume had levelled off over the critical-state window
    std::vector<double> peak, peak_strain, m, kmor, strong, force, delta, porosity, particles, wall_time;
    OrderedJson runs = OrderedJson::array();
    OrderedJson sample_info;
    const bool own = canonical(config, name) == name;  // else its rows are another sample's runs
    for (int r = 0; r < config.replicates; ++r) {
      if (own) ++report.runs;
      const std::string path = run_dir(config, name, r) + "/summary.json";
      std::error_code missing;
      if (!std::filesystem::exists(path, missing)) continue;
      // Every field the report uses is read before any is kept: a summary that is damaged or
      // lacks a field (a run stopped while writing it, an edited file) is left out with a warning
      // naming it, and the report of the other runs is still written.
      struct Row {
        double peak, peak_strain, m, kmor, strong, force, delta, porosity, particles, wall_time;
        OrderedJson sample_info, run;
        bool levelled;
      } row;
      try {
        const nlohmann::json j = nlohmann::json::parse(io::read_input_file(path, "run summary", io::kMaxJsonInputBytes));
        row.peak = j.at("peak").at("deviatoric_stress").get<double>() / 1e3;
        row.peak_strain = 100.0 * j.at("peak").at("axial_strain").get<double>();
        row.m = j.at("critical_state_ratio").get<double>();
        row.kmor = j.at("stress_concentration_factor").get<double>();
        row.strong = 100.0 * j.at("strong_contact_fraction").get<double>();
        row.force = j.at("mean_contact_force").get<double>();
        const nlohmann::json& fabric = j.at("fabric_anisotropy");
        row.delta = fabric.empty() ? 0.0 : fabric.back().at("value").get<double>();
        const nlohmann::json& sample = j.at("sample");
        row.porosity = sample.at("porosity_initial").get<double>();
        row.particles = sample.at("particles").get<double>();
        row.wall_time = j.at("wall_time").get<double>();
        row.sample_info = {{"aspect_ratio", sample.at("aspect_ratio").get<double>()},
                           {"sphericity", sample.at("sphericity").get<double>()},
                           {"equivalent_diameter", sample.at("equivalent_diameter").get<double>()}};
        row.run = {{"replicate", r + 1}, {"seed", sample.at("seed")}, {"directory", run_dir(config, name, r)},
                   {"peak_deviatoric_stress", j.at("peak").at("deviatoric_stress")},
                   {"critical_state_ratio", j.at("critical_state_ratio")},
                   {"stress_concentration_factor", j.at("stress_concentration_factor")},
                   {"strong_contact_fraction", j.at("strong_contact_fraction")},
                   {"final_fabric_anisotropy", row.delta}, {"wall_time", j.at("wall_time")},
                   {"porosity_initial", sample.at("porosity_initial")},
                   {"porosity_interior_initial", sample.value("porosity_interior_initial", nlohmann::json())},
                   {"critical_state", j.value("critical_state", nlohmann::json())}};
        row.levelled = j.contains("critical_state") && j.at("critical_state").is_object() &&
                       j.at("critical_state").value("levelled", false);
      } catch (const nlohmann::json::exception& e) {
        std::cerr << "warning: run summary " << path << " is damaged or incomplete (" << e.what()
                  << "); the run is left out of the report\n";
        continue;
      } catch (const InputError& e) {  // a directory, a FIFO or a huge file where summary.json should be
        std::cerr << "warning: " << e.what() << "; the run is left out of the report\n";
        continue;
      }
      if (own) ++report.completed;
      peak.push_back(row.peak);
      peak_strain.push_back(row.peak_strain);
      m.push_back(row.m);
      kmor.push_back(row.kmor);
      strong.push_back(row.strong);
      force.push_back(row.force);
      delta.push_back(row.delta);
      porosity.push_back(row.porosity);
      particles.push_back(row.particles);
      wall_time.push_back(row.wall_time);
      sample_info = row.sample_info;
      runs.push_back(row.run);
      if (row.levelled) ++levelled;
    }
    const Stats sp = stats(peak), ss = stats(peak_strain), sm = stats(m), sk = stats(kmor), sst = stats(strong),
                sf = stats(force), sd = stats(delta), spo = stats(porosity), sn = stats(particles), sw = stats(wall_time);
    peak_means[s] = sp.mean;
    auto stat_json = [](const Stats& x) { return OrderedJson{{"mean", x.mean}, {"sd", x.sd}, {"n", x.n}}; };
    samples.push_back({{"name", name}, {"runs_of", canonical(config, name)}, {"particle", sample_info}, {"runs", runs},
                       {"particles", stat_json(sn)}, {"porosity_initial", stat_json(spo)},
                       {"peak_deviatoric_stress_kPa", stat_json(sp)}, {"peak_axial_strain_percent", stat_json(ss)},
                       {"critical_state_ratio", stat_json(sm)}, {"critical_state_ratio_article", kArticleM[s]},
                       {"stress_concentration_factor", stat_json(sk)},
                       {"stress_concentration_factor_article", kArticleKmor[s]},
                       {"strong_contact_percent", stat_json(sst)}, {"mean_contact_force", stat_json(sf)},
                       {"final_fabric_anisotropy", stat_json(sd)}, {"wall_time", stat_json(sw)},
                       {"critical_state_levelled_runs", levelled},
                       {"clump_spheres", sample_clump_spheres(config, canonical(config, name))}});
    const bool have = !sample_info.is_null();
    const std::string shared = canonical(config, name) != name ? fmt::format(" (= {})", canonical(config, name)) : "";
    table += fmt::format("| {}{} | {} | {} | {} | {} | {} | {} | {} | {} | {:.2f} | {} | {} | {:.2f} | {} | {} | {} |\n", name, shared,
                         have ? fmt::format("{:.2f}", sample_info["aspect_ratio"].get<double>()) : "-",
                         have ? fmt::format("{:.2f}", sample_info["sphericity"].get<double>()) : "-",
                         have ? fmt::format("{:.2f}", 1e3 * sample_info["equivalent_diameter"].get<double>()) : "-",
                         sn.n ? fmt::format("{:.0f}", sn.mean) : "-", pm(spo, "{:.3f}"), pm(sp, "{:.0f}"), pm(ss, "{:.1f}"),
                         pm(sm, "{:.3f}"), kArticleM[s], sm.n ? fmt::format("{}/{}", levelled, sm.n) : "-", pm(sk, "{:.2f}"), kArticleKmor[s], pm(sst, "{:.1f}"),
                         pm(sf, "{:.1f}"), pm(sd, "{:.3f}"));
  }
  auto ratio = [&](std::size_t a, std::size_t b) { return peak_means[a] > 0.0 ? peak_means[b] / peak_means[a] : 0.0; };
  const double shape_trend = ratio(0, 4), size_trend = ratio(5, 9);
  std::string geometry_name = config.clump_spheres > 0 ? fmt::format("clumps of {}", config.clump_spheres) : "exact";
  if (config.clump_ridge_angle > 0.0) {
    geometry_name = fmt::format("clumps of ridge angle {}° (pebbles:", config.clump_ridge_angle);
    for (const std::string& name : campaign_samples())
      if (campaign_selects(config, name) && config.clump_spheres_of.count(name))
        geometry_name += fmt::format(" {} {}", name, config.clump_spheres_of.at(name));
    geometry_name += ")";
  }
  std::string md = fmt::format("# Triaxial campaign, scale {}, {} replicate(s) per sample, convention {}, geometry {}, "
                               "boundary {}, preparation friction {}, to {} % axial strain\n\n",
                               config.scale, config.replicates, config.convention,
                               geometry_name,
                               config.boundary, config.prep_friction, 100.0 * config.final_axial_strain);
  md += fmt::format("{} of {} runs completed. Values are mean ± standard deviation over the replicates.\n\n", report.completed,
                    report.runs);
  md += "\"levelled\": the runs whose q/p and volumetric strain had levelled off over the window M is taken from "
        "(summary.json's critical_state).\n\n";
  md += table;
  auto shown = [](double r) { return r > 0.0 ? fmt::format("{:.3f}", r) : std::string("-"); };  // -: a sample not run
  md += fmt::format("\nPeak q, Shape5 / Shape1: {} (article: 1.15-1.40). Size5 / Size1: {} (article: 1.20-1.35).\n",
                    shown(shape_trend), shown(size_trend));
  report.markdown = md;
  report.json = {{"scale", config.scale}, {"replicates", config.replicates}, {"convention", config.convention}, {"kernel", config.kernel},
                 {"clump_spheres", config.clump_spheres}, {"clump_ridge_angle", config.clump_ridge_angle},
                 {"base_seed", config.seed},
                 {"final_axial_strain", config.final_axial_strain}, {"boundary", config.boundary},
                 {"prep_friction", config.prep_friction}, {"particles", config.particles},
                 {"selected_samples", config.samples.empty() ? OrderedJson(campaign_samples()) : OrderedJson(config.samples)},
                 {"runs", report.runs},
                 {"completed", report.completed}, {"samples", samples},
                 {"peak_ratio_shape5_shape1", shape_trend}, {"peak_ratio_size5_size1", size_trend},
                 {"article", {{"peak_ratio_shape5_shape1", {1.15, 1.40}}, {"peak_ratio_size5_size1", {1.20, 1.35}},
                              {"strong_contact_percent_shape1", 40.0}, {"strong_contact_percent_shape5_at_least", 60.0}}},
                 {"hertzmorph_version", kVersion}, {"hertzmorph_revision", kRevision}};
  io::write_file_atomically(config.out_dir + "/campaign.json", report.json.dump(2) + "\n");
  io::write_file_atomically(config.out_dir + "/campaign.md", md);
  return report;
}

}  // namespace hertzmorph::experiments
