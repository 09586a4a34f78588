#pragma once
// Where every captured frame went (docs/architecture.md, Stages and threads): completed, dropped on
// an edge (with the reason), rejected by a stage (bad input, with the reason), or still in flight
// when the pipeline stopped. check() verifies the balance
//   captured == completed + dropped + rejected + in_flight_at_stop
// so a run that loses a frame silently is caught. All calls are thread safe (one mutex: a
// few hundred updates a second do not contend).

#include <cstdint>
#include <map>
#include <mutex>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <string_view>
#include <utility>

namespace semex::pipeline {

// A consistent copy of the counters (taken under the lock).
struct FrameCounts {
  // (edge, reason) -> frames, e.g. ("capture_to_segmentation", "full").
  using DropMap = std::map<std::pair<std::string, std::string>, std::uint64_t>;
  // (stage, reason) -> frames, e.g. ("projection", "probabilities do not sum to 1").
  using RejectMap = std::map<std::pair<std::string, std::string>, std::uint64_t>;

  std::uint64_t captured = 0;
  std::uint64_t completed = 0;
  DropMap dropped;
  RejectMap rejected;
  std::uint64_t in_flight_at_stop = 0;

  [[nodiscard]] std::uint64_t dropped_total() const;
  [[nodiscard]] std::uint64_t rejected_total() const;
  // completed + dropped + rejected + in flight.
  [[nodiscard]] std::uint64_t accounted() const;
};

struct AccountingCheck {
  bool balanced = false;
  // Always the equation with its numbers; on a mismatch, also how many frames are missing
  // or counted twice, e.g. "captured 10 != completed 7 + dropped 1 + rejected 0 + in flight
  // 1 = 9: 1 frame unaccounted for".
  std::string description;
};

class FrameAccounting {
 public:
  void add_captured(std::uint64_t n = 1);
  void add_completed(std::uint64_t n = 1);
  void add_dropped(std::string_view edge, std::string_view reason, std::uint64_t n = 1);
  void add_rejected(std::string_view stage, std::string_view reason, std::uint64_t n = 1);
  void add_in_flight_at_stop(std::uint64_t n = 1);

  [[nodiscard]] FrameCounts counts() const;
  [[nodiscard]] AccountingCheck check() const;
  // {"captured", "completed", "dropped": {edge: {reason: n}}, "dropped_total",
  //  "rejected": {stage: {reason: n}}, "rejected_total", "in_flight_at_stop", "balanced",
  //  "check": description}
  [[nodiscard]] nlohmann::json to_json() const;

 private:
  mutable std::mutex mutex_;
  FrameCounts counts_;
};

// The check of a snapshot (FrameAccounting::check() is this on counts()).
[[nodiscard]] AccountingCheck check_counts(const FrameCounts& counts);

}  // namespace semex::pipeline
