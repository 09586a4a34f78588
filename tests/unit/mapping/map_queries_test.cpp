// Map queries: voxel state and classes at a point, first occupied voxel along a ray, leaves
// in a box, each against hand-computed values on a small tree (resolution 0.1 m, K = 3).

#include "semex/mapping/map_queries.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "semex/mapping/sensor_model.hpp"
#include "support/class_log_probs.hpp"

namespace semex {
namespace {

using test::log_of;

constexpr double kRes = 0.1;
constexpr float kNan = std::numeric_limits<float>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

class MapQueriesTest : public ::testing::Test {
 protected:
  MapQueriesTest() : tree_(kRes, 3) { tree_.setOccupancyThres(0.7); }

  // The voxel containing (x, y, z) gets occupancy probability p.
  octomap::OcTreeKey set(double x, double y, double z, double p) {
    const octomap::OcTreeKey key = tree_.coordToKey(x, y, z);
    tree_.setNodeValue(key, log_odds(p));
    return key;
  }

  SemanticOcTree tree_;
};

TEST_F(MapQueriesTest, ClassifiesVoxelsByTheTreeThreshold) {
  const auto occupied = set(0.05, 0.05, 0.05, 0.8);
  const auto free_above_half = set(0.15, 0.05, 0.05, 0.6);  // > 0.5 but below 0.7
  EXPECT_EQ(voxel_state(tree_, occupied), VoxelState::kOccupied);
  EXPECT_EQ(voxel_state(tree_, free_above_half), VoxelState::kFree);
  EXPECT_EQ(voxel_state(tree_, octomap::point3d(0.01f, 0.09f, 0.02f)), VoxelState::kOccupied);
  EXPECT_EQ(voxel_state(tree_, octomap::point3d(0.25f, 0.05f, 0.05f)), VoxelState::kUnknown);
  // Outside the key range (+-3276.8 m at 0.1 m) and NaN: unknown, no exception.
  EXPECT_EQ(voxel_state(tree_, octomap::point3d(1e6f, 0.0f, 0.0f)), VoxelState::kUnknown);
  EXPECT_EQ(voxel_state(tree_, octomap::point3d(kNan, 0.0f, 0.0f)), VoxelState::kUnknown);
  EXPECT_EQ(node_state(tree_, nullptr), VoxelState::kUnknown);
}

TEST_F(MapQueriesTest, ReportsClassDistributionAndMostLikelyClass) {
  const auto a = set(0.05, 0.05, 0.05, 0.8);
  const auto b = set(0.15, 0.05, 0.05, 0.8);
  const auto never_observed = set(0.25, 0.05, 0.05, 0.8);
  ASSERT_TRUE(tree_.integrate_class_log_likelihood(a, log_of({0.7f, 0.2f, 0.1f})));
  ASSERT_TRUE(tree_.integrate_class_log_likelihood(b, log_of({0.1f, 0.3f, 0.6f})));

  const ClassArray pa = class_distribution(tree_, a);
  EXPECT_NEAR(pa[0], 0.7f, 1e-6f);
  EXPECT_NEAR(pa[1], 0.2f, 1e-6f);
  EXPECT_NEAR(pa[2], 0.1f, 1e-6f);
  EXPECT_EQ(pa[3], 0.0f);
  EXPECT_EQ(most_likely_class(tree_, a), 0);
  EXPECT_EQ(most_likely_class(tree_, octomap::point3d(0.15f, 0.05f, 0.05f)), 2);
  EXPECT_NEAR(class_distribution(tree_, octomap::point3d(0.15f, 0.05f, 0.05f))[2], 0.6f, 1e-6f);

  for (const ClassArray& p : {class_distribution(tree_, never_observed),
                              class_distribution(tree_, octomap::point3d(5.0f, 5.0f, 5.0f)),
                              class_distribution(tree_, octomap::point3d(kNan, 0.f, 0.f))}) {
    EXPECT_FLOAT_EQ(p[0], 1.0f / 3.0f);
    EXPECT_FLOAT_EQ(p[1], 1.0f / 3.0f);
    EXPECT_FLOAT_EQ(p[2], 1.0f / 3.0f);
    EXPECT_EQ(p[3], 0.0f);
  }
  EXPECT_EQ(most_likely_class(tree_, never_observed), 0);
  EXPECT_EQ(most_likely_class(tree_, octomap::point3d(5.0f, 5.0f, 5.0f)), 0);
}

TEST_F(MapQueriesTest, PrunedLeafAnswersForEveryVoxelInside) {
  // The 8 voxels of [0, 0.2)^3 with equal values collapse into one depth-15 leaf.
  for (unsigned i = 0; i < 8; ++i) {
    set(0.05 + 0.1 * (i & 1u), 0.05 + 0.1 * ((i >> 1) & 1u), 0.05 + 0.1 * ((i >> 2) & 1u), 0.9);
  }
  ASSERT_EQ(tree_.getNumLeafNodes(), 1u);
  EXPECT_EQ(voxel_state(tree_, octomap::point3d(0.19f, 0.01f, 0.15f)), VoxelState::kOccupied);
  EXPECT_EQ(voxel_state(tree_, octomap::point3d(0.21f, 0.01f, 0.15f)), VoxelState::kUnknown);
}

// -- rays -------------------------------------------------------------------------------------

class MapRayTest : public MapQueriesTest {
 protected:
  // Along y = z = 0.05: free voxels for x in [0, 0.5), an occupied one at [0.5, 0.6).
  void make_corridor() {
    for (int i = 0; i < 5; ++i) set(0.05 + 0.1 * i, 0.05, 0.05, 0.2);
    wall_ = set(0.55, 0.05, 0.05, 0.9);
  }
  octomap::OcTreeKey wall_;
};

TEST_F(MapRayTest, ReturnsFirstOccupiedVoxelWithEntryDistance) {
  make_corridor();
  const octomap::point3d origin(0.05f, 0.05f, 0.05f);
  // The direction need not be unit length.
  const auto hit = cast_ray(tree_, origin, {2.0f, 0.0f, 0.0f}, {.max_range = 5.0});
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->key, wall_);
  EXPECT_EQ(hit->state, VoxelState::kOccupied);
  EXPECT_NEAR(hit->centre.x(), 0.55f, 1e-5f);
  EXPECT_NEAR(hit->centre.y(), 0.05f, 1e-5f);
  EXPECT_NEAR(hit->distance, 0.45, 1e-6);  // enters at x = 0.5
  EXPECT_FALSE(hit->crossed_unknown);
}

TEST_F(MapRayTest, StopsAtMaxRangeMeasuredToTheVoxelEntry) {
  make_corridor();
  const octomap::point3d origin(0.05f, 0.05f, 0.05f);
  EXPECT_FALSE(cast_ray(tree_, origin, {1, 0, 0}, {.max_range = 0.44}).has_value());
  EXPECT_TRUE(cast_ray(tree_, origin, {1, 0, 0}, {.max_range = 0.46}).has_value());
  // Range 0 looks at the origin's voxel only.
  EXPECT_FALSE(cast_ray(tree_, origin, {1, 0, 0}, {.max_range = 0.0}).has_value());
}

TEST_F(MapRayTest, WalksNegativeDirections) {
  make_corridor();
  // From inside the wall's neighbour at x = 0.95 back towards the origin: the wall is the
  // first occupied voxel, entered at x = 0.6 (0.35 m); x in [0.6, 0.9) is unknown.
  const auto hit = cast_ray(tree_, {0.95f, 0.05f, 0.05f}, {-1, 0, 0}, {.max_range = 2.0});
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->key, wall_);
  EXPECT_NEAR(hit->distance, 0.35, 1e-6);
  EXPECT_TRUE(hit->crossed_unknown);
}

