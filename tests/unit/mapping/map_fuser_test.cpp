// MapFuser on hand-made clouds: the CDF endpoint model, p_free, clamping, occupied wins,
// one update per voxel per frame, the semantic product, free rays and every rejection.

#include "semex/mapping/map_fuser.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "semex/mapping/voxel_key.hpp"
namespace semex {
namespace {

constexpr float kMiss = -0.4054651f;  // log-odds of p_free = 0.4 (and OctoMap's prob_miss)
constexpr float kHit = 0.8472979f;    // log-odds of 0.7

MappingConfig config_for(FusionMode mode, double p_hit_max = 0.95) {
  MappingConfig c;
  c.mode = mode;
  c.resolution = 0.4;
  c.p_hit_max = p_hit_max;
  c.depth_noise_lambda_a = 0.005;
  return c;
}

// A cloud from `origin` with the given returns, each with distribution `probs[i]` (K = the
// size of the first distribution; empty = no classes).
SemanticCloud cloud_of(const Eigen::Vector3f& origin, const std::vector<Eigen::Vector3f>& points,
                       const std::vector<std::vector<float>>& probs = {}) {
  SemanticCloud c;
  c.frame_id = 7;
  c.origin_W = origin;
  c.points = points;
  for (const auto& p : points) c.ranges.push_back((p - origin).norm());
  c.num_classes = probs.empty() ? 0 : static_cast<int>(probs.front().size());
  for (const auto& row : probs) c.probs.insert(c.probs.end(), row.begin(), row.end());
  return c;
}

// The voxel (key x = kKeyOffset + i, y = z = kKeyOffset) on the x axis row through 0.2.
const SemanticOcTreeNode* row_voxel(const SemanticOcTree& tree, int i) {
  return tree.search(
      octomap::OcTreeKey(static_cast<octomap::key_type>(kKeyOffset + i), kKeyOffset, kKeyOffset));
}

// The class probabilities of row voxel i against hand-computed values (three classes).
void expect_class_probabilities(const SemanticOcTree& tree, int i,
                                const std::array<float, 3>& expected) {
  const SemanticOcTreeNode* voxel = row_voxel(tree, i);
  ASSERT_NE(voxel, nullptr) << i;
  const ClassArray p = voxel->probabilities(3);
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(p[c], expected[c], 2e-6f) << "voxel " << i << " class " << c;
}

TEST(MapFuser, FusesEndpointWithCdfModel) {
  MapFuser fuser(config_for(FusionMode::kGeometric), 3);
  auto tree = make_semantic_octree(fuser.config(), 3);
  // Range 4.8 m: sigma = 0.1152, p_in = erf(0.4 / (2 sqrt2 sigma)) = 0.9174558.
  const FusionResult r = fuser.fuse(cloud_of({0.2f, 0.2f, 0.2f}, {{5.0f, 0.2f, 0.2f}}), *tree);
  ASSERT_TRUE(r.ok()) << r.detail;
  ASSERT_NE(row_voxel(*tree, 12), nullptr);
  EXPECT_NEAR(row_voxel(*tree, 12)->getLogOdds(), 2.4082706f, 1e-5f);
  for (int i = 0; i < 12; ++i) {
    ASSERT_NE(row_voxel(*tree, i), nullptr) << i;
    EXPECT_FLOAT_EQ(row_voxel(*tree, i)->getLogOdds(), kMiss) << i;
  }
  EXPECT_EQ(row_voxel(*tree, 13), nullptr);
  EXPECT_EQ(r.stats.points, 1u);
  EXPECT_EQ(r.stats.endpoint_voxels, 1u);
  EXPECT_EQ(r.stats.occupied_updates, 1u);
  EXPECT_EQ(r.stats.free_updates, 12u);
  EXPECT_EQ(r.stats.rays, 1u);
  EXPECT_EQ(r.stats.class_updates, 0u);  // geometric mode: no classes
}

TEST(MapFuser, HitProbabilityIsCappedByPHitMax) {
  MapFuser fuser(config_for(FusionMode::kGeometric, 0.7), 3);
  auto tree = make_semantic_octree(fuser.config(), 3);
  ASSERT_TRUE(fuser.fuse(cloud_of({0.2f, 0.2f, 0.2f}, {{5.0f, 0.2f, 0.2f}}), *tree).ok());
  EXPECT_FLOAT_EQ(row_voxel(*tree, 12)->getLogOdds(), kHit);
}

TEST(MapFuser, NearestReturnInAVoxelSetsItsHitProbability) {
  MapFuser fuser(config_for(FusionMode::kGeometric), 3);
  auto tree = make_semantic_octree(fuser.config(), 3);
  // Both in voxel x in [6.8, 7.2): ranges 7.0 (p_in 0.5857) and 6.9 (p_in 0.5992).
  ASSERT_TRUE(
      fuser.fuse(cloud_of({0.1f, 0.2f, 0.2f}, {{7.1f, 0.2f, 0.2f}, {7.0f, 0.2f, 0.2f}}), *tree)
          .ok());
  EXPECT_NEAR(row_voxel(*tree, 17)->getLogOdds(), 0.4020542f, 1e-5f);
}

TEST(MapFuser, UninformativeEndpointIsNeitherHitNorCleared) {
  MapFuser fuser(config_for(FusionMode::kGeometric), 3);
  auto tree = make_semantic_octree(fuser.config(), 3);
  // Range 8.0 m: p_in = 0.468 <= 0.5. The second return, 9 m away on the same line, has its
  // ray through the first one's voxel (x key 20), which must stay untouched.
  const FusionResult r =
      fuser.fuse(cloud_of({0.1f, 0.2f, 0.2f}, {{8.1f, 0.2f, 0.2f}, {9.1f, 0.2f, 0.2f}}), *tree);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(row_voxel(*tree, 20), nullptr);
  EXPECT_EQ(row_voxel(*tree, 22), nullptr);
  EXPECT_FLOAT_EQ(row_voxel(*tree, 19)->getLogOdds(), kMiss);
  EXPECT_FLOAT_EQ(row_voxel(*tree, 21)->getLogOdds(), kMiss);
  EXPECT_EQ(r.stats.uninformative_endpoints, 2u);
  EXPECT_EQ(r.stats.occupied_updates, 0u);
}

TEST(MapFuser, OccupiedWinsOverFreeInOneFrame) {
  MapFuser fuser(config_for(FusionMode::kOctomap), 3);
  auto tree = make_semantic_octree(fuser.config(), 3);
  // The ray to x = 5.1 (key 12) passes through the voxel of the return at x = 2.1 (key 5).
  ASSERT_TRUE(
      fuser.fuse(cloud_of({0.1f, 0.2f, 0.2f}, {{2.1f, 0.2f, 0.2f}, {5.1f, 0.2f, 0.2f}}), *tree)
          .ok());
  EXPECT_FLOAT_EQ(row_voxel(*tree, 5)->getLogOdds(), kHit);
  EXPECT_FLOAT_EQ(row_voxel(*tree, 12)->getLogOdds(), kHit);
  for (int i : {0, 4, 6, 11}) EXPECT_FLOAT_EQ(row_voxel(*tree, i)->getLogOdds(), kMiss) << i;
}

TEST(MapFuser, OneUpdatePerVoxelPerFrame) {
  MapFuser fuser(config_for(FusionMode::kOctomap), 3);
  auto tree = make_semantic_octree(fuser.config(), 3);
  std::vector<Eigen::Vector3f> points;
  for (int i = 0; i < 50; ++i)
    points.emplace_back(3.21f + 0.005f * static_cast<float>(i), 0.25f, 0.3f);
  const FusionResult r = fuser.fuse(cloud_of({0.1f, 0.2f, 0.2f}, points), *tree);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.stats.endpoint_voxels, 1u);
  EXPECT_EQ(r.stats.rays, 1u);
  EXPECT_FLOAT_EQ(row_voxel(*tree, 8)->getLogOdds(), kHit);
}

TEST(MapFuser, LogOddsAreClamped) {
  MapFuser fuser(config_for(FusionMode::kOctomap), 3);
  auto tree = make_semantic_octree(fuser.config(), 3);
  const SemanticCloud cloud = cloud_of({0.1f, 0.2f, 0.2f}, {{2.1f, 0.2f, 0.2f}});
  for (int frame = 0; frame < 4; ++frame) ASSERT_TRUE(fuser.fuse(cloud, *tree).ok());
  EXPECT_NEAR(row_voxel(*tree, 5)->getLogOdds(), 4 * kHit, 1e-5f);   // 3.389 < 3.476
  EXPECT_NEAR(row_voxel(*tree, 2)->getLogOdds(), 4 * kMiss, 1e-5f);  // -1.622 > -1.992
  ASSERT_TRUE(fuser.fuse(cloud, *tree).ok());
  EXPECT_NEAR(row_voxel(*tree, 5)->getLogOdds(), 3.4760987f, 1e-5f);   // clamp_max 0.97
  EXPECT_NEAR(row_voxel(*tree, 2)->getLogOdds(), -1.9924302f, 1e-5f);  // clamp_min 0.12
}

TEST(MapFuser, FusesClassesByNormalisedGeometricMeanThenBayesProduct) {
  MapFuser fuser(config_for(FusionMode::kSemantic), 3);
  auto tree = make_semantic_octree(fuser.config(), 3);
  const Eigen::Vector3f origin(0.1f, 0.2f, 0.2f);
  // Two returns in voxel x key 8 (3.2 .. 3.6 m): geometric mean of [.7 .2 .1] and [.5 .3 .2]
  // normalised = [0.6049296, 0.2504646, 0.1446058]; the prior is uniform.
  const FusionResult r = fuser.fuse(cloud_of(origin, {{3.3f, 0.2f, 0.2f}, {3.4f, 0.3f, 0.2f}},
                                             {{0.7f, 0.2f, 0.1f}, {0.5f, 0.3f, 0.2f}}),
                                    *tree);
  ASSERT_TRUE(r.ok()) << r.detail;
  EXPECT_EQ(r.stats.class_updates, 1u);
  expect_class_probabilities(*tree, 8, {0.6049296f, 0.2504646f, 0.1446058f});
  // Next frame, [.2 .6 .2]: posterior = normalised product = [0.4030367, 0.5006191, 0.0963442].
  ASSERT_TRUE(fuser.fuse(cloud_of(origin, {{3.3f, 0.2f, 0.2f}}, {{0.2f, 0.6f, 0.2f}}), *tree).ok());
  expect_class_probabilities(*tree, 8, {0.4030367f, 0.5006191f, 0.0963442f});
  EXPECT_EQ(row_voxel(*tree, 8)->most_likely(3), 1);
  // Traversed voxels get no class update.
  EXPECT_FALSE(row_voxel(*tree, 3)->observed());
}

TEST(MapFuser, MixingEachFrameWithTheUniformBoundsWhatOneFrameSays) {
  MappingConfig config = config_for(FusionMode::kSemantic);
  config.class_measurement_mixing = 0.3;
  MapFuser fuser(config, 3);
  auto tree = make_semantic_octree(fuser.config(), 3);
  const Eigen::Vector3f origin(0.1f, 0.2f, 0.2f);
  // q = [.7 .2 .1] -> 0.7 q + 0.1 = [0.59 0.24 0.17], the posterior from a uniform prior.
  ASSERT_TRUE(fuser.fuse(cloud_of(origin, {{3.3f, 0.2f, 0.2f}}, {{0.7f, 0.2f, 0.1f}}), *tree).ok());
  expect_class_probabilities(*tree, 8, {0.59f, 0.24f, 0.17f});
  // [.2 .6 .2] -> [0.24 0.52 0.24]; product [0.1416 0.1248 0.0408] / 0.3072. Unmixed the
  // second frame wins (FusesClassesByNormalisedGeometricMeanThenBayesProduct: 0.50 for 1).
  ASSERT_TRUE(fuser.fuse(cloud_of(origin, {{3.3f, 0.2f, 0.2f}}, {{0.2f, 0.6f, 0.2f}}), *tree).ok());
  expect_class_probabilities(*tree, 8, {0.4609375f, 0.40625f, 0.1328125f});
  EXPECT_EQ(row_voxel(*tree, 8)->most_likely(3), 0);
  // A certain frame says at most (0.7 + 0.1) / 0.1 = 8 for its class, however sure it is.
  ASSERT_TRUE(fuser.fuse(cloud_of(origin, {{5.3f, 0.2f, 0.2f}}, {{1.0f, 0.0f, 0.0f}}), *tree).ok());
  expect_class_probabilities(*tree, 13, {0.8f, 0.1f, 0.1f});
  // The frame's own row, which the vote tally reads, keeps its most likely class.
  const auto rows = fuser.last_applied_class_rows();
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_NEAR(rows[0], std::log(0.8f), 1e-5f);  // the pixel floor 1e-6 and fast_log
  EXPECT_NEAR(rows[1], std::log(0.1f), 1e-5f);
}

TEST(MapFuser, ManyReturnsAtASmallFloorKeepTheirExactMean) {
  // Floor 1e-8: each pixel's zero counts as 1e-16, and 40 such factors (1e-640) would
  // underflow a double; the product's logarithm is taken often enough that the row is the
  // exact geometric mean, log 1e-16 = -36.84 below the certain class.
  MappingConfig config = config_for(FusionMode::kSemantic);
  config.class_probability_floor = 1e-8;
  MapFuser fuser(config, 2);
  auto tree = make_semantic_octree(fuser.config(), 2);
  const Eigen::Vector3f origin(0.1f, 0.2f, 0.2f);
  std::vector<Eigen::Vector3f> points;
  std::vector<std::vector<float>> probs;
  for (int i = 0; i < 40; ++i) {
    points.emplace_back(3.3f, 0.05f + 0.005f * static_cast<float>(i), 0.2f);
    probs.push_back({1.0f, 0.0f});
  }
  ASSERT_TRUE(fuser.fuse(cloud_of(origin, points, probs), *tree).ok());
  const auto rows = fuser.last_applied_class_rows();
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_NEAR(rows[1] - rows[0], std::log(1e-16f), 1e-3f);
}

TEST(MapFuser, ClassFloorLetsTheMapChangeItsMind) {
  MapFuser fuser(config_for(FusionMode::kSemantic), 3);
  auto tree = make_semantic_octree(fuser.config(), 3);
  const Eigen::Vector3f origin(0.1f, 0.2f, 0.2f);
  for (int i = 0; i < 20; ++i) {
    ASSERT_TRUE(
        fuser.fuse(cloud_of(origin, {{3.3f, 0.2f, 0.2f}}, {{0.98f, 0.01f, 0.01f}}), *tree).ok());
  }
  const auto& lp = row_voxel(*tree, 8)->log_probabilities();
  EXPECT_NEAR(lp[1], std::log(1e-3f), 1e-5f);  // floored, not -92
  int frames = 0;
  while (row_voxel(*tree, 8)->most_likely(3) != 1 && frames < 10) {
    ASSERT_TRUE(
        fuser.fuse(cloud_of(origin, {{3.3f, 0.2f, 0.2f}}, {{0.01f, 0.98f, 0.01f}}), *tree).ok());
    ++frames;
  }
  // From the floor: log(0.998/0.001) = 6.9 to overcome, 4.58 per frame: two frames.
  EXPECT_EQ(frames, 2);
}

TEST(MapFuser, FreeRaysClearUpToTheirEndAndHitNothing) {
  MapFuser fuser(config_for(FusionMode::kGeometric), 3);
  auto tree = make_semantic_octree(fuser.config(), 3);
  SemanticCloud cloud = cloud_of({0.1f, 0.2f, 0.2f}, {});
  cloud.free_ray_ends = {{4.1f, 0.2f, 0.2f}};  // key 10
  const FusionResult r = fuser.fuse(cloud, *tree);
  ASSERT_TRUE(r.ok());
  for (int i = 0; i < 10; ++i) EXPECT_FLOAT_EQ(row_voxel(*tree, i)->getLogOdds(), kMiss) << i;
  EXPECT_EQ(row_voxel(*tree, 10), nullptr);
  EXPECT_EQ(r.stats.rays, 1u);
  EXPECT_EQ(r.stats.occupied_updates, 0u);
}

// free_ray_margin_sigmas = 2 (lambda_a 0.005): a ray stops 2 * 0.005 * r^2 short of its end.
MappingConfig with_margin(FusionMode mode) {
  MappingConfig c = config_for(mode);
  c.free_ray_margin_sigmas = 2.0;
  return c;
}

TEST(MapFuser, MarginStopsTheRayShortOfItsReturn) {
  MapFuser fuser(with_margin(FusionMode::kGeometric), 3);
  auto tree = make_semantic_octree(fuser.config(), 3);
  // Range 4.8 m: margin 2 * 0.1152 = 0.2304 m. The ray to the endpoint voxel's centre
  // (x = 5.0, key 12) ends at x = 4.7696, in key 11, which it does not clear.
  const FusionResult r = fuser.fuse(cloud_of({0.2f, 0.2f, 0.2f}, {{5.0f, 0.2f, 0.2f}}), *tree);
  ASSERT_TRUE(r.ok()) << r.detail;
  EXPECT_NEAR(row_voxel(*tree, 12)->getLogOdds(), 2.4082706f, 1e-5f);  // the hit is unchanged
  for (int i = 0; i < 11; ++i) EXPECT_FLOAT_EQ(row_voxel(*tree, i)->getLogOdds(), kMiss) << i;
  EXPECT_EQ(row_voxel(*tree, 11), nullptr);
  EXPECT_EQ(r.stats.free_updates, 11u);
}

TEST(MapFuser, MarginKeepsAFarReturnFromClearingThroughItsSurface) {
  MapFuser fuser(with_margin(FusionMode::kGeometric), 3);
  auto tree = make_semantic_octree(fuser.config(), 3);
  // Range 9.0 m (uninformative, p_in <= 0.5): margin 2 * 0.405 = 0.81 m. The ray to x = 9.0
  // ends at x = 8.19 (key 20): keys 20 to 22 stay untouched; without the margin the ray
  // clears up to key 21.
  const FusionResult r = fuser.fuse(cloud_of({0.1f, 0.2f, 0.2f}, {{9.1f, 0.2f, 0.2f}}), *tree);
  ASSERT_TRUE(r.ok());
  for (int i = 0; i < 20; ++i) EXPECT_FLOAT_EQ(row_voxel(*tree, i)->getLogOdds(), kMiss) << i;
  for (int i : {20, 21, 22}) EXPECT_EQ(row_voxel(*tree, i), nullptr) << i;
}

TEST(MapFuser, MarginShortensANoReturnRayByTheNoiseAtItsEnd) {
  MapFuser fuser(with_margin(FusionMode::kGeometric), 3);
  auto tree = make_semantic_octree(fuser.config(), 3);
  SemanticCloud cloud = cloud_of({0.1f, 0.2f, 0.2f}, {});
  // End voxel key 25 (centre x = 10.2, 10.1 m away): margin 2 * 0.005 * 10.1^2 = 1.0201 m,
  // so the ray ends at x = 9.1799 (key 22) and clears keys 0 to 21.
  cloud.free_ray_ends = {{10.1f, 0.2f, 0.2f}};
  ASSERT_TRUE(fuser.fuse(cloud, *tree).ok());
  for (int i = 0; i < 22; ++i) EXPECT_FLOAT_EQ(row_voxel(*tree, i)->getLogOdds(), kMiss) << i;
  for (int i : {22, 23, 24, 25}) EXPECT_EQ(row_voxel(*tree, i), nullptr) << i;
}

TEST(MapFuser, OctomapModeIgnoresTheMargin) {
  MapFuser fuser(with_margin(FusionMode::kOctomap), 3);
  auto tree = make_semantic_octree(fuser.config(), 3);
  ASSERT_TRUE(fuser.fuse(cloud_of({0.2f, 0.2f, 0.2f}, {{5.0f, 0.2f, 0.2f}}), *tree).ok());
  for (int i = 0; i < 12; ++i) EXPECT_FLOAT_EQ(row_voxel(*tree, i)->getLogOdds(), kMiss) << i;
}

TEST(MapFuser, ARayNoLongerThanItsMarginClearsNothing) {
  MappingConfig c = with_margin(FusionMode::kGeometric);
  // Margin 10 * 0.5 * 4.8^2 = 115 m, longer than the 4.8 m ray.
  c.free_ray_margin_sigmas = 10.0;
  c.depth_noise_lambda_a = 0.5;
  MapFuser fuser(c, 3);
  auto tree = make_semantic_octree(fuser.config(), 3);
  const FusionResult r = fuser.fuse(cloud_of({0.2f, 0.2f, 0.2f}, {{5.0f, 0.2f, 0.2f}}), *tree);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.stats.free_updates, 0u);
  EXPECT_EQ(row_voxel(*tree, 0), nullptr);
}

