// The stress run's invariant checks, driven by hand: the watchdog's silence, memory and
// queue checks on a fake clock and fake probes (no thread, no sleeps), its sampling thread,
// the end-of-run checks on made-up results, and config/stress.yaml's reader.

#include "pipeline/stress/stress_monitor.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "pipeline/stress/stress_checks.hpp"
#include "pipeline/stress/stress_config.hpp"
#include "semex/core/config/config_document.hpp"
#include "semex/core/config/config_reader.hpp"
#include "support/temp_dir.hpp"

namespace semex::pipeline {
namespace {

using Clock = StressMonitor::Clock;
using std::chrono::milliseconds;
constexpr double kMiB = 1024.0 * 1024.0;

const Invariant& named(const std::vector<Invariant>& all, const std::string& name) {
  for (const Invariant& i : all) {
    if (i.name == name) return i;
  }
  throw std::runtime_error("no invariant " + name);
}

std::vector<QueueSample> queues_ok() {
  return {{"capture_to_segmentation", 2, 4, 4}, {"segmentation_to_projection", 0, 1, 4}};
}

class StressMonitorTest : public ::testing::Test {
 protected:
  StressMonitorTest() { bounds_.warmup_s = 1.0; }
  StressMonitor make(StressMonitor::QueueProbe q = queues_ok) {
    return StressMonitor(bounds_, std::move(q), [this] { return rss_; });
  }
  Clock::time_point at(int ms) const { return t0_ + milliseconds(ms); }

