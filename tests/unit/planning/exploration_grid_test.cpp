// The planner's dense grid: alignment with the octree's voxels, states, incremental refresh
// against a full rebuild, flown cells, the frontier and the surface relevance of semantic_frontier.
#include "semex/planning/exploration_grid.hpp"

#include <gtest/gtest.h>

#include <random>

#include "planning_maps.hpp"
#include "semex/mapping/map_statistics.hpp"
#include "semex/mapping/sensor_model.hpp"

namespace semex {
namespace {

using test::kRes;

ExplorationGrid make_grid(GainKind kind = GainKind::kBircher, int surface_radius = 1) {
  return ExplorationGrid({0, 0, 0}, {5, 4, 3}, kRes, 0.7,
                         VoxelGainModel(kind, {0.1, 0.1, 0.6, 0.1, 0.1}), surface_radius);
}

TEST(ExplorationGridTest, CellsAreTheTreeVoxelsWithCentresInTheBox) {
  const ExplorationGrid g = make_grid();
  EXPECT_EQ(g.dims(), Eigen::Vector3i(10, 8, 6));
  EXPECT_EQ(g.cell_count(), 480u);
  EXPECT_TRUE(g.origin().isApprox(Eigen::Vector3d::Zero()));
  Eigen::Vector3i c;
  ASSERT_TRUE(g.cell_of({1.26, 0.1, 2.99}, c));
  EXPECT_EQ(c, Eigen::Vector3i(2, 0, 5));
  EXPECT_TRUE(g.centre_of(c).isApprox(Eigen::Vector3d(1.25, 0.25, 2.75)));
  EXPECT_FALSE(g.cell_of({5.01, 1, 1}, c));
  EXPECT_FALSE(g.cell_of({NAN, 1, 1}, c));
  // The default shipyard at 0.4 m: centres 0.2, 0.6, ..., 145.0 (363 cells; 145.0 <= max).
  const ExplorationGrid yard({0, 0, 0}, {145, 30, 8}, 0.4, 0.7,
                             VoxelGainModel(GainKind::kBircher, {0.5, 0.5}), 0);
  EXPECT_EQ(yard.dims(), Eigen::Vector3i(363, 75, 20));
}

TEST(ExplorationGridTest, RejectsBadBoxes) {
  const VoxelGainModel m(GainKind::kBircher, {0.5, 0.5});
  EXPECT_THROW(ExplorationGrid({0, 0, 0}, {0.1, 1, 1}, kRes, 0.7, m, 0), std::invalid_argument);
  EXPECT_THROW(ExplorationGrid({0, 0, 0}, {NAN, 1, 1}, kRes, 0.7, m, 0), std::invalid_argument);
  EXPECT_THROW(ExplorationGrid({0, 0, 0}, {1, 1, 1}, 0.0, 0.7, m, 0), std::invalid_argument);
  EXPECT_THROW(ExplorationGrid({0, 0, 0}, {1, 1, 1}, kRes, 1.0, m, 0), std::invalid_argument);
  EXPECT_THROW(ExplorationGrid({0, 0, 0}, {1e6, 1, 1}, 0.01, 0.7, m, 0), std::invalid_argument);
}

TEST(ExplorationGridTest, RebuildReadsStatesAndGains) {
  auto tree = test::empty_tree();
  test::set_free_box(*tree, {0.25, 0.25, 0.25}, {1.75, 1.75, 1.75});
  test::set_occupied(*tree, {2.25, 0.25, 0.25});
  tree->updateNode(test::key_at({3.25, 0.25, 0.25}), 0.4f);  // p = 0.599: likely, not occupied
  ExplorationGrid g = make_grid();
  g.rebuild(*tree);
  EXPECT_EQ(g.known_count(), 64u + 2u);
  const std::size_t free_cell = g.index({1, 1, 1});
  const std::size_t occupied = g.index({4, 0, 0});
  const std::size_t likely = g.index({6, 0, 0});
  const std::size_t unknown = g.index({9, 7, 5});
  EXPECT_TRUE(g.known(free_cell));
  EXPECT_FALSE(g.blocks_sight(free_cell));
  EXPECT_FALSE(g.blocks_flight(free_cell, true));
  EXPECT_TRUE(g.blocks_sight(occupied));
  EXPECT_TRUE(g.blocks_flight(occupied, false));
  EXPECT_FALSE(g.blocks_sight(likely));
  EXPECT_TRUE(g.blocks_flight(likely, false));
  EXPECT_FALSE(g.known(unknown));
  EXPECT_TRUE(g.blocks_flight(unknown, true));
  EXPECT_FALSE(g.blocks_flight(unknown, false));
  EXPECT_FLOAT_EQ(g.gain(unknown), 1.0f);  // bircher
  EXPECT_FLOAT_EQ(g.gain(free_cell), 0.0f);
}

TEST(ExplorationGridTest, PrunedLeavesFillEveryCellTheyCover) {
  auto tree = test::empty_tree();
  // A 2 x 2 x 2 block aligned on a depth-15 node: OctoMap prunes it into one leaf.
  test::set_free_box(*tree, {0.25, 0.25, 0.25}, {0.75, 0.75, 0.75});
  tree->prune();
  ExplorationGrid g = make_grid(GainKind::kOccupancy);
  g.rebuild(*tree);
  EXPECT_EQ(g.known_count(), 8u);
  EXPECT_TRUE(g.known(g.index({1, 1, 1})));
  EXPECT_FALSE(g.known(g.index({2, 1, 1})));
}

TEST(ExplorationGridTest, RebuildMatchesTheTreeWithANegativeUnalignedBox) {
  auto tree = test::empty_tree();
  // A pruned 1 m block (depth 14: 2 x 2 x 2 voxels of 0.5 m... 4 x 4 x 4 here) at the
  // origin sticks out of the box on the high side; scattered voxels around it.
  test::set_free_box(*tree, {0.25, 0.25, 0.25}, {1.75, 1.75, 1.75});
  tree->prune();
  test::set_occupied(*tree, {-1.25, -0.25, 0.75});
  test::set_occupied(*tree, {-0.25, 1.75, -0.25});
  const ExplorationGrid g({-1.3, -0.7, -0.2}, {1.1, 2.0, 1.0}, kRes, 0.7,
                          VoxelGainModel(GainKind::kBircher, {0.5, 0.5, 0.0, 0.0, 0.0}), 0);
  // Centres in [-1.3, 1.1] x [-0.7, 2.0] x [-0.2, 1.0]: x -1.25 .. 0.75, y -0.25 .. 1.75,
  // z 0.25 .. 0.75 (-0.25 lies below -0.2).
  ASSERT_EQ(g.dims(), Eigen::Vector3i(5, 5, 2));
  EXPECT_TRUE(g.origin().isApprox(Eigen::Vector3d(-1.5, -0.5, 0.0)));
  ExplorationGrid rebuilt = g;
  rebuilt.rebuild(*tree);
  std::size_t known = 0;
  for (int z = 0; z < 2; ++z) {
    for (int y = 0; y < 5; ++y) {
      for (int x = 0; x < 5; ++x) {
        const Eigen::Vector3d c = rebuilt.centre_of({x, y, z});
        const SemanticOcTreeNode* n = tree->search(c.x(), c.y(), c.z());
        const std::size_t i = rebuilt.index({x, y, z});
        ASSERT_EQ(rebuilt.known(i), n != nullptr) << c.transpose();
        if (n != nullptr) {
          EXPECT_FLOAT_EQ(rebuilt.log_odds(i), n->getLogOdds());
        }
        known += n != nullptr ? 1 : 0;
      }
    }
  }
  EXPECT_EQ(known, 2u * 4u * 2u + 1u);  // the block's part inside (x 0.25, 0.75) + one voxel
  EXPECT_EQ(rebuilt.known_count(), known);
}

TEST(ExplorationGridTest, RefreshFromFusionUpdatesEqualsRebuild) {
  auto tree = test::empty_tree();
  ExplorationGrid incremental = make_grid(GainKind::kSemantic, 1);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int round = 0; round < 5; ++round) {
    std::vector<VoxelUpdate> updates;
    for (int i = 0; i < 60; ++i) {
      const Eigen::Vector3d p(u(rng) * 5.0, u(rng) * 4.0, u(rng) * 3.0);
      const octomap::OcTreeKey k = test::key_at(p);
      if (u(rng) < 0.5) {
        test::set_occupied(*tree, p,
                           {0.1f, 0.1f, static_cast<float>(0.2 + 0.6 * u(rng)), 0.1f, 0.1f});
      } else {
        tree->updateNode(k, -0.4f);
      }
      updates.push_back({morton_code(k), 0.0f, -1});
    }
    std::sort(updates.begin(), updates.end(),
              [](const VoxelUpdate& a, const VoxelUpdate& b) { return a.morton < b.morton; });
    incremental.refresh(*tree, updates);
  }
  ExplorationGrid full = make_grid(GainKind::kSemantic, 1);
  full.rebuild(*tree);
  ASSERT_EQ(incremental.known_count(), full.known_count());
  for (std::size_t i = 0; i < full.cell_count(); ++i) {
    ASSERT_EQ(incremental.known(i), full.known(i)) << i;
    ASSERT_EQ(incremental.blocks_sight(i), full.blocks_sight(i)) << i;
    ASSERT_FLOAT_EQ(incremental.gain(i), full.gain(i)) << i;
  }
}

TEST(ExplorationGridTest, FlownCellsAreFreeForFlightUnlessOccupied) {
  auto tree = test::empty_tree();
  test::set_occupied(*tree, {2.25, 2.25, 1.25});
  ExplorationGrid g = make_grid();
  g.rebuild(*tree);
  g.mark_flown({2.0, 2.0, 1.5}, {0.3, 0.3, 0.15});  // x, y in [1.7, 2.3]: cells 3-4; z cell 2-3
  EXPECT_FALSE(g.blocks_flight(g.index({3, 3, 2}), true));
  EXPECT_FALSE(g.blocks_flight(g.index({3, 4, 3}), true));
  EXPECT_TRUE(g.blocks_flight(g.index({4, 4, 2}), true));  // the occupied voxel
  EXPECT_TRUE(g.blocks_flight(g.index({5, 4, 2}), true));  // not flown, unknown
  EXPECT_FALSE(g.known(g.index({3, 3, 2})));               // flown is not observed
  // A noise hit (0.5 < p < P_occ) blocks flight, except where the vehicle has been.
  tree->updateNode(test::key_at({1.75, 1.75, 1.25}), 0.4f);
  tree->updateNode(test::key_at({0.25, 0.25, 0.25}), 0.4f);
  g.refresh(*tree,
            std::vector<VoxelUpdate>{{morton_code(test::key_at({0.25, 0.25, 0.25})), 0, -1},
                                     {morton_code(test::key_at({1.75, 1.75, 1.25})), 0, -1}});
  EXPECT_FALSE(g.blocks_flight(g.index({3, 3, 2}), true));
  EXPECT_TRUE(g.blocks_flight(g.index({0, 0, 0}), true));
}

// The frontier by brute force: unknown cells with a known cell of p < 0.5 as a face
// neighbour.
std::vector<std::uint32_t> brute_force_frontier(const ExplorationGrid& g) {
  std::vector<std::uint32_t> out;
  const Eigen::Vector3i& d = g.dims();
  for (int z = 0; z < d.z(); ++z) {
    for (int y = 0; y < d.y(); ++y) {
      for (int x = 0; x < d.x(); ++x) {
        const std::size_t i = g.index({x, y, z});
        if (g.known(i)) continue;
        bool frontier = false;
        for (int a = 0; a < 3; ++a) {
          for (int s = -1; s <= 1; s += 2) {
            Eigen::Vector3i n(x, y, z);
            n[a] += s;
            if (!g.in_grid(n)) continue;
            const std::size_t j = g.index(n);
            frontier = frontier || (g.known(j) && g.log_odds(j) < 0.0f);
          }
        }
        if (frontier) out.push_back(static_cast<std::uint32_t>(i));
      }
    }
  }
  return out;
}

std::vector<std::uint32_t> sorted(std::vector<std::uint32_t> v) {
  std::sort(v.begin(), v.end());
  return v;
}

TEST(ExplorationGridTest, FrontierIsTheUnknownCellsFacingKnownFreeSpace) {
  auto tree = test::empty_tree();
  // One free voxel in the middle: its six face neighbours are the frontier.
  test::set_free_box(*tree, {2.25, 2.25, 1.25}, {2.25, 2.25, 1.25});
  ExplorationGrid g = make_grid();
  g.rebuild(*tree);
  const std::vector<std::uint32_t> expected =
      sorted({static_cast<std::uint32_t>(g.index({3, 4, 2})),
              static_cast<std::uint32_t>(g.index({5, 4, 2})),
              static_cast<std::uint32_t>(g.index({4, 3, 2})),
              static_cast<std::uint32_t>(g.index({4, 5, 2})),
              static_cast<std::uint32_t>(g.index({4, 4, 1})),
              static_cast<std::uint32_t>(g.index({4, 4, 3}))});
  EXPECT_EQ(sorted(g.frontier()), expected);
  EXPECT_TRUE(g.is_frontier(g.index({3, 4, 2})));
  EXPECT_FALSE(g.is_frontier(g.index({3, 3, 2})));  // only an edge neighbour
  // An occupied voxel is not free space: it makes no frontier.
  auto occupied = test::empty_tree();
  test::set_occupied(*occupied, {2.25, 2.25, 1.25});
  g.rebuild(*occupied);
  EXPECT_TRUE(g.frontier().empty());
}

TEST(ExplorationGridTest, IncrementalFrontierAndFrontierGainsEqualARebuild) {
  auto tree = test::empty_tree();
  ExplorationGrid incremental = make_grid(GainKind::kSemanticFrontier);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int round = 0; round < 6; ++round) {
    std::vector<VoxelUpdate> updates;
    for (int i = 0; i < 80; ++i) {
      const Eigen::Vector3d p(u(rng) * 5.0, u(rng) * 4.0, u(rng) * 3.0);
      const octomap::OcTreeKey k = test::key_at(p);
      const double r = u(rng);
      if (r < 0.3) {
        // Occupied with a class that changes from round to round.
        const int c = static_cast<int>(u(rng) * 5.0) % 5;
        std::vector<float> probs(5, 0.05f);
        probs[static_cast<std::size_t>(c)] = 0.8f;
        test::set_occupied(*tree, p, {probs[0], probs[1], probs[2], probs[3], probs[4]});
      } else {
        tree->updateNode(k, r < 0.9 ? -0.4f : 1.5f);  // freer, or back towards occupied
      }
      updates.push_back({morton_code(k), 0.0f, -1});
    }
    incremental.refresh(*tree, updates);
    EXPECT_EQ(sorted(incremental.frontier()), brute_force_frontier(incremental)) << round;
  }
  ExplorationGrid full = make_grid(GainKind::kSemanticFrontier);
  full.rebuild(*tree);
  EXPECT_EQ(sorted(incremental.frontier()), sorted(full.frontier()));
  for (std::size_t i = 0; i < full.cell_count(); ++i) {
    ASSERT_EQ(incremental.surface_class(i), full.surface_class(i)) << i;
    ASSERT_EQ(incremental.is_frontier(i), full.is_frontier(i)) << i;
    ASSERT_FLOAT_EQ(incremental.gain(i), full.gain(i)) << i;
  }
}

