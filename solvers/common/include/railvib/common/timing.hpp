// Wall-clock time of a stage, for logs and run records.
#pragma once

#include <chrono>

namespace railvib {

/// The wall-clock seconds since `start` (std::chrono::steady_clock).
[[nodiscard]] inline double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace railvib
