// The RRT next-best-view planner on hand-made maps: bounds and collision rules, the
// degressive gain, best-branch reuse, done / stuck outcomes, determinism.
#include "semex/planning/nbv_planner.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>

#include "planning_maps.hpp"
#include "semex/core/camera_config.hpp"
#include "semex/core/errors.hpp"

namespace semex {
namespace {

using test::kRes;

ViewFrustum test_frustum() { return test::planner_test_frustum(); }
PlannerConfig test_config() { return test::planner_test_config(); }
const Eigen::Vector3d kBody = test::kPlannerTestBody;

// A 20 x 10 x 5 m world: the part x < 10 is known free, the rest unknown.
struct HalfKnown {
  std::unique_ptr<SemanticOcTree> tree = test::empty_tree();
  ExplorationGrid grid = test::bircher_grid({20, 10, 5});
  explicit HalfKnown(double known_until = 10.0) {
    test::set_free_box(*tree, {0.25, 0.25, 0.25}, {known_until - 0.25, 9.75, 4.75});
    grid.rebuild(*tree);
  }
};

TEST(NbvPlannerTest, CollisionBoxContainsTheBodyAtEveryYaw) {
  const NbvPlanner p(test_config(), test_frustum(), kBody, 1);
  EXPECT_NEAR(p.check_half_extents().x(), std::hypot(0.3, 0.3), 1e-12);
  EXPECT_NEAR(p.check_half_extents().z(), 0.15, 1e-12);
}

TEST(NbvPlannerTest, TheSafetyMarginGrowsTheCollisionBoxOnEverySide) {
  PlannerConfig c = test_config();
  c.safety_margin = 0.2;
  const NbvPlanner p(c, test_frustum(), kBody, 1);
  EXPECT_NEAR(p.check_half_extents().x(), std::hypot(0.3, 0.3) + 0.2, 1e-12);
  EXPECT_NEAR(p.check_half_extents().y(), std::hypot(0.3, 0.3) + 0.2, 1e-12);
  EXPECT_NEAR(p.check_half_extents().z(), 0.35, 1e-12);
  // The unknown space starts at x = 10: without the margin the box (0.42 m) ends at 9.92
  // from a centre at 9.5; with it (0.62 m) at 10.12, inside the unknown; from 9.3 at 9.92.
  HalfKnown m;
  EXPECT_FALSE(p.box_is_free(m.grid, {9.5, 5, 2}));
  EXPECT_TRUE(p.box_is_free(m.grid, {9.3, 5, 2}));
  EXPECT_FALSE(p.edge_is_free(m.grid, {8, 5, 2}, {9.5, 5, 2}));
  // Under an occupied cell [2, 2.5) above the centre: 0.15 m of body clears it from z 1.8
  // (top 1.95), the margin does not (top 2.15).
  test::set_occupied(*m.tree, {5.25, 5.25, 2.25});
  m.grid.rebuild(*m.tree);
  const NbvPlanner bare(test_config(), test_frustum(), kBody, 1);
  EXPECT_TRUE(bare.box_is_free(m.grid, {5.25, 5.25, 1.8}));
  EXPECT_FALSE(p.box_is_free(m.grid, {5.25, 5.25, 1.8}));
}

TEST(NbvPlannerTest, EdgesMustStayInKnownFreeSpaceAndInsideTheBounds) {
  HalfKnown m;
  const NbvPlanner p(test_config(), test_frustum(), kBody, 1);
  EXPECT_TRUE(p.edge_is_free(m.grid, {2, 5, 2}, {8, 5, 2}));
  EXPECT_FALSE(p.edge_is_free(m.grid, {8, 5, 2}, {11, 5, 2}));  // into unknown space
  // The box reaches 0.42 m beyond the centre: from x = 9.5 it ends at 9.92, short of the
  // unknown cell at 10; from 9.7 it reaches into it.
  EXPECT_TRUE(p.edge_is_free(m.grid, {8, 5, 2}, {9.5, 5, 2}));
  EXPECT_FALSE(p.edge_is_free(m.grid, {8, 5, 2}, {9.7, 5, 2}));
  EXPECT_FALSE(p.edge_is_free(m.grid, {2, 5, 2}, {2, 5, 0.2}));  // below the bounds
  EXPECT_FALSE(p.edge_is_free(m.grid, {2, 5, 2}, {2, 5, NAN}));
  // An occupied voxel on the way.
  test::set_occupied(*m.tree, {5.25, 5.25, 2.25});
  m.grid.rebuild(*m.tree);
  EXPECT_FALSE(p.edge_is_free(m.grid, {2, 5, 2}, {8, 5, 2}));
  EXPECT_TRUE(p.edge_is_free(m.grid, {2, 3, 2}, {8, 3, 2}));
}

TEST(NbvPlannerTest, AShortDiagonalEdgePastAnOccupiedCornerIsNotFree) {
  // The cell [5, 5.5] x [5, 5.5] x [2.5, 3] is occupied. The box (half sizes 0.424, 0.424,
  // 0.15) misses it at both ends of this 8.5 cm edge, at a in y (up to 4.982) and at b in z
  // (up to 2.498), but halfway it reaches 2 cm into y and 8 mm into z: a collision that
  // boxes at the ends alone do not see.
  HalfKnown m;
  test::set_occupied(*m.tree, {5.25, 5.25, 2.75});
  m.grid.rebuild(*m.tree);
  const NbvPlanner p(test_config(), test_frustum(), kBody, 1);
  const Eigen::Vector3d a{5.609, 4.558, 2.369};
  const Eigen::Vector3d b{5.579, 4.638, 2.348};
  EXPECT_TRUE(p.box_is_free(m.grid, a));
  EXPECT_TRUE(p.box_is_free(m.grid, b));
  EXPECT_FALSE(p.box_is_free(m.grid, 0.5 * (a + b)));
  EXPECT_FALSE(p.edge_is_free(m.grid, a, b));
  EXPECT_FALSE(p.edge_is_free(m.grid, b, a));
}

TEST(NbvPlannerTest, ACellOnlyTheCornersOfADiagonalStepsSpanReachIsNotHit) {
  // A 14 cm step (+x, -y) past the cell [5, 5.5] x [5, 5.5] x [2, 2.5]: the box spanning the
  // boxes at both ends reaches 2 cm into the cell in x and in y (at its low x, low y
  // corner), but the box never is at low x and low y at once: halfway its near corner is
  // at (5.53, 5.53). So the step is free, as the sweep is.
  HalfKnown m;
  test::set_occupied(*m.tree, {5.25, 5.25, 2.25});
  m.grid.rebuild(*m.tree);
  const NbvPlanner p(test_config(), test_frustum(), kBody, 1);
  const double h = p.check_half_extents().x();
  const Eigen::Vector3d a{5.5 + h - 0.02, 5.6 + h - 0.02, 2.25};
  const Eigen::Vector3d b{5.6 + h - 0.02, 5.5 + h - 0.02, 2.25};
  EXPECT_TRUE(p.edge_is_free(m.grid, a, b));
  EXPECT_TRUE(p.edge_is_free(m.grid, b, a));
  // 7 cm nearer in x the sweep does reach it: 8 to 9 cm along the step, the box is at
  // x < 5.5 and y < 5.5 at once.
  const Eigen::Vector3d nearer(0.07, 0.0, 0.0);
  EXPECT_FALSE(p.edge_is_free(m.grid, a - nearer, b - nearer));
}

TEST(NbvPlannerTest, UnknownSpaceIsFlyableOnlyWhenConfigured) {
  HalfKnown m;
  PlannerConfig c = test_config();
  c.unknown_is_obstacle = false;
  const NbvPlanner p(c, test_frustum(), kBody, 1);
  EXPECT_TRUE(p.edge_is_free(m.grid, {8, 5, 2}, {11, 5, 2}));
}

TEST(NbvPlannerTest, FlownCellsAreFlyable) {
  HalfKnown m;
  const NbvPlanner p(test_config(), test_frustum(), kBody, 1);
  EXPECT_FALSE(p.box_is_free(m.grid, {10.5, 5, 2}));
  m.grid.mark_flown({10.5, 5, 2}, p.check_half_extents());
  EXPECT_TRUE(p.box_is_free(m.grid, {10.5, 5, 2}));
}

TEST(NbvPlannerTest, PlansTowardsTheUnknownWithDegressiveBranchGains) {
  HalfKnown m;
  NbvPlanner p(test_config(), test_frustum(), kBody, 3);
  const PlanResult r = p.plan(m.grid, {7.0, 5.0, 2.5}, 0.0);
  ASSERT_EQ(r.status, PlanStatus::kPlanned);
  ASSERT_FALSE(r.branch.empty());
  EXPECT_GT(r.max_view_gain, 2.0);
  // G(n) = G(parent) + gain(n) * exp(-0.5 * cost(n)) for every node, and the best node wins.
  double best = 0.0;
  for (std::size_t i = 1; i < r.tree.size(); ++i) {
    const PlannerNode& n = r.tree[i];
    const PlannerNode& parent = r.tree[static_cast<std::size_t>(n.parent)];
    ASSERT_NEAR(n.cost, parent.cost + (n.position - parent.position).norm(), 1e-9);
    ASSERT_LE((n.position - parent.position).norm(), 1.0 + 1e-9);  // extension range
    ASSERT_NEAR(n.gain, parent.gain + n.view_gain * std::exp(-0.5 * n.cost), 1e-9);
    best = std::max(best, n.gain);
  }
  EXPECT_DOUBLE_EQ(r.best_gain, best);
  // Every node is inside the bounds with a collision-free edge to its parent.
  for (std::size_t i = 1; i < r.tree.size(); ++i) {
    const PlannerNode& n = r.tree[i];
    EXPECT_TRUE(
        p.edge_is_free(m.grid, r.tree[static_cast<std::size_t>(n.parent)].position, n.position));
  }
  EXPECT_TRUE(r.next.position.isApprox(r.branch.front().position));
  EXPECT_GT(r.nodes, 1u);
}

TEST(NbvPlannerTest, KeepsTheRestOfTheBestBranchToSeedTheNextTree) {
  HalfKnown m;
  NbvPlanner p(test_config(), test_frustum(), kBody, 5);
  const PlanResult first = p.plan(m.grid, {2.0, 5.0, 2.5}, 0.0);
  ASSERT_EQ(first.status, PlanStatus::kPlanned);
  ASSERT_GE(first.branch.size(), 2u);
  ASSERT_EQ(p.kept_branch().size(), first.branch.size() - 1);
  const std::vector<Waypoint> kept = p.kept_branch();
  const PlanResult second = p.plan(m.grid, first.next.position, first.next.yaw);
  EXPECT_EQ(second.seeded, kept.size());
  for (std::size_t i = 0; i < kept.size(); ++i) {
    EXPECT_TRUE(second.tree[i + 1].position.isApprox(kept[i].position));
    EXPECT_EQ(second.tree[i + 1].parent, static_cast<int>(i));
  }
}

TEST(NbvPlannerTest, KeptBranchIsCutWhereTheMapNowBlocksIt) {
  HalfKnown m;
  NbvPlanner p(test_config(), test_frustum(), kBody, 5);
  const PlanResult first = p.plan(m.grid, {2.0, 5.0, 2.5}, 0.0);
  ASSERT_GE(first.branch.size(), 2u);
  // An obstacle fills the space around the second branch node.
  const Eigen::Vector3d blocked = first.branch[1].position;
  for (double dx = -0.5; dx <= 0.5; dx += kRes) {
    for (double dy = -0.5; dy <= 0.5; dy += kRes) {
      for (double dz = -0.5; dz <= 0.5; dz += kRes) {
        test::set_occupied(*m.tree, blocked + Eigen::Vector3d(dx, dy, dz));
      }
    }
  }
  m.grid.rebuild(*m.tree);
  const PlanResult second = p.plan(m.grid, first.next.position, first.next.yaw);
  EXPECT_EQ(second.seeded, 0u);
}

TEST(NbvPlannerTest, FullyKnownMapIsDone) {
  HalfKnown m(20.0);
  NbvPlanner p(test_config(), test_frustum(), kBody, 1);
  const PlanResult r = p.plan(m.grid, {5.0, 5.0, 2.5}, 0.0);
  EXPECT_EQ(r.status, PlanStatus::kDone);
  EXPECT_LE(r.max_view_gain, 2.0);
  EXPECT_TRUE(r.branch.empty());
  EXPECT_GE(r.nodes, 200u);  // it grew to the cutoff before concluding
}

// Everything known free, with a closed shell of occupied voxels around a 2 x 2 x 2 m
// pocket: nothing left to see anywhere.
struct Pocket {
  std::unique_ptr<SemanticOcTree> tree = test::empty_tree();
  ExplorationGrid grid = test::bircher_grid({20, 10, 5});
  Pocket() {
    test::set_free_box(*tree, {0.25, 0.25, 0.25}, {19.75, 9.75, 4.75});
    for (double x = 3.75; x <= 6.3; x += kRes) {
      for (double y = 3.75; y <= 6.3; y += kRes) {
        for (double z = 0.75; z <= 3.3; z += kRes) {
          const bool shell = x < 4.0 || x > 6.0 || y < 4.0 || y > 6.0 || z < 1.0 || z > 3.0;
          if (shell) test::set_occupied(*tree, {x, y, z});
        }
      }
    }
    grid.rebuild(*tree);
  }
};

TEST(NbvPlannerTest, CrampedWithNothingToSeeIsStuckNotDone) {
  Pocket m;
  PlannerConfig c = test_config();
  c.max_nodes = 200;  // more nodes than fit: the samples run out first
  NbvPlanner p(c, test_frustum(), kBody, 1);
  const PlanResult r = p.plan(m.grid, {5.0, 5.0, 2.0}, 0.0);
  EXPECT_LT(r.nodes, 200u);
  EXPECT_EQ(r.samples, 20u * 200u);
  EXPECT_EQ(r.status, PlanStatus::kStuck)
      << r.nodes << " nodes, best gain " << r.best_gain << ", max view gain " << r.max_view_gain;
}

TEST(NbvPlannerTest, FullGrownTreeWithNothingToSeeIsDone) {
  Pocket m;
  PlannerConfig c = test_config();
  c.initial_nodes = 5;
  c.max_nodes = 5;
  c.sample_radius = 0.6;  // samples inside the pocket, so the tree grows
  NbvPlanner p(c, test_frustum(), kBody, 1);
  const PlanResult r = p.plan(m.grid, {5.0, 5.0, 2.0}, 0.0);
  ASSERT_EQ(r.nodes, 6u);  // root + 5
  EXPECT_EQ(r.status, PlanStatus::kDone);
}

TEST(NbvPlannerTest, BoxedInByUnknownSpaceIsStuckAndEnds) {
  auto tree = test::empty_tree();
  ExplorationGrid grid = test::bircher_grid({20, 10, 5});
  grid.rebuild(*tree);
  NbvPlanner p(test_config(), test_frustum(), kBody, 1);
  const PlanResult r = p.plan(grid, {5.0, 5.0, 2.5}, 0.0);
  EXPECT_EQ(r.status, PlanStatus::kStuck);
  EXPECT_EQ(r.nodes, 1u);
  EXPECT_EQ(r.samples, 20u * 200u);  // bounded: a stuck plan never hangs
}

TEST(NbvPlannerTest, SameSeedSameTreeWhateverTheThreadCount) {
  HalfKnown m;
  auto plan_with = [&](int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    NbvPlanner p(test_config(), test_frustum(), kBody, 11);
    return p.plan(m.grid, {3.0, 5.0, 2.5}, 0.3);
  };
  const PlanResult a = plan_with(1);
  const PlanResult b = plan_with(2);
  ASSERT_EQ(a.tree.size(), b.tree.size());
  for (std::size_t i = 0; i < a.tree.size(); ++i) {
    EXPECT_EQ(a.tree[i].position, b.tree[i].position);
    EXPECT_EQ(a.tree[i].yaw, b.tree[i].yaw);
    EXPECT_EQ(a.tree[i].view_gain, b.tree[i].view_gain);
  }
  NbvPlanner other(test_config(), test_frustum(), kBody, 12);
  EXPECT_NE(other.plan(m.grid, {3.0, 5.0, 2.5}, 0.3).tree[1].position, a.tree[1].position);
}

TEST(NbvPlannerTest, BestSectorYawFacesTheUnknown) {
  HalfKnown m;
  PlannerConfig c = test_config();
  c.yaw_mode = YawMode::kBestSector;
  c.yaw_sectors = 8;
  NbvPlanner p(c, test_frustum(), kBody, 2);
  const PlanResult r = p.plan(m.grid, {8.0, 5.0, 2.5}, 3.0);
  ASSERT_EQ(r.status, PlanStatus::kPlanned);
  // The unknown half lies at +x: the chosen view looks within 45 degrees of it.
  EXPECT_LE(std::fabs(r.next.yaw), M_PI / 4 + 1e-9);
}

TEST(NbvPlannerTest, BestNextTurnsOnlyThePoseFlownNextToTheUnknown) {
  HalfKnown m;
  PlannerConfig c = test_config();
  c.yaw_mode = YawMode::kBestNext;
  c.yaw_sectors = 8;
  NbvPlanner p(c, test_frustum(), kBody, 2);
  const PlanResult r = p.plan(m.grid, {8.0, 5.0, 2.5}, 3.0);
  ASSERT_EQ(r.status, PlanStatus::kPlanned);
  EXPECT_LE(std::fabs(r.next.yaw), M_PI / 4 + 1e-9);
  EXPECT_DOUBLE_EQ(r.next_view_gain,
                   view_gain(m.grid, test_frustum(), r.next.position, r.next.yaw).gain);
  // The tree itself keeps nbvplanner's random yaws: the same as a random-yaw plan's.
  c.yaw_mode = YawMode::kRandom;
  NbvPlanner random(c, test_frustum(), kBody, 2);
  const PlanResult q = random.plan(m.grid, {8.0, 5.0, 2.5}, 3.0);
  ASSERT_EQ(q.tree.size(), r.tree.size());
  for (std::size_t i = 0; i < q.tree.size(); ++i) {
    EXPECT_EQ(q.tree[i].position, r.tree[i].position) << i;
    if (q.tree[i].position != r.next.position) {
      EXPECT_EQ(q.tree[i].yaw, r.tree[i].yaw) << i;
    }
  }
}

TEST(NbvPlannerTest, RejectsBadConfig) {
  PlannerConfig c = test_config();
  c.class_weights = {0.5, 0.6};
  EXPECT_THROW(NbvPlanner(c, test_frustum(), kBody, 1), InvalidField);
  c = test_config();
  c.max_nodes = 5;
  EXPECT_THROW(NbvPlanner(c, test_frustum(), kBody, 1), InvalidField);
}

}  // namespace
}  // namespace semex
