#pragma once
// CPU time consumed so far, for the per-thread CPU figures of the profile (docs/architecture.md,
// Profiling): read each stage thread's clock from inside that thread (at its end, or periodically)
// and the process' from anywhere. Linux / POSIX clock_gettime; nanosecond resolution.

#include <chrono>

namespace semex::profiling {

// CPU time (user + system) of the calling thread since it started
// (CLOCK_THREAD_CPUTIME_ID). Throws semex::Error if the clock cannot be read.
[[nodiscard]] std::chrono::nanoseconds this_thread_cpu_time();

// CPU time of the whole process, every thread together, since it started
// (CLOCK_PROCESS_CPUTIME_ID). Throws semex::Error if the clock cannot be read.
[[nodiscard]] std::chrono::nanoseconds process_cpu_time();

}  // namespace semex::profiling