TEST(ExplorationGridTest, FrontierGainWeighsUnknownCellsByTheSurfaceTheyContinue) {
  auto tree = test::empty_tree();
  // Weights (0.1, 0.1, 0.6, 0.1, 0.1) of 5 classes: relevance 5 * w = 3 for the vessel
  // (class 2), 0.5 for the wall (class 3).
  test::set_occupied(*tree, {2.25, 2.25, 1.25}, {0.01f, 0.01f, 0.96f, 0.01f, 0.01f});
  test::set_occupied(*tree, {0.25, 0.25, 0.25}, {0.01f, 0.01f, 0.01f, 0.96f, 0.01f});
  // Free space beside the hull, converged at the lower clamp, and a little less sure.
  tree->updateNode(test::key_at({2.75, 2.25, 1.25}), -5.0f);
  tree->updateNode(test::key_at({1.75, 2.25, 1.25}), -0.4f);
  tree->updateNode(test::key_at({3.25, 0.25, 0.25}), 0.4f);  // p = 0.599, never classified
  ExplorationGrid g = make_grid(GainKind::kSemanticFrontier);
  g.rebuild(*tree);
  EXPECT_EQ(g.surface_class(g.index({4, 4, 2})), 2);
  EXPECT_EQ(g.surface_class(g.index({0, 0, 0})), 3);
  EXPECT_EQ(g.surface_class(g.index({5, 4, 2})), ExplorationGrid::kNoSurface);  // free
  EXPECT_FLOAT_EQ(g.gain(g.index({4, 5, 3})), 3.0f);  // unknown, a diagonal neighbour of hull
  EXPECT_FLOAT_EQ(g.gain(g.index({1, 1, 1})), 0.5f);  // unknown beside the wall
  EXPECT_FLOAT_EQ(g.gain(g.index({8, 6, 4})), 0.5f);  // open unknown: the least relevant class
  // Known cells give nothing: open space borrows no class from the hull beside it, converged
  // or not, nor does a likely but unclassified surface or the hull voxel itself.
  for (const Eigen::Vector3i& known : {Eigen::Vector3i(5, 4, 2), Eigen::Vector3i(3, 4, 2),
                                       Eigen::Vector3i(6, 0, 0), Eigen::Vector3i(4, 4, 2)}) {
    EXPECT_FLOAT_EQ(g.gain(g.index(known)), 0.0f) << known.transpose();
  }
  // An unknown cell touching both keeps the most relevant: the hull's.
  EXPECT_EQ(g.adjacent_surface_class({4, 5, 3}), 2);
  EXPECT_DOUBLE_EQ(g.adjacent_surface_relevance({8, 6, 4}), 0.5);
}

