// StageRecorder: service time, queue wait and deadline misses from frame stamps, end-to-end
// latencies, queue depth series (bounded), and exact totals with concurrent writers.

#include "profiling/recorder/stage_recorder.hpp"

#include <gtest/gtest.h>

#include <latch>
#include <nlohmann/json.hpp>
#include <thread>
#include <vector>

#include "semex/core/errors.hpp"
#include "support/durations.hpp"

namespace semex::profiling {
namespace {

using namespace std::chrono_literals;

std::array<std::chrono::nanoseconds, kStageCount> recorder_budgets() {
  return {33ms, 30ms, 10ms, 10ms, 30ms};
}

TEST(StageRecorderTest, RecordsServiceWaitAndDeadlineMissesFromStamps) {
  StageRecorder r(recorder_budgets());
  // Projection (budget 10 ms): 12 ms is a miss, 5 ms and exactly 10 ms are not.
  r.record_stage(Stage::kProjection,
                 {100 * test::kNsPerMs, 101 * test::kNsPerMs, 113 * test::kNsPerMs});
  r.record_stage(Stage::kProjection,
                 {200 * test::kNsPerMs, 203 * test::kNsPerMs, 208 * test::kNsPerMs});
  r.record_stage(Stage::kProjection,
                 {300 * test::kNsPerMs, 300 * test::kNsPerMs, 310 * test::kNsPerMs});
  EXPECT_EQ(r.deadline_misses(Stage::kProjection), 1u);
  const RecorderReport rep = r.report();
  const StageReport& p = rep.stages[static_cast<int>(Stage::kProjection)];
  EXPECT_EQ(p.name, "projection");
  EXPECT_EQ(p.budget_ns, 10 * test::kNsPerMs);
  EXPECT_EQ(p.service.count, 3u);
  EXPECT_DOUBLE_EQ(p.service.p50_ns, 10.0 * test::kNsPerMs);
  EXPECT_EQ(p.service.max_ns, 12 * test::kNsPerMs);
  EXPECT_EQ(p.queue_wait.count, 3u);
  EXPECT_EQ(p.queue_wait.min_ns, 0);
  EXPECT_EQ(p.queue_wait.max_ns, 3 * test::kNsPerMs);
  EXPECT_DOUBLE_EQ(p.queue_wait.p50_ns, 1.0 * test::kNsPerMs);
  EXPECT_EQ(rep.stages[static_cast<int>(Stage::kFusion)].service.count, 0u);
}

TEST(StageRecorderTest, SkipsUnsetStamps) {
  StageRecorder r(recorder_budgets());
  r.record_stage(Stage::kCapture,
                 {0, 5 * test::kNsPerMs, 9 * test::kNsPerMs});  // capture has no input queue
  r.record_stage(Stage::kFusion, {1 * test::kNsPerMs, 2 * test::kNsPerMs, 0});  // never finished
  const RecorderReport rep = r.report();
  EXPECT_EQ(rep.stages[0].service.count, 1u);
  EXPECT_EQ(rep.stages[0].queue_wait.count, 0u);
  EXPECT_EQ(rep.stages[static_cast<int>(Stage::kFusion)].service.count, 0u);
  EXPECT_EQ(rep.stages[static_cast<int>(Stage::kFusion)].queue_wait.count, 1u);
}

TEST(StageRecorderTest, EndToEndRunsFromTheCaptureStart) {
  StageRecorder r(recorder_budgets());
  Frame f;
  f.at(Stage::kCapture).started_ns = 10 * test::kNsPerMs;
  f.at(Stage::kFusion).finished_ns = 55 * test::kNsPerMs;
  f.at(Stage::kPlanning).finished_ns = 90 * test::kNsPerMs;
  r.record_end_to_end(f);
  Frame dropped_before_planning;
  dropped_before_planning.at(Stage::kCapture).started_ns = 10 * test::kNsPerMs;
  dropped_before_planning.at(Stage::kFusion).finished_ns = 30 * test::kNsPerMs;
  r.record_end_to_end(dropped_before_planning);
  r.record_end_to_end(Frame{});  // no stamps: nothing
  const RecorderReport rep = r.report();
  EXPECT_EQ(rep.capture_to_map.count, 2u);
  EXPECT_EQ(rep.capture_to_map.min_ns, 20 * test::kNsPerMs);
  EXPECT_EQ(rep.capture_to_map.max_ns, 45 * test::kNsPerMs);
  EXPECT_EQ(rep.capture_to_plan.count, 1u);
  EXPECT_EQ(rep.capture_to_plan.max_ns, 80 * test::kNsPerMs);
}

TEST(StageRecorderTest, DepthSeriesHalvesPastTheCapAndKeepsExactStatistics) {
  StageRecorder r(recorder_budgets(), RecorderLimits{1024, 4});
  for (std::int64_t i = 0; i < 10; ++i) {
    r.record_queue_depth("q", i * test::kNsPerMs, static_cast<std::size_t>(i));
  }
  const RecorderReport rep = r.report();
  ASSERT_EQ(rep.queues.size(), 1u);
  const QueueDepthReport& q = rep.queues[0];
  EXPECT_EQ(q.name, "q");
  EXPECT_EQ(q.recorded, 10u);
  EXPECT_EQ(q.max_depth, 9u);
  EXPECT_DOUBLE_EQ(q.mean_depth, 4.5);
  // 0 1 2 3 | full: 0 2 (+4 6) | full: 0 4 (+8): every 4th sample from the start.
  EXPECT_EQ(q.stride, 4u);
  ASSERT_EQ(q.series.size(), 3u);
  EXPECT_EQ(q.series[0].depth, 0u);
  EXPECT_EQ(q.series[1].depth, 4u);
  EXPECT_EQ(q.series[2].depth, 8u);
  EXPECT_EQ(q.series[2].t_ns, 8 * test::kNsPerMs);
}

TEST(StageRecorderTest, ConcurrentWritersAreAllCounted) {
  constexpr int kThreads = 4;
  constexpr int kSamples = 2500;
  StageRecorder r(recorder_budgets());
  std::latch start(kThreads);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      start.arrive_and_wait();
      for (int i = 0; i < kSamples; ++i) {
        // Segmentation (30 ms budget): odd samples take 40 ms, even ones 20 ms.
        const std::int64_t service = (i % 2 == 1 ? 40 : 20) * test::kNsPerMs;
        r.record_stage(Stage::kSegmentation, {1, 1 + test::kNsPerMs, 1 + test::kNsPerMs + service});
        r.record_capture_to_map(std::chrono::nanoseconds((t + 1) * test::kNsPerMs));
        r.record_queue_depth(t % 2 == 0 ? "a" : "b", i, static_cast<std::size_t>(t));
      }
    });
  }
  for (auto& th : threads) th.join();
  const RecorderReport rep = r.report();
  const StageReport& s = rep.stages[static_cast<int>(Stage::kSegmentation)];
  EXPECT_EQ(s.service.count, static_cast<std::uint64_t>(kThreads * kSamples));
  EXPECT_EQ(s.queue_wait.count, static_cast<std::uint64_t>(kThreads * kSamples));
  EXPECT_EQ(s.deadline_misses, static_cast<std::uint64_t>(kThreads * kSamples / 2));
  EXPECT_EQ(s.service.min_ns, 20 * test::kNsPerMs);
  EXPECT_EQ(s.service.max_ns, 40 * test::kNsPerMs);
  EXPECT_DOUBLE_EQ(s.service.mean_ns, 30.0 * test::kNsPerMs);
  EXPECT_EQ(rep.capture_to_map.count, static_cast<std::uint64_t>(kThreads * kSamples));
  EXPECT_EQ(rep.capture_to_map.max_ns, kThreads * test::kNsPerMs);
  ASSERT_EQ(rep.queues.size(), 2u);
  EXPECT_EQ(rep.queues[0].recorded, static_cast<std::uint64_t>(2 * kSamples));
  EXPECT_EQ(rep.queues[1].recorded, static_cast<std::uint64_t>(2 * kSamples));
  EXPECT_EQ(rep.queues[1].max_depth, 3u);
}