// The voxel of keys (kKeyOffset + i, kKeyOffset + j, kKeyOffset).
const SemanticOcTreeNode* plane_voxel(const SemanticOcTree& tree, int i, int j) {
  return tree.search(octomap::OcTreeKey(static_cast<octomap::key_type>(kKeyOffset + i),
                                        static_cast<octomap::key_type>(kKeyOffset + j),
                                        kKeyOffset));
}

// Two returns in the endpoint voxel of keys (12, 1): x in [4.8, 5.2), y in [0.4, 0.8). The
// ray to its centre (5.0, 0.6) crosses y = 0.4 at x = 2.6, so it clears keys (6..11, 1); the
// ray to the nearest return (4.81, 0.41) crosses it at x = 4.59 and clears keys (0..11, 0)
// and (11, 1) only.
SemanticCloud corner_cloud() {
  return cloud_of({0.2f, 0.2f, 0.2f}, {{5.15f, 0.75f, 0.2f}, {4.81f, 0.41f, 0.2f}});
}

TEST(MapFuser, ARayToTheNearestReturnClearsOnlyWhatThatPixelsRayCrossed) {
  MappingConfig c = config_for(FusionMode::kGeometric);
  c.ray_end = RayEnd::kNearestReturn;
  MapFuser fuser(c, 3);
  auto tree = make_semantic_octree(fuser.config(), 3);
  ASSERT_TRUE(fuser.fuse(corner_cloud(), *tree).ok());
  for (int i = 0; i <= 11; ++i) {
    ASSERT_NE(plane_voxel(*tree, i, 0), nullptr) << i;
    EXPECT_FLOAT_EQ(plane_voxel(*tree, i, 0)->getLogOdds(), kMiss) << i;
  }
  for (int i = 6; i <= 10; ++i) EXPECT_EQ(plane_voxel(*tree, i, 1), nullptr) << i;
  EXPECT_FLOAT_EQ(plane_voxel(*tree, 11, 1)->getLogOdds(), kMiss);
  EXPECT_GT(plane_voxel(*tree, 12, 1)->getLogOdds(), 0.0f);  // the endpoint: a hit
}

