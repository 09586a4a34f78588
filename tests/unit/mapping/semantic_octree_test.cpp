// SemanticOcTree: Bayes class fusion with a log floor, pruning that keeps class data, inner
// nodes that take the class of their most occupied child.

#include "semex/mapping/semantic_octree.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "support/class_log_probs.hpp"

namespace semex {
namespace {

using test::log_of;

// The 8 depth-16 voxels that share one depth-15 parent.
std::array<octomap::OcTreeKey, 8> siblings() {
  std::array<octomap::OcTreeKey, 8> keys;
  for (unsigned i = 0; i < 8; ++i) {
    keys[i] =
        octomap::OcTreeKey(32768 + (i & 1u), 32768 + ((i >> 1) & 1u), 32768 + ((i >> 2) & 1u));
  }
  return keys;
}

std::size_t leaves_at_depth(const SemanticOcTree& tree, unsigned depth) {
  std::size_t n = 0;
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) n += it.getDepth() == depth;
  return n;
}

TEST(SemanticNodeTest, SizeOfNodeIsDocumented) {
  // 8 B children pointer + 4 B log-odds + 32 B class log-probs + 1 B flag, padded: 48 B.
  EXPECT_EQ(sizeof(SemanticOcTreeNode), 48u);
}

TEST(SemanticNodeTest, NeverObservedNodeIsUniform) {
  SemanticOcTreeNode node;
  EXPECT_FALSE(node.observed());
  const ClassArray p = node.probabilities(4);
  for (int k = 0; k < 4; ++k) EXPECT_FLOAT_EQ(p[k], 0.25f);
  for (int k = 4; k < kMaxClasses; ++k) EXPECT_EQ(p[k], 0.0f);
  node.set_uniform(4);
  EXPECT_TRUE(node.observed());
  EXPECT_FLOAT_EQ(node.log_probabilities()[0], std::log(0.25f));
  EXPECT_EQ(node.log_probabilities()[4], 0.0f);
}

TEST(SemanticOcTreeTest, RejectsInvalidConstruction) {
  EXPECT_THROW(SemanticOcTree(0.1, 1), std::invalid_argument);
  EXPECT_THROW(SemanticOcTree(0.1, 9), std::invalid_argument);
  EXPECT_THROW(SemanticOcTree(0.1, 4, std::log(0.5f)), std::invalid_argument);
  const SemanticOcTree tree(0.1, 5);
  EXPECT_EQ(tree.getTreeType(), "SemanticOcTree");
  EXPECT_EQ(tree.num_classes(), 5);
  EXPECT_FLOAT_EQ(tree.log_floor(), std::log(1e-3f));
  std::unique_ptr<SemanticOcTree> copy(tree.create());
  EXPECT_EQ(copy->num_classes(), 5);
  EXPECT_DOUBLE_EQ(copy->getResolution(), 0.1);
}

TEST(SemanticOcTreeTest, FusesClassesByNormalisedBayesProduct) {
  SemanticOcTree tree(0.1, 3);
  const octomap::OcTreeKey key = tree.coordToKey(1.0, 2.0, 0.5);
  EXPECT_FALSE(tree.integrate_class_log_likelihood(key, log_of({0.7f, 0.2f, 0.1f})))
      << "unknown voxel: no update";
  tree.updateNode(key, true);
  EXPECT_TRUE(tree.integrate_class_log_likelihood(key, log_of({0.7f, 0.2f, 0.1f})));
  EXPECT_TRUE(tree.integrate_class_log_likelihood(key, log_of({0.6f, 0.3f, 0.1f})));
  // uniform * (0.7,0.2,0.1) * (0.6,0.3,0.1) = normalise(0.42, 0.06, 0.01), sum 0.49.
  const SemanticOcTreeNode* node = tree.search(key);
  ASSERT_NE(node, nullptr);
  const ClassArray p = node->probabilities(3);
  EXPECT_NEAR(p[0], 0.42f / 0.49f, 1e-6f);
  EXPECT_NEAR(p[1], 0.06f / 0.49f, 1e-6f);
  EXPECT_NEAR(p[2], 0.01f / 0.49f, 1e-6f);
  EXPECT_NEAR(node->log_probabilities()[2], std::log(0.01f / 0.49f), 1e-5f);  // not clamped
  EXPECT_EQ(node->most_likely(3), 0);
  EXPECT_GT(node->getOccupancy(), 0.5) << "occupancy untouched by the class update";
}

TEST(SemanticOcTreeTest, LogFloorLetsTheMapChangeItsMind) {
  // 20 updates of (0.99, 0.01) drive class 1 to the floor 1e-3: P ~ (1, 1e-3) / 1.001.
  // Each (0.1, 0.9) then multiplies the odds P1/P0 by 9: 1e-3 -> 9e-3 -> 0.081 -> 0.729
  // -> 6.56, so the argmax flips on the 4th contradicting update.
  SemanticOcTree tree(0.1, 2);
  SemanticOcTree no_floor(0.1, 2, -80.0f);  // floor far below anything 20 updates reach
  const octomap::OcTreeKey key = tree.coordToKey(0.3, 0.3, 0.3);
  tree.updateNode(key, true);
  no_floor.updateNode(key, true);
  for (int i = 0; i < 20; ++i) {
    ASSERT_TRUE(tree.integrate_class_log_likelihood(key, log_of({0.99f, 0.01f})));
    ASSERT_TRUE(no_floor.integrate_class_log_likelihood(key, log_of({0.99f, 0.01f})));
  }
  EXPECT_FLOAT_EQ(tree.search(key)->log_probabilities()[1], std::log(1e-3f));
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(tree.integrate_class_log_likelihood(key, log_of({0.1f, 0.9f})));
    ASSERT_TRUE(no_floor.integrate_class_log_likelihood(key, log_of({0.1f, 0.9f})));
  }
  EXPECT_EQ(tree.search(key)->most_likely(2), 0);
  EXPECT_NEAR(tree.search(key)->probabilities(2)[1], 0.729f / 1.729f, 1e-3f);
  ASSERT_TRUE(tree.integrate_class_log_likelihood(key, log_of({0.1f, 0.9f})));
  ASSERT_TRUE(no_floor.integrate_class_log_likelihood(key, log_of({0.1f, 0.9f})));
  EXPECT_EQ(tree.search(key)->most_likely(2), 1);
  EXPECT_EQ(no_floor.search(key)->most_likely(2), 0) << "without a floor it would need ~36";
}

