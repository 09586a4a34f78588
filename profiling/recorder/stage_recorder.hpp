#pragma once
// The pipeline's latency recorder (docs/architecture.md, Profiling). Per stage: service time
// (started -> finished), queue wait (enqueued -> started) and deadline misses (service time above
// the stage's budget); end to end: capture -> map updated (fusion finished) and capture -> plan
// (planning finished), both from the capture stage's start; per queue: depth over time.
//
// Thread safe: every stage thread records into it at once (one lock per stage, one for the
// end-to-end pair, one for the queue series, so stages do not wait on each other).
//
// Bounded memory: each latency histogram keeps at most limits.max_latency_samples samples
// (then a uniform reservoir, see latency_histogram.hpp). Each queue's depth series keeps at
// most limits.max_depth_samples points: when full, every other point is dropped and from then
// on only every 2nd (then 4th, 8th, ...) sample is kept, so the series always spans the whole
// run at an even stride. The maximum and mean depth stay exact over every sample. The
// end-to-end latency series (capture -> map, capture -> plan, one point per frame: capture
// time, latency) are bounded the same way, by max_depth_samples.
//
// Per stage the service time is also counted into fixed log-spaced bins (exact counts over
// every sample, never sampled): the histogram the profile plots.
//
// Named latencies: any other duration the caller wants summarised (map lock wait and hold,
// parts of planning), one histogram per name, bounded like the stages' histograms.

#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "profiling/recorder/latency_histogram.hpp"
#include "semex/core/frame.hpp"

namespace semex::profiling {

// steady_clock now in nanoseconds, the time base of every stamp (docs/architecture.md,
// Conventions).
[[nodiscard]] inline std::int64_t steady_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

struct RecorderLimits {
  std::size_t max_latency_samples = LatencyHistogram::kDefaultMaxSamples;  // >= 1
  // Per queue; >= 2. 4096 points of (time, depth) are 64 KiB and plot legibly.
  std::size_t max_depth_samples = 4096;
};

struct DepthSample {
  std::int64_t t_ns = 0;  // steady clock
  std::size_t depth = 0;
};

// Fixed latency bins: bin 0 is [0, 1 us) (and anything negative), bins 1..160 split
// [1 us, 100 s) into 20 log-spaced bins per decade (each about 12 % wide), bin 161 is
// [100 s, inf). The edges are whole nanoseconds: kLatencyBinEdgesNs[i] is the lower edge of
// bin i + 1, so bin i spans [latency_bin_lower_ns(i), latency_bin_upper_ns(i)).
inline constexpr int kLatencyBinsPerDecade = 20;
inline constexpr std::size_t kLatencyBinCount = 8 * kLatencyBinsPerDecade + 2;
// The bin of a latency of `ns`.
[[nodiscard]] std::size_t latency_bin(std::int64_t ns);
// Lower edge of bin i (0 for bin 0) and upper edge (INT64_MAX for the last bin), in ns.
// Throws semex::Error for i >= kLatencyBinCount.
[[nodiscard]] std::int64_t latency_bin_lower_ns(std::size_t i);
[[nodiscard]] std::int64_t latency_bin_upper_ns(std::size_t i);

struct LatencyBins {
  std::vector<std::uint64_t> counts = std::vector<std::uint64_t>(kLatencyBinCount, 0);
  void add(std::int64_t ns) { ++counts[latency_bin(ns)]; }
  [[nodiscard]] std::uint64_t total() const;
};

struct StageReport {
  std::string name;
  std::int64_t budget_ns = 0;
  LatencySummary service;
  LatencySummary queue_wait;
  std::uint64_t deadline_misses = 0;
  LatencyBins service_bins;  // exact counts of every service time recorded
};

// One frame's end-to-end latency, at the time its capture started (steady clock).
struct LatencySample {
  std::int64_t t_ns = 0;
  std::int64_t latency_ns = 0;
};

struct LatencySeriesReport {
  std::uint64_t recorded = 0;         // samples recorded (all of them, kept or not)
  std::uint64_t stride = 1;           // the series keeps every stride-th recorded sample
  std::vector<LatencySample> series;  // in the order recorded
};

struct QueueDepthReport {
  std::string name;
  std::uint64_t recorded = 0;  // samples recorded (all of them, kept or not)
  std::size_t max_depth = 0;   // exact
  double mean_depth = 0.0;     // exact
  std::uint64_t stride = 1;    // the series keeps every stride-th recorded sample
  std::vector<DepthSample> series;
};

struct RecorderReport {
  std::array<StageReport, kStageCount> stages;
  LatencySummary capture_to_map;
  LatencySummary capture_to_plan;
  std::vector<QueueDepthReport> queues;  // by name
  LatencySeriesReport capture_to_map_series;
  LatencySeriesReport capture_to_plan_series;
  std::map<std::string, LatencySummary> latencies;  // record_latency's, by name
};

// {"stages": {name: {"budget_ms", "service", "queue_wait", "deadline_misses",
//                    "service_bins": {"lower_ms": [...], "upper_ms": [...], "counts": [...]}}},
//  "end_to_end": {"capture_to_map", "capture_to_plan"},
//  "end_to_end_series": {"capture_to_map", "capture_to_plan":
//                        {"recorded", "stride", "series": [[t_ms, latency_ms], ...]}},
//  "latencies": {name: summary},
//  "queues": {name: {"recorded", "max_depth", "mean_depth", "stride",
//                    "series": [[t_ms, depth], ...]}}}
// service_bins lists the bins from the first to the last non-empty one (none when empty);
// the last bin's upper_ms is null. Series times are milliseconds since `origin_ns` (the
// run's start).
[[nodiscard]] nlohmann::json to_json(const RecorderReport& report, std::int64_t origin_ns);

class StageRecorder {
 public:
  // budgets: each stage's deadline (> 0). Throws semex::Error for bad budgets or limits.
  explicit StageRecorder(const std::array<std::chrono::nanoseconds, kStageCount>& budgets,
                         RecorderLimits limits = {});
  StageRecorder(const StageRecorder&) = delete;
  StageRecorder& operator=(const StageRecorder&) = delete;

