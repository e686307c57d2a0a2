// fuzz_number_parser: arbitrary bytes as the text of a numeric option, through the one number
// parser of the command line (harness/cli/number.h). Invariants, each against an independent
// reading of the same text:
//   - never throws, never crashes; a refusal carries a reason;
//   - a real is accepted exactly when the text is a decimal number by the grammar (checked here
//     character by character) whose value is finite and not a non-zero that rounds to zero; the
//     value is strtod's; the canonical text reads back, by strtod and by CLI11's strtold-then-cast,
//     as that value;
//   - an integer is accepted exactly when std::from_chars (base 10, no prefixes, the whole text)
//     reads it without overflow (a leading '+' allowed; for an unsigned one "-0" too), and the
//     canonical text reads back through CLI11's base-0 strtoll/strtoull as the same value.
#include <cassert>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "cli/number.h"

namespace {

void require(bool condition) {
  if (!condition) std::abort();
}

bool digit(char c) { return c >= '0' && c <= '9'; }

// The grammar, written again: [+-]? (D+ ('.' D*)? | '.' D+) ([eE] [+-]? D+)?
bool decimal_grammar(const std::string& s) {
  std::size_t i = 0, n = s.size();
  if (i < n && (s[i] == '+' || s[i] == '-')) ++i;
  const std::size_t int_start = i;
  while (i < n && digit(s[i])) ++i;
  const bool int_digits = i > int_start;
  bool frac_digits = false;
  if (i < n && s[i] == '.') {
    const std::size_t frac_start = ++i;
    while (i < n && digit(s[i])) ++i;
    frac_digits = i > frac_start;
  }
  if (!int_digits && !frac_digits) return false;
  if (i < n && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < n && (s[i] == '+' || s[i] == '-')) ++i;
    const std::size_t exp_start = i;
    while (i < n && digit(s[i])) ++i;
    if (i == exp_start) return false;
  }
  return i == n;
}

bool all_zero_mantissa(const std::string& s) {
  for (char c : s) {
    if (c == 'e' || c == 'E') break;
    if (digit(c) && c != '0') return false;
  }
  return true;
}

void check_real(const std::string& text) {
  double value = 0.0;
  const auto why = hertzmorph::cli::parse_real(text, value);
  const bool grammar = decimal_grammar(text);
  if (!grammar) {
    require(why.has_value() && !why->empty());
    return;
  }
  const double reference = std::strtod(text.c_str(), nullptr);
  const bool acceptable = std::isfinite(reference) && (reference != 0.0 || all_zero_mantissa(text));
  require(acceptable == !why.has_value());
  if (why) {
    require(!why->empty());
    return;
  }
  require(value == reference || (std::isnan(value) && std::isnan(reference)));
  const std::string canonical = hertzmorph::cli::canonical_real(text, value);
  require(std::strtod(canonical.c_str(), nullptr) == value);
  require(static_cast<double>(std::strtold(canonical.c_str(), nullptr)) == value);  // CLI11's reading
}

void check_integer(const std::string& text, bool is_signed) {
  std::int64_t s = 0;
  std::uint64_t u = 0;
  const auto why = hertzmorph::cli::parse_integer(text, is_signed, s, u);
  // The reference: from_chars on the text without a leading '+' ("-0" is zero for an unsigned).
  std::string body = text;
  if (!body.empty() && body[0] == '+' && body.size() > 1 && body[1] != '-' && body[1] != '+') body.erase(0, 1);
  bool accepted = false;
  std::int64_t rs = 0;
  std::uint64_t ru = 0;
  if (!body.empty()) {
    const char* first = body.data();
    const char* last = body.data() + body.size();
    if (is_signed) {
      const auto r = std::from_chars(first, last, rs, 10);
      accepted = r.ec == std::errc() && r.ptr == last;
    } else {
      const bool minus_zero = body[0] == '-' && body.size() > 1 && body.find_first_not_of('0', 1) == std::string::npos;
      if (minus_zero) {
        accepted = true;
        ru = 0;
      } else {
        const auto r = std::from_chars(first, last, ru, 10);
        accepted = r.ec == std::errc() && r.ptr == last;
      }
    }
  }
  require(accepted == !why.has_value());
  if (why) {
    require(!why->empty());
    return;
  }
  const std::string canonical = hertzmorph::cli::canonical_integer(text);
  if (is_signed) {
    require(s == rs);
    char* end = nullptr;
    require(std::strtoll(canonical.c_str(), &end, 0) == s && *end == '\0');  // CLI11's reading (base 0)
  } else {
    require(u == ru);
    char* end = nullptr;
    require(std::strtoull(canonical.c_str(), &end, 0) == u && *end == '\0');
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 4096) return 0;
  const std::string text(reinterpret_cast<const char*>(data), size);
  check_real(text);
  check_integer(text, true);
  check_integer(text, false);
  (void)hertzmorph::cli::quote_text(text);
  return 0;
}
