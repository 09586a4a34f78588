// StageRecorder additions: end-to-end latency series (bounded like the depth series),
// named latencies, the fixed log-spaced service-time bins, and their JSON.

#include <gtest/gtest.h>

#include <latch>
#include <limits>
#include <nlohmann/json.hpp>
#include <thread>
#include <vector>

#include "profiling/recorder/stage_recorder.hpp"
#include "semex/core/errors.hpp"
#include "support/durations.hpp"

namespace semex::profiling {
namespace {

using namespace std::chrono_literals;

std::array<std::chrono::nanoseconds, kStageCount> budgets() {
  return {33ms, 30ms, 10ms, 10ms, 30ms};
}

TEST(StageRecorderSeriesTest, EndToEndSeriesHoldsCaptureTimeAndLatencyPerFrame) {
  StageRecorder r(budgets());
  Frame a;
  a.at(Stage::kCapture).started_ns = 100 * test::kNsPerMs;
  a.at(Stage::kFusion).finished_ns = 130 * test::kNsPerMs;
  a.at(Stage::kPlanning).finished_ns = 170 * test::kNsPerMs;
  Frame b;  // mapped, never planned
  b.at(Stage::kCapture).started_ns = 133 * test::kNsPerMs;
  b.at(Stage::kFusion).finished_ns = 158 * test::kNsPerMs;
  r.record_end_to_end(a);
  r.record_end_to_end(b);
  r.record_end_to_end(Frame{});  // no capture stamp: no point
  const RecorderReport rep = r.report();
  ASSERT_EQ(rep.capture_to_map_series.series.size(), 2u);
  EXPECT_EQ(rep.capture_to_map_series.recorded, 2u);
  EXPECT_EQ(rep.capture_to_map_series.stride, 1u);
  EXPECT_EQ(rep.capture_to_map_series.series[0].t_ns, 100 * test::kNsPerMs);
  EXPECT_EQ(rep.capture_to_map_series.series[0].latency_ns, 30 * test::kNsPerMs);
  EXPECT_EQ(rep.capture_to_map_series.series[1].t_ns, 133 * test::kNsPerMs);
  EXPECT_EQ(rep.capture_to_map_series.series[1].latency_ns, 25 * test::kNsPerMs);
  ASSERT_EQ(rep.capture_to_plan_series.series.size(), 1u);
  EXPECT_EQ(rep.capture_to_plan_series.series[0].t_ns, 100 * test::kNsPerMs);
  EXPECT_EQ(rep.capture_to_plan_series.series[0].latency_ns, 70 * test::kNsPerMs);
  // The histograms and the series count the same frames.
  EXPECT_EQ(rep.capture_to_map.count, 2u);
  EXPECT_EQ(rep.capture_to_plan.count, 1u);
}

TEST(StageRecorderSeriesTest, EndToEndSeriesHalvesPastTheCapAndKeepsExactHistograms) {
  StageRecorder r(budgets(), RecorderLimits{1024, 4});
  for (std::int64_t i = 0; i < 10; ++i) {
    r.record_capture_to_map(i * test::kNsPerMs, std::chrono::nanoseconds((i + 1) * test::kNsPerMs));
  }
  const RecorderReport rep = r.report();
  const LatencySeriesReport& s = rep.capture_to_map_series;
  EXPECT_EQ(s.recorded, 10u);
  // 0 1 2 3 | full: 0 2 (+4 6) | full: 0 4 (+8): every 4th sample from the start.
  EXPECT_EQ(s.stride, 4u);
  ASSERT_EQ(s.series.size(), 3u);
  EXPECT_EQ(s.series[0].t_ns, 0);
  EXPECT_EQ(s.series[1].t_ns, 4 * test::kNsPerMs);
  EXPECT_EQ(s.series[1].latency_ns, 5 * test::kNsPerMs);
  EXPECT_EQ(s.series[2].t_ns, 8 * test::kNsPerMs);
  EXPECT_EQ(s.series[2].latency_ns, 9 * test::kNsPerMs);
  EXPECT_EQ(rep.capture_to_map.count, 10u);  // the histogram is not thinned
  EXPECT_EQ(rep.capture_to_map.max_ns, 10 * test::kNsPerMs);
  EXPECT_EQ(rep.capture_to_plan_series.recorded, 0u);
  EXPECT_TRUE(rep.capture_to_plan_series.series.empty());
}

TEST(StageRecorderSeriesTest, LatencyWithoutCaptureTimeIsPlacedAtNowMinusLatency) {
  StageRecorder r(budgets());
  const std::int64_t before = steady_now_ns();
  r.record_capture_to_plan(40ms);
  const std::int64_t after = steady_now_ns();
  const RecorderReport rep = r.report();
  ASSERT_EQ(rep.capture_to_plan_series.series.size(), 1u);
  const LatencySample& p = rep.capture_to_plan_series.series[0];
  EXPECT_EQ(p.latency_ns, 40 * test::kNsPerMs);
  EXPECT_GE(p.t_ns, before - 40 * test::kNsPerMs);
  EXPECT_LE(p.t_ns, after - 40 * test::kNsPerMs);
}

TEST(StageRecorderSeriesTest, NamedLatenciesAreSummarisedByName) {
  StageRecorder r(budgets());
  r.record_latency("map_lock_wait", 1ms);
  r.record_latency("map_lock_wait", 3ms);
  r.record_latency("map_lock_hold", 7ms);
  const RecorderReport rep = r.report();
  ASSERT_EQ(rep.latencies.size(), 2u);
  const LatencySummary& wait = rep.latencies.at("map_lock_wait");
  EXPECT_EQ(wait.count, 2u);
  EXPECT_EQ(wait.min_ns, 1 * test::kNsPerMs);
  EXPECT_EQ(wait.max_ns, 3 * test::kNsPerMs);
  EXPECT_DOUBLE_EQ(wait.p50_ns, 2.0 * test::kNsPerMs);
  EXPECT_EQ(rep.latencies.at("map_lock_hold").count, 1u);
  EXPECT_TRUE(StageRecorder(budgets()).report().latencies.empty());
}

TEST(StageRecorderSeriesTest, NamedLatenciesAreBoundedByTheSampleLimit) {
  StageRecorder r(budgets(), RecorderLimits{8, 16});
  for (int i = 0; i < 100; ++i) r.record_latency("x", std::chrono::nanoseconds(i));
  const LatencySummary s = r.report().latencies.at("x");
  EXPECT_EQ(s.count, 100u);
  EXPECT_EQ(s.kept, 8u);
  EXPECT_TRUE(s.sampled);
  EXPECT_EQ(s.max_ns, 99);
}

TEST(StageRecorderSeriesTest, BinEdgesAreLogSpacedWholeNanoseconds) {
  EXPECT_EQ(latency_bin(-5), 0u);
  EXPECT_EQ(latency_bin(0), 0u);
  EXPECT_EQ(latency_bin(999), 0u);
  EXPECT_EQ(latency_bin(1000), 1u);  // 1 us
  EXPECT_EQ(latency_bin(1121), 1u);
  EXPECT_EQ(latency_bin(1122), 2u);                            // 10^(1/20) us = 1122.02 ns, rounded
  EXPECT_EQ(latency_bin(10'000), 21u);                         // 10 us
  EXPECT_EQ(latency_bin(1 * test::kNsPerMs), 61u);             // 1 ms
  EXPECT_EQ(latency_bin(100'000 * test::kNsPerMs - 1), 160u);  // just under 100 s
  EXPECT_EQ(latency_bin(100'000 * test::kNsPerMs), 161u);
  EXPECT_EQ(latency_bin(std::numeric_limits<std::int64_t>::max()), 161u);
  EXPECT_EQ(latency_bin_lower_ns(61), 1 * test::kNsPerMs);
  EXPECT_EQ(latency_bin_upper_ns(60), 1 * test::kNsPerMs);
  EXPECT_EQ(latency_bin_lower_ns(81), 10 * test::kNsPerMs);
  EXPECT_EQ(latency_bin_upper_ns(kLatencyBinCount - 1), std::numeric_limits<std::int64_t>::max());
  for (std::size_t i = 0; i < kLatencyBinCount; ++i) {
    const std::int64_t lo = latency_bin_lower_ns(i), hi = latency_bin_upper_ns(i);
    ASSERT_LT(lo, hi) << i;
    EXPECT_EQ(latency_bin(lo), i);
    EXPECT_EQ(latency_bin(hi - 1), i);
    if (i > 0) {
      EXPECT_EQ(latency_bin_upper_ns(i - 1), lo);
    }
  }
  EXPECT_THROW((void)latency_bin_lower_ns(kLatencyBinCount), Error);
  EXPECT_THROW((void)latency_bin_upper_ns(kLatencyBinCount), Error);
}

TEST(StageRecorderSeriesTest, ServiceBinsCountEveryServiceTime) {
  StageRecorder r(budgets(), RecorderLimits{2, 16});  // tiny reservoir: the bins stay exact
  for (int i = 0; i < 5; ++i) r.record_service(Stage::kFusion, 1ms);
  r.record_stage(Stage::kFusion,
                 {1 * test::kNsPerMs, 2 * test::kNsPerMs, 12 * test::kNsPerMs});  // 10 ms
  r.record_stage(Stage::kFusion,
                 {1 * test::kNsPerMs, 2 * test::kNsPerMs, 0});  // unfinished: not counted
  const RecorderReport rep = r.report();
  const LatencyBins& bins = rep.stages[static_cast<int>(Stage::kFusion)].service_bins;
  ASSERT_EQ(bins.counts.size(), kLatencyBinCount);
  EXPECT_EQ(bins.total(), 6u);
  EXPECT_EQ(bins.counts[61], 5u);
  EXPECT_EQ(bins.counts[81], 1u);
  EXPECT_EQ(rep.stages[static_cast<int>(Stage::kPlanning)].service_bins.total(), 0u);
}

TEST(StageRecorderSeriesTest, ToJsonHasSeriesLatenciesAndBins) {
  StageRecorder r(budgets());
  r.record_capture_to_map(1010 * test::kNsPerMs, 20ms);
  r.record_latency("plan_gain", 4ms);
  r.record_service(Stage::kProjection, 1ms);
  r.record_service(Stage::kProjection, 10ms);
  const nlohmann::json j = to_json(r.report(), 1000 * test::kNsPerMs);
  const nlohmann::json& map = j.at("end_to_end_series").at("capture_to_map");
  EXPECT_EQ(map.at("recorded"), 1);
  EXPECT_EQ(map.at("stride"), 1);
  ASSERT_EQ(map.at("series").size(), 1u);
  EXPECT_DOUBLE_EQ(map.at("series")[0][0].get<double>(), 10.0);
  EXPECT_DOUBLE_EQ(map.at("series")[0][1].get<double>(), 20.0);
  EXPECT_TRUE(j.at("end_to_end_series").at("capture_to_plan").at("series").empty());
  EXPECT_DOUBLE_EQ(j.at("latencies").at("plan_gain").at("p99_ms").get<double>(), 4.0);
  // Bins from the first to the last non-empty one: 1 ms (bin 61) .. 10 ms (bin 81).
  const nlohmann::json& bins = j.at("stages").at("projection").at("service_bins");
  ASSERT_EQ(bins.at("counts").size(), 21u);
  EXPECT_EQ(bins.at("counts")[0], 1);
  EXPECT_EQ(bins.at("counts")[20], 1);
  EXPECT_EQ(bins.at("counts")[10], 0);
  EXPECT_DOUBLE_EQ(bins.at("lower_ms")[0].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(bins.at("lower_ms")[20].get<double>(), 10.0);
  EXPECT_TRUE(j.at("stages").at("fusion").at("service_bins").at("counts").empty());
  // Existing keys are unchanged.
  EXPECT_EQ(j.at("end_to_end").at("capture_to_map").at("count"), 1);
}

TEST(StageRecorderSeriesTest, ConcurrentNamedAndEndToEndWritersAreAllCounted) {
  constexpr int kThreads = 4;
  constexpr int kSamples = 2000;
  StageRecorder r(budgets(), RecorderLimits{1024, 64});
  std::latch start(kThreads);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      start.arrive_and_wait();
      for (int i = 0; i < kSamples; ++i) {
        r.record_latency(t % 2 == 0 ? "even" : "odd", std::chrono::nanoseconds(t + 1));
        r.record_capture_to_plan(i, std::chrono::nanoseconds(t + 1));
      }
    });
  }
  for (auto& th : threads) th.join();
  const RecorderReport rep = r.report();
  EXPECT_EQ(rep.latencies.at("even").count, static_cast<std::uint64_t>(2 * kSamples));
  EXPECT_EQ(rep.latencies.at("odd").count, static_cast<std::uint64_t>(2 * kSamples));
  EXPECT_EQ(rep.latencies.at("odd").max_ns, 4);
  EXPECT_EQ(rep.capture_to_plan_series.recorded, static_cast<std::uint64_t>(kThreads * kSamples));
  EXPECT_LE(rep.capture_to_plan_series.series.size(), 64u);
  EXPECT_EQ(rep.capture_to_plan.count, static_cast<std::uint64_t>(kThreads * kSamples));
}

}  // namespace
}  // namespace semex::profiling
