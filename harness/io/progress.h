// A progress line on stderr: stage, fraction done, a bar and the ETA. On a terminal it redraws in
// place at most every 0.5 s; otherwise (a log file) it prints a line at every 10 % step.
#pragma once

#include <chrono>
#include <functional>
#include <string>

namespace hertzmorph::io {

// A run's progress as it goes, for a caller that shows it its own way (Python's callback): the
// stage, the fraction of it done, the detail the line shows, and the seconds elapsed in the stage
// and left (-1: not known yet). Called from the run's thread, at most every 0.5 s and at each
// stage's start, whether or not the line is shown.
struct ProgressReport {
  std::string stage;
  double fraction = 0.0;
  std::string detail;
  double elapsed_seconds = 0.0, eta_seconds = -1.0;
};
using ProgressListener = std::function<void(const ProgressReport&)>;

class Progress {
 public:
  explicit Progress(bool enabled, ProgressListener listener = {});
  // fraction in [0, 1] of the current stage; detail is printed after the bar.
  void update(const std::string& stage, double fraction, const std::string& detail);
  void finish();  // ends the line on a terminal

 private:
  ProgressListener listener_;
  bool enabled_ = false, terminal_ = false, drawn_ = false;
  std::chrono::steady_clock::time_point last_report_;
  std::string stage_;
  int last_decile_ = -1;
  double stage_start_fraction_ = 0.0;
  std::chrono::steady_clock::time_point stage_start_, last_draw_;
};

}  // namespace hertzmorph::io