TEST(MapFuser, ARayToTheVoxelCentreIsOctomapsAndTheOctomapModeKeepsIt) {
  for (FusionMode mode : {FusionMode::kGeometric, FusionMode::kOctomap}) {
    MappingConfig c = config_for(mode);
    c.ray_end = mode == FusionMode::kOctomap ? RayEnd::kNearestReturn : RayEnd::kVoxelCentre;
    MapFuser fuser(c, 3);
    auto tree = make_semantic_octree(fuser.config(), 3);
    ASSERT_TRUE(fuser.fuse(corner_cloud(), *tree).ok());
    for (int i = 6; i <= 11; ++i) {
      ASSERT_NE(plane_voxel(*tree, i, 1), nullptr) << i;
      EXPECT_FLOAT_EQ(plane_voxel(*tree, i, 1)->getLogOdds(), kMiss) << i;
    }
    for (int i = 7; i <= 11; ++i) EXPECT_EQ(plane_voxel(*tree, i, 0), nullptr) << i;
  }
}

// keep_grazed: a ray from (0.2, 0.2, 0.2) to a return at (8.0, 0.75, 0.2) crosses the voxels
// of keys (9, 1), (10, 1) and (11, 1); a second return at (4.05, 0.3, 0.2), 3.85 m away, lies in
// key (10, 0), a neighbour of all three. Key (10, 1)'s centre (4.2, 0.6) is 4.02 m away and
// (11, 1)'s 4.44 m: beside the return at its depth. Key (9, 1)'s centre is 3.62 m away: in
// front of it.
void expect_grazed_voxels(bool keep_grazed) {
  MappingConfig c = config_for(FusionMode::kGeometric);
  c.ray_end = RayEnd::kNearestReturn;
  c.keep_grazed = keep_grazed;
  MapFuser fuser(c, 3);
  auto tree = make_semantic_octree(fuser.config(), 3);
  const auto key = [](int i, int j) {
    return octomap::OcTreeKey(static_cast<octomap::key_type>(kKeyOffset + i),
                              static_cast<octomap::key_type>(kKeyOffset + j), kKeyOffset);
  };
  tree->updateNode(key(9, 1), 2.0f);   // occupied, in front of the return
  tree->updateNode(key(10, 1), 2.0f);  // occupied, beside it
  const FusionResult r =
      fuser.fuse(cloud_of({0.2f, 0.2f, 0.2f}, {{8.0f, 0.75f, 0.2f}, {4.05f, 0.3f, 0.2f}}), *tree);
  ASSERT_TRUE(r.ok()) << r.detail;
  EXPECT_FLOAT_EQ(plane_voxel(*tree, 9, 1)->getLogOdds(), 2.0f + kMiss);
  EXPECT_FLOAT_EQ(plane_voxel(*tree, 10, 1)->getLogOdds(), keep_grazed ? 2.0f : 2.0f + kMiss);
  // Never occupied: beside the return, and still cleared.
  EXPECT_FLOAT_EQ(plane_voxel(*tree, 11, 1)->getLogOdds(), kMiss);
  if (keep_grazed) {
    EXPECT_GE(r.stats.grazed_updates, 2u);  // keys (10, 1) and (11, 1) at least
  } else {
    EXPECT_EQ(r.stats.grazed_updates, 0u);
  }
}

