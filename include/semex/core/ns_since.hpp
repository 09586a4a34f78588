#pragma once
// Nanoseconds of the steady clock since a time point: the unit of the components' own timing
// statistics (the fuser's FusionStats, the planner's PlanResult).

#include <chrono>
#include <cstdint>

namespace semex {

[[nodiscard]] inline std::int64_t ns_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - t0)
      .count();
}

}  // namespace semex
