// Global re-positioning on hand-made maps: flight distances through mapped free space,
// frontier clusters, the choice of a global goal, setting goals aside, and the exploration
// planner's step outcomes (local, global transit, complete, stuck).
#include "semex/planning/global_planner.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "planning_maps.hpp"
#include "semex/core/camera_config.hpp"
#include "semex/planning/exploration_planner.hpp"
#include "semex/planning/flight_distance_field.hpp"

namespace semex {
namespace {

using test::kRes;

ViewFrustum frontier_test_frustum() { return test::planner_test_frustum(); }

// A local tree that cannot reach the far end of the map.
PlannerConfig frontier_test_config() {
  PlannerConfig c = test::planner_test_config();
  c.max_nodes = 100;
  c.sample_radius = 3.0;
  c.global.standoffs = {2.0, 3.0};
  return c;
}

const Eigen::Vector3d kFrontierTestBody = test::kPlannerTestBody;

// A 20 x 10 x 5 m world, known free for x < 15 except a wall across it at x in [6, 6.5]
// with a 2 m gap at y in [1, 3]; unknown beyond x = 15.
struct WalledFrontierMap {
  std::unique_ptr<SemanticOcTree> tree = test::empty_tree();
  ExplorationGrid grid = test::bircher_grid({20, 10, 5});
  WalledFrontierMap() {
    test::set_free_box(*tree, {0.25, 0.25, 0.25}, {14.75, 9.75, 4.75});
    for (double y = 0.25; y < 10.0; y += kRes) {
      if (y > 1.0 && y < 3.0) continue;
      for (double z = 0.25; z < 5.0; z += kRes) test::set_occupied(*tree, {6.25, y, z});
    }
    grid.rebuild(*tree);
  }
};

TEST(FlightDistanceFieldTest, DistancesFollowTheFreeSpaceAroundAWall) {
  WalledFrontierMap m;
  NbvPlanner planner(frontier_test_config(), frontier_test_frustum(), kFrontierTestBody, 1);
  FlightDistanceField field;
  const Eigen::Vector3d start(3.25, 7.25, 2.25);  // a cell centre, behind the wall
  field.compute(m.grid, planner, start);
  Eigen::Vector3i c;
  // Straight along y on the same side: 2 m.
  ASSERT_TRUE(m.grid.cell_of({3.25, 5.25, 2.25}, c));
  EXPECT_NEAR(field.distance(m.grid.index(c)), 2.0, 1e-5);
  // Through the gap to the other side: no shorter than the straight lines through the
  // gap's centre, and within the detour of 26-connected moves and the 1 m corridor the
  // box's width leaves through the wall (x 5.75 .. 6.75 at y 1.75 or 2.25).
  ASSERT_TRUE(m.grid.cell_of({9.25, 7.25, 2.25}, c));
  const float through_gap = field.distance(m.grid.index(c));
  const double straight_via_gap =
      (Eigen::Vector3d(6.25, 2.0, 2.25) - start).norm() +
      (Eigen::Vector3d(9.25, 7.25, 2.25) - Eigen::Vector3d(6.25, 2.0, 2.25)).norm();
  EXPECT_GE(through_gap, straight_via_gap - 1e-3);
  EXPECT_LT(through_gap, straight_via_gap * 1.15);
  // The path goes through the gap, and every leg of it is free for the vehicle's box.
  const std::vector<Eigen::Vector3d> path = field.path_to(m.grid.index(c));
  ASSERT_GE(path.size(), 2u);
  EXPECT_TRUE(path.front().isApprox(start));
  EXPECT_TRUE(path.back().isApprox(Eigen::Vector3d(9.25, 7.25, 2.25)));
  bool crossed_in_gap = false;
  for (std::size_t i = 1; i < path.size(); ++i) {
    EXPECT_TRUE(planner.edge_is_free(m.grid, path[i - 1], path[i])) << i;
    if (path[i - 1].x() < 6.25 && path[i].x() >= 6.25) crossed_in_gap = path[i].y() < 3.0;
  }
  EXPECT_TRUE(crossed_in_gap);
  const std::vector<Eigen::Vector3d> short_path = shortcut_path(m.grid, planner, path);
  EXPECT_LT(short_path.size(), path.size());
  for (std::size_t i = 1; i < short_path.size(); ++i) {
    EXPECT_TRUE(planner.edge_is_free(m.grid, short_path[i - 1], short_path[i])) << i;
  }
  // Unknown space is not flown through: a cell beyond x = 15 is unreachable, and so is
  // the wall itself.
  ASSERT_TRUE(m.grid.cell_of({17.25, 5.25, 2.25}, c));
  EXPECT_EQ(field.distance(m.grid.index(c)), FlightDistanceField::kUnreachable);
  EXPECT_TRUE(field.path_to(m.grid.index(c)).empty());
  ASSERT_TRUE(m.grid.cell_of({6.25, 7.25, 2.25}, c));
  EXPECT_EQ(field.distance(m.grid.index(c)), FlightDistanceField::kUnreachable);
}

TEST(FlightDistanceFieldTest, ItsBoxTestIsThePlannersOnEveryCell) {
  // Random occupied and unknown cells over a known free world, a margin so the box spans
  // several cells, and bounds that cut the grid: the summed-volume lookup must answer as
  // NbvPlanner::box_is_free does, cell by cell.
  std::unique_ptr<SemanticOcTree> tree = test::empty_tree();
  ExplorationGrid grid = test::bircher_grid({10, 6, 4});
  test::set_free_box(*tree, {0.25, 0.25, 0.25}, {8.75, 5.75, 3.75});
  std::uint32_t state = 12345;
  const auto next = [&state] { return state = state * 1664525u + 1013904223u; };
  for (int k = 0; k < 60; ++k) {
    const double x = 0.25 + kRes * static_cast<double>(next() % 18);
    const double y = 0.25 + kRes * static_cast<double>(next() % 12);
    const double z = 0.25 + kRes * static_cast<double>(next() % 8);
    test::set_occupied(*tree, {x, y, z});
  }
  grid.rebuild(*tree);
  for (const double margin : {0.0, 0.3}) {
    PlannerConfig c = frontier_test_config();
    c.safety_margin = margin;
    c.bounds_min = {0.6, 0.6, 0.6};
    c.bounds_max = {9.0, 5.4, 3.4};
    c.start_position = {1.25, 1.25, 1.25};
    const NbvPlanner planner(c, frontier_test_frustum(), kFrontierTestBody, 1);
    FlightDistanceField field;
    field.compute(grid, planner, {1.25, 1.25, 1.25});
    std::size_t free = 0;
    for (std::size_t i = 0; i < grid.cell_count(); ++i) {
      const Eigen::Vector3i cell = grid.cell_at(i);
      const bool expected = planner.box_is_free(grid, grid.centre_of(cell));
      ASSERT_EQ(field.box_is_free_at(cell), expected) << margin << " " << cell.transpose();
      free += expected ? 1 : 0;
    }
    EXPECT_GT(free, 50u) << margin;  // the test sees both answers
    EXPECT_LT(free, grid.cell_count() / 2) << margin;
  }
}

TEST(FlightDistanceFieldTest, DiagonalMovesNeedEveryCornerBoxFree) {
  auto tree = test::empty_tree();
  ExplorationGrid grid = test::bircher_grid({20, 10, 5});
  test::set_free_box(*tree, {0.25, 0.25, 0.25}, {19.75, 9.75, 4.75});
  grid.rebuild(*tree);
  NbvPlanner planner(frontier_test_config(), frontier_test_frustum(), kFrontierTestBody, 1);
  FlightDistanceField field;
  const Eigen::Vector3d start(5.25, 5.25, 2.25);
  Eigen::Vector3i c;
  ASSERT_TRUE(grid.cell_of({7.25, 7.25, 2.25}, c));
  // In free space: four diagonal moves.
  field.compute(grid, planner, start);
  EXPECT_NEAR(field.distance(grid.index(c)), 4.0 * kRes * std::sqrt(2.0), 1e-5);
  // An occupied voxel beside the diagonal blocks the boxes of the cells around it (the box
  // is 0.42 m wide each side of its centre), so the flight goes round it, a layer up.
  test::set_occupied(*tree, {6.25, 5.75, 2.25});
  grid.rebuild(*tree);
  field.compute(grid, planner, start);
  const float around = field.distance(grid.index(c));
  EXPECT_GT(around, 4.0 * kRes * std::sqrt(2.0) + 1e-3);
  EXPECT_LT(around, 10.0f);
  const std::vector<Eigen::Vector3d> path = field.path_to(grid.index(c));
  for (std::size_t i = 1; i < path.size(); ++i) {
    EXPECT_TRUE(planner.edge_is_free(grid, path[i - 1], path[i])) << i;
  }
}

TEST(GlobalPlannerTest, ClustersGroupTheFrontierInCubes) {
  WalledFrontierMap m;
  // The frontier is the unknown face at x = 15 (cells x index 30), 20 x 10 cells, and the
  // clusters are 2.4 m cubes at 0.5 m cells: round(2.4 / 0.5) = 5 cells a side.
  const std::vector<FrontierCluster> clusters = cluster_frontier(m.grid, 2.4);
  std::size_t cells = 0;
  for (const FrontierCluster& c : clusters) {
    cells += c.cells;
    EXPECT_NEAR(c.centroid.x(), 15.25, 1e-9);
    EXPECT_EQ(c.gain, static_cast<double>(c.cells));  // bircher: 1 per unknown cell
  }
  EXPECT_EQ(cells, m.grid.frontier().size());
  EXPECT_EQ(cells, 20u * 10u);
  EXPECT_EQ(clusters.size(), 4u * 2u);  // y: 20 cells / 5, z: 10 cells / 5
}

TEST(GlobalPlannerTest, FliesToTheFrontierBehindTheWall) {
  WalledFrontierMap m;
  NbvPlanner local(frontier_test_config(), frontier_test_frustum(), kFrontierTestBody, 1);
  GlobalPlanner global(local);
  const Eigen::Vector3d start(3.25, 7.25, 2.25);
  const GlobalPlan plan = global.plan(m.grid, start);
  ASSERT_TRUE(plan.found);
  EXPECT_GT(plan.view_gain, 2.0);
  EXPECT_GT(plan.goal.position.x(), 6.5);  // past the wall, facing the unknown
  EXPECT_GT(plan.goal.position.x(), 11.0);
  EXPECT_GT(plan.path_length, (plan.goal.position - start).norm());
  ASSERT_FALSE(plan.path.empty());
  EXPECT_TRUE(plan.path.back().position.isApprox(plan.goal.position));
  Eigen::Vector3d from = start;
  for (const Waypoint& w : plan.path) {
    EXPECT_TRUE(local.edge_is_free(m.grid, from, w.position));
    from = w.position;
  }
  EXPECT_GT(plan.evaluated, 0u);
  // Setting the goal aside twice moves the next plan elsewhere (more than a metre away).
  global.count_use(plan.goal.position);
  global.count_use(plan.goal.position);
  EXPECT_TRUE(global.set_aside(plan.goal.position));
  const GlobalPlan again = global.plan(m.grid, start);
  ASSERT_TRUE(again.found);
  EXPECT_GT((again.goal.position - plan.goal.position).norm(), 1.0);
}

TEST(GlobalPlannerTest, NothingToSeeAnywhereFindsNothing) {
  auto tree = test::empty_tree();
  ExplorationGrid grid = test::bircher_grid({20, 10, 5});
  test::set_free_box(*tree, {0.25, 0.25, 0.25}, {19.75, 9.75, 4.75});
  grid.rebuild(*tree);
  NbvPlanner local(frontier_test_config(), frontier_test_frustum(), kFrontierTestBody, 1);
  GlobalPlanner global(local);
  const GlobalPlan plan = global.plan(grid, {5.0, 5.0, 2.5});
  EXPECT_FALSE(plan.found);
  EXPECT_EQ(plan.clusters, 0u);
}

TEST(ExplorationPlannerTest, GoesGlobalWhenTheLocalTreeSeesNothingAndFliesOneEdgeAStep) {
  WalledFrontierMap m;
  ExplorationPlanner planner(frontier_test_config(), frontier_test_frustum(), kFrontierTestBody, 1);
  Eigen::Vector3d at(3.25, 7.25, 2.25);
  const PlanStep first = planner.step(m.grid, at, 0.0);
  ASSERT_EQ(first.kind, StepKind::kGlobal);
  EXPECT_TRUE(first.global_planned);
  EXPECT_GT(first.local.nodes, 1u);  // the local tree was grown and found nothing
  EXPECT_LE((first.next.position - at).norm(), 1.0 + 1e-9);
  EXPECT_TRUE(planner.in_transit());
  // The transit goes on one edge a step, with no local tree, until the goal.
  int steps = 1;
  at = first.next.position;
  while (planner.in_transit() && steps < 100) {
    const PlanStep s = planner.step(m.grid, at, 0.0);
    ASSERT_EQ(s.kind, StepKind::kGlobal) << steps;
    EXPECT_EQ(s.local.nodes, 0u);
    EXPECT_FALSE(s.global_planned);
    EXPECT_LE((s.next.position - at).norm(), 1.0 + 1e-9);
    EXPECT_TRUE(planner.local().edge_is_free(m.grid, at, s.next.position));
    at = s.next.position;
    ++steps;
  }
  EXPECT_FALSE(planner.in_transit());
  EXPECT_TRUE(at.isApprox(planner.goal().position));
  EXPECT_GE(steps, static_cast<int>(std::floor(first.global.path_length)));
  EXPECT_EQ(planner.global_plans(), 1u);
}

TEST(ExplorationPlannerTest, BestLocalUtilityDiscountsEachNodeByItsPathLength) {
  std::vector<PlannerNode> tree(3);
  tree[0].view_gain = 1000.0;  // the root: what the vehicle sees already, never counted
  tree[1].view_gain = 10.0;
  tree[1].cost = 2.0;
  tree[2].view_gain = 30.0;
  tree[2].cost = 20.0;
  // 10 exp(-0.1) = 9.048, 30 exp(-1) = 11.036.
  EXPECT_NEAR(best_local_utility(tree, 0.05), 11.036383, 1e-6);
  EXPECT_DOUBLE_EQ(best_local_utility(tree, 0.0), 30.0);
  EXPECT_DOUBLE_EQ(best_local_utility({PlannerNode{}}, 0.05), 0.0);
}

// The walled map with a pocket of four unknown cells beside the start: the local tree sees
// it (gain 4, above the threshold of 2), while the unknown half beyond x = 15 is much more.
struct PocketMap : WalledFrontierMap {
  PocketMap() {
    for (double x : {1.25, 1.75}) {
      for (double y : {8.25, 8.75}) tree->deleteNode(test::key_at({x, y, 2.25}));
    }
    grid.rebuild(*tree);
  }
};

TEST(ExplorationPlannerTest, AComparisonStepFliesTheGlobalGoalWhenItBeatsTheLocalTree) {
  PocketMap m;
  const Eigen::Vector3d at(3.25, 7.25, 2.25);
  PlannerConfig c = frontier_test_config();
  ExplorationPlanner never(c, frontier_test_frustum(), kFrontierTestBody, 1);
  const PlanStep local = never.step(m.grid, at, 0.0);
  ASSERT_EQ(local.kind, StepKind::kLocal);  // without comparisons the pocket is flown to
  EXPECT_FALSE(local.global_planned);

  c.global.compare_every = 2;
  ExplorationPlanner every_second(c, frontier_test_frustum(), kFrontierTestBody, 1);
  const PlanStep first = every_second.step(m.grid, at, 0.0);
  EXPECT_EQ(first.kind, StepKind::kLocal);
  EXPECT_FALSE(first.global_planned);
  const PlanStep second = every_second.step(m.grid, at, 0.0);
  ASSERT_EQ(second.kind, StepKind::kGlobal);
  ASSERT_TRUE(second.global_planned);
  EXPECT_EQ(second.local.status, PlanStatus::kPlanned);  // the local tree had a view
  EXPECT_GT(second.global.goal.position.x(), 6.5);       // beyond the wall
  EXPECT_GT(
      second.global.view_gain * std::exp(-c.global.distance_lambda * second.global.path_length),
      best_local_utility(second.local.tree, c.global.distance_lambda));
  EXPECT_TRUE(every_second.in_transit());
}

TEST(ExplorationPlannerTest, CompleteWhenNothingReachableGains) {
  // Known free everywhere, with unknown space only inside a closed occupied shell.
  auto tree = test::empty_tree();
  ExplorationGrid grid = test::bircher_grid({20, 10, 5});
  test::set_free_box(*tree, {0.25, 0.25, 0.25}, {19.75, 9.75, 4.75});
  grid.rebuild(*tree);
  PlannerConfig c = frontier_test_config();
  ExplorationPlanner planner(c, frontier_test_frustum(), kFrontierTestBody, 1);
  const PlanStep s = planner.step(grid, {5.0, 5.0, 2.5}, 0.0);
  EXPECT_EQ(s.kind, StepKind::kComplete);
  EXPECT_TRUE(s.global_planned);
  EXPECT_FALSE(s.global.found);
}

TEST(ExplorationPlannerTest, BoxedInByUnknownSpaceIsStuck) {
  auto tree = test::empty_tree();
  ExplorationGrid grid = test::bircher_grid({20, 10, 5});
  grid.rebuild(*tree);
  ExplorationPlanner planner(frontier_test_config(), frontier_test_frustum(), kFrontierTestBody, 1);
  const PlanStep s = planner.step(grid, {5.0, 5.0, 2.5}, 0.0);
  EXPECT_EQ(s.kind, StepKind::kStuck);
}

TEST(ExplorationPlannerTest, WithoutGlobalRepositioningTheLocalDoneIsComplete) {
  WalledFrontierMap m;
  PlannerConfig c = frontier_test_config();
  c.global.enabled = false;
  ExplorationPlanner planner(c, frontier_test_frustum(), kFrontierTestBody, 1);
  const PlanStep s = planner.step(m.grid, {3.25, 7.25, 2.25}, 0.0);
  EXPECT_EQ(s.kind, StepKind::kComplete);
  EXPECT_FALSE(s.global_planned);
}

}  // namespace
}  // namespace semex