TEST(SemanticOcTreeTest, EightEqualChildrenCollapseAndKeepTheirClass) {
  SemanticOcTree tree(0.1, 3);
  const auto keys = siblings();
  for (const auto& key : keys) {
    tree.updateNode(key, true);
    ASSERT_TRUE(tree.integrate_class_log_likelihood(key, log_of({0.7f, 0.2f, 0.1f})));
  }
  EXPECT_EQ(tree.getNumLeafNodes(), 1u);
  EXPECT_EQ(leaves_at_depth(tree, 15), 1u);
  for (const auto& key : keys) {
    const SemanticOcTreeNode* node = tree.search(key);
    ASSERT_NE(node, nullptr);
    const ClassArray p = node->probabilities(3);
    EXPECT_NEAR(p[0], 0.7f, 1e-6f);
    EXPECT_NEAR(p[1], 0.2f, 1e-6f);
    EXPECT_NEAR(p[2], 0.1f, 1e-6f);
  }
  // Updating one voxel of the pruned region expands it; only that voxel changes.
  ASSERT_TRUE(tree.integrate_class_log_likelihood(keys[3], log_of({0.1f, 0.1f, 0.8f})));
  EXPECT_EQ(leaves_at_depth(tree, 16), 8u);
  for (unsigned i = 0; i < 8; ++i) {
    EXPECT_EQ(tree.search(keys[i])->most_likely(3), i == 3 ? 2 : 0) << i;
  }
}

TEST(SemanticOcTreeTest, ChildrenEqualInOccupancyButNotInClassDoNotCollapse) {
  // ColorOcTree's isNodeCollapsible would merge these (occupancy only) and keep child 0's
  // class for all eight.
  SemanticOcTree tree(0.1, 3);
  const auto keys = siblings();
  for (unsigned i = 0; i < 8; ++i) {
    tree.updateNode(keys[i], true);
    const ClassArray ll = i < 4 ? log_of({0.7f, 0.2f, 0.1f}) : log_of({0.1f, 0.2f, 0.7f});
    ASSERT_TRUE(tree.integrate_class_log_likelihood(keys[i], ll));
  }
  for (const auto& key : keys) {
    EXPECT_EQ(tree.search(key)->getLogOdds(), tree.search(keys[0])->getLogOdds());
  }
  tree.prune();
  EXPECT_EQ(leaves_at_depth(tree, 16), 8u);
  for (unsigned i = 0; i < 8; ++i) EXPECT_EQ(tree.search(keys[i])->most_likely(3), i < 4 ? 0 : 2);
}

TEST(SemanticOcTreeTest, InnerNodeTakesClassOfMostOccupiedChild) {
  SemanticOcTree tree(0.1, 3);
  const auto keys = siblings();
  tree.updateNode(keys[0], 2.0f);
  tree.updateNode(keys[5], 0.5f);
  ASSERT_TRUE(tree.integrate_class_log_likelihood(keys[0], log_of({0.7f, 0.2f, 0.1f})));
  ASSERT_TRUE(tree.integrate_class_log_likelihood(keys[5], log_of({0.1f, 0.2f, 0.7f})));
  const SemanticOcTreeNode* parent = tree.search(keys[0], 15);
  ASSERT_NE(parent, nullptr);
  EXPECT_FLOAT_EQ(parent->getLogOdds(), 2.0f);  // max of children
  EXPECT_EQ(parent->most_likely(3), 0);
  EXPECT_EQ(tree.getRoot()->most_likely(3), 0);

  tree.updateNode(keys[5], 3.0f);  // 0.5 + 3.0 = 3.5, below the default clamp 3.51
  EXPECT_FLOAT_EQ(parent->getLogOdds(), 3.5f);
  EXPECT_EQ(parent->most_likely(3), 2);
  EXPECT_EQ(tree.getRoot()->most_likely(3), 2);

  // Lazy updates followed by updateInnerOccupancy() follow the same rule.
  tree.updateNode(keys[0], 3.0f, /*lazy_eval=*/true);
  tree.updateNode(keys[5], -3.0f, /*lazy_eval=*/true);
  tree.updateInnerOccupancy();
  EXPECT_FLOAT_EQ(parent->getLogOdds(), tree.search(keys[0])->getLogOdds());  // clamped 3.51
  EXPECT_EQ(parent->most_likely(3), 0);
  EXPECT_EQ(tree.getRoot()->most_likely(3), 0);
}

}  // namespace
}  // namespace semex
