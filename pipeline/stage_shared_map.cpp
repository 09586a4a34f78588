#include "pipeline/stage_shared_map.hpp"

#include <nlohmann/json.hpp>

#include "semex/core/errors.hpp"

namespace semex::pipeline {

void to_json(nlohmann::json& j, const MapLockReport& r) {
  j = nlohmann::json{{"read_wait", r.read_wait},
                     {"read_hold", r.read_hold},
                     {"write_wait", r.write_wait},
                     {"write_hold", r.write_hold}};
}

SharedMap::SharedMap(std::unique_ptr<SemanticOcTree> tree) : tree_(std::move(tree)) {
  if (!tree_) throw Error("SharedMap: no tree given");
}

void SharedMap::attach_trace(profiling::ChromeTrace& trace) {
  trace_ = &trace;
  write_track_ = trace.add_track("map lock: write");
  read_track_ = trace.add_track("map lock: read");
}

void SharedMap::record(Access access, std::int64_t asked_ns, std::int64_t acquired_ns,
                       std::int64_t released_ns) const noexcept {
  const bool reading = access == Access::kRead;
  try {
    {
      const std::lock_guard lock(stats_mutex_);
      (reading ? read_wait_ : write_wait_).add(acquired_ns - asked_ns);
      (reading ? read_hold_ : write_hold_).add(released_ns - acquired_ns);
    }
    if (trace_ != nullptr) {
      const int tid = reading ? read_track_ : write_track_;
      // Zero-length waits are left out: they are the common case and would only clutter.
      if (acquired_ns > asked_ns) {
        (void)trace_->add_complete({reading ? "read wait" : "write wait", "lock", tid, asked_ns,
                                    acquired_ns - asked_ns, -1, -1});
      }
      (void)trace_->add_complete({reading ? "read hold" : "write hold", "lock", tid, acquired_ns,
                                  released_ns - acquired_ns, -1, -1});
    }
  } catch (...) {
    // Profiling must never turn a map access into a failure (this runs in a destructor);
    // the only possible failure is an allocation, and then the sample is lost.
  }
}

MapLockReport SharedMap::lock_report() const {
  const std::lock_guard lock(stats_mutex_);
  return {read_wait_.summary(), read_hold_.summary(), write_wait_.summary(), write_hold_.summary()};
}

}  // namespace semex::pipeline