TEST(ExplorationGridTest, FrontierGainCountsOpenUnknownSpaceAsTheLeastRelevantClass) {
  auto tree = test::empty_tree();
  test::set_occupied(*tree, {2.25, 2.25, 1.25}, {0.01f, 0.01f, 0.96f, 0.01f, 0.01f});
  ExplorationGrid g({0, 0, 0}, {5, 4, 3}, kRes, 0.7,
                    VoxelGainModel(GainKind::kSemanticFrontier, {0.1, 0.1, 0.6, 0.1, 0.1}), 1);
  EXPECT_FLOAT_EQ(g.gain(g.index({8, 6, 4})), 0.5f);  // before any map: 5 * 0.1
  g.rebuild(*tree);
  EXPECT_FLOAT_EQ(g.gain(g.index({8, 6, 4})), 0.5f);
  EXPECT_FLOAT_EQ(g.gain(g.index({4, 5, 3})), 3.0f);  // beside the hull
}

TEST(ExplorationGridTest, FrontierGainWithUniformWeightsCountsEveryUnknownCellOnce) {
  auto tree = test::empty_tree();
  test::set_occupied(*tree, {2.25, 2.25, 1.25}, {0.01f, 0.01f, 0.96f, 0.01f, 0.01f});
  ExplorationGrid g({0, 0, 0}, {5, 4, 3}, kRes, 0.7,
                    VoxelGainModel(GainKind::kSemanticFrontier, {0.2, 0.2, 0.2, 0.2, 0.2}), 0);
  g.rebuild(*tree);
  EXPECT_FLOAT_EQ(g.gain(g.index({4, 5, 3})), 1.0f);
  EXPECT_FLOAT_EQ(g.gain(g.index({8, 6, 4})), 1.0f);
}

}  // namespace
}  // namespace semex