TEST(MapFuser, KeepGrazedLetsAnOccupiedVoxelBesideAReturnIgnoreTheMiss) {
  expect_grazed_voxels(true);
}

TEST(MapFuser, WithoutKeepGrazedEveryCrossedVoxelIsMissed) { expect_grazed_voxels(false); }

TEST(MapFuser, FreeRaysEndingInOneVoxelAreCastOnce) {
  MapFuser fuser(config_for(FusionMode::kGeometric), 3);
  auto tree = make_semantic_octree(fuser.config(), 3);
  SemanticCloud cloud = cloud_of({0.1f, 0.2f, 0.2f}, {});
  // Three ends in the voxel of key 10, one in key 12, one outside the map (no key).
  cloud.free_ray_ends = {{4.1f, 0.2f, 0.2f},
                         {4.2f, 0.3f, 0.1f},
                         {4.3f, 0.35f, 0.05f},
                         {4.9f, 0.2f, 0.2f},
                         {1e6f, 0.2f, 0.2f}};
  const FusionResult r = fuser.fuse(cloud, *tree);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.stats.free_rays, 5u);
  EXPECT_EQ(r.stats.free_rays_outside_map, 1u);
  EXPECT_EQ(r.stats.rays, 2u);
  for (int i = 0; i < 12; ++i) EXPECT_FLOAT_EQ(row_voxel(*tree, i)->getLogOdds(), kMiss) << i;
  EXPECT_EQ(row_voxel(*tree, 12), nullptr);
}

