#include "analysis/critical_state.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hertzmorph::analysis {

double least_squares_slope(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() != y.size()) throw std::invalid_argument("least_squares_slope: x and y differ in length");
  if (x.size() < 2) return 0.0;
  const double n = static_cast<double>(x.size());
  double mx = 0.0, my = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    mx += x[i];
    my += y[i];
  }
  mx /= n;
  my /= n;
  double sxx = 0.0, sxy = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxx += (x[i] - mx) * (x[i] - mx);
    sxy += (x[i] - mx) * (y[i] - my);
  }
  return sxx > 0.0 ? sxy / sxx : 0.0;
}

CriticalStateWindow critical_state_window(const std::vector<double>& axial_strain, const std::vector<double>& stress_ratio,
                                          const std::vector<double>& volumetric_strain, double final_axial_strain) {
  if (axial_strain.size() != stress_ratio.size() || axial_strain.size() != volumetric_strain.size())
    throw std::invalid_argument("critical_state_window: the columns differ in length");
  CriticalStateWindow w;
  w.end = final_axial_strain;
  w.begin = std::max(0.0, final_axial_strain - std::max(kCriticalWindowMin, kCriticalWindowShare * final_axial_strain));
  std::vector<double> x, ratio, volume;
  for (std::size_t i = 0; i < axial_strain.size(); ++i)
    if (axial_strain[i] >= w.begin - 1e-12) {
      x.push_back(axial_strain[i]);
      ratio.push_back(stress_ratio[i]);
      volume.push_back(volumetric_strain[i]);
    }
  w.rows = x.size();
  if (x.empty()) return w;
  for (double r : ratio) w.stress_ratio_mean += r;
  w.stress_ratio_mean /= static_cast<double>(ratio.size());
  w.stress_ratio_slope = least_squares_slope(x, ratio);
  w.volumetric_strain_slope = least_squares_slope(x, volume);
  w.levelled = w.rows >= 3 &&
               std::abs(w.stress_ratio_slope) * (w.end - w.begin) <= kLevelledStressRatioDrift * std::abs(w.stress_ratio_mean) &&
               std::abs(w.volumetric_strain_slope) <= kLevelledDilatancy;
  return w;
}

}  // namespace hertzmorph::analysis