TEST(StageRecorderTest, ReportToJson) {
  StageRecorder r(recorder_budgets());
  r.record_stage(Stage::kFusion, {1 * test::kNsPerMs, 3 * test::kNsPerMs, 15 * test::kNsPerMs});
  r.record_capture_to_plan(50ms);
  r.record_queue_depth("projection_to_fusion", 1002 * test::kNsPerMs, 2);
  const nlohmann::json j = to_json(r.report(), 1000 * test::kNsPerMs);
  const nlohmann::json& fusion = j.at("stages").at("fusion");
  EXPECT_DOUBLE_EQ(fusion.at("budget_ms").get<double>(), 10.0);
  EXPECT_EQ(fusion.at("deadline_misses"), 1);
  EXPECT_DOUBLE_EQ(fusion.at("service").at("p50_ms").get<double>(), 12.0);
  EXPECT_DOUBLE_EQ(fusion.at("queue_wait").at("max_ms").get<double>(), 2.0);
  EXPECT_EQ(j.at("stages").size(), static_cast<std::size_t>(kStageCount));
  EXPECT_DOUBLE_EQ(j.at("end_to_end").at("capture_to_plan").at("p99_ms").get<double>(), 50.0);
  EXPECT_EQ(j.at("end_to_end").at("capture_to_map").at("count"), 0);
  const nlohmann::json& q = j.at("queues").at("projection_to_fusion");
  EXPECT_EQ(q.at("max_depth"), 2);
  ASSERT_EQ(q.at("series").size(), 1u);
  EXPECT_DOUBLE_EQ(q.at("series")[0][0].get<double>(), 2.0);
  EXPECT_EQ(q.at("series")[0][1], 2);
}

TEST(StageRecorderTest, RejectsBadBudgetsAndLimits) {
  auto b = recorder_budgets();
  b[2] = 0ns;
  EXPECT_THROW(StageRecorder{b}, Error);
  EXPECT_THROW((StageRecorder{recorder_budgets(), RecorderLimits{16, 1}}), Error);
  EXPECT_THROW((StageRecorder{recorder_budgets(), RecorderLimits{0, 16}}), Error);
}

}  // namespace
}  // namespace semex::profiling
