#pragma once
// Latency samples with exact percentiles (docs/architecture.md, Profiling): the samples are kept
// and sorted when a summary is asked for, never estimated from an unsorted window.
//
// Percentiles follow the rule of semex/core/sample_statistics.hpp (linear interpolation
// between the closest ranks; NaN for no samples).
//
// Bounded memory: at most `max_samples` samples are kept. Past that the histogram keeps a
// uniform random sample of everything added (reservoir sampling, Vitter's algorithm R, with
// a fixed seed, so a run is repeatable): count, min, max and mean stay exact over all
// samples, the percentiles become estimates from the reservoir (summary().sampled says so).
// Not thread safe; StageRecorder guards its histograms.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <nlohmann/json_fwd.hpp>
#include <random>
#include <vector>

namespace semex::profiling {

struct LatencySummary {
  std::uint64_t count = 0;  // samples added
  std::size_t kept = 0;     // samples the percentiles were computed on
  bool sampled = false;     // count > kept: percentiles estimated from a uniform sample
  std::int64_t min_ns = 0;  // exact; 0 when count == 0
  std::int64_t max_ns = 0;  // exact; 0 when count == 0
  double mean_ns = 0.0;     // exact; 0 when count == 0
  // NaN when count == 0: no samples, no percentile.
  double p50_ns = std::numeric_limits<double>::quiet_NaN();
  double p95_ns = std::numeric_limits<double>::quiet_NaN();
  double p99_ns = std::numeric_limits<double>::quiet_NaN();
};

// {"count", "kept", "sampled", "min_ms", "mean_ms", "p50_ms", "p95_ms", "p99_ms", "max_ms"}
void to_json(nlohmann::json& j, const LatencySummary& s);

class LatencyHistogram {
 public:
  // 2^17 samples (1 MiB): 72 minutes of one sample per frame at 30 Hz before sampling starts.
  static constexpr std::size_t kDefaultMaxSamples = std::size_t{1} << 17;

  // max_samples >= 1 (semex::Error otherwise). Memory grows with use, up to max_samples.
  explicit LatencyHistogram(std::size_t max_samples = kDefaultMaxSamples);

  void add(std::int64_t ns);

  [[nodiscard]] std::uint64_t count() const { return count_; }
  [[nodiscard]] std::size_t kept() const { return samples_.size(); }
  [[nodiscard]] std::size_t max_samples() const { return max_samples_; }
  // Sorts a copy of the kept samples: O(n log n), meant for reports, not per frame.
  [[nodiscard]] LatencySummary summary() const;
  // The p-th percentile of the kept samples; NaN when empty. Throws for p outside [0, 1].
  [[nodiscard]] double percentile(double p) const;

 private:
  std::size_t max_samples_;
  std::vector<std::int64_t> samples_;
  std::uint64_t count_ = 0;
  std::int64_t min_ = 0;
  std::int64_t max_ = 0;
  long double sum_ = 0.0L;  // long double: ns sums of long runs exceed a double's exact range
  std::mt19937_64 random_{0x5e3e7ULL};
};

}  // namespace semex::profiling
