// LatencyHistogram: exact percentiles on sorted samples (linear interpolation between
// closest ranks) against hand-computed values, and bounded memory past the sample cap.

#include "profiling/recorder/latency_histogram.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <vector>

#include "semex/core/errors.hpp"

namespace semex::profiling {
namespace {

TEST(LatencyHistogramTest, PercentilesInterpolateBetweenClosestRanks) {
  // Sorted: 15 20 35 40 50 (added out of order: the summary sorts).
  LatencyHistogram h;
  for (std::int64_t v : {40, 15, 50, 35, 20}) h.add(v);
  const LatencySummary s = h.summary();
  EXPECT_EQ(s.count, 5u);
  EXPECT_EQ(s.kept, 5u);
  EXPECT_FALSE(s.sampled);
  EXPECT_EQ(s.min_ns, 15);
  EXPECT_EQ(s.max_ns, 50);
  EXPECT_DOUBLE_EQ(s.mean_ns, 32.0);
  EXPECT_DOUBLE_EQ(s.p50_ns, 35.0);  // h = 4 * 0.50 = 2    -> x[2]
  EXPECT_DOUBLE_EQ(s.p95_ns, 48.0);  // h = 4 * 0.95 = 3.8  -> 40 + 0.8 * (50 - 40)
  EXPECT_DOUBLE_EQ(s.p99_ns, 49.6);  // h = 4 * 0.99 = 3.96 -> 40 + 0.96 * 10
  EXPECT_DOUBLE_EQ(h.percentile(0.0), 15.0);
  EXPECT_DOUBLE_EQ(h.percentile(1.0), 50.0);
  EXPECT_DOUBLE_EQ(h.percentile(0.25), 20.0);  // h = 1
  EXPECT_DOUBLE_EQ(h.percentile(0.1), 17.0);   // h = 0.4 -> 15 + 0.4 * 5
}

TEST(LatencyHistogramTest, HundredSamples) {
  // 1..100: h = 99 p, x[i] = i + 1.
  LatencyHistogram h;
  for (std::int64_t v = 100; v >= 1; --v) h.add(v);
  const LatencySummary s = h.summary();
  EXPECT_DOUBLE_EQ(s.p50_ns, 50.5);   // h = 49.5
  EXPECT_DOUBLE_EQ(s.p95_ns, 95.05);  // h = 94.05
  EXPECT_DOUBLE_EQ(s.p99_ns, 99.01);  // h = 98.01
  EXPECT_EQ(s.max_ns, 100);
  EXPECT_DOUBLE_EQ(s.mean_ns, 50.5);
}

TEST(LatencyHistogramTest, MedianOfAnEvenCountIsTheMeanOfTheMiddleTwo) {
  LatencyHistogram h;
  for (std::int64_t v : {4, 1, 3, 2}) h.add(v);
  EXPECT_DOUBLE_EQ(h.percentile(0.5), 2.5);
  LatencyHistogram one;
  one.add(7);
  EXPECT_DOUBLE_EQ(one.percentile(0.0), 7.0);
  EXPECT_DOUBLE_EQ(one.percentile(0.99), 7.0);
  EXPECT_DOUBLE_EQ(one.percentile(1.0), 7.0);
}

TEST(LatencyHistogramTest, RejectsPercentilesOutsideZeroOneAndNoSampleSlots) {
  LatencyHistogram h;
  h.add(1);
  h.add(2);
  EXPECT_THROW((void)h.percentile(-0.1), Error);
  EXPECT_THROW((void)h.percentile(1.5), Error);
  EXPECT_THROW((void)LatencyHistogram().percentile(1.5), Error);
  EXPECT_THROW((void)LatencyHistogram(0), Error);
}

TEST(LatencyHistogramTest, EmptySummaryHasNoPercentiles) {
  // No samples, no percentile: NaN, not a latency of 0.
  const LatencyHistogram h;
  const LatencySummary s = h.summary();
  EXPECT_EQ(s.count, 0u);
  EXPECT_EQ(s.max_ns, 0);
  EXPECT_TRUE(std::isnan(s.p50_ns));
  EXPECT_TRUE(std::isnan(s.p95_ns));
  EXPECT_TRUE(std::isnan(s.p99_ns));
  EXPECT_TRUE(std::isnan(h.percentile(0.5)));
}

TEST(LatencyHistogramTest, EmptySummaryIsNullInJson) {
  // No samples is no latency, not one of 0 ms (summary.json, stress.json).
  const nlohmann::json j = LatencyHistogram().summary();
  EXPECT_EQ(j.at("count").get<std::uint64_t>(), 0u);
  for (const char* key : {"min_ms", "mean_ms", "p50_ms", "p95_ms", "p99_ms", "max_ms"}) {
    EXPECT_TRUE(j.at(key).is_null()) << key;
  }
}

TEST(LatencyHistogramTest, PastTheCapKeepsAUniformSampleAndExactExtremes) {
  LatencyHistogram h(4);
  for (std::int64_t v = 1; v <= 1000; ++v) h.add(v);
  const LatencySummary s = h.summary();
  EXPECT_EQ(s.count, 1000u);
  EXPECT_EQ(s.kept, 4u);
  EXPECT_TRUE(s.sampled);
  EXPECT_EQ(s.min_ns, 1);
  EXPECT_EQ(s.max_ns, 1000);
  EXPECT_DOUBLE_EQ(s.mean_ns, 500.5);
  // The kept four are spread over the stream: keeping the first four would give a median of
  // 2.5, keeping the last four 998.5.
  EXPECT_GT(s.p50_ns, 4.0);
  EXPECT_LT(s.p50_ns, 997.0);
  EXPECT_LE(s.p50_ns, s.p95_ns);
  EXPECT_LE(s.p95_ns, s.p99_ns);
  EXPECT_LE(s.p99_ns, 1000.0);
  // Repeatable: the reservoir's generator has a fixed seed.
  LatencyHistogram again(4);
  for (std::int64_t v = 1; v <= 1000; ++v) again.add(v);
  EXPECT_DOUBLE_EQ(again.summary().p50_ns, s.p50_ns);
  EXPECT_DOUBLE_EQ(again.summary().p95_ns, s.p95_ns);
}

TEST(LatencyHistogramTest, ReservoirIsRoughlyUniform) {
  // 100 000 samples 0..99 999 into 10 000 slots: the kept median lands near 50 000 (a
  // biased rule, such as keeping the first samples, would give ~5 000).
  LatencyHistogram h(10000);
  for (std::int64_t v = 0; v < 100000; ++v) h.add(v);
  EXPECT_NEAR(h.summary().p50_ns, 50000.0, 3000.0);
}

TEST(LatencyHistogramTest, SummaryToJsonInMilliseconds) {
  LatencyHistogram h;
  h.add(1'000'000);
  h.add(3'000'000);
  const nlohmann::json j = h.summary();
  EXPECT_EQ(j.at("count"), 2);
  EXPECT_DOUBLE_EQ(j.at("p50_ms").get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(j.at("max_ms").get<double>(), 3.0);
  EXPECT_DOUBLE_EQ(j.at("min_ms").get<double>(), 1.0);
  EXPECT_EQ(j.at("sampled"), false);
  for (const char* key : {"kept", "mean_ms", "p95_ms", "p99_ms"}) EXPECT_TRUE(j.contains(key));
}

}  // namespace
}  // namespace semex::profiling
