// MapFuser on rendered shipyard frames: parity of the `octomap` mode with OctoMap's own
// insertPointCloud(discretize = true), independence of the thread count, and a saved map
// that goes on fusing exactly as the live one.

#include <gtest/gtest.h>
#include <octomap/OcTree.h>
#include <tbb/task_arena.h>

#include <map>
#include <utility>

#include "semex/mapping/map_fuser.hpp"
#include "semex/mapping/voxel_key.hpp"
#include "support/temp_dir.hpp"
#include "unit/mapping/rendered_clouds.hpp"

namespace semex {
namespace {

const std::vector<SemanticCloud>& clouds() {
  static const std::vector<SemanticCloud> c = test::rendered_clouds(3);
  return c;
}

// Every voxel of an expanded tree: morton code -> (log-odds, class log-probs).
template <class Tree>
std::map<std::uint64_t, std::pair<float, ClassArray>> voxels_of(Tree& tree) {
  tree.expand();
  std::map<std::uint64_t, std::pair<float, ClassArray>> out;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    EXPECT_EQ(it.getDepth(), 16u);
    ClassArray classes{};
    if constexpr (std::is_same_v<Tree, SemanticOcTree>) classes = it->log_probabilities();
    out[morton_code(it.getKey())] = {it->getLogOdds(), classes};
  }
  return out;
}

TEST(MapFuserRendered, OctomapModeMatchesInsertPointCloudDiscretized) {
  ASSERT_EQ(clouds().size(), 3u);
  MappingConfig config;
  config.mode = FusionMode::kOctomap;
  MapFuser fuser(config, 5);
  auto ours = make_semantic_octree(config, 5);
  octomap::OcTree reference(config.resolution);
  reference.setProbHit(config.octomap_prob_hit);
  reference.setProbMiss(config.octomap_prob_miss);
  reference.setClampingThresMin(config.clamp_min);
  reference.setClampingThresMax(config.clamp_max);
  std::size_t occupied = 0, free = 0;
  for (SemanticCloud cloud : clouds()) {
    // OctoMap gets the returns only: its free rays (points beyond maxrange) are not the
    // projection's no-return rays, so those are compared in other tests.
    cloud.free_ray_ends.clear();
    octomap::Pointcloud scan;
    for (const auto& p : cloud.points) scan.push_back(p.x(), p.y(), p.z());
    ASSERT_GT(scan.size(), 10000u);
    const octomap::point3d origin(cloud.origin_W.x(), cloud.origin_W.y(), cloud.origin_W.z());
    reference.insertPointCloud(scan, origin, -1.0, false, true);
    const FusionResult r = fuser.fuse(cloud, *ours);
    ASSERT_TRUE(r.ok()) << r.detail;
    occupied += r.stats.occupied_updates;
    free += r.stats.free_updates;
  }
  EXPECT_GT(occupied, 1000u);
  EXPECT_GT(free, 1000u);
  const auto a = voxels_of(*ours);
  const auto b = voxels_of(reference);
  ASSERT_EQ(a.size(), b.size());
  std::size_t mismatches = 0;
  for (const auto& [code, value] : b) {
    const auto it = a.find(code);
    if (it == a.end() || it->second.first != value.first) ++mismatches;
  }
  EXPECT_EQ(mismatches, 0u);
}

std::map<std::uint64_t, std::pair<float, ClassArray>> fuse_with_threads(int threads) {
  MappingConfig config;  // semantic mode
  MapFuser fuser(config, 5);
  auto tree = make_semantic_octree(config, 5);
  tbb::task_arena arena(threads);
  arena.execute([&] {
    for (const SemanticCloud& cloud : clouds()) EXPECT_TRUE(fuser.fuse(cloud, *tree).ok());
  });
  return voxels_of(*tree);
}

TEST(MapFuserRendered, ResultsDoNotDependOnThreadCount) {
  const auto one = fuse_with_threads(1);
  EXPECT_GT(one.size(), 3000u);
  EXPECT_EQ(fuse_with_threads(2), one);
  EXPECT_EQ(fuse_with_threads(4), one);
}

TEST(MapFuserRendered, SavedMapGoesOnFusingAsTheLiveOne) {
  const test::TempDir dir;
  MappingConfig config;
  MapFuser fuser(config, 5);
  auto live = make_semantic_octree(config, 5);
  ASSERT_TRUE(fuser.fuse(clouds()[0], *live).ok());
  ASSERT_TRUE(fuser.fuse(clouds()[1], *live).ok());
  const auto file = dir.path() / "map.ot";
  live->save(file);
  auto loaded = SemanticOcTree::load(file, 5);
  EXPECT_THROW(fuser.apply(*loaded), std::invalid_argument);  // OctoMap's default clamping
  configure_semantic_octree(*loaded, config);
  EXPECT_EQ(loaded->size(), live->size());
  ASSERT_TRUE(fuser.fuse(clouds()[2], *live).ok());
  ASSERT_TRUE(fuser.fuse(clouds()[2], *loaded).ok());
  EXPECT_EQ(voxels_of(*loaded), voxels_of(*live));
}

}  // namespace
}  // namespace semex
