// `harness triaxial`'s entry points: a new run, and a run resumed from its checkpoint (checked:
// the checkpoint's shape, the plugin, the run identity of the checkpoint and of its directory).
// The rest is in triaxial_*.cpp (triaxial_internal.h lists them).
#include "experiments/triaxial.h"

#include <filesystem>
#include <optional>
#include <fmt/format.h>

#include "experiments/triaxial_run.h"
#include "hertzmorph/input_error.h"
#include "io/atomic_file.h"
#include "io/checkpoint.h"
#include "io/input_file.h"

namespace hertzmorph::experiments {

using triaxial_detail::Json;
using triaxial_detail::TriaxialRun;
using triaxial_detail::write_final_files;
using OrderedJson = nlohmann::ordered_json;

TriaxialOutcome run_triaxial(const plugin::ContactModelMechanical& prototype, const TriaxialConfig& config,
                             const std::atomic<bool>* interrupt) {
  check_triaxial_config(config);
  io::ensure_directory(config.out_dir);
  TriaxialRun run(prototype, config);
  run.generate();
  run.write_identity();
  return run.run(interrupt);
}

namespace {

// The run identity recorded in `out_dir`/run.json, or nullopt when there is none; an InputError
// naming the file when it is not a run.json of hertzmorph.
std::optional<Json> recorded_identity(const std::string& out_dir) {
  const std::string run_file = out_dir + "/run.json";
  std::error_code missing;
  if (!std::filesystem::exists(run_file, missing)) return std::nullopt;
  try {
    return Json::parse(io::read_input_file(run_file, "run identity", io::kMaxJsonInputBytes)).at("identity");
  } catch (const nlohmann::json::exception& e) {
    throw InputError(fmt::format("run identity {}: not a run.json of hertzmorph ({})", run_file, e.what()));
  }
}

// A finished run whose last files could not be written (triaxial_output.cpp, write_outputs): its
// checkpoint holds their text. Written out here, checked first against the directory's run.json;
// then the checkpoint is removed, as at the end of any run.
TriaxialOutcome finish_final_checkpoint(const std::string& out_dir, const Json& checkpoint) {
  const std::string file = out_dir + "/checkpoint.hmc";
  const Json& final = checkpoint.at("final");
  if (!final.is_object() || !final.contains("summary") || !final.at("summary").is_string() ||
      !final.contains("history") || !final.at("history").is_string())
    throw InputError("checkpoint " + file + ": 'final' must hold the run's summary and history as text");
  if (!checkpoint.contains("identity") || !checkpoint.at("identity").is_object())
    throw InputError("checkpoint " + file + ": a final checkpoint must hold its run's identity");
  TriaxialOutcome outcome;
  try {
    outcome.summary = OrderedJson::parse(final.at("summary").get<std::string>());
  } catch (const nlohmann::json::exception& e) {
    throw InputError(fmt::format("checkpoint {}: its final summary is not JSON ({})", file, e.what()));
  }
  if (!outcome.summary.is_object()) throw InputError("checkpoint " + file + ": its final summary is not a JSON object");
  if (const auto recorded = recorded_identity(out_dir); recorded && *recorded != checkpoint.at("identity"))
    throw InputError(fmt::format("checkpoint {} belongs to another run than the directory's {}/run.json; a checkpoint "
                                 "resumes only in its own run's directory", file, out_dir));
  write_final_files(out_dir, final.at("history").get<std::string>(), final.at("summary").get<std::string>());
  std::error_code ignored;
  std::filesystem::remove(file, ignored);
  outcome.out_dir = out_dir;
  outcome.completed = true;
  return outcome;
}

}  // namespace

TriaxialOutcome resume_triaxial(const plugin::ContactModelMechanical& prototype, const std::string& out_dir,
                                const std::atomic<bool>* interrupt, std::uint64_t stop_at_step, bool progress,
                                int threads, const nlohmann::json& plugin, std::optional<engine::ContactKernel> kernel,
                                io::ProgressListener progress_listener) {
  const Json checkpoint = io::read_checkpoint(out_dir + "/checkpoint.hmc");
  // Its shape before anything is read from it: an object of a triaxial run with its three parts.
  const bool triaxial = checkpoint.is_object() && checkpoint.contains("kind") && checkpoint.at("kind").is_string() &&
                        checkpoint.at("kind").get<std::string>() == "triaxial";
  if (!triaxial) throw InputError("checkpoint " + out_dir + "/checkpoint.hmc is not a triaxial run's");
  if (checkpoint.contains("final")) return finish_final_checkpoint(out_dir, checkpoint);
  for (const char* part : {"config", "driver", "scene"})
    if (!checkpoint.contains(part) || !checkpoint.at(part).is_object())
      throw InputError(fmt::format("checkpoint {}/checkpoint.hmc: '{}' is missing or not an object", out_dir, part));
  TriaxialConfig config = triaxial_config_from_json(checkpoint.at("config"));
  if (!plugin.is_null() && !config.plugin.is_null()) {
    for (const char* key : {"name", "version", "hash"})
      if (plugin.value(key, "") != config.plugin.value(key, ""))
        throw InputError(fmt::format("checkpoint {}/checkpoint.hmc: the run began with the plugin {} (version {}, hash "
                                     "{}); this is {} (version {}, hash {}): resume with the plugin that began it "
                                     "(--model {})",
                                     out_dir, config.plugin.value("name", "?"), config.plugin.value("version", "?"),
                                     config.plugin.value("hash", "?"), plugin.value("name", "?"),
                                     plugin.value("version", "?"), plugin.value("hash", "?"),
                                     config.plugin.value("path", "?")));
  }
  if (!plugin.is_null()) config.plugin = plugin;  // the path it is loaded from now
  config.out_dir = out_dir;
  config.stop_at_step = stop_at_step;
  config.progress = progress;
  config.progress_listener = std::move(progress_listener);
  config.threads = threads;
  // Unless told, the kernel the state was written with (Scene::save_state marks a fast one).
  config.kernel = kernel ? *kernel
                  : checkpoint.at("scene").contains("kernel") ? engine::ContactKernel::fast
                                                              : engine::ContactKernel::batch;
  TriaxialRun run(prototype, config);
  run.generate();  // the same bodies and clump templates, then the saved state over them
  run.restore(checkpoint);
  // The checkpoint must be this directory's run's (io/run_directory.h): not one copied from
  // another run (another seed, sample, convention, particle count or plugin).
  const Json identity = run.identity();
  auto differences = [&](const Json& other) {
    std::string keys;
    for (auto it = identity.begin(); it != identity.end(); ++it)
      if (!other.is_object() || !other.contains(it.key()) || other.at(it.key()) != it.value())
        keys += (keys.empty() ? "" : ", ") + it.key();
    if (other.is_object())
      for (auto it = other.begin(); it != other.end(); ++it)
        if (!identity.contains(it.key())) keys += (keys.empty() ? "" : ", ") + it.key();
    return keys;
  };
  if (checkpoint.contains("identity")) {
    const std::string keys = differences(checkpoint.at("identity"));
    if (!keys.empty())
      throw InputError(fmt::format("checkpoint {}/checkpoint.hmc: its state does not match its own run identity ({}); "
                                   "the file was edited", out_dir, keys));
  }
  if (const auto recorded = recorded_identity(out_dir)) {
    const std::string keys = differences(*recorded);
    if (!keys.empty())
      throw InputError(fmt::format("checkpoint {}/checkpoint.hmc belongs to another run than the directory's {}/run.json "
                                   "(they differ in: {}); a checkpoint resumes only in its own run's directory",
                                   out_dir, out_dir, keys));
  } else {
    run.write_identity();  // a directory from before run.json, or a run moved on its own
  }
  // The run stops when its step count reaches stop_at_step: one the checkpoint has passed would
  // never be reached (the run would go on to the end instead of stopping).
  if (stop_at_step > 0 && stop_at_step <= run.steps())
    throw InputError(fmt::format("--stop-at-step = {}: checkpoint {}/checkpoint.hmc is at step {} already; valid "
                                 "values are above {} (or 0: run to the end)",
                                 stop_at_step, out_dir, run.steps(), run.steps()));
  return run.run(interrupt);
}

}  // namespace hertzmorph::experiments
