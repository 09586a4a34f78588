// MapStatistics: entropies and voxel counts in the workspace, checked against values worked
// out by hand on tiny maps (unknown voxels count ln 2 and ln K each).

#include "semex/mapping/map_statistics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "semex/core/errors.hpp"
#include "unit/metrics/tiny_map.hpp"

namespace semex {
namespace {

using test::box;
using test::fill_pruned_block;
using test::fill_tiny_map;
using test::kTinyClasses;
using test::set_voxel;
using test::tiny_workspace;

const double kLn2 = std::log(2.0);
const double kLn3 = std::log(3.0);

// -p ln p, the per-term entropy written out for the hand computations below.
double term(double p) { return -p * std::log(p); }
double h_binary(double p) { return term(p) + term(1.0 - p); }

std::size_t leaves_at_depth(const SemanticOcTree& tree, unsigned depth) {
  std::size_t n = 0;
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) n += it.getDepth() == depth;
  return n;
}

TEST(MapStatisticsTest, EntropyFormulasMatchHandValues) {
  EXPECT_NEAR(occupancy_entropy(0.5), kLn2, 1e-15);
  EXPECT_NEAR(occupancy_entropy(0.9), 0.325082973391448, 1e-12);
  EXPECT_EQ(occupancy_entropy(0.0), 0.0);
  EXPECT_EQ(occupancy_entropy(1.0), 0.0);
  SemanticOcTreeNode never_observed;
  EXPECT_NEAR(semantic_entropy(never_observed, 3), kLn3, 1e-15);
}

TEST(MapStatisticsTest, TinyMapMatchesHandComputation) {
  SemanticOcTree tree(1.0, kTinyClasses);
  fill_tiny_map(tree);
  const MapStatistics s = compute_map_statistics(tree, tiny_workspace());

  EXPECT_EQ(s.voxels_in_bounds, 64u);
  EXPECT_EQ(s.unknown, 60u);
  EXPECT_EQ(s.occupied, 2u);  // p = 0.9 and 0.8; 0.6 is not above P_occ = 0.7
  EXPECT_EQ(s.free, 2u);      // p = 0.2 and 0.6
  EXPECT_EQ(s.occupied_per_class, (std::vector<std::uint64_t>{1, 0, 1}));
  EXPECT_EQ(s.num_classes, 3);
  EXPECT_EQ(s.resolution, 1.0);

  // H_o: 0.325083 + 0.500402 + 0.500402 + 0.673012 + 60 ln 2 = 43.587730.
  const double h_o = h_binary(0.9) + h_binary(0.8) + h_binary(0.2) + h_binary(0.6) + 60 * kLn2;
  EXPECT_NEAR(s.occupancy_entropy, h_o, 1e-5);
  EXPECT_NEAR(s.occupancy_entropy, 43.587730, 1e-5);
  // H_s: (0.7,0.2,0.1) 0.801819 + (0.1,0.1,0.8) 0.639032 + uniform ln 3 + (0.5,0.25,0.25)
  // 1.039721 + 60 ln 3 = 69.495921.
  const double h_s = term(0.7) + term(0.2) + term(0.1) + term(0.1) + term(0.1) + term(0.8) + kLn3 +
                     term(0.5) + term(0.25) + term(0.25) + 60 * kLn3;
  EXPECT_NEAR(s.semantic_entropy, h_s, 1e-5);
  EXPECT_NEAR(s.semantic_entropy, 69.495921, 1e-5);
}

TEST(MapStatisticsTest, OccupiedThresholdIsAParameter) {
  SemanticOcTree tree(1.0, kTinyClasses);
  fill_tiny_map(tree);
  const MapStatistics s = compute_map_statistics(tree, tiny_workspace(), 0.5);
  EXPECT_EQ(s.occupied, 3u);  // now p = 0.6 (class 0) too
  EXPECT_EQ(s.free, 1u);
  EXPECT_EQ(s.occupied_per_class, (std::vector<std::uint64_t>{2, 0, 1}));
  EXPECT_EQ(s.occupied_threshold, 0.5);
}

TEST(MapStatisticsTest, EmptyMapIsAllUnknown) {
  const SemanticOcTree tree(1.0, 5);
  const MapStatistics s = compute_map_statistics(tree, tiny_workspace());
  EXPECT_EQ(s.voxels_in_bounds, 64u);
  EXPECT_EQ(s.unknown, 64u);
  EXPECT_EQ(s.free + s.occupied, 0u);
  EXPECT_NEAR(s.occupancy_entropy, 64 * kLn2, 1e-12);
  EXPECT_NEAR(s.semantic_entropy, 64 * std::log(5.0), 1e-12);
  EXPECT_EQ(s.occupied_per_class, (std::vector<std::uint64_t>(5, 0)));
}

TEST(MapStatisticsTest, HugeWorkspaceIsCountedNotIterated) {
  // 10^4 voxels per axis: 10^12 voxels, done in microseconds because unknown voxels are
  // counted, never visited.
  SemanticOcTree tree(0.1, kTinyClasses);
  set_voxel(tree, 0, 0, 0, 0.9, {0.1f, 0.8f, 0.1f});
  const MapStatistics s = compute_map_statistics(tree, box(-500, -500, -500, 500, 500, 500));
  EXPECT_EQ(s.voxels_in_bounds, 1'000'000'000'000ull);
  EXPECT_EQ(s.unknown, 999'999'999'999ull);
  EXPECT_EQ(s.occupied_per_class, (std::vector<std::uint64_t>{0, 1, 0}));
  EXPECT_NEAR(s.occupancy_entropy / 1e12, kLn2, 1e-9);
}

TEST(MapStatisticsTest, PrunedLeafCountsAllItsVoxels) {
  SemanticOcTree tree(1.0, kTinyClasses);
  fill_pruned_block(tree, 0.9, {0.1f, 0.1f, 0.8f});
  ASSERT_EQ(tree.getNumLeafNodes(), 1u);
  ASSERT_EQ(leaves_at_depth(tree, 15), 1u);

  const MapStatistics s = compute_map_statistics(tree, tiny_workspace());
  EXPECT_EQ(s.occupied, 8u);
  EXPECT_EQ(s.unknown, 56u);
  EXPECT_EQ(s.occupied_per_class, (std::vector<std::uint64_t>{0, 0, 8}));
  const double h_s = 2 * term(0.1) + term(0.8);
  EXPECT_NEAR(s.occupancy_entropy, 8 * h_binary(0.9) + 56 * kLn2, 1e-5);
  EXPECT_NEAR(s.semantic_entropy, 8 * h_s + 56 * kLn3, 1e-5);
}

TEST(MapStatisticsTest, PrunedLeafCountsOnlyVoxelsInsideBounds) {
  SemanticOcTree tree(1.0, kTinyClasses);
  fill_pruned_block(tree, 0.9, {0.1f, 0.1f, 0.8f});
  ASSERT_EQ(leaves_at_depth(tree, 15), 1u);
  // x in [0, 1] holds only the centre 0.5: 1 x 2 x 2 of the leaf's voxels, and the x = -1
  // column of the box (4 x 4 voxels wide in y, z) is unknown.
  const MapStatistics s = compute_map_statistics(tree, box(-1, 0, 0, 1, 4, 4));
  EXPECT_EQ(s.voxels_in_bounds, 2u * 4u * 4u);
  EXPECT_EQ(s.occupied, 4u);
  EXPECT_EQ(s.occupied_per_class, (std::vector<std::uint64_t>{0, 0, 4}));
  EXPECT_EQ(s.unknown, 28u);
  EXPECT_NEAR(s.occupancy_entropy, 4 * h_binary(0.9) + 28 * kLn2, 1e-5);
}

TEST(MapStatisticsTest, CoarsePrunedLeafIsCutWithoutExpanding) {
  // 64 equal voxels (indices 0..3 per axis) prune into one depth-14 leaf.
  SemanticOcTree tree(1.0, kTinyClasses);
  for (int x = 0; x < 4; ++x) {
    for (int y = 0; y < 4; ++y) {
      for (int z = 0; z < 4; ++z) set_voxel(tree, x, y, z, 0.2);
    }
  }
  ASSERT_EQ(tree.getNumLeafNodes(), 1u);
  ASSERT_EQ(leaves_at_depth(tree, 14), 1u);
  const MapStatistics s = compute_map_statistics(tree, box(0, 0, 0, 2, 4, 4));
  EXPECT_EQ(s.voxels_in_bounds, 32u);
  EXPECT_EQ(s.free, 32u);
  EXPECT_EQ(s.unknown, 0u);
  EXPECT_NEAR(s.occupancy_entropy, 32 * h_binary(0.2), 1e-5);
  EXPECT_NEAR(s.semantic_entropy, 32 * kLn3, 1e-12);  // never given classes: uniform
  EXPECT_EQ(tree.getNumLeafNodes(), 1u);              // still pruned
}

TEST(MapStatisticsTest, RejectsThresholdOutsideUnitInterval) {
  const SemanticOcTree tree(1.0, kTinyClasses);
  EXPECT_THROW((void)compute_map_statistics(tree, tiny_workspace(), 1.5), Error);
  EXPECT_THROW((void)compute_map_statistics(tree, tiny_workspace(), std::nan("")), Error);
}

TEST(MapStatisticsTest, JsonHasStableSnakeCaseKeys) {
  SemanticOcTree tree(1.0, kTinyClasses);
  fill_tiny_map(tree);
  const nlohmann::json j = compute_map_statistics(tree, tiny_workspace()).to_json();
  for (const char* key :
       {"resolution", "num_classes", "occupied_threshold", "occupancy_entropy", "semantic_entropy",
        "voxels_in_bounds", "unknown", "free", "occupied", "occupied_per_class"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j.size(), 10u);
  EXPECT_EQ(j["unknown"].get<std::uint64_t>(), 60u);
  EXPECT_EQ(j["occupied_per_class"], nlohmann::json::parse("[1, 0, 1]"));
}

}  // namespace
}  // namespace semex
