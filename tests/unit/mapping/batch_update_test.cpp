// SemanticOcTree::apply_sorted_updates: one depth-first walk gives the same map as
// updateNode + integrate_class_log_likelihood voxel by voxel, including pruned regions.

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <vector>

#include "semex/mapping/semantic_octree.hpp"
#include "semex/mapping/voxel_key.hpp"

namespace semex {
namespace {

struct Change {
  octomap::OcTreeKey key;
  float log_odds;
  ClassArray ll;
  bool with_classes;
};

std::map<std::uint64_t, std::pair<float, ClassArray>> leaves(SemanticOcTree& tree) {
  tree.expand();
  std::map<std::uint64_t, std::pair<float, ClassArray>> out;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    out[morton_code(it.getKey())] = {it->getLogOdds(), it->log_probabilities()};
  }
  return out;
}

void apply_both(const std::vector<Change>& changes, SemanticOcTree& batch, SemanticOcTree& single) {
  std::vector<VoxelUpdate> updates;
  std::vector<float> rows;
  for (const Change& c : changes) {
    std::int32_t row = -1;
    if (c.with_classes) {
      row = static_cast<std::int32_t>(rows.size() / 3);
      rows.insert(rows.end(), c.ll.begin(), c.ll.begin() + 3);
    }
    updates.push_back(VoxelUpdate{morton_code(c.key), c.log_odds, row});
    single.updateNode(c.key, c.log_odds);
    if (c.with_classes) {
      ASSERT_TRUE(single.integrate_class_log_likelihood(c.key, c.ll));
    }
  }
  std::sort(updates.begin(), updates.end(),
            [](const VoxelUpdate& a, const VoxelUpdate& b) { return a.morton < b.morton; });
  batch.apply_sorted_updates(updates, rows);
}

TEST(BatchUpdate, EqualsUpdateNodeVoxelByVoxel) {
  SemanticOcTree batch(0.4, 3);
  SemanticOcTree single(0.4, 3);
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> coord(kKeyOffset - 12, kKeyOffset + 12);
  std::uniform_real_distribution<float> lo(-0.6f, 1.0f);
  std::uniform_real_distribution<float> ll(-3.0f, 0.0f);
  for (int frame = 0; frame < 6; ++frame) {
    std::map<std::uint64_t, Change> unique;
    for (int i = 0; i < 800; ++i) {
      const octomap::OcTreeKey k(static_cast<octomap::key_type>(coord(rng)),
                                 static_cast<octomap::key_type>(coord(rng)),
                                 static_cast<octomap::key_type>(coord(rng)));
      unique[morton_code(k)] = Change{k, lo(rng), {ll(rng), ll(rng), ll(rng)}, (i % 3) == 0};
    }
    // A solid 4x4x4 cube of identical updates, so both trees prune it.
    for (int x = 0; x < 4; ++x)
      for (int y = 0; y < 4; ++y)
        for (int z = 0; z < 4; ++z) {
          const octomap::OcTreeKey k(static_cast<octomap::key_type>(kKeyOffset + 40 + x),
                                     static_cast<octomap::key_type>(kKeyOffset + 40 + y),
                                     static_cast<octomap::key_type>(kKeyOffset + 40 + z));
          unique[morton_code(k)] = Change{k, -0.4f, {}, false};
        }
    std::vector<Change> changes;
    for (const auto& [code, c] : unique) changes.push_back(c);
    std::shuffle(changes.begin(), changes.end(), rng);
    apply_both(changes, batch, single);
    ASSERT_EQ(batch.size(), single.size()) << "frame " << frame;
  }
  const auto a = leaves(batch);
  const auto b = leaves(single);
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [code, value] : b) {
    const auto it = a.find(code);
    ASSERT_NE(it, a.end());
    EXPECT_EQ(it->second.first, value.first);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(it->second.second[k], value.second[k], 1e-6f);
  }
}

TEST(BatchUpdate, InnerNodesFollowTheMostOccupiedChild) {
  SemanticOcTree tree(1.0, 3);
  const octomap::OcTreeKey a(kKeyOffset, kKeyOffset, kKeyOffset);
  const octomap::OcTreeKey b(kKeyOffset + 1, kKeyOffset, kKeyOffset);
  std::vector<VoxelUpdate> updates = {{morton_code(a), -0.4f, -1}, {morton_code(b), 2.0f, 0}};
  const std::vector<float> rows = {-5.0f, 0.0f, -5.0f};
  tree.apply_sorted_updates(updates, rows);
  const SemanticOcTreeNode* parent = tree.search(a, 15);
  ASSERT_NE(parent, nullptr);
  EXPECT_FLOAT_EQ(parent->getLogOdds(), 2.0f);
  EXPECT_EQ(parent->most_likely(3), 1);
  EXPECT_FLOAT_EQ(tree.getRoot()->getLogOdds(), 2.0f);
}

TEST(BatchUpdate, AMissUnlessOccupiedLeavesAnOccupiedVoxelAndUpdatesTheRest) {
  SemanticOcTree tree(1.0, 3);
  tree.setOccupancyThres(0.7);
  const octomap::OcTreeKey occupied(kKeyOffset, kKeyOffset, kKeyOffset);
  const octomap::OcTreeKey weak(kKeyOffset + 1, kKeyOffset, kKeyOffset);  // 0.62: not occupied
  const octomap::OcTreeKey fresh(kKeyOffset + 2, kKeyOffset, kKeyOffset);
  tree.updateNode(occupied, 2.0f);
  tree.updateNode(weak, 0.5f);
  constexpr std::int32_t kUnless = VoxelUpdate::kMissUnlessOccupied;
  std::vector<VoxelUpdate> updates = {{morton_code(occupied), -0.4f, kUnless},
                                      {morton_code(weak), -0.4f, kUnless},
                                      {morton_code(fresh), -0.4f, kUnless}};
  std::sort(updates.begin(), updates.end(),
            [](const VoxelUpdate& a, const VoxelUpdate& b) { return a.morton < b.morton; });
  tree.apply_sorted_updates(updates, {});
  EXPECT_FLOAT_EQ(tree.search(occupied)->getLogOdds(), 2.0f);
  EXPECT_FLOAT_EQ(tree.search(weak)->getLogOdds(), 0.1f);
  EXPECT_FLOAT_EQ(tree.search(fresh)->getLogOdds(), -0.4f);
}

TEST(BatchUpdate, RefusesUnsortedOrDuplicateUpdates) {
  SemanticOcTree tree(1.0, 3);
  std::vector<VoxelUpdate> unsorted = {{9, 1.0f, -1}, {3, 1.0f, -1}};
  EXPECT_THROW(tree.apply_sorted_updates(unsorted, {}), std::invalid_argument);
  std::vector<VoxelUpdate> duplicate = {{3, 1.0f, -1}, {3, 1.0f, -1}};
  EXPECT_THROW(tree.apply_sorted_updates(duplicate, {}), std::invalid_argument);
  std::vector<VoxelUpdate> bad_row = {{3, 1.0f, 2}};
  EXPECT_THROW(tree.apply_sorted_updates(bad_row, std::vector<float>(3, 0.0f)),
               std::invalid_argument);
  EXPECT_EQ(tree.size(), 0u);
}

}  // namespace
}  // namespace semex
