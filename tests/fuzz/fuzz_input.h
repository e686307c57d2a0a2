// Decoding a fuzzer's bytes into values, shared by the fuzz targets. Reading past the end yields
// zeros (and exhausted() turns true), so every input decodes to something.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <limits>
#include <stdexcept>
#include <string>

#include "hertzmorph/input_error.h"

namespace hertzmorph::fuzz {

// Stops the fuzzer with a message: libFuzzer saves the input that got here.
[[noreturn]] inline void fail(const char* invariant, const std::string& detail = {}) {
  std::fprintf(stderr, "fuzz invariant violated: %s %s\n", invariant, detail.c_str());
  std::abort();
}
#define HERTZMORPH_FUZZ_CHECK(condition, detail) \
  do {                                           \
    if (!(condition)) ::hertzmorph::fuzz::fail(#condition, (detail)); \
  } while (false)

// True if `error` is a refusal of an input: a hertzmorph::InputError, the only exception a target
// lets pass. (The tolerance of known defects, HERTZMORPH_FUZZ_TOLERATE_KNOWN, went with their
// fixes: defects 6-8 of docs/reliability.md; their reproducers are seeds now.)
inline bool is_refusal(const std::exception& error) { return dynamic_cast<const InputError*>(&error) != nullptr; }

class Input {
 public:
  Input(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  bool exhausted() const { return position_ >= size_; }
  std::size_t remaining() const { return exhausted() ? 0 : size_ - position_; }

  std::uint8_t byte() { return position_ < size_ ? data_[position_++] : (++position_, 0); }
  std::uint16_t u16() { return static_cast<std::uint16_t>(byte() | (byte() << 8)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(u16()) | (static_cast<std::uint32_t>(u16()) << 16); }
  std::uint64_t u64() { return static_cast<std::uint64_t>(u32()) | (static_cast<std::uint64_t>(u32()) << 32); }
  bool flag() { return (byte() & 1) != 0; }
  // Uniform in [0, 1].
  double unit16() { return u16() / 65535.0; }
  double unit32() { return u32() / 4294967295.0; }

  double raw_double() {
    const std::uint64_t bits = u64();
    double value;
    std::memcpy(&value, &bits, sizeof value);
    return value;
  }

  // Any double, biased towards the ones that break code: specials, boundaries, plausible
  // magnitudes over many decades, or raw bits (NaN payloads, denormals, huge, negative).
  double number() {
    static const double kSpecial[] = {0.0,
                                      -0.0,
                                      1.0,
                                      -1.0,
                                      0.5,
                                      0.3,
                                      0.25,
                                      0.02,
                                      1e10,
                                      1e-3,
                                      1e-6,
                                      -1e-6,
                                      1e3,
                                      2.0,
                                      std::nextafter(0.5, 0.0),
                                      std::numeric_limits<double>::quiet_NaN(),
                                      -std::numeric_limits<double>::quiet_NaN(),
                                      std::numeric_limits<double>::infinity(),
                                      -std::numeric_limits<double>::infinity(),
                                      std::numeric_limits<double>::max(),
                                      -std::numeric_limits<double>::max(),
                                      std::numeric_limits<double>::min(),
                                      std::numeric_limits<double>::denorm_min(),
                                      -std::numeric_limits<double>::denorm_min(),
                                      std::numeric_limits<double>::epsilon(),
                                      1e300,
                                      -1e300,
                                      1e-300};
    const std::uint8_t mode = byte();
    switch (mode % 4) {
      case 0: return kSpecial[byte() % (sizeof kSpecial / sizeof kSpecial[0])];
      case 1: {  // (1 + f) 10^e, e in [-24, 24], either sign
        const double fraction = u16() / 65536.0;
        const int exponent = static_cast<int>(byte() % 49) - 24;
        return ((mode & 4) ? -1.0 : 1.0) * (1.0 + fraction) * std::pow(10.0, exponent);
      }
      case 2: return raw_double();
      default: return static_cast<double>(static_cast<std::int8_t>(byte())) / 16.0;  // small, exact
    }
  }

  std::string text(std::size_t max_length) {
    const std::size_t length = byte() % (max_length + 1);
    std::string out;
    for (std::size_t i = 0; i < length; ++i) out.push_back(static_cast<char>(byte()));
    return out;
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t position_ = 0;
};

}  // namespace hertzmorph::fuzz
