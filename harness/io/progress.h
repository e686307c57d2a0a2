// A progress line on stderr: stage, fraction done, a bar and the ETA. On a terminal it redraws in
// place at most every 0.5 s; otherwise (a log file) it prints a line at every 10 % step.
#pragma once

#include <chrono>
#include <string>

namespace hertzmorph::io {

class Progress {
 public:
  explicit Progress(bool enabled);
  // fraction in [0, 1] of the current stage; detail is printed after the bar.
  void update(const std::string& stage, double fraction, const std::string& detail);
  void finish();  // ends the line on a terminal

 private:
  bool enabled_ = false, terminal_ = false, drawn_ = false;
  std::string stage_;
  int last_decile_ = -1;
  double stage_start_fraction_ = 0.0;
  std::chrono::steady_clock::time_point stage_start_, last_draw_;
};

}  // namespace hertzmorph::io
