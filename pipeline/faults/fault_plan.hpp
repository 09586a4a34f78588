#pragma once
// Which faults a stress run injects, how often, and the counters of what was injected.
//
// Each enabled fault has the same probability per frame. The faults of one frame are
// mutually exclusive: frame `id` carries at most one, drawn from a std::mt19937_64 seeded
// with (seed, id) alone, so the schedule is the same whichever thread asks (the source, the
// segmenter decorator, a stage hook) and in whatever order, and each rejected frame has
// exactly one reason to be rejected. Hence probability * (number enabled) <= 1.
//
// --faults syntax: "all", or a comma list of fault names (fault_kind.hpp), e.g.
// "nan_depth,drop"; blanks around names are ignored, an empty item or an unknown name is an
// error naming the word.

#include <array>
#include <atomic>
#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <random>
#include <string_view>
#include <vector>

#include "pipeline/faults/fault_kind.hpp"
#include "semex/core/errors.hpp"

namespace semex::pipeline {

// A --faults list that does not parse (the CLI reports it as a usage error).
class FaultListError : public Error {
 public:
  using Error::Error;
};

// The parameters of the faults (the `stress.faults` section of config/stress.yaml).
struct FaultOptions {
  double probability = 0.02;     // per frame per enabled fault, (0, 1]
  double patch_fraction = 0.25;  // depth patches: side as a fraction of the image side, (0, 1]
  double pose_jump_m = 10.0;     // teleport distance, (0, 1e4] metres
  int stall_ms = 200;            // how long a stalled stage sleeps, [0, 60000]

  void validate() const;  // throws InvalidField naming the field
};

// The faults of "all" or a comma list. Throws FaultListError naming an unknown word (and the
// known ones), or an empty list or item.
[[nodiscard]] std::vector<FaultKind> parse_fault_list(std::string_view list);

class FaultPlan {
 public:
  // Duplicates in `enabled` count once. Throws InvalidField for bad options, or when
  // probability * (number enabled) > 1 ("probability").
  FaultPlan(std::vector<FaultKind> enabled, FaultOptions options, std::uint64_t seed);

  [[nodiscard]] bool enabled(FaultKind kind) const;
  [[nodiscard]] const std::vector<FaultKind>& enabled_faults() const { return enabled_; }
  [[nodiscard]] const FaultOptions& options() const { return options_; }
  [[nodiscard]] std::uint64_t seed() const { return seed_; }

  // The fault frame `frame_id` carries, if any.
  [[nodiscard]] std::optional<FaultKind> fault_for(std::uint64_t frame_id) const;
  // The generator for the fault's own draws on this frame (patch position, ...), seeded with
  // (seed, id): independent of fault_for's draw.
  [[nodiscard]] std::mt19937_64 rng_for(std::uint64_t frame_id) const;

 private:
  std::vector<FaultKind> enabled_;
  FaultOptions options_;
  std::uint64_t seed_;
};

// Injected faults per kind; add() from any thread.
class FaultCounts {
 public:
  void add(FaultKind kind, std::uint64_t n = 1);
  [[nodiscard]] std::uint64_t get(FaultKind kind) const;
  [[nodiscard]] std::uint64_t total() const;
  // {name: n} for every kind.
  [[nodiscard]] nlohmann::json to_json() const;

 private:
  std::array<std::atomic<std::uint64_t>, kFaultKindCount> counts_{};
};

}  // namespace semex::pipeline
