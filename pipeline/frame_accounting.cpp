#include "pipeline/frame_accounting.hpp"

#include <nlohmann/json.hpp>

namespace semex::pipeline {
namespace {

template <class Map>
std::uint64_t total(const Map& m) {
  std::uint64_t sum = 0;
  for (const auto& [key, n] : m) sum += n;
  return sum;
}

template <class Map>
nlohmann::json nested(const Map& m) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [key, n] : m) j[key.first][key.second] = n;
  return j;
}

std::string frames(std::uint64_t n) { return std::to_string(n) + (n == 1 ? " frame" : " frames"); }

}  // namespace

std::uint64_t FrameCounts::dropped_total() const { return total(dropped); }
std::uint64_t FrameCounts::rejected_total() const { return total(rejected); }
std::uint64_t FrameCounts::accounted() const {
  return completed + dropped_total() + rejected_total() + in_flight_at_stop;
}

void FrameAccounting::add_captured(std::uint64_t n) {
  const std::lock_guard lock(mutex_);
  counts_.captured += n;
}

void FrameAccounting::add_completed(std::uint64_t n) {
  const std::lock_guard lock(mutex_);
  counts_.completed += n;
}

void FrameAccounting::add_dropped(std::string_view edge, std::string_view reason, std::uint64_t n) {
  const std::lock_guard lock(mutex_);
  counts_.dropped[{std::string(edge), std::string(reason)}] += n;
}

void FrameAccounting::add_rejected(std::string_view stage, std::string_view reason,
                                   std::uint64_t n) {
  const std::lock_guard lock(mutex_);
  counts_.rejected[{std::string(stage), std::string(reason)}] += n;
}

void FrameAccounting::add_in_flight_at_stop(std::uint64_t n) {
  const std::lock_guard lock(mutex_);
  counts_.in_flight_at_stop += n;
}

FrameCounts FrameAccounting::counts() const {
  const std::lock_guard lock(mutex_);
  return counts_;
}

AccountingCheck FrameAccounting::check() const { return check_counts(counts()); }

AccountingCheck check_counts(const FrameCounts& c) {
  const std::uint64_t accounted = c.accounted();
  AccountingCheck result;
  result.balanced = accounted == c.captured;
  std::string text =
      "captured " + std::to_string(c.captured) + (result.balanced ? " == " : " != ") +
      "completed " + std::to_string(c.completed) + " + dropped " +
      std::to_string(c.dropped_total()) + " + rejected " + std::to_string(c.rejected_total()) +
      " + in flight " + std::to_string(c.in_flight_at_stop) + " = " + std::to_string(accounted);
  if (accounted < c.captured) {
    text += ": " + frames(c.captured - accounted) + " unaccounted for";
  } else if (accounted > c.captured) {
    text +=
        ": " + frames(accounted - c.captured) + " more accounted than captured (counted twice?)";
  }
  result.description = std::move(text);
  return result;
}

nlohmann::json FrameAccounting::to_json() const {
  const FrameCounts c = counts();
  const AccountingCheck check = check_counts(c);
  return nlohmann::json{{"captured", c.captured},
                        {"completed", c.completed},
                        {"dropped", nested(c.dropped)},
                        {"dropped_total", c.dropped_total()},
                        {"rejected", nested(c.rejected)},
                        {"rejected_total", c.rejected_total()},
                        {"in_flight_at_stop", c.in_flight_at_stop},
                        {"balanced", check.balanced},
                        {"check", check.description}};
}

}  // namespace semex::pipeline
