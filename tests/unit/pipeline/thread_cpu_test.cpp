// Thread and process CPU clocks: a thread that burns CPU sees its own clock grow, a thread
// that waits does not, and the process clock counts every thread.

#include "profiling/recorder/thread_cpu.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>

namespace semex::profiling {
namespace {

using namespace std::chrono_literals;

// Spins until the calling thread has used `cpu` of CPU time (or 10 s of wall time pass, so a
// broken clock fails the test instead of hanging it). Returns the CPU time used.
std::chrono::nanoseconds burn(std::chrono::nanoseconds cpu) {
  const auto start = this_thread_cpu_time();
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  volatile double sink = 0.0;
  while (this_thread_cpu_time() - start < cpu && std::chrono::steady_clock::now() < deadline) {
    for (int i = 0; i < 1000; ++i) sink = sink + std::sqrt(static_cast<double>(i));
  }
  return this_thread_cpu_time() - start;
}

TEST(ThreadCpuTest, BurningCpuGrowsTheThreadClock) {
  const auto wall_start = std::chrono::steady_clock::now();
  const auto used = burn(30ms);
  const auto wall = std::chrono::steady_clock::now() - wall_start;
  EXPECT_GE(used, 30ms);
  // One thread cannot use more CPU than wall time (plus the clocks' granularity).
  EXPECT_LE(used, wall + 1ms);
  EXPECT_GT(this_thread_cpu_time().count(), 0);
}

TEST(ThreadCpuTest, AThreadClockCountsOnlyThatThread) {
  const auto main_start = this_thread_cpu_time();
  const auto process_start = process_cpu_time();
  std::chrono::nanoseconds worker_used{};
  std::thread worker([&] { worker_used = burn(40ms); });
  worker.join();  // this thread blocks meanwhile: its clock barely moves
  const auto main_used = this_thread_cpu_time() - main_start;
  const auto process_used = process_cpu_time() - process_start;
  EXPECT_GE(worker_used, 40ms);
  EXPECT_LT(main_used, 20ms);
  EXPECT_GE(process_used, worker_used);
}

TEST(ThreadCpuTest, ANewThreadStartsNearZero) {
  burn(20ms);  // this thread has used some CPU; a new one has not
  std::chrono::nanoseconds fresh{};
  std::thread([&] { fresh = this_thread_cpu_time(); }).join();
  EXPECT_LT(fresh, 10ms);
  EXPECT_GE(this_thread_cpu_time(), 20ms);
}

}  // namespace
}  // namespace semex::profiling
