#include "profiling/recorder/thread_cpu.hpp"

#include <cerrno>
#include <ctime>
#include <string>
#include <system_error>

#include "semex/core/errors.hpp"

namespace semex::profiling {
namespace {

std::chrono::nanoseconds read_clock(clockid_t clock, const char* name) {
  timespec ts{};
  if (::clock_gettime(clock, &ts) != 0) {
    throw Error(std::string("clock_gettime(") + name +
                ") failed: " + std::error_code(errno, std::system_category()).message());
  }
  return std::chrono::seconds(ts.tv_sec) + std::chrono::nanoseconds(ts.tv_nsec);
}

}  // namespace

std::chrono::nanoseconds this_thread_cpu_time() {
  return read_clock(CLOCK_THREAD_CPUTIME_ID, "CLOCK_THREAD_CPUTIME_ID");
}

std::chrono::nanoseconds process_cpu_time() {
  return read_clock(CLOCK_PROCESS_CPUTIME_ID, "CLOCK_PROCESS_CPUTIME_ID");
}

}  // namespace semex::profiling
