// Work budgets: what a run will cost, estimated from its configuration before any work, and the
// documented limits past which it is refused (docs/reliability.md, "Budgets in work") unless the
// user asks for it with the option of the field "exceed_budget" (`--exceed-budget`).
//
// A step budget alone let a run of 100,000 bodies x 2.5e8 steps start; these count the work:
//   - body-steps: bodies x steps, a clump counting each of its pebbles (the pebble pairs a clump
//     contact tests grow with them: Scene::clump_pair), of one run and of a campaign or bench bed;
//   - history rows kept and rewritten with every checkpoint;
//   - checkpoint bytes: one checkpoint's size, and the bytes per second of wall time its interval
//     asks the disk for (an interval of 1e-300 s wrote one every step).
// Each limit sits above every documented benchmark and campaign: a paper-scale run (about 1e9
// body-steps), 1e5 bodies through a quick triaxial (about 2.5e10), the ten-sample paper campaign
// with three replicates (27 runs, about 3e10; `harness campaign --scale paper` prints it), a bench
// bed of 1e5 bodies (its build at most 4.2e10).
#pragma once

#include <cstdint>
#include <fmt/format.h>
#include <string>

namespace hertzmorph::experiments {

// The limits (unit in each name).
inline constexpr double kMaxRunBodySteps = 1e11;        // one run: about a day of one core at 1e6 per second
inline constexpr double kMaxTotalBodySteps = 3e11;      // a campaign's runs together (ten times the paper campaign), a bench bed's build and timing
inline constexpr double kMaxHistoryRows = 1e6;          // rows of history.csv (and of each checkpoint)
inline constexpr double kMaxCheckpointBytes = 4e9;      // one checkpoint (it is held in memory twice while written)
inline constexpr double kMaxCheckpointBytesPerSecond = 1e7;  // checkpoint size / checkpoint interval

// Checkpoint size per body and per history row, measured on checkpoints of triaxial runs (about
// 470 bytes a body and 1,000 a contact record, at most four records a body once jammed, twice that
// for clumps' pebble contacts; 200 bytes a row) and rounded up.
inline constexpr double kCheckpointBytesPerBody = 5000.0;
inline constexpr double kCheckpointBytesPerClumpBody = 9000.0;
inline constexpr double kCheckpointBytesPerRow = 250.0;

struct WorkEstimate {
  double bodies = 0.0;
  double elements_per_body = 1.0;  // pebbles of a clump, 1 for an exact body
  double steps = 0.0;              // an upper estimate: preparation caps plus the shearing estimate
  double history_rows = 0.0;
  double checkpoint_bytes = 0.0;   // one checkpoint
  double body_steps() const { return bodies * elements_per_body * steps; }
};

// How budgets print their amounts: three digits, an exponent without '+' or leading zeros
// ("2.3e12", "4.5e4"), whole numbers below a million as they are ("45000").
inline std::string format_amount(double value) {
  if (value >= 0.0 && value < 1e6 && value == static_cast<double>(static_cast<std::int64_t>(value)))
    return fmt::format("{}", static_cast<std::int64_t>(value));
  std::string text = fmt::format("{:.3g}", value);
  const std::size_t e = text.find('e');
  if (e == std::string::npos) return text;
  std::string exponent = text.substr(e + 1);
  const bool negative = !exponent.empty() && exponent[0] == '-';
  if (!exponent.empty() && (exponent[0] == '+' || exponent[0] == '-')) exponent.erase(0, 1);
  while (exponent.size() > 1 && exponent[0] == '0') exponent.erase(0, 1);
  return text.substr(0, e) + "e" + (negative ? "-" : "") + exponent;
}

}  // namespace hertzmorph::experiments
