// The one parser of the numbers typed on the command line: every numeric option (main.cpp's
// guard_options, cli/common.h's range_validator) and the numbers inside an option's text
// (--rotate-*, collide's OMEGA,S,DE) read their text here, so the value checked is the value used.
//
// Accepted: decimal only, the whole string: an optional sign, digits, and for a real an optional
// fraction and exponent ("1e-3", "-.5", "2."). Leading zeros are decimal ("0100" is one hundred).
// Refused, with a reason: any whitespace or control character, hexadecimal ("0x40"), octal and
// binary prefixes, text after the number, "inf" and "nan" (not finite), an integer that does not
// fit 64 bits, a real beyond the largest double, and a non-zero real that rounds to zero
// (subnormals are numbers). CLI11's own conversion is never given a text it could read otherwise:
// a checked text is replaced by a canonical one where CLI11 would read it otherwise (integers
// without leading zeros; a real that CLI11's strtold-then-cast would round to another double, with
// 17 significant digits).
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace hertzmorph::cli {

// The text as a message shows it: quoted, control characters and non-ASCII bytes escaped
// ('\n-1', '\x0b5').
std::string quote_text(const std::string& text);

// nullopt when `text` is a decimal real (then `value` is it), else why not ("is not a decimal
// number", "is not a finite number", "is beyond the largest double (1.8e308)" ...).
std::optional<std::string> parse_real(const std::string& text, double& value);

// The same for an integer of 64 bits, signed or not (an unsigned one refuses a sign '-').
std::optional<std::string> parse_integer(const std::string& text, bool is_signed, std::int64_t& signed_value,
                                         std::uint64_t& unsigned_value);

// The canonical text of a checked number, which CLI11's conversion reads as exactly that value.
std::string canonical_real(const std::string& checked_text, double value);
std::string canonical_integer(const std::string& checked_text);

// A real inside an option's text, e.g. the angle of --rotate-upper y:90: the value, or an
// InputError "OPTION = 'SPEC': 'PIECE' is not a decimal number".
double real_in_option(const std::string& option, const std::string& spec, const std::string& piece);

}  // namespace hertzmorph::cli
