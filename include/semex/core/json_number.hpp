#pragma once
// Reports write measures that can be undefined (an accuracy over no pixels, a median of no
// samples): JSON has no NaN or infinity, so those are written as null. One rule for every
// JSON writer (metrics, profiling, the CLI). The core does not link nlohmann_json, so the JSON
// type is the caller's: number_or_null<nlohmann::json>(v).

#include <cmath>
#include <optional>

namespace semex {

// `v` as a JSON number; null when it is NaN or infinite.
template <class Json>
[[nodiscard]] Json number_or_null(double v) {
  return std::isfinite(v) ? Json(v) : Json(nullptr);
}

// As above; null also when there is no value.
template <class Json>
[[nodiscard]] Json number_or_null(const std::optional<double>& v) {
  return v ? number_or_null<Json>(*v) : Json(nullptr);
}

}  // namespace semex