TEST_F(MapRayTest, DiagonalRayEntersVoxelAtItsCorner) {
  const auto target = set(0.35, 0.35, 0.05, 0.9);
  // From (0.05, 0.05) along (1, 1): reaches x = y = 0.3 after 0.25 * sqrt(2) m; the voxels
  // passed on the way are unknown.
  const auto hit = cast_ray(tree_, {0.05f, 0.05f, 0.05f}, {1, 1, 0}, {.max_range = 1.0});
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->key, target);
  EXPECT_NEAR(hit->distance, 0.25 * std::sqrt(2.0), 1e-5);
  EXPECT_TRUE(hit->crossed_unknown);
}

TEST_F(MapRayTest, FlagsOrStopsAtUnknownVoxels) {
  make_corridor();
  tree_.deleteNode(tree_.coordToKey(0.25, 0.05, 0.05));  // a hole of unknown at [0.2, 0.3)
  const octomap::point3d origin(0.05f, 0.05f, 0.05f);
  const auto through = cast_ray(tree_, origin, {1, 0, 0}, {.max_range = 5.0});
  ASSERT_TRUE(through.has_value());
  EXPECT_EQ(through->key, wall_);
  EXPECT_TRUE(through->crossed_unknown);

  const auto stopped =
      cast_ray(tree_, origin, {1, 0, 0}, {.max_range = 5.0, .stop_at_unknown = true});
  ASSERT_TRUE(stopped.has_value());
  EXPECT_EQ(stopped->state, VoxelState::kUnknown);
  EXPECT_EQ(stopped->key, tree_.coordToKey(0.25, 0.05, 0.05));
  EXPECT_NEAR(stopped->distance, 0.15, 1e-6);
  EXPECT_FALSE(stopped->crossed_unknown);
}