TEST(MapFuser, APointMergedFromSeveralReturnsCountsAsAllOfThem) {
  // Nine returns of [.9 .05 .05] and one of [.01 .98 .01] in voxel 8, as ten points and as
  // the voxel filter gives them (one point holding the nine). Weighted geometric mean:
  // normalise(.9^.9 .01^.1, .05^.9 .98^.1, .05^.9 .01^.1) = [0.8392811, 0.0984657, 0.0622533].
  const Eigen::Vector3f origin(0.1f, 0.2f, 0.2f);
  const std::vector<float> many = {0.9f, 0.05f, 0.05f}, one = {0.01f, 0.98f, 0.01f};
  std::vector<Eigen::Vector3f> points(9, Eigen::Vector3f(3.3f, 0.2f, 0.2f));
  points.emplace_back(3.4f, 0.3f, 0.2f);
  std::vector<std::vector<float>> probs(9, many);
  probs.push_back(one);
  SemanticCloud merged = cloud_of(origin, {{3.3f, 0.2f, 0.2f}, {3.4f, 0.3f, 0.2f}}, {many, one});
  merged.returns = {9, 1};
  for (const SemanticCloud& cloud : {cloud_of(origin, points, probs), merged}) {
    MapFuser fuser(config_for(FusionMode::kSemantic), 3);
    auto tree = make_semantic_octree(fuser.config(), 3);
    const FusionResult r = fuser.fuse(cloud, *tree);
    ASSERT_TRUE(r.ok()) << r.detail;
    EXPECT_EQ(r.stats.class_updates, 1u);
    expect_class_probabilities(*tree, 8, {0.8392811f, 0.0984657f, 0.0622533f});
  }
}

