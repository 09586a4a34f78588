// Medians and percentiles (linear interpolation between the closest ranks) against values
// computed by hand, and NaN for no samples.

#include "semex/core/sample_statistics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "semex/core/errors.hpp"

namespace semex {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(SampleStatistics, PercentilesInterpolateBetweenTheClosestRanks) {
  // Sorted: 15 20 35 40 50, so h = 4 p.
  const std::vector<double> sorted = {15, 20, 35, 40, 50};
  EXPECT_DOUBLE_EQ(percentile_of_sorted(sorted, 0.0), 15.0);   // the minimum
  EXPECT_DOUBLE_EQ(percentile_of_sorted(sorted, 0.1), 17.0);   // h = 0.4: 15 + 0.4 * 5
  EXPECT_DOUBLE_EQ(percentile_of_sorted(sorted, 0.25), 20.0);  // h = 1
  EXPECT_DOUBLE_EQ(percentile_of_sorted(sorted, 0.5), 35.0);   // h = 2
  EXPECT_DOUBLE_EQ(percentile_of_sorted(sorted, 0.95), 48.0);  // h = 3.8: 40 + 0.8 * 10
  EXPECT_DOUBLE_EQ(percentile_of_sorted(sorted, 0.99), 49.6);  // h = 3.96: 40 + 0.96 * 10
  EXPECT_DOUBLE_EQ(percentile_of_sorted(sorted, 1.0), 50.0);   // the maximum
}

TEST(SampleStatistics, UnsortedValuesAreSortedFirst) {
  EXPECT_DOUBLE_EQ(percentile_of({40, 15, 50, 35, 20}, 0.95), 48.0);
  // 0..10: h = 9.9, between 9 and 10.
  EXPECT_NEAR(percentile_of({10, 9, 8, 7, 6, 5, 4, 3, 2, 1, 0}, 0.99), 9.9, 1e-12);
}

TEST(SampleStatistics, MedianOfAnOddCountIsTheMiddleValue) {
  EXPECT_DOUBLE_EQ(median_of({5, 1, 3}), 3.0);
  EXPECT_DOUBLE_EQ(median_of({7}), 7.0);
}

TEST(SampleStatistics, MedianOfAnEvenCountIsTheMeanOfTheTwoMiddleValues) {
  EXPECT_DOUBLE_EQ(median_of({4, 1, 3, 2}), 2.5);
  EXPECT_DOUBLE_EQ(median_of({10, 20}), 15.0);
  EXPECT_DOUBLE_EQ(median_of({1, 2, 3, 100}), 2.5);
}

TEST(SampleStatistics, ValuesThatAreNotFiniteAreNotSamples) {
  EXPECT_DOUBLE_EQ(median_of({4, 1, 3, kNan, 2}), 2.5);
  EXPECT_DOUBLE_EQ(median_of({kInf, 1, 3, -kInf}), 2.0);
  // 10 20 30 1000: h = 2.97, 30 + 0.97 * 970 = 970.9.
  EXPECT_NEAR(percentile_of({1000, kNan, 20, 10, 30}, 0.99), 970.9, 1e-9);
}

TEST(SampleStatistics, NoSamplesIsNan) {
  EXPECT_TRUE(std::isnan(median_of({})));
  EXPECT_TRUE(std::isnan(median_of({kNan, kInf})));
  EXPECT_TRUE(std::isnan(percentile_of({}, 0.99)));
  EXPECT_TRUE(std::isnan(percentile_of_sorted(std::vector<double>{}, 0.0)));
}

TEST(SampleStatistics, APercentileOutsideZeroToOneThrows) {
  EXPECT_THROW((void)percentile_of({1, 2}, -0.1), Error);
  EXPECT_THROW((void)percentile_of({1, 2}, 1.5), Error);
  EXPECT_THROW((void)percentile_of({}, kNan), Error);
  EXPECT_THROW((void)percentile_of_sorted(std::vector<double>{1.0}, 2.0), Error);
}

}  // namespace
}  // namespace semex