  // One stage's pass over a frame, from its stamps: service time when started and finished
  // are set (non-zero), queue wait when enqueued and started are (capture has no queue).
  void record_stage(Stage stage, const StageStamps& stamps);
  void record_service(Stage stage, std::chrono::nanoseconds service);
  void record_queue_wait(Stage stage, std::chrono::nanoseconds wait);

  // End to end from the frame's stamps: capture started -> fusion finished, and capture
  // started -> planning finished. Each is skipped when one of its stamps is not set.
  // Each also adds a point (capture start, latency) to its series.
  void record_end_to_end(const Frame& frame);
  // Without a capture time the series point is placed at now - latency (the latency is taken
  // to end now); with one, at capture_ns (steady clock).
  void record_capture_to_map(std::chrono::nanoseconds latency);
  void record_capture_to_plan(std::chrono::nanoseconds latency);
  void record_capture_to_map(std::int64_t capture_ns, std::chrono::nanoseconds latency);
  void record_capture_to_plan(std::int64_t capture_ns, std::chrono::nanoseconds latency);

  // A named latency (e.g. "map_lock_wait"), summarised per name in the report.
  void record_latency(std::string_view name, std::chrono::nanoseconds latency);

  // The depth of queue `queue` at steady-clock time t_ns.
  void record_queue_depth(std::string_view queue, std::int64_t t_ns, std::size_t depth);

  [[nodiscard]] std::uint64_t deadline_misses(Stage stage) const;
  [[nodiscard]] std::chrono::nanoseconds budget(Stage stage) const;
  // Sorts copies of every histogram: for the end of a run or a periodic report.
  [[nodiscard]] RecorderReport report() const;

 private:
  struct StageData {
    mutable std::mutex mutex;
    LatencyHistogram service;
    LatencyHistogram queue_wait;
    std::uint64_t misses = 0;
    std::int64_t budget_ns = 0;
    LatencyBins service_bins;
    StageData(std::size_t max_samples, std::int64_t budget);
  };
  struct DepthSeries {
    std::uint64_t recorded = 0;
    std::size_t max_depth = 0;
    long double depth_sum = 0.0L;
    std::uint64_t stride = 1;
    std::vector<DepthSample> series;
  };

  struct LatencySeries {
    std::uint64_t recorded = 0;
    std::uint64_t stride = 1;
    std::vector<LatencySample> series;
  };

  [[nodiscard]] StageData& data(Stage stage) const;
  void add_service(StageData& d, std::int64_t service_ns);  // d.mutex held
  void add_end_to_end(LatencyHistogram& histogram, LatencySeries& series, std::int64_t t_ns,
                      std::int64_t latency_ns);  // end_to_end_mutex_ held

  RecorderLimits limits_;
  std::array<std::unique_ptr<StageData>, kStageCount> stages_;
  mutable std::mutex end_to_end_mutex_;
  LatencyHistogram capture_to_map_;
  LatencyHistogram capture_to_plan_;
  LatencySeries capture_to_map_series_;
  LatencySeries capture_to_plan_series_;
  mutable std::mutex queues_mutex_;
  std::map<std::string, DepthSeries, std::less<>> queues_;
  mutable std::mutex latencies_mutex_;
  std::map<std::string, LatencyHistogram, std::less<>> latencies_;
};

}  // namespace semex::profiling