TEST_F(MapRayTest, OriginInsideOccupiedVoxelIsHitAtDistanceZero) {
  make_corridor();
  const auto hit = cast_ray(tree_, {0.52f, 0.05f, 0.05f}, {-1, 0, 0}, {.max_range = 5.0});
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->key, wall_);
  EXPECT_EQ(hit->distance, 0.0);
  EXPECT_FALSE(hit->crossed_unknown);
}

TEST_F(MapRayTest, DegenerateInputCastsNoRay) {
  make_corridor();
  const octomap::point3d origin(0.05f, 0.05f, 0.05f);
  EXPECT_FALSE(cast_ray(tree_, origin, {0, 0, 0}, {.max_range = 5.0}).has_value());
  EXPECT_FALSE(cast_ray(tree_, origin, {kNan, 1, 0}, {.max_range = 5.0}).has_value());
  EXPECT_FALSE(cast_ray(tree_, {kNan, 0, 0}, {1, 0, 0}, {.max_range = 5.0}).has_value());
  EXPECT_FALSE(cast_ray(tree_, {1e6f, 0, 0}, {-1, 0, 0}, {.max_range = kInf}).has_value());
  EXPECT_FALSE(cast_ray(tree_, origin, {1, 0, 0}, {.max_range = -1.0}).has_value());
  EXPECT_FALSE(cast_ray(tree_, origin, {1, 0, 0}, {.max_range = std::nan("")}).has_value());
}

TEST_F(MapRayTest, RayLeavingTheMapReturnsNothing) {
  // The map ends at x = 32768 * 0.1 = 3276.8 m; the last voxel is free.
  set(3276.75, 0.05, 0.05, 0.2);
  const auto hit = cast_ray(tree_, {3276.75f, 0.05f, 0.05f}, {1, 0, 0}, {.max_range = kInf});
  EXPECT_FALSE(hit.has_value());
  // At the low edge too, towards -x.
  set(-3276.75, 0.05, 0.05, 0.2);
  EXPECT_FALSE(
      cast_ray(tree_, {-3276.75f, 0.05f, 0.05f}, {-1, 0, 0}, {.max_range = kInf}).has_value());
}

// -- boxes ------------------------------------------------------------------------------------

TEST_F(MapQueriesTest, ListsLeavesIntersectingTheBox) {
  const auto a = set(0.05, 0.05, 0.05, 0.8);
  set(0.35, 0.05, 0.05, 0.3);
  set(1.05, 0.05, 0.05, 0.8);  // outside
  ASSERT_TRUE(tree_.integrate_class_log_likelihood(a, log_of({0.1f, 0.2f, 0.7f})));

  const auto voxels = voxels_in_box(tree_, {0.0f, 0.0f, 0.0f}, {0.5f, 0.5f, 0.5f});
  ASSERT_EQ(voxels.size(), 2u);
  const VoxelInfo& first = voxels[0].key == a ? voxels[0] : voxels[1];
  const VoxelInfo& second = voxels[0].key == a ? voxels[1] : voxels[0];
  EXPECT_NEAR(first.centre.x(), 0.05f, 1e-5f);
  EXPECT_DOUBLE_EQ(first.size, 0.1);
  EXPECT_EQ(first.depth, 16u);
  EXPECT_EQ(first.state, VoxelState::kOccupied);
  EXPECT_EQ(first.most_likely_class, 2);
  EXPECT_NEAR(first.occupancy, 0.8f, 1e-6f);
  EXPECT_NEAR(second.centre.x(), 0.35f, 1e-5f);
  EXPECT_EQ(second.state, VoxelState::kFree);
  EXPECT_EQ(second.most_likely_class, 0);
  EXPECT_NEAR(second.occupancy, 0.3f, 1e-6f);
}

