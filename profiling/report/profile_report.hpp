#pragma once
// The report of `semex profile` (docs/architecture.md, Profiling): profile.json, profile.md and PNG
// plots from a run's recorder report and frame accounting, given as plain data (this library does
// not depend on pipeline/).
//
// profile.json:
//   {"stages": {name: {"count", "p50_ms", "p95_ms", "p99_ms", "max_ms" (service time),
//                      "queue_wait_p99_ms", "dropped", "deadline_misses", "budget_ms",
//                      "cpu_s", "cpu_share"}},
//    "end_to_end": {"capture_to_map", "capture_to_plan":
//                   {"count", "p50_ms", "p95_ms", "p99_ms", "max_ms"}},
//    "frames": {"captured", "completed", "dropped", "rejected", "in_flight",
//               "rate_hz_requested", "rate_hz_achieved", "accounting_holds"},
//    "duration_s", "segmentation_backend",
//    "paper": {"mapping": {...}, "planning": {...}},
//    "latencies": {name: {"count", "p50_ms", "p95_ms", "p99_ms", "max_ms"}},
//    "queues": {name: {"recorded", "max_depth", "mean_depth"}},
//    "thread_cpu_s": {name: seconds}, "process_cpu_s" (when given),
//    "machine_load": {"wall_s", "cpus", "steal_share", "busy_share", "own_share",
//                     "others_share", "idle_share"} or null (machine_load.hpp),
//    "targets": [{"name", "requirement", "measured", "met"}],
//    ...every key of `extra`}
// A figure with no samples (a percentile, a rate over no time, a ratio to nothing) is null,
// never NaN. cpu_s is null where the thread's CPU time is unknown; cpu_share is cpu_s over
// the run's duration_s (1.0 = one core all the time).

#include <cstdint>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "profiling/recorder/machine_load.hpp"
#include "profiling/recorder/stage_recorder.hpp"

namespace semex::profiling {

// The paper's per-iteration figures (mapping, planning), which the report compares against.
inline constexpr double kPaperMappingMs = 170.2;
inline constexpr double kPaperPlanningMs = 101.5;

// The size of every plot write_profile_plots writes.
inline constexpr int kProfilePlotWidth = 960;
inline constexpr int kProfilePlotHeight = 540;

struct ProfileInputs {  // all plain data
  // Stages are named by their position (kStageNames), whatever StageReport::name says.
  RecorderReport recorder;
  std::int64_t origin_ns = 0;  // steady clock at the run's start: series times count from it
  // Frame accounting totals.
  std::uint64_t captured = 0, completed = 0, dropped = 0, rejected = 0, in_flight = 0;
  // Stage name -> frames dropped on its input edge. Names must be stage names.
  std::map<std::string, std::uint64_t> dropped_by_stage;
  double rate_hz_requested = 0.0, rate_hz_achieved = 0.0, duration_s = 0.0;
  std::string segmentation_backend;  // "oracle" | "onnx"
  // Thread name -> CPU seconds (stage names for the stage threads; other threads may be
  // listed too); empty if unknown.
  std::map<std::string, double> thread_cpu_s;
  // Merged into profile.json at the top level (map lock report, config, ...): an object or
  // null; its keys must not be ones the report writes itself.
  nlohmann::json extra;
  std::optional<double> process_cpu_s;  // the whole process, when known
  // The machine over the run (steal, other processes), when /proc/stat could be read; else
  // why not (MachineLoadMeter::reason).
  std::optional<MachineLoad> machine_load;
  std::string machine_load_unknown_because;
};

// One of the profile's latency targets, judged for this run.
struct TargetCheck {
  std::string name;         // e.g. "oracle: capture->map p99"
  std::string requirement;  // e.g. "<= 50 ms"
  std::string measured;     // e.g. "42.10 ms", "no samples"
  bool met = false;         // false when there is nothing to measure
};

// The latency targets that apply to this run's backend:
//  - oracle: a 30 Hz request for >= 60 s (the target's conditions; 1 % slack on the
//    duration), no dropped frames, achieved rate >= 99 % of the request, capture->map
//    p99 <= 50 ms;
//  - onnx: a 10 Hz request for >= 60 s, no dropped frames, capture->map p99 <= 100 ms;
//  - every backend: fusion service p99 <= 10 ms, planning service p99 <= 30 ms.
[[nodiscard]] std::vector<TargetCheck> profile_targets(const ProfileInputs& in);

// Throws std::invalid_argument for a dropped_by_stage name that is no stage, a non-object
// `extra`, or an `extra` key the report writes itself.
[[nodiscard]] nlohmann::json profile_json(const ProfileInputs& in);

// Markdown: run summary, tables per stage, end to end, frames, named latencies, queues, the
// paper comparison and the targets, each marked "met" or "not met". Throws as profile_json.
[[nodiscard]] std::string profile_markdown(const ProfileInputs& in);

// Writes into `dir` (created if missing), each kProfilePlotWidth x kProfilePlotHeight, PNG,
// atomically: latency_<stage>.png (a histogram of the stage's service time over the
// recorder's log bins; "no samples" when the stage has none), end_to_end.png (capture->map
// and capture->plan latency over the run), queue_depths.png (one series per queue). Returns
// nothing; throws IoError when a file cannot be written.
void write_profile_plots(const std::filesystem::path& dir, const ProfileInputs& in);

// The file names write_profile_plots writes, in order.
[[nodiscard]] std::vector<std::string> profile_plot_names();

}  // namespace semex::profiling
