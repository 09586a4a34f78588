#pragma once
// The semantic map as the fusion stage owns it and other threads (the planner) read it
// (docs/architecture.md, Stages and threads): one SemanticOcTree behind a std::shared_mutex. The
// fusion stage writes under the exclusive lock (MapFuser::apply only: prepare() reads nothing of
// the tree, so it runs outside the lock); readers take the shared lock. Every acquisition records
// how long it waited for the lock and how long it held it (exact-percentile histograms, and slices
// on two trace tracks when a ChromeTrace is attached), so lock contention shows in reports.

#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <nlohmann/json_fwd.hpp>
#include <shared_mutex>
#include <type_traits>
#include <utility>

#include "profiling/recorder/chrome_trace.hpp"
#include "profiling/recorder/latency_histogram.hpp"
#include "profiling/recorder/stage_recorder.hpp"
#include "semex/mapping/semantic_octree.hpp"

namespace semex::pipeline {

struct MapLockReport {
  profiling::LatencySummary read_wait;
  profiling::LatencySummary read_hold;
  profiling::LatencySummary write_wait;
  profiling::LatencySummary write_hold;
};

// {"read_wait", "read_hold", "write_wait", "write_hold"}: LatencySummary objects (ms).
void to_json(nlohmann::json& j, const MapLockReport& r);

class SharedMap {
 public:
  // Throws semex::Error for a null tree.
  explicit SharedMap(std::unique_ptr<SemanticOcTree> tree);
  SharedMap(const SharedMap&) = delete;
  SharedMap& operator=(const SharedMap&) = delete;

  // Adds the tracks "map lock: write" and "map lock: read" to `trace`, which must outlive
  // this object; lock slices go there from then on. Call before other threads use the map.
  void attach_trace(profiling::ChromeTrace& trace);

  // Any thread: fn(const SemanticOcTree&) under the shared lock; returns what fn returns.
  template <class Fn>
  decltype(auto) read(Fn&& fn) const {
    const std::int64_t asked = profiling::steady_now_ns();
    const std::shared_lock lock(mutex_);
    const HoldRecorder hold(*this, Access::kRead, asked);
    return std::invoke(std::forward<Fn>(fn), std::as_const(*tree_));
  }

  // The writer (the fusion stage): fn(SemanticOcTree&) under the exclusive lock.
  template <class Fn>
  decltype(auto) write(Fn&& fn) {
    const std::int64_t asked = profiling::steady_now_ns();
    const std::unique_lock lock(mutex_);
    const HoldRecorder hold(*this, Access::kWrite, asked);
    return std::invoke(std::forward<Fn>(fn), *tree_);
  }

  [[nodiscard]] MapLockReport lock_report() const;

 private:
  enum class Access { kRead, kWrite };

  // Records wait (asked -> acquired) and hold (acquired -> its destruction, which precedes
  // the lock's release) even when fn throws.
  class HoldRecorder {
   public:
    HoldRecorder(const SharedMap& map, Access access, std::int64_t asked_ns)
        : map_(map),
          access_(access),
          asked_ns_(asked_ns),
          acquired_ns_(profiling::steady_now_ns()) {}
    ~HoldRecorder() { map_.record(access_, asked_ns_, acquired_ns_, profiling::steady_now_ns()); }
    HoldRecorder(const HoldRecorder&) = delete;
    HoldRecorder& operator=(const HoldRecorder&) = delete;

   private:
    const SharedMap& map_;
    Access access_;
    std::int64_t asked_ns_;
    std::int64_t acquired_ns_;
  };

  void record(Access access, std::int64_t asked_ns, std::int64_t acquired_ns,
              std::int64_t released_ns) const noexcept;

  std::unique_ptr<SemanticOcTree> tree_;
  mutable std::shared_mutex mutex_;
  // The statistics have their own mutex: readers hold mutex_ only shared, so several may
  // record at once.
  mutable std::mutex stats_mutex_;
  mutable profiling::LatencyHistogram read_wait_;
  mutable profiling::LatencyHistogram read_hold_;
  mutable profiling::LatencyHistogram write_wait_;
  mutable profiling::LatencyHistogram write_hold_;
  profiling::ChromeTrace* trace_ = nullptr;  // not owned
  int write_track_ = 0;
  int read_track_ = 0;
};

}  // namespace semex::pipeline
