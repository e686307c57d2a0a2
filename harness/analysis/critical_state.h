// The critical state of a sheared sample, read from its history: the window of the last axial
// strain over which q/p is averaged (the article's gamma, M, Eq 32), and the slopes over that
// window of q/p and of the volumetric strain against the axial strain, so a reader can see whether
// the sample had reached a critical state there (q/p and the volume levelled off) or was still
// softening or dilating (issue 13).
#pragma once

#include <cstddef>
#include <vector>

namespace hertzmorph::analysis {

// The window: the last max(5 %, a fifth of the final strain) of axial strain (5 % to 25 %: the
// article's last 5 %; 10 % of a run to 50 %), from 0 if the run is shorter.
inline constexpr double kCriticalWindowMin = 0.05;
inline constexpr double kCriticalWindowShare = 0.2;
// Levelled off: across the window q/p drifts by less than this share of its mean (|slope| x width),
// and the volume changes by less than this much per unit of axial strain (|d eps_v / d eps_a|;
// 0 at a critical state, about 0.3-0.5 while a dense sample dilates).
inline constexpr double kLevelledStressRatioDrift = 0.05;
inline constexpr double kLevelledDilatancy = 0.05;

struct CriticalStateWindow {
  double begin = 0.0, end = 0.0;         // axial strain
  std::size_t rows = 0;                  // history rows in the window
  double stress_ratio_mean = 0.0;        // M: mean q/p of the rows (0 with no rows)
  double stress_ratio_slope = 0.0;       // d(q/p)/d eps_a, least squares (0 with fewer than two strains)
  double volumetric_strain_slope = 0.0;  // d eps_v / d eps_a, least squares (compression > 0)
  bool levelled = false;                 // both criteria above hold (false with fewer than three rows)
};

// Least-squares slope of y against x; 0 when x has fewer than two distinct values.
double least_squares_slope(const std::vector<double>& x, const std::vector<double>& y);

// From the shearing rows' axial strains, q/p and volumetric strains (equal lengths, any order).
CriticalStateWindow critical_state_window(const std::vector<double>& axial_strain, const std::vector<double>& stress_ratio,
                                          const std::vector<double>& volumetric_strain, double final_axial_strain);

}  // namespace hertzmorph::analysis
