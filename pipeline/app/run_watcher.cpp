#include "pipeline/app/run_watcher.hpp"

#include <spdlog/spdlog.h>

#include <utility>

namespace semex::app {
namespace {

using Clock = std::chrono::steady_clock;
// How often the stop flag is polled: a stop takes effect within this.
constexpr std::chrono::milliseconds kPoll{20};
constexpr std::chrono::seconds kProgressEvery{10};

}  // namespace

RunWatcher::RunWatcher(WatchedRun run, const StopSignal& stop)
    : run_(std::move(run)), stop_(stop), thread_([this] { watch(); }) {}

RunWatcher::~RunWatcher() { finish(); }

void RunWatcher::finish() {
  {
    const std::lock_guard lock(mutex_);
    done_ = true;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void RunWatcher::watch() {
  const auto t0 = Clock::now();
  auto last_log = t0;
  auto last_periodic = t0;
  std::unique_lock lock(mutex_);
  while (!cv_.wait_for(lock, kPoll, [this] { return done_; })) {
    if (stop_.requested()) {
      finish_then_stop(lock);
      return;
    }
    const auto now = Clock::now();
    if (now - last_log >= kProgressEvery) {
      last_log = now;
      spdlog::info("{:.0f} s: {}", std::chrono::duration<double>(now - t0).count(),
                   run_.progress());
    }
    if (run_.periodic && run_.period_s > 0.0 &&
        std::chrono::duration<double>(now - last_periodic).count() >= run_.period_s) {
      last_periodic = now;
      lock.unlock();
      run_.periodic();
      lock.lock();
    }
  }
}

void RunWatcher::finish_then_stop(std::unique_lock<std::mutex>& lock) {
  // What the source delivered is still fused (nothing is lost), for at most stop_timeout;
  // then the stages stop where they are.
  const auto drain = run_.stop_timeout();
  spdlog::warn("stop requested: {} (at most {} ms), then {}", run_.finishing,
               std::chrono::duration_cast<std::chrono::milliseconds>(drain).count(), run_.then);
  run_.request_finish();
  if (!cv_.wait_for(lock, drain, [this] { return done_; })) {
    spdlog::warn("the frames in the pipeline took longer than stop_timeout_ms: stopping it");
    run_.request_stop();
  }
}

}  // namespace semex::app
