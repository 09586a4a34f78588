#include "pipeline/faults/fault_plan.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "semex/core/seed_hash.hpp"
#include "semex/core/text_trim.hpp"

namespace semex::pipeline {
namespace {

// Distinct streams for the schedule and for the faults' own draws on one frame.
constexpr std::uint64_t kScheduleStream = 0x5C4ED01Eull;
constexpr std::uint64_t kParameterStream = 0xFA017ull;

}  // namespace

void FaultOptions::validate() const {
  check_field(std::isfinite(probability) && probability > 0.0 && probability <= 1.0, "probability",
              "must be in (0, 1]");
  check_field(std::isfinite(patch_fraction) && patch_fraction > 0.0 && patch_fraction <= 1.0,
              "patch_fraction", "must be in (0, 1]");
  check_field(std::isfinite(pose_jump_m) && pose_jump_m > 0.0 && pose_jump_m <= 1e4, "pose_jump_m",
              "must be in (0, 10000] metres");
  check_field(stall_ms >= 0 && stall_ms <= 60000, "stall_ms", "must be in [0, 60000] ms");
}

std::vector<FaultKind> parse_fault_list(std::string_view list) {
  const std::string_view all = trim_whitespace(list);
  if (all == "all") return {kAllFaultKinds.begin(), kAllFaultKinds.end()};
  if (all.empty()) {
    throw FaultListError("--faults: empty list (give 'all' or a comma list of " + fault_names() +
                         ")");
  }
  std::vector<FaultKind> kinds;
  std::size_t begin = 0;
  while (begin <= list.size()) {
    const std::size_t comma = std::min(list.find(',', begin), list.size());
    const std::string_view word = trim_whitespace(list.substr(begin, comma - begin));
    if (word.empty()) {
      throw FaultListError("--faults '" + std::string(list) + "': empty item");
    }
    const auto kind = fault_from_string(word);
    if (!kind) {
      throw FaultListError("--faults: unknown fault '" + std::string(word) + "' (expected all or " +
                           fault_names() + ")");
    }
    if (std::find(kinds.begin(), kinds.end(), *kind) == kinds.end()) kinds.push_back(*kind);
    begin = comma + 1;
  }
  return kinds;
}

FaultPlan::FaultPlan(std::vector<FaultKind> enabled, FaultOptions options, std::uint64_t seed)
    : options_(options), seed_(seed) {
  options_.validate();
  // In kAllFaultKinds order, each once: the schedule does not depend on how the list was
  // written.
  for (const FaultKind k : kAllFaultKinds) {
    if (std::find(enabled.begin(), enabled.end(), k) != enabled.end()) enabled_.push_back(k);
  }
  const double total = options_.probability * static_cast<double>(enabled_.size());
  check_field(total <= 1.0 + 1e-12, "probability",
              "times the " + std::to_string(enabled_.size()) +
                  " faults enabled must be at most 1 (a frame carries one fault at most), got " +
                  std::to_string(total));
}

bool FaultPlan::enabled(FaultKind kind) const {
  return std::find(enabled_.begin(), enabled_.end(), kind) != enabled_.end();
}

std::optional<FaultKind> FaultPlan::fault_for(std::uint64_t frame_id) const {
  if (enabled_.empty()) return std::nullopt;
  std::mt19937_64 rng(frame_noise_seed(seed_ ^ kScheduleStream, frame_id));
  const double u = std::uniform_real_distribution<double>(0.0, 1.0)(rng);
  // Fault i owns [i p, (i + 1) p) of the unit interval.
  const auto slot = static_cast<std::size_t>(u / options_.probability);
  if (slot >= enabled_.size()) return std::nullopt;
  return enabled_[slot];
}

std::mt19937_64 FaultPlan::rng_for(std::uint64_t frame_id) const {
  return std::mt19937_64(frame_noise_seed(seed_ ^ kParameterStream, frame_id));
}

void FaultCounts::add(FaultKind kind, std::uint64_t n) {
  counts_[static_cast<std::size_t>(kind)].fetch_add(n, std::memory_order_relaxed);
}

std::uint64_t FaultCounts::get(FaultKind kind) const {
  return counts_[static_cast<std::size_t>(kind)].load(std::memory_order_relaxed);
}

std::uint64_t FaultCounts::total() const {
  std::uint64_t t = 0;
  for (const FaultKind k : kAllFaultKinds) t += get(k);
  return t;
}

nlohmann::json FaultCounts::to_json() const {
  nlohmann::json j = nlohmann::json::object();
  for (const FaultKind k : kAllFaultKinds) j[std::string(to_string(k))] = get(k);
  return j;
}

}  // namespace semex::pipeline
