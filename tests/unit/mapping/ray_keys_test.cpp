#include "semex/mapping/ray_keys.hpp"

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <random>
#include <vector>

namespace semex {
namespace {

std::vector<octomap::OcTreeKey> our_ray(const VoxelGrid& grid, const octomap::point3d& a,
                                        const octomap::point3d& b, bool* ok = nullptr) {
  std::vector<octomap::OcTreeKey> keys;
  const float o[3] = {a.x(), a.y(), a.z()};
  const float e[3] = {b.x(), b.y(), b.z()};
  const bool r =
      for_each_ray_key(grid, o, e, [&](const octomap::OcTreeKey& k) { keys.push_back(k); });
  if (ok != nullptr) *ok = r;
  return keys;
}

std::vector<octomap::OcTreeKey> octomap_ray(const octomap::OcTree& tree, const octomap::point3d& a,
                                            const octomap::point3d& b) {
  octomap::KeyRay ray;
  EXPECT_TRUE(tree.computeRayKeys(a, b, ray));
  return {ray.begin(), ray.end()};
}

TEST(RayKeys, MatchesOctomapComputeRayKeys) {
  std::mt19937 rng(7);
  for (const double res : {0.4, 0.1, 1.0, 0.25}) {
    const octomap::OcTree tree(res);
    const VoxelGrid grid(res);
    std::uniform_real_distribution<float> coord(-25.0f, 25.0f);
    // Coordinates on voxel boundaries and axis-aligned rays stress ties and zero steps.
    std::uniform_int_distribution<int> lattice(-40, 40);
    for (int i = 0; i < 6000; ++i) {
      octomap::point3d a(coord(rng), coord(rng), coord(rng));
      octomap::point3d b(coord(rng), coord(rng), coord(rng));
      if (i % 3 == 1) {
        a = octomap::point3d(static_cast<float>(lattice(rng) * res * 0.5),
                             static_cast<float>(lattice(rng) * res * 0.5),
                             static_cast<float>(lattice(rng) * res * 0.5));
        b = octomap::point3d(static_cast<float>(lattice(rng) * res * 0.5), a.y(),
                             static_cast<float>(lattice(rng) * res * 0.5));
      } else if (i % 3 == 2) {
        b = octomap::point3d(a.x() + coord(rng) * 0.2f, a.y(), a.z());
      }
      ASSERT_EQ(our_ray(grid, a, b), octomap_ray(tree, a, b))
          << "res " << res << " ray " << i << " from " << a << " to " << b;
    }
  }
}

TEST(RayKeys, SameVoxelVisitsNothing) {
  const VoxelGrid grid(0.4);
  bool ok = false;
  EXPECT_TRUE(our_ray(grid, {0.05f, 0.05f, 0.05f}, {0.3f, 0.3f, 0.3f}, &ok).empty());
  EXPECT_TRUE(ok);
}

TEST(RayKeys, AxisRayVisitsOriginVoxelAndExcludesEnd) {
  // From x = 0.1 to x = 1.5 at 0.4 m: voxels x in [0, 0.4), [0.4, 0.8), [0.8, 1.2) are
  // traversed; [1.2, 1.6) holds the end and is excluded.
  const VoxelGrid grid(0.4);
  const auto keys = our_ray(grid, {0.1f, 0.1f, 0.1f}, {1.5f, 0.1f, 0.1f});
  ASSERT_EQ(keys.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(keys[static_cast<std::size_t>(i)][0], kKeyOffset + i);
    EXPECT_EQ(keys[static_cast<std::size_t>(i)][1], kKeyOffset);
    EXPECT_EQ(keys[static_cast<std::size_t>(i)][2], kKeyOffset);
  }
}

TEST(RayKeys, ShortenRayMovesTheEndTowardsTheOrigin) {
  const float origin[3] = {1.0f, 2.0f, 3.0f};
  float end[3] = {4.0f, 6.0f, 3.0f};  // 5 m away
  EXPECT_FLOAT_EQ(ray_length(origin, end), 5.0f);
  ASSERT_TRUE(shorten_ray(origin, end, 2.0f));
  EXPECT_FLOAT_EQ(end[0], 2.8f);
  EXPECT_FLOAT_EQ(end[1], 4.4f);
  EXPECT_FLOAT_EQ(end[2], 3.0f);
  float short_end[3] = {1.0f, 2.0f, 4.0f};  // 1 m away, margin 1 m: nothing left
  EXPECT_FALSE(shorten_ray(origin, short_end, 1.0f));
  EXPECT_FLOAT_EQ(short_end[2], 4.0f);
}

TEST(RayKeys, OutsideTheMapOrNotFiniteIsRefused) {
  const VoxelGrid grid(0.1);  // keys span +-3276.8 m
  bool ok = true;
  EXPECT_TRUE(our_ray(grid, {0, 0, 0}, {4000.0f, 0, 0}, &ok).empty());
  EXPECT_FALSE(ok);
  ok = true;
  EXPECT_TRUE(
      our_ray(grid, {0, 0, 0}, {std::numeric_limits<float>::quiet_NaN(), 0, 0}, &ok).empty());
  EXPECT_FALSE(ok);
  ok = true;
  EXPECT_TRUE(
      our_ray(grid, {0, 0, 0}, {std::numeric_limits<float>::infinity(), 0, 0}, &ok).empty());
  EXPECT_FALSE(ok);
}

}  // namespace
}  // namespace semex
