#include "semex/sim/depth_noise.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

namespace semex {
namespace {

constexpr std::uint64_t kSeed = 20240611ull;
constexpr int kSamples = 1 << 20;  // ~1e6

std::vector<double> samples(std::uint64_t seed, int n) {
  std::vector<double> x(n);
  for (int i = 0; i < n; ++i) x[i] = standard_normal(seed, static_cast<std::uint64_t>(i));
  return x;
}

double mean(const std::vector<double>& x) {
  double s = 0.0;
  for (const double v : x) s += v;
  return s / static_cast<double>(x.size());
}

// Pearson correlation of (a[i], b[i]).
double correlation(const std::vector<double>& a, const std::vector<double>& b) {
  const double ma = mean(a), mb = mean(b);
  double sab = 0.0, saa = 0.0, sbb = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  return sab / std::sqrt(saa * sbb);
}

TEST(StandardNormal, HasMeanZeroVarianceOneAndNormalTails) {
  const std::vector<double> x = samples(kSeed, kSamples);
  const double m = mean(x);
  double m2 = 0.0, m4 = 0.0;
  int beyond_196 = 0;
  for (const double v : x) {
    m2 += (v - m) * (v - m);
    m4 += std::pow(v - m, 4);
    if (std::abs(v) > 1.959964) ++beyond_196;
  }
  const double n = static_cast<double>(x.size());
  const double var = m2 / (n - 1.0);
  const double kurtosis = (m4 / n) / ((m2 / n) * (m2 / n));
  // Standard errors at n = 2^20: mean 0.001, variance 0.0014, kurtosis ~0.005, tail 0.0002.
  EXPECT_NEAR(m, 0.0, 0.005);
  EXPECT_NEAR(var, 1.0, 0.007);
  EXPECT_NEAR(kurtosis, 3.0, 0.03);
  EXPECT_NEAR(beyond_196 / n, 0.05, 0.001);
}

TEST(StandardNormal, BoxMullerPairMembersAreUncorrelated) {
  // Indices 2k and 2k+1 share (u1, u2): r cos(a) and r sin(a) must be independent, so both
  // they and their squares are uncorrelated.
  const std::vector<double> x = samples(kSeed, kSamples);
  std::vector<double> even, odd, even2, odd2;
  for (int k = 0; 2 * k + 1 < kSamples; ++k) {
    even.push_back(x[2 * k]);
    odd.push_back(x[2 * k + 1]);
    even2.push_back(x[2 * k] * x[2 * k]);
    odd2.push_back(x[2 * k + 1] * x[2 * k + 1]);
  }
  // Standard error of a correlation at n = 2^19: ~0.0014.
  EXPECT_NEAR(correlation(even, odd), 0.0, 0.007);
  EXPECT_NEAR(correlation(even2, odd2), 0.0, 0.01);
  // Each member alone is standard normal.
  EXPECT_NEAR(mean(even2), 1.0, 0.01);
  EXPECT_NEAR(mean(odd2), 1.0, 0.01);
}

TEST(StandardNormal, AdjacentIndicesAcrossPairsAreUncorrelated) {
  const std::vector<double> x = samples(kSeed, kSamples);
  std::vector<double> a, b;  // (2k+1, 2k+2): neighbours from different pairs
  for (int k = 0; 2 * k + 2 < kSamples; ++k) {
    a.push_back(x[2 * k + 1]);
    b.push_back(x[2 * k + 2]);
  }
  EXPECT_NEAR(correlation(a, b), 0.0, 0.007);
  const std::vector<double> lag0(x.begin(), x.end() - 1), lag1(x.begin() + 1, x.end());
  EXPECT_NEAR(correlation(lag0, lag1), 0.0, 0.005);
}

TEST(StandardNormal, IsAPureFunctionOfSeedAndIndex) {
  EXPECT_EQ(standard_normal(kSeed, 12345), standard_normal(kSeed, 12345));
  EXPECT_EQ(standard_normal(7, 0), standard_normal(7, 0));
  // Different seeds give unrelated streams.
  const std::vector<double> a = samples(1, 1 << 16), b = samples(2, 1 << 16);
  int equal = 0;
  for (std::size_t i = 0; i < a.size(); ++i) equal += a[i] == b[i];
  EXPECT_EQ(equal, 0);
  EXPECT_NEAR(correlation(a, b), 0.0, 0.02);
}

TEST(StandardNormal, IsAlwaysFinite) {
  for (const std::uint64_t seed : {std::uint64_t{0}, std::uint64_t{1}, ~std::uint64_t{0}, kSeed}) {
    for (std::uint64_t i = 0; i < 20000; ++i) {
      const double v = standard_normal(seed, i);
      ASSERT_TRUE(std::isfinite(v)) << "seed " << seed << " index " << i;
      ASSERT_LT(std::abs(v), 9.0);  // u1 >= 2^-54: |x| <= sqrt(2 * 54 ln 2) ~ 8.65
    }
  }
}

TEST(AxialNoiseSigma, IsLambdaTimesRangeSquared) {
  EXPECT_DOUBLE_EQ(axial_noise_sigma(0.005, 2.0), 0.02);
  EXPECT_DOUBLE_EQ(axial_noise_sigma(0.005, 10.0), 0.5);
  EXPECT_DOUBLE_EQ(axial_noise_sigma(0.0, 7.0), 0.0);
  EXPECT_DOUBLE_EQ(axial_noise_sigma(0.01, 3.0), 0.09);
}

}  // namespace
}  // namespace semex
