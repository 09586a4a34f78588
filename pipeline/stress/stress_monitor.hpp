#pragma once
// The stress run's watchdog (docs/architecture.md, Faults and stress): a thread that samples every
// bounds.sample_period_ms and checks, while the pipeline runs,
//   queue_depth     every queue's depth and high-water mark at most its capacity
//   memory_growth   resident memory (/proc/self/statm) after the warm-up at most
//                   bounds.memory_growth_mib above its first sample after warmup_s
//   stage_silence   no stage silent (no after_stage call) for longer than bounds.watchdog_ms
//                   while it has frames to work on
// Each check ends as an Invariant {name, ok, value, bound, detail}.
//
// "Has frames to work on": capture always, until the stop request (the source is to keep
// delivering); a later stage when its upstream forwarded more frames than it finished
// (after_stage with any outcome). A stage's silence runs from the later of its last
// after_stage call and the moment it last got work while idle; it is measured at every
// after_stage call and every sample, so a stage that never comes back is caught too. Under
// the `latest` policy superseded frames never reach their stage, so they count as work
// until the stage's next frame; the stage keeps working while frames come, so this only
// matters once capture has stopped.
//
// Clock and memory reader are injectable so tests drive it without the thread.

#include <array>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "pipeline/staged_pipeline.hpp"
#include "pipeline/stress/stress_config.hpp"

namespace semex::pipeline {

struct Invariant {
  std::string name;
  bool ok = false;
  double value = 0.0;
  double bound = 0.0;
  std::string detail;
};

void to_json(nlohmann::json& j, const Invariant& i);

struct QueueSample {
  std::string name;
  std::size_t depth = 0;
  std::size_t high_water = 0;
  std::size_t capacity = 0;
};

// Resident set size of this process in bytes (/proc/self/statm); 0 when unreadable.
[[nodiscard]] std::uint64_t resident_bytes();

class StressMonitor {
 public:
  using Clock = std::chrono::steady_clock;
  using QueueProbe = std::function<std::vector<QueueSample>()>;
  using MemoryProbe = std::function<std::uint64_t()>;

  // Throws InvalidField for bad bounds. `queues` may be empty (no queue check: the
  // invariant then fails, saying so).
  StressMonitor(StressBounds bounds, QueueProbe queues, MemoryProbe memory = resident_bytes);
  ~StressMonitor();
  StressMonitor(const StressMonitor&) = delete;
  StressMonitor& operator=(const StressMonitor&) = delete;

  // Starts the clock (and, with_thread, the sampling thread). Once.
  void start(bool with_thread = true, Clock::time_point now = Clock::now());
  // Ends the sampling thread (joins); idempotent. Takes one last sample.
  void stop();

  // From the after_stage hooks (any thread).
  void on_after_stage(Stage stage, FrameOutcome outcome, Clock::time_point now = Clock::now());
  // The run is stopping: silence is not measured from here on.
  void on_stop_requested(Clock::time_point now = Clock::now());
  // One sample (the thread calls it; tests may too).
  void sample(Clock::time_point now = Clock::now());

  // queue_depth, memory_growth, stage_silence (as of now).
  [[nodiscard]] std::vector<Invariant> invariants() const;
  // {"samples", "memory": {...}, "stages": {name: {...}}, "queues": {name: {...}}}
  [[nodiscard]] nlohmann::json to_json() const;

 private:
  static constexpr int kStages = 4;  // capture .. fusion
  struct StageState {
    std::uint64_t forwarded = 0;
    std::uint64_t finished = 0;
    Clock::time_point last_activity{};
    Clock::time_point work_since{};  // when it last got work while idle
    double max_silence_ms = 0.0;
  };
  struct QueueState {
    std::size_t capacity = 0;
    std::size_t max_depth = 0;
    std::size_t max_high_water = 0;
  };

  [[nodiscard]] bool has_work(int s) const;            // under mutex_
  void measure_silence(int s, Clock::time_point now);  // under mutex_
  void run_thread();

  StressBounds bounds_;
  QueueProbe queue_probe_;
  MemoryProbe memory_probe_;

  mutable std::mutex mutex_;
  bool started_ = false;
  Clock::time_point start_{};
  std::optional<Clock::time_point> stop_requested_;
  std::array<StageState, kStages> stages_{};
  std::vector<std::pair<std::string, QueueState>> queues_;
  std::uint64_t samples_ = 0;
  std::uint64_t memory_first_ = 0;
  std::optional<std::uint64_t> memory_baseline_;
  std::uint64_t memory_peak_ = 0;

  std::mutex thread_mutex_;
  std::condition_variable thread_cv_;
  bool thread_stop_ = false;
  std::thread thread_;
};

}  // namespace semex::pipeline
