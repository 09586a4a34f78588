#pragma once
// The stop watcher of an open-loop StagedPipeline run (`semex map`, `semex profile
// --sequence`).

#include <spdlog/spdlog.h>

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "pipeline/app/stop_signal.hpp"
#include "pipeline/staged_pipeline.hpp"

namespace semex::app {

// The companion thread of the run: turns a stop signal into StagedPipeline::request_finish,
// and into request_stop when the drain takes longer than stop_timeout (the signal handler may
// only set a flag, so this thread polls it every 20 ms), and logs
// progress every 10 s. Works for both modes: the sequential run checks the pipeline's stop
// flag between frames. Joined by finish() or the destructor.
class StopWatcher {
 public:
  StopWatcher(pipeline::StagedPipeline& pipeline, const StopSignal& stop,
              std::optional<std::size_t> total)
      : pipeline_(pipeline), stop_(stop), total_(total), thread_([this] { watch(); }) {}
  ~StopWatcher() { finish(); }
  StopWatcher(const StopWatcher&) = delete;
  StopWatcher& operator=(const StopWatcher&) = delete;

  void finish() {
    {
      const std::lock_guard lock(mutex_);
      done_ = true;
    }
    cv_.notify_all();
    if (thread_.joinable()) thread_.join();
  }

 private:
  void watch() {
    constexpr std::chrono::milliseconds kPoll{20};
    const auto t0 = std::chrono::steady_clock::now();
    auto last_log = t0;
    std::unique_lock lock(mutex_);
    while (!cv_.wait_for(lock, kPoll, [this] { return done_; })) {
      if (stop_.requested()) {
        // The source stops and the frames it delivered are still fused (nothing is lost), for
        // at most the pipeline's stop_timeout; then the stages stop where they are.
        const auto drain = pipeline_.config().stop_timeout();
        spdlog::warn(
            "stop requested: fusing the frames read so far (at most {} ms), then "
            "writing the map",
            std::chrono::duration_cast<std::chrono::milliseconds>(drain).count());
        pipeline_.request_finish();
        if (!cv_.wait_for(lock, drain, [this] { return done_; })) {
          spdlog::warn("the frames in the pipeline took longer than stop_timeout_ms: stopping it");
          pipeline_.request_stop();
        }
        return;
      }
      const auto now = std::chrono::steady_clock::now();
      if (now - last_log >= std::chrono::seconds(10)) {
        last_log = now;
        const pipeline::FrameCounts c = pipeline_.accounting().counts();
        spdlog::info("{:.0f} s: {} of {} frames captured, {} fused, {} dropped, {} rejected",
                     std::chrono::duration<double>(now - t0).count(), c.captured,
                     total_ ? std::to_string(*total_) : std::string("?"), c.completed,
                     c.dropped_total(), c.rejected_total());
      }
    }
  }

  pipeline::StagedPipeline& pipeline_;
  const StopSignal& stop_;
  std::optional<std::size_t> total_;
  std::mutex mutex_;
  std::condition_variable cv_;
  bool done_ = false;
  std::thread thread_;  // last: starts once the rest is set
};

}  // namespace semex::app
