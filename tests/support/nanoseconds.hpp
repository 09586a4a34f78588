#pragma once
// Durations in the recorder's and the profile report's unit (int64 nanoseconds), for tests
// that write their expected latencies in milliseconds.

#include <cstdint>

namespace semex::test {

inline constexpr std::int64_t kNsPerMs = 1'000'000;

}  // namespace semex::test
