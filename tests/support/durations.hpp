#pragma once
// Durations for tests: the recorder's and the profile report's unit (int64 nanoseconds) for
// expected latencies written in milliseconds, and the wall time a test waited.

#include <chrono>
#include <cstdint>

namespace semex::test {

inline constexpr std::int64_t kNsPerMs = 1'000'000;

// Seconds of the steady clock since `t0`.
[[nodiscard]] inline double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace semex::test
