// A run directory belongs to one run. Before a command writes anything it checks that its output
// directory can be written (check_writable_directory); a run with a checkpoint also claims its
// directory (claim_run_directory): a directory that already holds a run (its run.json,
// checkpoint.hmc or summary.json) is refused unless the user asks to overwrite it, and then the old
// run's files are removed first, so that two runs' files never mix. Its identity (run.json) is
// compared with a checkpoint's on resume (experiments/triaxial.cpp).
#pragma once

#include <string>
#include <vector>

namespace hertzmorph::io {

// Creates `dir` (and parents) if needed and writes and removes a probe file in it. Throws
// InputError naming `option` and the directory when it is empty, not a directory, or not writable.
void check_writable_directory(const std::string& dir, const std::string& option);

// The files of a run in its directory: `files` are names in it, `subdirectories` are removed whole
// (the run's own, e.g. vtu/). The first of `markers` found means "a run is here".
struct RunFiles {
  std::vector<std::string> markers;  // e.g. run.json, checkpoint.hmc, summary.json
  std::vector<std::string> files;
  std::vector<std::string> subdirectories;
};

// Throws InputError when `dir` holds a run and overwrite is false (naming the option, the
// directory, what was found and what to do: --resume or --overwrite); with overwrite removes the
// run's files. Then check_writable_directory.
void claim_run_directory(const std::string& dir, const std::string& option, bool overwrite, const RunFiles& run);

}  // namespace hertzmorph::io
