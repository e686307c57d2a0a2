// Input validation shared by the physics, the plugin and the host.
// Every message names the parameter, the value it got, and the valid range.
#pragma once

#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>

namespace hertzmorph {

// Thrown for any bad input value (wrong range, NaN, infinity, wrong type, unknown name).
class InputError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// The shortest of 15, 16 or 17 significant digits that reads back as the same double.
inline std::string format_number(double value) {
  for (int digits = 15; digits <= 17; ++digits) {
    std::ostringstream out;
    out.precision(digits);
    out << value;
    if (digits == 17 || !std::isfinite(value) || std::strtod(out.str().c_str(), nullptr) == value) return out.str();
  }
  return {};
}

// An interval with open or closed ends, printed as "(0, 1]" or "[0, inf)".
struct Range {
  double low;
  double high;
  bool low_closed;
  bool high_closed;
  const char* unit = "";

  bool contains(double value) const {
    if (!std::isfinite(value)) return false;
    const bool above = low_closed ? value >= low : value > low;
    const bool below = high_closed ? value <= high : value < high;
    return above && below;
  }
  std::string to_string() const {
    std::string text = low_closed ? "[" : "(";
    text += std::isinf(low) ? std::string("-inf") : format_number(low);
    text += ", ";
    text += std::isinf(high) ? std::string("inf") : format_number(high);
    text += high_closed ? "]" : ")";
    if (unit[0] != '\0') {
      text += " ";
      text += unit;
    }
    return text;
  }
};

inline constexpr double kInf = std::numeric_limits<double>::infinity();

inline Range open_closed(double low, double high, const char* unit = "") { return {low, high, false, true, unit}; }
inline Range closed_closed(double low, double high, const char* unit = "") { return {low, high, true, true, unit}; }
inline Range closed_open(double low, double high, const char* unit = "") { return {low, high, true, false, unit}; }
inline Range open_open(double low, double high, const char* unit = "") { return {low, high, false, false, unit}; }
inline Range positive(const char* unit = "") { return {0.0, kInf, false, false, unit}; }
inline Range non_negative(const char* unit = "") { return {0.0, kInf, true, false, unit}; }
inline Range any_finite(const char* unit = "") { return {-kInf, kInf, false, false, unit}; }

// Ranges shared by the plugin, the physics and the harness's inputs.
inline Range friction_range() { return non_negative(); }
inline Range damping_ratio_range() { return closed_closed(0.0, 1.0); }
inline Range density_range() { return positive("kg/m^3"); }

[[noreturn]] inline void throw_out_of_range(std::string_view name, double value, const Range& range) {
  std::string message = std::string(name) + " = " + format_number(value);
  message += std::isfinite(value) ? " is out of range" : " is not a finite number";
  message += "; valid range is " + range.to_string();
  throw InputError(message);
}

// Returns value if it lies in range, throws InputError naming it otherwise.
inline double require(std::string_view name, double value, const Range& range) {
  if (!range.contains(value)) throw_out_of_range(name, value, range);
  return value;
}

}  // namespace hertzmorph
