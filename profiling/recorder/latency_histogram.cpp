#include "profiling/recorder/latency_histogram.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "semex/core/errors.hpp"
#include "semex/core/sample_statistics.hpp"

namespace semex::profiling {
namespace {

double ms(double ns) { return ns * 1e-6; }

// The kept samples ascending, as doubles: exact for any latency below 2^53 ns (104 days).
std::vector<double> sorted_copy(const std::vector<std::int64_t>& samples) {
  std::vector<double> sorted(samples.begin(), samples.end());
  std::sort(sorted.begin(), sorted.end());
  return sorted;
}

}  // namespace

LatencyHistogram::LatencyHistogram(std::size_t max_samples) : max_samples_(max_samples) {
  if (max_samples_ < 1) throw Error("LatencyHistogram: max_samples must be >= 1");
}

void LatencyHistogram::add(std::int64_t ns) {
  if (count_ == 0) {
    min_ = max_ = ns;
  } else {
    min_ = std::min(min_, ns);
    max_ = std::max(max_, ns);
  }
  ++count_;
  sum_ += static_cast<long double>(ns);
  if (samples_.size() < max_samples_) {
    // Grow by doubling (a short run stays small) but never past max_samples, which the
    // vector's own growth would overshoot.
    if (samples_.size() == samples_.capacity()) {
      samples_.reserve(std::min(max_samples_, std::max<std::size_t>(64, 2 * samples_.size())));
    }
    samples_.push_back(ns);
    return;
  }
  // Algorithm R: the count_-th sample replaces a random kept one with probability
  // max_samples / count_, which keeps every sample seen equally likely to be in the reservoir.
  std::uniform_int_distribution<std::uint64_t> pick(0, count_ - 1);
  const std::uint64_t slot = pick(random_);
  if (slot < max_samples_) samples_[static_cast<std::size_t>(slot)] = ns;
}

double LatencyHistogram::percentile(double p) const {
  return percentile_of_sorted(sorted_copy(samples_), p);
}

LatencySummary LatencyHistogram::summary() const {
  LatencySummary s;
  s.count = count_;
  s.kept = samples_.size();
  s.sampled = count_ > samples_.size();
  if (count_ == 0) return s;
  s.min_ns = min_;
  s.max_ns = max_;
  s.mean_ns = static_cast<double>(sum_ / static_cast<long double>(count_));
  const std::vector<double> sorted = sorted_copy(samples_);
  s.p50_ns = percentile_of_sorted(sorted, 0.50);
  s.p95_ns = percentile_of_sorted(sorted, 0.95);
  s.p99_ns = percentile_of_sorted(sorted, 0.99);
  return s;
}

void to_json(nlohmann::json& j, const LatencySummary& s) {
  // No samples, no latency: null, not a latency of 0 ms.
  const auto value = [&](double ns) {
    return s.count == 0 ? nlohmann::json(nullptr) : nlohmann::json(ms(ns));
  };
  j = nlohmann::json{{"count", s.count},
                     {"kept", s.kept},
                     {"sampled", s.sampled},
                     {"min_ms", value(static_cast<double>(s.min_ns))},
                     {"mean_ms", value(s.mean_ns)},
                     {"p50_ms", value(s.p50_ns)},
                     {"p95_ms", value(s.p95_ns)},
                     {"p99_ms", value(s.p99_ns)},
                     {"max_ms", value(static_cast<double>(s.max_ns))}};
}

}  // namespace semex::profiling