TEST(MapFuser, RejectsACloudWhoseRangesOrReturnCountsAreNotOnePerPoint) {
  MapFuser fuser(config_for(FusionMode::kSemantic), 3);
  auto tree = make_semantic_octree(fuser.config(), 3);
  const auto cloud = [] {
    return cloud_of({0.1f, 0.2f, 0.2f}, {{2.1f, 0.2f, 0.2f}, {2.5f, 0.2f, 0.2f}},
                    {{0.5f, 0.3f, 0.2f}, {0.5f, 0.3f, 0.2f}});
  };
  SemanticCloud no_ranges = cloud();
  no_ranges.ranges.pop_back();
  SemanticCloud short_returns = cloud();
  short_returns.returns = {3};
  SemanticCloud zero_returns = cloud();
  zero_returns.returns = {3, 0};
  for (const SemanticCloud& bad : {no_ranges, short_returns, zero_returns}) {
    const FusionResult r = fuser.fuse(bad, *tree);
    EXPECT_EQ(r.reason, FusionReject::kMalformedCloud);
    EXPECT_NE(r.detail.find("frame 7: 2 points"), std::string::npos) << r.detail;
  }
  EXPECT_EQ(tree->size(), 0u);  // nothing written
  EXPECT_EQ(to_string(FusionReject::kMalformedCloud), "malformed_cloud");
}

