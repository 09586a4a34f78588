// ChromeTrace: the trace-event JSON shape (parsed back), one named track per stage, times in
// microseconds since the origin, the event cap, concurrent writers, and the atomic write.

#include "profiling/recorder/chrome_trace.hpp"

#include <gtest/gtest.h>

#include <latch>
#include <map>
#include <nlohmann/json.hpp>
#include <thread>
#include <vector>

#include "profiling/recorder/stage_names.hpp"
#include "support/file_text.hpp"
#include "support/temp_dir.hpp"

namespace semex::profiling {
namespace {

using nlohmann::json;

std::vector<json> events_with_phase(const json& trace, const std::string& ph) {
  std::vector<json> out;
  for (const json& e : trace.at("traceEvents")) {
    if (e.at("ph") == ph) out.push_back(e);
  }
  return out;
}

TEST(ChromeTraceTest, StageSlicesHaveTheTraceEventShapeInMicroseconds) {
  ChromeTrace trace(1'000'000);
  EXPECT_TRUE(trace.add_stage(Stage::kSegmentation, 42, {1'200'000, 1'500'500, 4'000'750}));
  EXPECT_TRUE(trace.add_stage(Stage::kCapture, 42, {0, 1'000'000, 1'100'000}));
  const json j = json::parse(trace.to_string());
  const std::vector<json> slices = events_with_phase(j, "X");
  ASSERT_EQ(slices.size(), 2u);
  const json& s = slices[0];
  for (const char* key : {"name", "cat", "ph", "ts", "dur", "pid", "tid", "args"}) {
    EXPECT_TRUE(s.contains(key)) << key;
  }
  EXPECT_EQ(s.at("name"), "segmentation");
  EXPECT_EQ(s.at("cat"), "stage");
  EXPECT_DOUBLE_EQ(s.at("ts").get<double>(), 500.5);     // (1 500 500 - 1 000 000) ns
  EXPECT_DOUBLE_EQ(s.at("dur").get<double>(), 2500.25);  // 2 500 250 ns
  EXPECT_EQ(s.at("pid"), 1);
  EXPECT_EQ(s.at("tid"), ChromeTrace::stage_tid(Stage::kSegmentation));
  EXPECT_EQ(s.at("args").at("frame"), 42);
  EXPECT_DOUBLE_EQ(s.at("args").at("queue_wait_us").get<double>(), 300.5);
  // Capture: no input queue, so no queue wait.
  EXPECT_EQ(slices[1].at("tid"), ChromeTrace::stage_tid(Stage::kCapture));
  EXPECT_DOUBLE_EQ(slices[1].at("ts").get<double>(), 0.0);
  EXPECT_FALSE(slices[1].at("args").contains("queue_wait_us"));
}

TEST(ChromeTraceTest, EveryStageIsANamedTrackInPipelineOrder) {
  const ChromeTrace trace(0);
  const json j = json::parse(trace.to_string());
  std::map<int, std::string> names;
  std::map<int, int> order;
  for (const json& m : events_with_phase(j, "M")) {
    if (m.at("name") == "thread_name") names[m.at("tid")] = m.at("args").at("name");
    if (m.at("name") == "thread_sort_index") order[m.at("tid")] = m.at("args").at("sort_index");
  }
  ASSERT_EQ(names.size(), static_cast<std::size_t>(kStageCount));
  for (int i = 0; i < kStageCount; ++i) {
    const auto stage = static_cast<Stage>(i);
    EXPECT_EQ(names.at(ChromeTrace::stage_tid(stage)), stage_name(stage));
    EXPECT_EQ(order.at(ChromeTrace::stage_tid(stage)), i + 1);
  }
}

TEST(ChromeTraceTest, ExtraTracksFollowTheStages) {
  ChromeTrace trace(0);
  const int lock = trace.add_track("map \"lock\"");
  EXPECT_EQ(lock, kStageCount + 1);
  EXPECT_TRUE(trace.add_complete({"hold", "lock", lock, 5000, 2000, -1, -1}));
  const json j = json::parse(trace.to_string());  // the quotes are escaped
  bool named = false;
  for (const json& m : events_with_phase(j, "M")) {
    named |= m.at("name") == "thread_name" && m.at("tid") == lock &&
             m.at("args").at("name") == "map \"lock\"";
  }
  EXPECT_TRUE(named);
  const std::vector<json> slices = events_with_phase(j, "X");
  ASSERT_EQ(slices.size(), 1u);
  EXPECT_EQ(slices[0].at("tid"), lock);
  EXPECT_DOUBLE_EQ(slices[0].at("dur").get<double>(), 2.0);
  EXPECT_TRUE(slices[0].at("args").empty());
}

TEST(ChromeTraceTest, SkipsStagesThatDidNotRun) {
  ChromeTrace trace(0);
  EXPECT_FALSE(trace.add_stage(Stage::kFusion, 1, {10, 20, 0}));
  EXPECT_FALSE(trace.add_stage(Stage::kFusion, 1, {10, 0, 30}));
  EXPECT_EQ(trace.event_count(), 0u);
}

TEST(ChromeTraceTest, KeepsTheFirstEventsUpToTheCapAndCountsTheRest) {
  ChromeTrace trace(0, 2);
  for (std::int64_t id = 0; id < 5; ++id) {
    (void)trace.add_stage(Stage::kProjection, static_cast<std::uint64_t>(id),
                          {0, 1000 * (id + 1), 1000 * (id + 2)});
  }
  EXPECT_EQ(trace.event_count(), 2u);
  EXPECT_EQ(trace.dropped_events(), 3u);
  const json j = json::parse(trace.to_string());
  const std::vector<json> slices = events_with_phase(j, "X");
  ASSERT_EQ(slices.size(), 2u);
  EXPECT_EQ(slices[0].at("args").at("frame"), 0);
  EXPECT_EQ(slices[1].at("args").at("frame"), 1);
  EXPECT_EQ(j.at("otherData").at("dropped_events"), 3);
  EXPECT_EQ(j.at("otherData").at("max_events"), 2);
}

TEST(ChromeTraceTest, ConcurrentWritersAreAllStored) {
  constexpr int kThreads = 4;
  constexpr int kEvents = 500;
  ChromeTrace trace(0);
  std::latch start(kThreads);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      start.arrive_and_wait();
      const auto stage = static_cast<Stage>(t);
      for (int i = 0; i < kEvents; ++i) {
        (void)trace.add_stage(stage, static_cast<std::uint64_t>(i),
                              {0, 1000 * (i + 1), 1000 * (i + 1) + 500});
      }
    });
  }
  for (auto& th : threads) th.join();
  EXPECT_EQ(trace.event_count(), static_cast<std::size_t>(kThreads * kEvents));
  const json j = json::parse(trace.to_string());
  std::map<int, int> per_tid;
  for (const json& e : events_with_phase(j, "X")) ++per_tid[e.at("tid").get<int>()];
  ASSERT_EQ(per_tid.size(), static_cast<std::size_t>(kThreads));
  for (const auto& [tid, n] : per_tid) EXPECT_EQ(n, kEvents) << "tid " << tid;
}

TEST(ChromeTraceTest, WritesTheFileAtomically) {
  const test::TempDir dir;
  ChromeTrace trace(0);
  (void)trace.add_stage(Stage::kPlanning, 3, {100, 200, 900});
  const auto file = dir.path() / "trace.json";
  trace.write(file);
  const json j = json::parse(test::read_text(file));
  EXPECT_EQ(events_with_phase(j, "X").size(), 1u);
  EXPECT_EQ(j.at("displayTimeUnit"), "ms");
  // Only the trace itself is left in the directory (no temporary beside it).
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir.path()))
    ++files;
  EXPECT_EQ(files, 1u);
}

}  // namespace
}  // namespace semex::profiling
