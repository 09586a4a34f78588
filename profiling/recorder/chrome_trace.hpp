#pragma once
// A Chrome trace-event file (docs/architecture.md, Profiling) that opens in Perfetto
// (ui.perfetto.dev) or chrome://tracing: {"traceEvents": [...], "displayTimeUnit": "ms",
// "otherData": {...}}. Every slice is a complete event {"name", "cat", "ph": "X", "ts", "dur",
// "pid", "tid", "args"} with ts and dur in microseconds (fractional, so nanosecond stamps keep
// their precision) since the trace's origin. Each stage is one thread (tid = stage index + 1, named
// by "ph": "M" thread_name metadata and ordered by thread_sort_index), so Perfetto shows one track
// per stage in pipeline order; add_track() adds more (a lock, a queue).
//
// Thread safe. Bounded memory: at most max_events slices are kept, the first ones of the
// run; later ones are counted (otherData.dropped_events) and not stored, so a long run
// still yields a trace of its start rather than an unbounded buffer. A slice is ~80 bytes
// in memory and ~170 bytes of JSON.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <mutex>
#include <string>
#include <vector>

#include "semex/core/frame.hpp"

namespace semex::profiling {

struct TraceEvent {
  std::string name;
  std::string category;
  int tid = 0;
  std::int64_t start_ns = 0;     // steady clock
  std::int64_t duration_ns = 0;  // >= 0
  std::int64_t frame_id = -1;    // args.frame when >= 0
  std::int64_t wait_ns = -1;     // args.queue_wait_us when >= 0
};

class ChromeTrace {
 public:
  // 200 000 slices (~16 MiB, ~34 MB of JSON): 11 minutes of five stages at 30 Hz.
  static constexpr std::size_t kDefaultMaxEvents = 200000;

  // origin_ns: the steady-clock time that becomes ts = 0 (the run's start).
  explicit ChromeTrace(std::int64_t origin_ns, std::size_t max_events = kDefaultMaxEvents);
  ChromeTrace(const ChromeTrace&) = delete;
  ChromeTrace& operator=(const ChromeTrace&) = delete;

  [[nodiscard]] static constexpr int stage_tid(Stage stage) { return static_cast<int>(stage) + 1; }
  // A further named track; returns its tid (after the stage tracks).
  [[nodiscard]] int add_track(std::string name);

  // A complete ("X") slice. Returns false when the cap was reached and it was not stored.
  bool add_complete(TraceEvent event);
  // The stage's service slice of one frame, from its stamps: named after the stage, category
  // "stage", on the stage's track, args {frame, queue_wait_us (when enqueued is set)}.
  // Nothing is recorded (returns false) when started or finished is 0.
  bool add_stage(Stage stage, std::uint64_t frame_id, const StageStamps& stamps);

  [[nodiscard]] std::size_t event_count() const;
  [[nodiscard]] std::uint64_t dropped_events() const;
  [[nodiscard]] std::int64_t origin_ns() const { return origin_ns_; }

  // The whole trace as JSON text (metadata first, then slices in the order added).
  [[nodiscard]] std::string to_string() const;
  // Writes to_string() atomically (semex::write_file_atomically); throws IoError.
  void write(const std::filesystem::path& file) const;

 private:
  std::int64_t origin_ns_;
  std::size_t max_events_;
  mutable std::mutex mutex_;
  std::vector<std::string> track_names_;  // index = tid - 1
  std::vector<TraceEvent> events_;
  std::uint64_t dropped_ = 0;
};

}  // namespace semex::profiling
