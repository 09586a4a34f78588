#pragma once
// The companion thread of a run in the CLI, shared by the open-loop pipeline (StopWatcher)
// and the threaded mission (MissionWatcher): turns a stop signal into the run's
// request_finish (the source stops and what it delivered is still fused), and into
// request_stop when that takes longer than stop_timeout (the signal handler may only set a
// flag, so this thread polls it every 20 ms); logs progress every 10 s; and, when asked,
// calls a periodic task (a map checkpoint) outside its lock. Joined by finish() or the
// destructor.

#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

#include "pipeline/app/stop_signal.hpp"

namespace semex::app {

// What a watcher does to the run it watches.
struct WatchedRun {
  std::function<void()> request_finish;
  std::function<void()> request_stop;
  std::function<std::chrono::nanoseconds()> stop_timeout;
  // The stop's log line: "stop requested: <finishing> (at most N ms), then <then>".
  std::string finishing;
  std::string then;
  // The progress line's counts, after "<seconds> s: ".
  std::function<std::string()> progress;
  // Called every period_s (> 0) from the watcher's thread, outside its lock; unset: none.
  std::function<void()> periodic;
  double period_s = 0.0;
};

class RunWatcher {
 public:
  // Starts the thread; `stop` must outlive it.
  RunWatcher(WatchedRun run, const StopSignal& stop);
  ~RunWatcher();
  RunWatcher(const RunWatcher&) = delete;
  RunWatcher& operator=(const RunWatcher&) = delete;

  // Ends the thread (idempotent).
  void finish();

 private:
  void watch();
  // After a stop signal: finish the run, stop it when finishing outlasts stop_timeout.
  void finish_then_stop(std::unique_lock<std::mutex>& lock);

  WatchedRun run_;
  const StopSignal& stop_;
  std::mutex mutex_;
  std::condition_variable cv_;
  bool done_ = false;
  std::thread thread_;  // last: starts once the rest is set
};

}  // namespace semex::app