TEST(MapFuser, RejectsACloudWithAnotherClassCount) {
  MapFuser fuser(config_for(FusionMode::kSemantic), 3);
  auto tree = make_semantic_octree(fuser.config(), 3);
  const FusionResult r =
      fuser.fuse(cloud_of({0.1f, 0.2f, 0.2f}, {{2.1f, 0.2f, 0.2f}}, {{0.5f, 0.5f}}), *tree);
  EXPECT_EQ(r.reason, FusionReject::kWrongClassCount);
  EXPECT_NE(r.detail.find("frame 7"), std::string::npos) << r.detail;
  EXPECT_EQ(tree->size(), 0u);  // nothing written
}

TEST(MapFuser, RejectsABadOrigin) {
  MapFuser fuser(config_for(FusionMode::kGeometric), 3);
  auto tree = make_semantic_octree(fuser.config(), 3);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  FusionResult r = fuser.fuse(cloud_of({nan, 0.2f, 0.2f}, {{2.1f, 0.2f, 0.2f}}), *tree);
  EXPECT_EQ(r.reason, FusionReject::kBadOrigin);
  r = fuser.fuse(cloud_of({1e5f, 0.2f, 0.2f}, {{2.1f, 0.2f, 0.2f}}), *tree);  // beyond 13 km
  EXPECT_EQ(r.reason, FusionReject::kBadOrigin);
  EXPECT_EQ(to_string(r.reason), "bad_origin");
  EXPECT_EQ(tree->size(), 0u);
}