  StressBounds bounds_;
  std::uint64_t rss_ = 100 * 1024 * 1024;
  Clock::time_point t0_ = Clock::now();
};

TEST_F(StressMonitorTest, AStageStuckOnItsFramesIsSilentBeyondTheWatchdog) {
  StressMonitor m = make();
  m.start(false, at(0));
  // Frames flow for 1 s: capture forwards every 100 ms, each stage passes it on 10 ms later.
  for (int t = 100; t <= 1000; t += 100) {
    m.on_after_stage(Stage::kCapture, FrameOutcome::kForwarded, at(t));
    m.on_after_stage(Stage::kSegmentation, FrameOutcome::kForwarded, at(t + 10));
    m.on_after_stage(Stage::kProjection, FrameOutcome::kForwarded, at(t + 20));
    m.on_after_stage(Stage::kFusion, FrameOutcome::kCompleted, at(t + 30));
  }
  m.sample(at(1050));
  EXPECT_TRUE(named(m.invariants(), "stage_silence").ok)
      << named(m.invariants(), "stage_silence").detail;
  // Then fusion hangs on the frame projection hands it at 1120 ms; the rest goes on.
  for (int t = 1100; t <= 2500; t += 100) {
    m.on_after_stage(Stage::kCapture, FrameOutcome::kForwarded, at(t));
    m.on_after_stage(Stage::kSegmentation, FrameOutcome::kForwarded, at(t + 10));
    m.on_after_stage(Stage::kProjection, FrameOutcome::kForwarded, at(t + 20));
  }
  m.sample(at(2000));
  // Fusion was idle from 1030 ms (its last frame) to 1120 ms (its next): silent from then.
  EXPECT_TRUE(named(m.invariants(), "stage_silence").ok);  // 880 ms
  m.sample(at(2131));
  const Invariant silent = named(m.invariants(), "stage_silence");
  EXPECT_FALSE(silent.ok);
  EXPECT_DOUBLE_EQ(silent.value, 1011.0);
  EXPECT_DOUBLE_EQ(silent.bound, 1000.0);
  EXPECT_NE(silent.detail.find("fusion 1011.0 ms"), std::string::npos) << silent.detail;
  EXPECT_NE(silent.detail.find("capture 100.0 ms"), std::string::npos) << silent.detail;
}

TEST_F(StressMonitorTest, SilenceCountsFromWhenAnIdleStageGotWork) {
  StressMonitor m = make();
  m.start(false, at(0));
  // Capture rejects every frame for 3 s: segmentation has nothing to do, so it is not silent.
  for (int t = 100; t <= 3000; t += 100) {
    m.on_after_stage(Stage::kCapture, FrameOutcome::kRejected, at(t));
  }
  m.sample(at(3000));
  EXPECT_TRUE(named(m.invariants(), "stage_silence").ok)
      << named(m.invariants(), "stage_silence").detail;
  // A frame comes at 3100 ms and segmentation finishes it 900 ms later: 900 ms, not 4000.
  m.on_after_stage(Stage::kCapture, FrameOutcome::kForwarded, at(3100));
  m.sample(at(3500));
  m.on_after_stage(Stage::kSegmentation, FrameOutcome::kRejected, at(4000));
  const Invariant ok = named(m.invariants(), "stage_silence");
  EXPECT_TRUE(ok.ok) << ok.detail;
  EXPECT_NE(ok.detail.find("segmentation 900.0 ms"), std::string::npos) << ok.detail;
}

TEST_F(StressMonitorTest, CaptureThatStopsDeliveringIsSilent) {
  StressMonitor m = make();
  m.start(false, at(0));
  m.on_after_stage(Stage::kCapture, FrameOutcome::kDropped, at(100));
  m.sample(at(1200));
  const Invariant i = named(m.invariants(), "stage_silence");
  EXPECT_FALSE(i.ok);
  EXPECT_NE(i.detail.find("capture 1100.0 ms"), std::string::npos) << i.detail;
}

TEST_F(StressMonitorTest, NothingIsSilentAfterTheStopRequest) {
  StressMonitor m = make();
  m.start(false, at(0));
  m.on_after_stage(Stage::kCapture, FrameOutcome::kForwarded, at(100));
  m.on_stop_requested(at(500));
  m.sample(at(5000));
  m.on_after_stage(Stage::kSegmentation, FrameOutcome::kInFlight, at(6000));
  const Invariant i = named(m.invariants(), "stage_silence");
  EXPECT_TRUE(i.ok) << i.detail;
  EXPECT_DOUBLE_EQ(i.value, 400.0);  // capture, 100 -> 500 ms; segmentation 400 ms too
}

TEST_F(StressMonitorTest, MemoryGrowthIsMeasuredFromTheFirstSampleAfterTheWarmUp) {
  bounds_.memory_growth_mib = 5.0;
  StressMonitor m = make();
  m.start(false, at(0));
  rss_ = static_cast<std::uint64_t>(100 * kMiB);
  m.sample(at(500));  // warm-up: not the baseline
  rss_ = static_cast<std::uint64_t>(120 * kMiB);
  m.sample(at(1000));  // baseline
  rss_ = static_cast<std::uint64_t>(124 * kMiB);
  m.sample(at(1500));
  Invariant i = named(m.invariants(), "memory_growth");
  EXPECT_TRUE(i.ok) << i.detail;
  EXPECT_DOUBLE_EQ(i.value, 4.0);
  rss_ = static_cast<std::uint64_t>(130 * kMiB);
  m.sample(at(2000));
  rss_ = static_cast<std::uint64_t>(110 * kMiB);  // the peak counts, not the last sample
  m.sample(at(2500));
  i = named(m.invariants(), "memory_growth");
  EXPECT_FALSE(i.ok);
  EXPECT_DOUBLE_EQ(i.value, 10.0);
  EXPECT_DOUBLE_EQ(i.bound, 5.0);
  EXPECT_NE(i.detail.find("resident 120.0 MiB"), std::string::npos) << i.detail;
  const nlohmann::json j = m.to_json();
  EXPECT_DOUBLE_EQ(j["memory"]["baseline_mib"].get<double>(), 120.0);
  EXPECT_DOUBLE_EQ(j["memory"]["peak_mib"].get<double>(), 130.0);
  EXPECT_EQ(j["samples"], 5);
}

TEST_F(StressMonitorTest, ARunWithinTheWarmUpHasNoMemoryMeasureAndFailsIt) {
  StressMonitor m = make();
  m.start(false, at(0));
  m.sample(at(900));
  const Invariant i = named(m.invariants(), "memory_growth");
  EXPECT_FALSE(i.ok);
  EXPECT_NE(i.detail.find("not measured"), std::string::npos) << i.detail;
}

TEST_F(StressMonitorTest, QueueAboveItsCapacityFails) {
  int calls = 0;
  StressMonitor m = make([&calls] {
    ++calls;
    std::vector<QueueSample> q = queues_ok();
    if (calls == 2) q[1].depth = 5;  // one sample above capacity 4
    return q;
  });
  m.start(false, at(0));
  m.sample(at(50));
  EXPECT_TRUE(named(m.invariants(), "queue_depth").ok);
  m.sample(at(100));
  m.sample(at(150));
  const Invariant i = named(m.invariants(), "queue_depth");
  EXPECT_FALSE(i.ok);
  EXPECT_DOUBLE_EQ(i.value, 5.0);
  EXPECT_DOUBLE_EQ(i.bound, 4.0);
  EXPECT_NE(i.detail.find("segmentation_to_projection: depth max 5"), std::string::npos)
      << i.detail;
  EXPECT_NE(i.detail.find("ABOVE CAPACITY"), std::string::npos);
  StressMonitor blind = make({});
  blind.start(false, at(0));
  blind.sample(at(50));
  EXPECT_FALSE(named(blind.invariants(), "queue_depth").ok);
}

TEST_F(StressMonitorTest, TheThreadSamplesUntilStopped) {
  bounds_.sample_period_ms = 1;
  StressMonitor m = make();
  m.start(true);
  while (m.to_json()["samples"].get<int>() < 3) std::this_thread::yield();
  m.stop();
  const int after_stop = m.to_json()["samples"].get<int>();
  m.stop();  // idempotent
  EXPECT_EQ(m.to_json()["samples"].get<int>(), after_stop);
  EXPECT_THROW(m.start(false), Error);
}

TEST(StressChecksTest, AccountingAndHighWater) {
  PipelineResult r;
  r.counts.captured = 10;
  r.counts.completed = 7;
  r.counts.rejected[{"capture", "bad_pose"}] = 2;
  r.check = check_counts(r.counts);
  Invariant a = check_accounting(r);
  EXPECT_FALSE(a.ok);
  EXPECT_DOUBLE_EQ(a.value, 9.0);
  EXPECT_DOUBLE_EQ(a.bound, 10.0);
  EXPECT_NE(a.detail.find("1 frame unaccounted for"), std::string::npos) << a.detail;
  r.counts.in_flight_at_stop = 1;
  r.check = check_counts(r.counts);
  EXPECT_TRUE(check_accounting(r).ok);

  QueueStats q;
  q.name = "projection_to_fusion";
  q.capacity = 4;
  q.high_water = 4;
  EXPECT_TRUE(check_queue_high_water({q}).ok);
  q.high_water = 5;
  EXPECT_FALSE(check_queue_high_water({q}).ok);
  EXPECT_FALSE(check_queue_high_water({}).ok);
}

TEST(StressChecksTest, StopLatencyNeedsAStopWithinTheBound) {
  PipelineResult r;
  r.stopped = true;
  EXPECT_TRUE(check_stop_latency(milliseconds(300), r, 1000).ok);
  const Invariant slow = check_stop_latency(milliseconds(1200), r, 1000);
  EXPECT_FALSE(slow.ok);
  EXPECT_DOUBLE_EQ(slow.value, 1200.0);
  r.stop_timed_out = true;
  EXPECT_FALSE(check_stop_latency(milliseconds(300), r, 1000).ok);
  r = {};
  EXPECT_FALSE(check_stop_latency(milliseconds(0), r, 1000).ok);
}

TEST(StressChecksTest, MapFileMustLoadWithTheSameNodes) {
  test::TempDir dir;
  SemanticOcTree tree(0.4, 5);
  tree.updateNode(octomap::point3d(1.0f, 2.0f, 3.0f), true);
  tree.updateNode(octomap::point3d(5.0f, 2.0f, 3.0f), true);
  const auto file = dir.path() / "map.ot";
  tree.save(file);
  const Invariant ok = check_map_file(file, tree);
  EXPECT_TRUE(ok.ok) << ok.detail;
  EXPECT_DOUBLE_EQ(ok.value, static_cast<double>(tree.size()));
  tree.updateNode(octomap::point3d(-5.0f, 2.0f, 3.0f), true);  // the file is now stale
  EXPECT_FALSE(check_map_file(file, tree).ok);
  std::ofstream(dir.path() / "broken.ot") << "not an octree";
  const Invariant broken = check_map_file(dir.path() / "broken.ot", tree);
  EXPECT_FALSE(broken.ok);
  EXPECT_NE(broken.detail.find("does not load"), std::string::npos) << broken.detail;
  EXPECT_FALSE(check_map_file(dir.path() / "missing.ot", tree).ok);
}

TEST(StressChecksTest, EveryRejectionMustBeExplainedByAnInjectedFault) {
  const FaultPlan plan(parse_fault_list("bad_pose,duplicate,nan_depth"), {0.1, 0.25, 10.0, 0}, 1);
  FaultCounts injected;
  injected.add(FaultKind::kBadPose, 3);
  injected.add(FaultKind::kDuplicate, 2);
  injected.add(FaultKind::kNanDepth, 4);  // survived: no rejection expected
  FrameCounts c;
  c.captured = 100;
  c.rejected[{"capture", "bad_pose"}] = 3;
  c.rejected[{"capture", "stale_stamp"}] = 2;
  Invariant i = check_fault_rejections(plan, injected, c);
  EXPECT_TRUE(i.ok) << i.detail;
  EXPECT_DOUBLE_EQ(i.value, 5.0);
  EXPECT_DOUBLE_EQ(i.bound, 5.0);
  // One bad pose frame short: only fine when a frame was lost to a drop or the stop.
  c.rejected[{"capture", "bad_pose"}] = 2;
  EXPECT_FALSE(check_fault_rejections(plan, injected, c).ok);
  c.in_flight_at_stop = 1;
  EXPECT_TRUE(check_fault_rejections(plan, injected, c).ok);
  // More than injected, or a reason no fault explains, never is.
  c.rejected[{"capture", "bad_pose"}] = 4;
  EXPECT_FALSE(check_fault_rejections(plan, injected, c).ok);
  c.rejected[{"capture", "bad_pose"}] = 3;
  c.rejected[{"fusion", "bad_origin"}] = 1;
  i = check_fault_rejections(plan, injected, c);
  EXPECT_FALSE(i.ok);
  EXPECT_NE(i.detail.find("fusion/bad_origin: 1 rejected, no injected fault explains it"),
            std::string::npos)
      << i.detail;
}

StressConfig read(const std::string& yaml) {
  const ConfigDocument doc = ConfigDocument::from_string(yaml, "stress.yaml");
  return StressConfig::from_config(doc.reader());
}

TEST(StressConfigTest, ReadsEveryKeyAndDefaultsTheRest) {
  const StressConfig d = read("{}");
  EXPECT_EQ(d.bounds.watchdog_ms, 1000);
  EXPECT_DOUBLE_EQ(d.faults.probability, 0.02);
  const StressConfig c = read(
      "stress:\n  watchdog_ms: 300\n  memory_growth_mib: 0.5\n  warmup_s: 0\n"
      "  faults: {probability: 0.5, stall_ms: 900}\n");
  EXPECT_EQ(c.bounds.watchdog_ms, 300);
  EXPECT_DOUBLE_EQ(c.bounds.memory_growth_mib, 0.5);
  EXPECT_DOUBLE_EQ(c.bounds.warmup_s, 0.0);
  EXPECT_DOUBLE_EQ(c.faults.probability, 0.5);
  EXPECT_EQ(c.faults.stall_ms, 900);
  EXPECT_EQ(c.bounds.stop_latency_ms, 1000);
}

TEST(StressConfigTest, UnknownKeysAndBadValuesNameTheKey) {
  const auto message = [](const std::string& yaml) {
    try {
      (void)read(yaml);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("stress:\n  watchdog: 3\n").find("stress.watchdog"), std::string::npos);
  EXPECT_NE(message("stress:\n  faults: {stall: 3}\n").find("stress.faults.stall"),
            std::string::npos);
  EXPECT_NE(message("stress:\n  watchdog_ms: 0\n").find("stress.watchdog_ms"), std::string::npos);
  EXPECT_NE(message("stress:\n  faults: {probability: 2}\n").find("stress.faults.probability"),
            std::string::npos)
      << message("stress:\n  faults: {probability: 2}\n");
}

TEST(StressConfigTest, TheShippedFileLoads) {
  const ConfigDocument doc =
      ConfigDocument::load(std::filesystem::path(SEMEX_SOURCE_DIR) / "config" / "stress.yaml");
  const ConfigReader root = doc.reader();
  const StressConfig c = StressConfig::from_config(root);
  root.finish();
  EXPECT_EQ(c.bounds.sample_period_ms, 50);
  EXPECT_EQ(c.faults.stall_ms, 200);
}

}  // namespace
}  // namespace semex::pipeline
