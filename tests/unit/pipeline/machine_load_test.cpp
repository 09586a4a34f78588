// The machine's load from /proc/stat: the aggregate CPU line parsed field by field, the shares
// between two readings against hand-computed values, and a meter that degrades to "unknown"
// (with the reason) where the file cannot be read.

#include "profiling/recorder/machine_load.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "semex/core/errors.hpp"

namespace semex::profiling {
namespace {

using namespace std::chrono_literals;

TEST(MachineLoad, ParsesTheAggregateCpuLineAndNotThePerCpuOnes) {
  std::istringstream in(
      "cpu  8184381 4990 871805 2584325 15837 3 10064 274711 7 9\n"
      "cpu0 4000000 2000 400000 1200000 7000 1 5000 137000 0 0\n"
      "intr 12345\n");
  const CpuTicks t = parse_cpu_ticks(in, "/proc/stat");
  EXPECT_EQ(t.user, 8184381u);
  EXPECT_EQ(t.nice, 4990u);
  EXPECT_EQ(t.system, 871805u);
  EXPECT_EQ(t.idle, 2584325u);
  EXPECT_EQ(t.iowait, 15837u);
  EXPECT_EQ(t.irq, 3u);
  EXPECT_EQ(t.softirq, 10064u);
  EXPECT_EQ(t.steal, 274711u);  // guest and guest_nice (7, 9) are inside user and nice
  EXPECT_EQ(t.busy(), 8184381u + 4990u + 871805u + 3u + 10064u);
  EXPECT_EQ(t.total(), t.busy() + 2584325u + 15837u + 274711u);
}

TEST(MachineLoad, AnOldKernelsShortLineCountsTheMissingFieldsAsZero) {
  std::istringstream in("cpu 10 20 30 40\n");
  const CpuTicks t = parse_cpu_ticks(in, "stat");
  EXPECT_EQ(t.user, 10u);
  EXPECT_EQ(t.idle, 40u);
  EXPECT_EQ(t.iowait, 0u);
  EXPECT_EQ(t.steal, 0u);
}

TEST(MachineLoad, ABadLineIsAnErrorNamingTheFileLineAndField) {
  std::istringstream words("intr 1\ncpu 10 20 x 40\n");
  try {
    (void)parse_cpu_ticks(words, "/tmp/stat");
    FAIL() << "no error";
  } catch (const IoError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("/tmp/stat:2: ", 0), 0u) << what;
    EXPECT_NE(what.find("system"), std::string::npos) << what;
    EXPECT_NE(what.find("'x'"), std::string::npos) << what;
  }
  std::istringstream negative("cpu 10 -20 30 40\n");
  EXPECT_THROW((void)parse_cpu_ticks(negative, "stat"), IoError);
  std::istringstream short_line("cpu 10 20 30\n");
  EXPECT_THROW((void)parse_cpu_ticks(short_line, "stat"), IoError);
  std::istringstream none("cpu0 1 2 3 4\nintr 5\n");
  EXPECT_THROW((void)parse_cpu_ticks(none, "stat"), IoError);
  EXPECT_THROW((void)read_cpu_ticks("/nonexistent/semex/stat"), IoError);
}

TEST(MachineLoad, SharesBetweenTwoReadingsAsComputedByHand) {
  const CpuTicks before{100, 0, 50, 1000, 10, 0, 0, 5};
  // +300 user, +100 system, +50 irq, +50 softirq: busy 500; +500 idle; +100 steal: 1100 ticks.
  const CpuTicks after{400, 0, 150, 1500, 10, 50, 50, 105};
  // At 100 ticks a second, 11 CPU-seconds in 5.5 s of wall time: 2 CPUs; this process used 3.
  const MachineLoad load = load_between(before, after, 5500ms, 3s, 100);
  EXPECT_DOUBLE_EQ(load.wall_s, 5.5);
  EXPECT_DOUBLE_EQ(load.cpus, 2.0);
  EXPECT_DOUBLE_EQ(load.steal_share, 100.0 / 1100.0);
  EXPECT_DOUBLE_EQ(load.busy_share, 500.0 / 1100.0);
  EXPECT_DOUBLE_EQ(load.idle_share, 500.0 / 1100.0);
  EXPECT_DOUBLE_EQ(load.own_share, 3.0 / 11.0);
  EXPECT_NEAR(load.others_share, 500.0 / 1100.0 - 3.0 / 11.0, 1e-12);
  EXPECT_NEAR(load.steal_share + load.busy_share + load.idle_share, 1.0, 1e-12);
  EXPECT_EQ(describe(load),
            "steal 9.1 %, other processes 18.2 %, this process 27.3 % of 2.0 CPUs over 5.5 s");
  const nlohmann::json j = to_json(load);
  EXPECT_DOUBLE_EQ(j.at("steal_share").get<double>(), 100.0 / 1100.0);
  EXPECT_DOUBLE_EQ(j.at("cpus").get<double>(), 2.0);
}

TEST(MachineLoad, QuietMeansStealAndOtherProcessesTogetherAtMostFivePercent) {
  MachineLoad load;
  load.steal_share = 0.03;
  load.others_share = 0.015;
  EXPECT_TRUE(is_quiet(load));
  load.others_share = 0.025;
  EXPECT_FALSE(is_quiet(load));
  EXPECT_TRUE(is_quiet(load, 0.06));
  // The bound is inclusive: 1/32 + 1/32 is exactly 1/16.
  load.steal_share = load.others_share = 0.03125;
  EXPECT_TRUE(is_quiet(load, 0.0625));
}

TEST(MachineLoad, OwnTimeAboveTheCountedBusyTimeIsClampedAndNoCountersIsAllZero) {
  const CpuTicks before{0, 0, 0, 0, 0, 0, 0, 0};
  const CpuTicks after{10, 0, 0, 90, 0, 0, 0, 0};
  // 0.15 s of own CPU against 0.10 s of counted busy ticks: the clocks' granularity.
  const MachineLoad load = load_between(before, after, 500ms, 150ms, 100);
  EXPECT_DOUBLE_EQ(load.own_share, 0.1);
  EXPECT_DOUBLE_EQ(load.others_share, 0.0);
  const MachineLoad none = load_between(before, before, 1ms, 1ms, 100);
  EXPECT_EQ(none.busy_share, 0.0);
  EXPECT_EQ(none.own_share, 0.0);
  EXPECT_EQ(none.cpus, 0.0);
  EXPECT_THROW((void)load_between(before, after, 1s, 0s, 0), std::invalid_argument);
}

TEST(MachineLoad, ACounterThatWentBackwardsAdvancedByNothing) {
  // proc(5): iowait can decrease. The other counters still give the shares.
  const CpuTicks before{100, 0, 0, 100, 50, 0, 0, 0};
  const CpuTicks after{130, 0, 0, 170, 40, 0, 0, 0};
  const MachineLoad load = load_between(before, after, 1s, 0s, 100);
  EXPECT_DOUBLE_EQ(load.busy_share, 30.0 / 100.0);
  EXPECT_DOUBLE_EQ(load.idle_share, 70.0 / 100.0);
  EXPECT_DOUBLE_EQ(load.cpus, 1.0);
}

TEST(MachineLoad, AMeterWithoutTheFileSaysWhyAndMeasuresNothing) {
  MachineLoadMeter meter("/nonexistent/semex/stat");
  EXPECT_FALSE(meter.available());
  ASSERT_TRUE(meter.reason().has_value());
  EXPECT_NE(meter.reason()->find("/nonexistent/semex/stat"), std::string::npos);
  EXPECT_FALSE(meter.measure().has_value());
}

TEST(MachineLoad, AFileWhoseCountersNeverMoveIsUnknownNotIdle) {
  // gVisor's /proc/stat prints zeros: that is no measurement, not an idle machine.
  const std::filesystem::path file =
      std::filesystem::path(::testing::TempDir()) / "semex_static_stat";
  {
    std::ofstream out(file);
    out << "cpu  0 0 0 0 0 0 0 0 0 0\n";
  }
  MachineLoadMeter meter(file);
  ASSERT_TRUE(meter.available());
  std::this_thread::sleep_for(MachineLoadMeter::kMinMeasuredWall + 10ms);
  EXPECT_FALSE(meter.measure().has_value());
  ASSERT_TRUE(meter.reason().has_value());
  EXPECT_NE(meter.reason()->find("did not move"), std::string::npos) << *meter.reason();
  EXPECT_NE(meter.reason()->find(file.string()), std::string::npos) << *meter.reason();
  std::filesystem::remove(file);
}

TEST(MachineLoad, AMeterOnThisMachineSeesItsOwnWork) {
  if (!std::filesystem::exists("/proc/stat")) GTEST_SKIP() << "no /proc/stat here";
  MachineLoadMeter meter;
  ASSERT_TRUE(meter.available()) << *meter.reason();
  // 0.2 s of work: 20 ticks at the usual 100 Hz, enough for the counters to see it.
  const auto deadline = std::chrono::steady_clock::now() + 200ms;
  volatile double sink = 0.0;
  while (std::chrono::steady_clock::now() < deadline) sink = sink + std::sqrt(2.0);
  const auto load = meter.measure();
  if (!load && meter.reason()->find("did not move") != std::string::npos) {
    GTEST_SKIP() << *meter.reason();
  }
  ASSERT_TRUE(load.has_value()) << *meter.reason();
  EXPECT_GT(load->cpus, 0.0);
  EXPECT_GT(load->busy_share, 0.0);
  EXPECT_GT(load->own_share, 0.0);
  EXPECT_NEAR(load->steal_share + load->busy_share + load->idle_share, 1.0, 1e-9);
}

}  // namespace
}  // namespace semex::profiling
