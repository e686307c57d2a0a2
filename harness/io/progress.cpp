#include "io/progress.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fmt/format.h>
#include <unistd.h>
#include <utility>

namespace hertzmorph::io {
namespace {

std::string duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0.0) return "--";
  const long s = std::lround(seconds);
  return s >= 3600 ? fmt::format("{}h{:02d}m", s / 3600, (s / 60) % 60) : fmt::format("{}m{:02d}s", s / 60, s % 60);
}

}  // namespace

Progress::Progress(bool enabled, ProgressListener listener)
    : listener_(std::move(listener)), enabled_(enabled), terminal_(enabled && ::isatty(STDERR_FILENO) != 0) {}

void Progress::update(const std::string& stage, double fraction, const std::string& detail) {
  if (!enabled_ && !listener_) return;
  const auto now = std::chrono::steady_clock::now();
  fraction = std::clamp(fraction, 0.0, 1.0);
  const bool new_stage = stage != stage_;
  if (new_stage) {
    if (drawn_ && terminal_) std::fputc('\n', stderr);
    stage_ = stage;
    stage_start_ = now;
    stage_start_fraction_ = fraction;
    last_decile_ = -1;
    drawn_ = false;
  }
  const auto eta_of = [&](double elapsed) {
    const double done = fraction - stage_start_fraction_;
    return done > 1e-6 ? elapsed * (1.0 - fraction) / done : -1.0;
  };
  if (listener_ && (new_stage || now - last_report_ >= std::chrono::milliseconds(500))) {
    last_report_ = now;
    const double elapsed = std::chrono::duration<double>(now - stage_start_).count();
    listener_({stage, fraction, detail, elapsed, eta_of(elapsed)});
  }
  if (!enabled_) return;
  const int decile = static_cast<int>(fraction * 10.0);
  if (terminal_ ? (drawn_ && now - last_draw_ < std::chrono::milliseconds(500)) : decile == last_decile_) return;
  last_draw_ = now;
  last_decile_ = decile;
  const double elapsed = std::chrono::duration<double>(now - stage_start_).count();
  const double eta = eta_of(elapsed);
  const int width = 24, filled = static_cast<int>(fraction * width);
  const std::string bar = std::string(filled, '#') + std::string(width - filled, '.');
  // fputs, not fmt::print: a progress line that cannot be written (a closed pipe, a full log disk)
  // must not stop the run (fmt::print throws on a failed write).
  const std::string line = fmt::format("{}{:<11} [{}] {:5.1f}%  {}  elapsed {}  ETA {}{}", terminal_ ? "\r" : "", stage,
                                       bar, 100.0 * fraction, detail, duration(elapsed), duration(eta),
                                       terminal_ ? "\x1b[K" : "\n");
  std::fputs(line.c_str(), stderr);
  std::fflush(stderr);
  drawn_ = true;
}

void Progress::finish() {
  if (enabled_ && terminal_ && drawn_) std::fputc('\n', stderr);
  drawn_ = false;
}

}  // namespace hertzmorph::io