TEST_F(MapQueriesTest, ReportsPrunedLeafOnceWithItsSize) {
  for (unsigned i = 0; i < 8; ++i) {
    set(0.05 + 0.1 * (i & 1u), 0.05 + 0.1 * ((i >> 1) & 1u), 0.05 + 0.1 * ((i >> 2) & 1u), 0.9);
  }
  set(0.25, 0.05, 0.05, 0.9);  // a neighbour outside the box: not reported
  // A box touching only the block's corner voxel (0.15, 0.15, 0.15) still gets the whole leaf.
  const auto voxels = voxels_in_box(tree_, {0.12f, 0.12f, 0.12f}, {0.18f, 0.18f, 0.18f});
  ASSERT_EQ(voxels.size(), 1u);
  EXPECT_EQ(voxels[0].depth, 15u);
  EXPECT_DOUBLE_EQ(voxels[0].size, 0.2);
  EXPECT_NEAR(voxels[0].centre.x(), 0.1f, 1e-5f);
  EXPECT_NEAR(voxels[0].centre.z(), 0.1f, 1e-5f);
  EXPECT_EQ(voxels[0].state, VoxelState::kOccupied);
}

TEST_F(MapQueriesTest, LeafEndingBeforeTheBoxIsNotReported) {
  // The pruned block covers x in [0, 0.2); OctoMap's leaf_bbx_iterator's overlap test also
  // yields it for a box that starts at x = 0.2 (one key later).
  for (unsigned i = 0; i < 8; ++i) {
    set(0.05 + 0.1 * (i & 1u), 0.05 + 0.1 * ((i >> 1) & 1u), 0.05 + 0.1 * ((i >> 2) & 1u), 0.9);
  }
  const auto far_voxel = set(0.25, 0.05, 0.05, 0.9);
  const auto voxels = voxels_in_box(tree_, {0.21f, 0.0f, 0.0f}, {0.29f, 0.19f, 0.19f});
  ASSERT_EQ(voxels.size(), 1u);
  EXPECT_EQ(voxels[0].key, far_voxel);
}

TEST_F(MapQueriesTest, ClampsBoxesToTheMapAndRejectsEmptyOnes) {
  set(0.05, 0.05, 0.05, 0.8);
  // Reaching beyond the key range: clamped, the voxel inside is still found.
  EXPECT_EQ(voxels_in_box(tree_, {-1e6f, -1e6f, -1e6f}, {1e6f, 1e6f, 1e6f}).size(), 1u);
  EXPECT_TRUE(voxels_in_box(tree_, {1e5f, 0.f, 0.f}, {1e6f, 1.f, 1.f}).empty());  // outside
  EXPECT_TRUE(voxels_in_box(tree_, {0.5f, 0.f, 0.f}, {0.f, 1.f, 1.f}).empty());   // min > max
  EXPECT_TRUE(voxels_in_box(tree_, {kNan, 0.f, 0.f}, {1.f, 1.f, 1.f}).empty());
  EXPECT_FALSE(key_box(tree_, {0.f, 0.f, 0.f}, {kNan, 1.f, 1.f}).has_value());

  const auto box = key_box(tree_, {-0.05f, 0.0f, 0.1f}, {0.25f, 0.0f, 0.1f});
  ASSERT_TRUE(box.has_value());
  EXPECT_EQ(box->min, octomap::OcTreeKey(32767, 32768, 32769));
  EXPECT_EQ(box->max, octomap::OcTreeKey(32770, 32768, 32769));
}

TEST(MapKeyRangeTest, LeafKeyRangeMatchesOctoMapChildKeys) {
  // Depth 16: the key itself; depth 15 (key k covers k-1..k); the root covers everything.
  const octomap::OcTreeKey k(32769, 32767, 100);
  EXPECT_EQ(leaf_key_range(k, 16).min, k);
  EXPECT_EQ(leaf_key_range(k, 16).max, k);
  EXPECT_EQ(leaf_key_range(k, 15).min, octomap::OcTreeKey(32768, 32766, 99));
  EXPECT_EQ(leaf_key_range(k, 15).max, k);
  const KeyBox root = leaf_key_range(octomap::OcTreeKey(32768, 32768, 32768), 0);
  EXPECT_EQ(root.min, octomap::OcTreeKey(0, 0, 0));
  EXPECT_EQ(root.max, octomap::OcTreeKey(65535, 65535, 65535));
  EXPECT_TRUE(key_boxes_overlap(root, {k, k}));
  EXPECT_FALSE(
      key_boxes_overlap({k, k}, leaf_key_range(octomap::OcTreeKey(32771, 32767, 100), 15)));
}

}  // namespace
}  // namespace semex
