// A number for a JSON record: JSON has no NaN or infinity, so a value that is not finite (a
// quantity that could not be formed) is written as null.
#pragma once

#include <cmath>
#include <nlohmann/json.hpp>

namespace railvib {

/// `x`, or null when it is not finite.
[[nodiscard]] inline nlohmann::json finite_or_null(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
}

}  // namespace railvib
