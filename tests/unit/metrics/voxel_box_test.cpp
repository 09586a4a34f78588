// VoxelBox: which finest voxels of a workspace count, found arithmetically and identical to
// the ground truth's centre-inside predicate.

#include "semex/mapping/voxel_box.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "semex/core/errors.hpp"
#include "unit/metrics/tiny_map.hpp"

namespace semex {
namespace {

using test::box;

TEST(VoxelBoxTest, HoldsVoxelsWhoseCentresAreInside) {
  const VoxelBox b = voxel_box_in_bounds(box(0, 0, 0, 4, 4, 4), 1.0);
  EXPECT_EQ(b.min, (std::array<int, 3>{32768, 32768, 32768}));
  EXPECT_EQ(b.max, (std::array<int, 3>{32771, 32771, 32771}));
  EXPECT_EQ(b.count(), 64u);
  // Centres 0.5 and 3.5 lie on the faces of [0.5, 3.5]: included; [0.6, 3.4] drops them.
  EXPECT_EQ(voxel_box_in_bounds(box(0.5f, 0.5f, 0.5f, 3.5f, 3.5f, 3.5f), 1.0).count(), 64u);
  EXPECT_EQ(voxel_box_in_bounds(box(0.6f, 0.6f, 0.6f, 3.4f, 3.4f, 3.4f), 1.0).count(), 8u);
  // Negative coordinates: indices -2..-1 -> keys 32766..32767.
  const VoxelBox n = voxel_box_in_bounds(box(-2, -2, -2, 0, 0, 0), 1.0);
  EXPECT_EQ(n.min[0], 32766);
  EXPECT_EQ(n.max[0], 32767);
  EXPECT_TRUE(n.contains(octomap::OcTreeKey(32767, 32766, 32767)));
  EXPECT_FALSE(n.contains(octomap::OcTreeKey(32768, 32766, 32767)));
}

TEST(VoxelBoxTest, MatchesTheGroundTruthPredicateVoxelByVoxel) {
  // The ground truth keeps a voxel when float((i + 0.5) * res) lies in the float bounds.
  const float los[] = {0.0f, -3.3f, 0.2f, 1.0f, -0.6f};
  const float his[] = {145.0f, 30.0f, 8.0f, 2.2f, 0.6f};
  const double resolutions[] = {0.4, 0.1, 0.25, 1.0 / 3.0};
  for (double res : resolutions) {
    for (float lo : los) {
      for (float hi : his) {
        if (hi < lo) continue;
        int expected_first = 0;
        int count = 0;
        for (int i = -400; i < 2000; ++i) {
          const auto c = static_cast<float>((i + 0.5) * res);
          if (c >= lo && c <= hi) {
            if (count == 0) expected_first = i;
            ++count;
          }
        }
        const VoxelBox b = voxel_box_in_bounds(box(lo, 0, 0, hi, 1, 1), res);
        ASSERT_EQ(b.max[0] - b.min[0] + 1, count) << res << " " << lo << " " << hi;
        if (count > 0) {
          EXPECT_EQ(b.min[0], expected_first + kKeyOffset);
        }
      }
    }
  }
  // The dock at 0.4 m: 363 x 75 x 20 (the top face at 145 m holds the centre 362.5 * 0.4).
  EXPECT_EQ(voxel_box_in_bounds(box(0, 0, 0, 145, 30, 8), 0.4).count(), 363u * 75u * 20u);
}

TEST(VoxelBoxTest, InvalidOrNanBoundsAreEmpty) {
  EXPECT_TRUE(voxel_box_in_bounds(Aabb{}, 1.0).empty());  // default Aabb: min > max
  EXPECT_TRUE(voxel_box_in_bounds(box(2, 0, 0, 1, 4, 4), 1.0).empty());
  const float nan = std::numeric_limits<float>::quiet_NaN();
  EXPECT_TRUE(voxel_box_in_bounds(box(0, nan, 0, 4, 4, 4), 1.0).empty());
  EXPECT_EQ(voxel_box_in_bounds(box(0.6f, 0, 0, 0.9f, 4, 4), 1.0).count(), 0u);  // no centre
}

TEST(VoxelBoxTest, ClipsToTheOctoMapKeyRange) {
  const VoxelBox b = voxel_box_in_bounds(box(-1e9f, -1e9f, 0, 1e9f, 1e9f, 1), 1.0);
  EXPECT_EQ(b.min[0], 0);
  EXPECT_EQ(b.max[0], 65535);
  EXPECT_EQ(b.count(), 65536ull * 65536ull);
  EXPECT_TRUE(voxel_box_in_bounds(box(1e9f, 0, 0, 2e9f, 1, 1), 1.0).empty());
}

TEST(VoxelBoxTest, OverlapCountsVoxelsOfABlockInside) {
  const VoxelBox b = voxel_box_in_bounds(box(0, 0, 0, 4, 4, 4), 1.0);
  EXPECT_EQ(b.overlap({32768, 32768, 32768}, 2), 8u);
  EXPECT_EQ(b.overlap({32770, 32770, 32770}, 4), 8u);  // 2 of 4 per axis inside
  EXPECT_EQ(b.overlap({0, 0, 0}, 65536), 64u);
  EXPECT_EQ(b.overlap({32772, 32768, 32768}, 1), 0u);
}

TEST(VoxelBoxTest, RejectsBadResolution) {
  EXPECT_THROW((void)voxel_box_in_bounds(box(0, 0, 0, 1, 1, 1), 0.0), Error);
  EXPECT_THROW((void)voxel_box_in_bounds(box(0, 0, 0, 1, 1, 1), -1.0), Error);
  EXPECT_THROW(
      (void)voxel_box_in_bounds(box(0, 0, 0, 1, 1, 1), std::numeric_limits<double>::infinity()),
      Error);
}

}  // namespace
}  // namespace semex
