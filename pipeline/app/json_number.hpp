#pragma once
// Reports write measures that can be undefined (an accuracy over no pixels, a median of no
// samples): JSON has no NaN or infinity, so those become null.

#include <cmath>
#include <nlohmann/json.hpp>

namespace semex::app {

[[nodiscard]] inline nlohmann::json number_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

}  // namespace semex::app
