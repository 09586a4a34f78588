// downsample_voxels: centroid, nearest member's range, normalised geometric mean and the
// count of returns per voxel, singletons untouched, output sorted by voxel key.

#include "semex/projection/voxel_downsample.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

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
  // The nearer member's range, sqrt(0.03), not the centroid's sqrt(0.0725): the fusion's
  // p_hit is the nearest return's.
  EXPECT_NEAR(c.ranges[1], 0.1732051f, 1e-6f);
  EXPECT_EQ(c.returns, (std::vector<std::uint32_t>{1, 2, 1}));
  // normalise(sqrt(0.54), sqrt(0.04)) = (0.7348469, 0.2) / 0.9348469.
  EXPECT_NEAR(c.probs_of(1)[0], 0.7860612f, 1e-6f);
  EXPECT_NEAR(c.probs_of(1)[1], 0.2139388f, 1e-6f);
  EXPECT_EQ(c.points[2], Eigen::Vector3f(1.2f, 0.0f, 0.0f));
}

TEST(VoxelDownsampleTest, RangeIsTheNearestMembersFromTheSensorOrigin) {
  SemanticCloud c = cloud_of({{4.3f, 0.0f, 0.0f}, {4.1f, 0.0f, 0.0f}}, {0.5f, 0.5f, 0.5f, 0.5f});
  c.origin_W = {1.0f, 0.0f, 0.0f};
  c.ranges = {3.3f, 3.1f};  // as the projection measures them, from origin_W
  EXPECT_EQ(downsample_voxels(c, 1.0), 1u);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_FLOAT_EQ(c.ranges[0], 3.1f);
  EXPECT_NEAR(c.probs_of(0)[0], 0.5f, 1e-6f);
}

TEST(VoxelDownsampleTest, ACloudDownsampledAgainWeighsEachPointByItsReturns) {
  // Three returns of [.9 .1] in one 0.1 m voxel and one of [.6 .4] in the next, then the
  // 0.5 m voxel holding both: the merged point holds 3 returns and weighs 3 against 1,
  // normalise(.9^.75 .6^.25, .1^.75 .4^.25) = [0.8518626, 0.1481374], as the four at once.
  SemanticCloud c = cloud_of(
      {{0.11f, 0.11f, 0.11f}, {0.12f, 0.12f, 0.12f}, {0.13f, 0.13f, 0.13f}, {0.31f, 0.11f, 0.11f}},
      {0.9f, 0.1f, 0.9f, 0.1f, 0.9f, 0.1f, 0.6f, 0.4f});
  SemanticCloud at_once = c;
  EXPECT_EQ(downsample_voxels(c, 0.1), 2u);
  EXPECT_EQ(c.returns, (std::vector<std::uint32_t>{3, 1}));
  EXPECT_EQ(downsample_voxels(c, 0.5), 1u);
  EXPECT_EQ(downsample_voxels(at_once, 0.5), 3u);
  for (const SemanticCloud* r : {&c, &at_once}) {
    ASSERT_EQ(r->size(), 1u);
    EXPECT_EQ(r->returns, (std::vector<std::uint32_t>{4}));
    EXPECT_NEAR(r->probs_of(0)[0], 0.8518626f, 1e-6f);
    EXPECT_NEAR(r->probs_of(0)[1], 0.1481374f, 1e-6f);
    EXPECT_NEAR(r->ranges[0], std::sqrt(3.0f) * 0.11f, 1e-6f);
  }
  // The centroid of the four returns, the merged point weighed by its three.
  EXPECT_TRUE(c.points[0].isApprox(at_once.points[0], 1e-6f));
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
