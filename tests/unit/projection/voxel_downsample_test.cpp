// downsample_voxels: centroid, recomputed range and normalised geometric mean per voxel,
// singletons untouched, output sorted by voxel key.

#include "semex/projection/voxel_downsample.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace semex {
namespace {

SemanticCloud cloud_of(const std::vector<Eigen::Vector3f>& points,
                       const std::vector<float>& probs) {
  SemanticCloud c;
  c.num_classes = 2;
  c.points = points;
  for (const auto& p : points) c.ranges.push_back(p.norm());
  c.probs = probs;
  return c;
}

TEST(VoxelDownsampleTest, MergesTwoReturnsToCentroidWithGeometricMean) {
  // Input order: far singleton, first of the pair, negative-x singleton, second of the pair.
  SemanticCloud c =
      cloud_of({{1.2f, 0.0f, 0.0f}, {0.1f, 0.1f, 0.1f}, {-0.1f, 0.0f, 0.0f}, {0.3f, 0.2f, 0.1f}},
               {0.5f, 0.5f, 0.9f, 0.1f, 0.25f, 0.75f, 0.6f, 0.4f});
  EXPECT_EQ(downsample_voxels(c, 0.5), 1u);
  ASSERT_EQ(c.size(), 3u);
  ASSERT_EQ(c.ranges.size(), 3u);
  ASSERT_EQ(c.probs.size(), 6u);
  // Sorted by key: (-1,0,0), (0,0,0), (2,0,0).
  EXPECT_EQ(c.points[0], Eigen::Vector3f(-0.1f, 0.0f, 0.0f));
  EXPECT_FLOAT_EQ(c.probs_of(0)[0], 0.25f);  // singletons exactly as they were
  EXPECT_FLOAT_EQ(c.probs_of(0)[1], 0.75f);
  EXPECT_TRUE(c.points[1].isApprox(Eigen::Vector3f(0.2f, 0.15f, 0.1f), 1e-6f));
  EXPECT_NEAR(c.ranges[1], 0.2692582f, 1e-6f);  // sqrt(0.0725), from origin_W = 0
  // normalise(sqrt(0.54), sqrt(0.04)) = (0.7348469, 0.2) / 0.9348469.
  EXPECT_NEAR(c.probs_of(1)[0], 0.7860612f, 1e-6f);
  EXPECT_NEAR(c.probs_of(1)[1], 0.2139388f, 1e-6f);
  EXPECT_EQ(c.points[2], Eigen::Vector3f(1.2f, 0.0f, 0.0f));
}

TEST(VoxelDownsampleTest, RangeIsMeasuredFromTheSensorOrigin) {
  SemanticCloud c = cloud_of({{4.1f, 0.0f, 0.0f}, {4.3f, 0.0f, 0.0f}}, {0.5f, 0.5f, 0.5f, 0.5f});
  c.origin_W = {1.0f, 0.0f, 0.0f};
  EXPECT_EQ(downsample_voxels(c, 1.0), 1u);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_NEAR(c.ranges[0], 3.2f, 1e-5f);
  EXPECT_NEAR(c.probs_of(0)[0], 0.5f, 1e-6f);
}

TEST(VoxelDownsampleTest, ZeroProbabilityDoesNotMakeTheMeanUndefined) {
  SemanticCloud c = cloud_of({{0.1f, 0.1f, 0.1f}, {0.2f, 0.2f, 0.2f}}, {1.0f, 0.0f, 0.0f, 1.0f});
  EXPECT_EQ(downsample_voxels(c, 1.0), 1u);
  EXPECT_TRUE(std::isfinite(c.probs_of(0)[0]));
  EXPECT_NEAR(c.probs_of(0)[0], 0.5f, 1e-6f);  // complete disagreement: no preference
  EXPECT_NEAR(c.probs_of(0)[1], 0.5f, 1e-6f);
}

TEST(VoxelDownsampleTest, NonPositiveVoxelLeavesTheCloudAlone) {
  SemanticCloud c = cloud_of({{0.1f, 0.1f, 0.1f}, {0.2f, 0.2f, 0.2f}}, {1.0f, 0.0f, 0.0f, 1.0f});
  EXPECT_EQ(downsample_voxels(c, 0.0), 0u);
  EXPECT_EQ(c.size(), 2u);
}

}  // namespace
}  // namespace semex
