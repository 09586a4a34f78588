#include "semex/mapping/voxel_key.hpp"

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <cmath>
#include <random>

#include "semex/mapping/fast_log.hpp"
#include "semex/mapping/sensor_model.hpp"

namespace semex {
namespace {

TEST(VoxelKey, MortonCodeRoundTrips) {
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> key(0, 0xFFFF);
  for (int i = 0; i < 1000; ++i) {
    const octomap::OcTreeKey k(static_cast<octomap::key_type>(key(rng)),
                               static_cast<octomap::key_type>(key(rng)),
                               static_cast<octomap::key_type>(key(rng)));
    EXPECT_EQ(key_of_morton(morton_code(k)), k);
  }
  EXPECT_EQ(morton_code(octomap::OcTreeKey(1, 0, 0)), 1u);
  EXPECT_EQ(morton_code(octomap::OcTreeKey(0, 1, 0)), 2u);
  EXPECT_EQ(morton_code(octomap::OcTreeKey(0, 0, 1)), 4u);
  EXPECT_EQ(morton_code(octomap::OcTreeKey(2, 0, 0)), 8u);
  EXPECT_EQ(morton_code(octomap::OcTreeKey(0xFFFF, 0xFFFF, 0xFFFF)), (std::uint64_t{1} << 48) - 1);
}

TEST(VoxelKey, MortonDigitsAreOctomapChildIndices) {
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> key(0, 0xFFFF);
  for (int i = 0; i < 200; ++i) {
    const octomap::OcTreeKey k(static_cast<octomap::key_type>(key(rng)),
                               static_cast<octomap::key_type>(key(rng)),
                               static_cast<octomap::key_type>(key(rng)));
    const std::uint64_t m = morton_code(k);
    for (int depth = 0; depth < kTreeDepth; ++depth) {
      const int level = kTreeDepth - 1 - depth;
      EXPECT_EQ((m >> (3 * level)) & 7u, octomap::computeChildIdx(k, level));
    }
  }
}

TEST(VoxelKey, GridKeysEqualOctomapKeys) {
  const octomap::OcTree tree(0.4);
  const VoxelGrid grid(0.4);
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> coord(-100.0f, 100.0f);
  for (int i = 0; i < 1000; ++i) {
    const octomap::point3d p(coord(rng), coord(rng), coord(rng));
    octomap::OcTreeKey ours;
    ASSERT_TRUE(grid.point_to_key(p.x(), p.y(), p.z(), ours));
    EXPECT_EQ(ours, tree.coordToKey(p));
    EXPECT_DOUBLE_EQ(grid.key_to_coord(ours[0]), tree.keyToCoord(ours[0]));
  }
}

TEST(FastLog, MatchesStdLog) {
  for (float x = 1e-6f; x <= 1.0f; x *= 1.01f) {
    EXPECT_NEAR(fast_log(x), std::log(x), 2e-6f * std::fabs(std::log(x)) + 2e-7f) << x;
  }
  EXPECT_NEAR(fast_log(1.0f), 0.0f, 1e-7f);
  EXPECT_NEAR(fast_log(0.5f), -0.69314718f, 1e-7f);
  EXPECT_NEAR(fast_log(1.41421f), 0.34657f, 1e-5f);
  EXPECT_NEAR(fast_log(1.41422f), 0.34658f, 1e-5f);
  for (double x = 1e-190; x <= 1.0; x *= 1.7) {
    EXPECT_NEAR(fast_log(x), std::log(x), 2e-7 * std::fabs(std::log(x)) + 2e-7) << x;
  }
}

// Hand values: sigma = 0.005 r^2, p_in = erf(0.4 / (2 sqrt 2 sigma)).
TEST(SensorModel, EndpointProbabilityFollowsTheCdfModel) {
  EXPECT_NEAR(endpoint_in_voxel_probability(5.0, 0.005, 0.4), 0.8904014, 1e-6);  // x = 1.6
  EXPECT_NEAR(endpoint_in_voxel_probability(7.0, 0.005, 0.4), 0.5856866, 1e-6);
  EXPECT_NEAR(endpoint_in_voxel_probability(8.0, 0.005, 0.4), 0.4680289, 1e-6);
  EXPECT_NEAR(endpoint_in_voxel_probability(2.0, 0.005, 0.4), 1.0, 1e-12);  // x = 10
  EXPECT_EQ(endpoint_in_voxel_probability(5.0, 0.0, 0.4), 1.0);             // exact depth
  EXPECT_NEAR(endpoint_hit_probability(5.0, 0.005, 0.4, 0.7), 0.7, 1e-12);
  EXPECT_NEAR(endpoint_hit_probability(5.0, 0.005, 0.4, 0.95), 0.8904014, 1e-6);
  EXPECT_NEAR(endpoint_hit_probability(7.0, 0.005, 0.4, 0.7), 0.5856866, 1e-6);
}

TEST(SensorModel, LogOddsHandValues) {
  EXPECT_NEAR(log_odds(0.7), 0.8472979f, 1e-6f);
  EXPECT_NEAR(log_odds(0.4), -0.4054651f, 1e-6f);
  EXPECT_NEAR(log_odds(0.97), 3.4760987f, 1e-6f);
  EXPECT_NEAR(probability_of_log_odds(0.8472979), 0.7, 1e-7);
}

}  // namespace
}  // namespace semex
