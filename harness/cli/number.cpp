#include "cli/number.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>

#include <fmt/format.h>

#include "hertzmorph/input_error.h"

namespace hertzmorph::cli {

namespace {

bool is_digit(char c) { return c >= '0' && c <= '9'; }

// Where the decimal number at the start of `text` ends (npos-like text.size()+1 when it is not
// one): sign? digits ('.' digits?)? ([eE] sign? digits)?, with at least one digit in the mantissa.
bool is_decimal_real(const std::string& text) {
  std::size_t i = 0;
  const std::size_t n = text.size();
  if (i < n && (text[i] == '+' || text[i] == '-')) ++i;
  std::size_t digits = 0;
  while (i < n && is_digit(text[i])) ++i, ++digits;
  if (i < n && text[i] == '.') {
    ++i;
    while (i < n && is_digit(text[i])) ++i, ++digits;
  }
  if (digits == 0) return false;
  if (i < n && (text[i] == 'e' || text[i] == 'E')) {
    ++i;
    if (i < n && (text[i] == '+' || text[i] == '-')) ++i;
    std::size_t exponent_digits = 0;
    while (i < n && is_digit(text[i])) ++i, ++exponent_digits;
    if (exponent_digits == 0) return false;
  }
  return i == n;
}

bool has_space_or_control(const std::string& text) {
  for (unsigned char c : text)
    if (c <= 0x20 || c == 0x7f) return true;
  return false;
}

bool names_non_finite(const std::string& text) {
  std::string lower;
  for (char c : text) lower += static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
  if (!lower.empty() && (lower[0] == '+' || lower[0] == '-')) lower.erase(0, 1);
  return lower == "inf" || lower == "infinity" || lower == "nan";
}

std::optional<std::string> not_decimal(const std::string& text, const char* what) {
  if (text.empty()) return std::string("is empty; give a number");
  if (has_space_or_control(text)) return fmt::format("holds whitespace or a control character; give {} alone", what);
  if (names_non_finite(text)) return std::string("is not a finite number");
  return fmt::format("is not {} (decimal digits only: no hexadecimal, octal or other prefix, nothing after it)", what);
}

}  // namespace

std::string quote_text(const std::string& text) {
  std::string out = "'";
  for (unsigned char c : text) {
    switch (c) {
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      case '\v': out += "\\v"; break;
      case '\f': out += "\\f"; break;
      default:
        if (c < 0x20 || c >= 0x7f) out += fmt::format("\\x{:02x}", c);
        else out += static_cast<char>(c);
    }
  }
  return out + "'";
}

std::optional<std::string> parse_real(const std::string& text, double& value) {
  if (!is_decimal_real(text)) return not_decimal(text, "a decimal number");
  errno = 0;
  char* end = nullptr;
  const double parsed = std::strtod(text.c_str(), &end);
  if (std::isinf(parsed)) return fmt::format("is beyond the largest double ({:.4g})", std::numeric_limits<double>::max());
  if (parsed == 0.0 && errno == ERANGE) {
    // strtod gives 0 for a non-zero number below the smallest subnormal (zero itself sets no ERANGE)
    return fmt::format("is not zero but below the smallest positive double ({:.4g})",
                       std::numeric_limits<double>::denorm_min());
  }
  value = parsed;  // subnormals are numbers (ERANGE with a non-zero result is accepted)
  return std::nullopt;
}

std::optional<std::string> parse_integer(const std::string& text, bool is_signed, std::int64_t& signed_value,
                                         std::uint64_t& unsigned_value) {
  std::size_t i = 0;
  bool negative = false;
  if (i < text.size() && (text[i] == '+' || text[i] == '-')) negative = text[i++] == '-';
  const bool digits_only = i < text.size() && [&] {
    for (std::size_t k = i; k < text.size(); ++k)
      if (!is_digit(text[k])) return false;
    return true;
  }();
  if (!digits_only) return not_decimal(text, "a decimal integer");
  std::uint64_t magnitude = 0;
  constexpr std::uint64_t kMax = std::numeric_limits<std::uint64_t>::max();
  for (std::size_t k = i; k < text.size(); ++k) {
    const auto digit = static_cast<std::uint64_t>(text[k] - '0');
    if (magnitude > (kMax - digit) / 10)
      return fmt::format("is beyond the largest {} integer ({})", is_signed ? "64-bit" : "unsigned 64-bit",
                         is_signed ? std::to_string(std::numeric_limits<std::int64_t>::max()) : std::to_string(kMax));
    magnitude = magnitude * 10 + digit;
  }
  if (!is_signed) {
    if (negative && magnitude != 0) return std::string("is negative; valid values are integers >= 0");
    unsigned_value = magnitude;
    return std::nullopt;
  }
  constexpr auto kSignedMax = static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max());
  if (magnitude > kSignedMax + (negative ? 1 : 0))
    return fmt::format("is beyond the {} 64-bit integer ({})", negative ? "smallest" : "largest",
                       negative ? std::to_string(std::numeric_limits<std::int64_t>::min())
                                : std::to_string(std::numeric_limits<std::int64_t>::max()));
  signed_value = negative ? static_cast<std::int64_t>(0 - magnitude) : static_cast<std::int64_t>(magnitude);
  return std::nullopt;
}

std::string canonical_real(const std::string& checked_text, double value) {
  // CLI11 reads a real with strtold and casts it to double, which can differ from strtod's
  // correctly rounded double by one ulp (double rounding): the text as typed where it does not,
  // else 17 significant digits, which both read as `value` (within 5e-17 of it, relative: inside
  // half an ulp, however it is rounded on the way).
  if (static_cast<double>(std::strtold(checked_text.c_str(), nullptr)) == value) return checked_text;
  return fmt::format("{:.17g}", value);
}

std::string canonical_integer(const std::string& checked_text) {
  std::size_t i = 0;
  std::string sign;
  if (i < checked_text.size() && (checked_text[i] == '+' || checked_text[i] == '-')) {
    if (checked_text[i] == '-') sign = "-";
    ++i;
  }
  while (i + 1 < checked_text.size() && checked_text[i] == '0') ++i;  // decimal: 0100 is 100
  const std::string digits = checked_text.substr(i);
  return digits == "0" ? digits : sign + digits;
}

double real_in_option(const std::string& option, const std::string& spec, const std::string& piece) {
  double value = 0.0;
  if (auto why = parse_real(piece, value)) throw InputError(option + " = " + quote_text(spec) + ": " + quote_text(piece) + " " + *why);
  return value;
}

}  // namespace hertzmorph::cli