TEST(MapFuser, CountsReturnsOutsideTheMapAndFusesTheRest) {
  MapFuser fuser(config_for(FusionMode::kOctomap), 3);
  auto tree = make_semantic_octree(fuser.config(), 3);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const FusionResult r =
      fuser.fuse(cloud_of({0.1f, 0.2f, 0.2f},
                          {{nan, 0.2f, 0.2f}, {2.1f, 0.2f, 0.2f}, {inf, 0, 0}, {2e4f, 0, 0}}),
                 *tree);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.stats.points_outside_map, 3u);
  EXPECT_FLOAT_EQ(row_voxel(*tree, 5)->getLogOdds(), kHit);
}

TEST(MapFuser, RejectsAFrameTooLargeForTheWindow) {
  MappingConfig c = config_for(FusionMode::kOctomap);
  c.resolution = 0.01;  // keys span +-327 m
  MapFuser fuser(c, 3);
  auto tree = make_semantic_octree(c, 3);
  const FusionResult r = fuser.fuse(
      cloud_of({0.0f, 0.0f, 0.0f}, {{300.0f, 0.0f, 0.0f}, {0.0f, 300.0f, 0.0f}, {0, 0, 300.0f}}),
      *tree);
  EXPECT_EQ(r.reason, FusionReject::kExtentTooLarge);
  EXPECT_NE(r.detail.find("coarser resolution"), std::string::npos) << r.detail;
}

TEST(MapFuser, ApplyRefusesATreeOfAnotherResolutionOrClassCount) {
  MapFuser fuser(config_for(FusionMode::kOctomap), 3);
  SemanticOcTree coarse(0.8, 3);
  SemanticOcTree other_k(0.4, 4);
  ASSERT_TRUE(fuser.prepare(cloud_of({0.1f, 0.2f, 0.2f}, {{2.1f, 0.2f, 0.2f}})).ok());
  EXPECT_THROW(fuser.apply(coarse), std::invalid_argument);
  EXPECT_THROW(fuser.apply(other_k), std::invalid_argument);
}

// A rejected prepare() discards what an accepted one before it prepared: apply() then writes
// nothing, and no updates are reported for the planner's mirror.
TEST(MapFuser, ApplyAfterARejectedPrepareWritesNothing) {
  MapFuser fuser(config_for(FusionMode::kGeometric), 3);
  auto tree = make_semantic_octree(fuser.config(), 3);
  ASSERT_TRUE(fuser.prepare(cloud_of({0.1f, 0.2f, 0.2f}, {{2.1f, 0.2f, 0.2f}})).ok());
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const FusionResult rejected = fuser.prepare(cloud_of({nan, 0.2f, 0.2f}, {{2.1f, 0.2f, 0.2f}}));
  ASSERT_EQ(rejected.reason, FusionReject::kBadOrigin);
  EXPECT_NO_THROW((void)fuser.apply(*tree));
  EXPECT_EQ(tree->size(), 0u);
  EXPECT_TRUE(fuser.last_applied_updates().empty());
  EXPECT_TRUE(fuser.last_applied_class_rows().empty());
}

TEST(MapFuser, EmptyCloudChangesNothing) {
  MapFuser fuser(config_for(FusionMode::kSemantic), 3);
  auto tree = make_semantic_octree(fuser.config(), 3);
  SemanticCloud cloud = cloud_of({0.1f, 0.2f, 0.2f}, {});
  cloud.num_classes = 3;
  const FusionResult r = fuser.fuse(cloud, *tree);
  ASSERT_TRUE(r.ok()) << r.detail;
  EXPECT_EQ(tree->size(), 0u);
}

TEST(MakeSemanticOctree, TakesTheConfigsThresholds) {
  MappingConfig c;
  c.clamp_min = 0.2;
  c.clamp_max = 0.9;
  c.occupied_threshold = 0.6;
  auto tree = make_semantic_octree(c, 5);
  EXPECT_NEAR(tree->getClampingThresMin(), 0.2, 1e-6);
  EXPECT_NEAR(tree->getClampingThresMax(), 0.9, 1e-6);
  EXPECT_NEAR(tree->getOccupancyThres(), 0.6, 1e-6);
  EXPECT_NEAR(tree->log_floor(), std::log(1e-3f), 1e-6f);
  EXPECT_EQ(tree->num_classes(), 5);
}

}  // namespace
}  // namespace semex
