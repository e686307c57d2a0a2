// Wall-clock seconds for stage timings and benchmarks (steady_clock: never goes back).
#pragma once

#include <chrono>

namespace hertzmorph::engine {

inline double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace hertzmorph::engine
