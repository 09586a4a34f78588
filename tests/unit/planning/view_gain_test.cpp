// View gain: exact counts of a known block of unknown voxels, the frustum and its range,
// occlusion by occupied voxels, and the best-yaw search.
#include "semex/planning/view_gain.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "planning_maps.hpp"
#include "semex/core/camera_config.hpp"
#include "semex/core/errors.hpp"

namespace semex {
namespace {

using test::kRes;

// A square camera of 90 x 90 degrees at the body origin, looking along body x.
ViewFrustum square_frustum(double range) {
  const PinholeCamera cam = PinholeCamera::from_hfov(100, 100, 90.0, 0.3, 10.0);
  Eigen::Isometry3d T_B_C = Eigen::Isometry3d::Identity();
  T_B_C.linear() = R_body_optical();
  return ViewFrustum::of_camera(cam, T_B_C, range);
}

// 10 x 10 x 6 m, all free except a 2 x 2 x 2 block of unknown voxels (8 cells) centred on
// the camera's axis at x = 3.
struct BlockMap {
  std::unique_ptr<SemanticOcTree> tree = test::empty_tree();
  ExplorationGrid grid = test::bircher_grid({10, 10, 6});
  BlockMap() {
    test::set_free_box(*tree, {0.25, 0.25, 0.25}, {9.75, 9.75, 5.75});
    for (double x : {2.75, 3.25}) {
      for (double y : {4.75, 5.25}) {
        for (double z : {2.75, 3.25}) tree->deleteNode(test::key_at({x, y, z}));
      }
    }
    grid.rebuild(*tree);
  }
};

TEST(ViewGainTest, CountsEveryUnknownVoxelInViewExactly) {
  BlockMap m;
  EXPECT_EQ(m.grid.known_count(), 20u * 20u * 12u - 8u);
  const ViewGain g = view_gain(m.grid, square_frustum(6.0), {1.0, 5.0, 3.0}, 0.0);
  EXPECT_DOUBLE_EQ(g.gain, 8.0);
  EXPECT_GT(g.visible, 8u);  // the free voxels are visible too (gain 0)
}

TEST(ViewGainTest, NothingOutsideTheFrustumOrRangeCounts) {
  BlockMap m;
  const ViewFrustum f = square_frustum(6.0);
  EXPECT_DOUBLE_EQ(view_gain(m.grid, f, {1.0, 5.0, 3.0}, std::numbers::pi).gain, 0.0);  // behind
  EXPECT_DOUBLE_EQ(view_gain(m.grid, f, {1.0, 5.0, 3.0}, std::numbers::pi / 2).gain, 0.0);
  // Range 1.4 from (1, 5, 3): the block's nearest centre is 1.79 m away.
  EXPECT_DOUBLE_EQ(view_gain(m.grid, square_frustum(1.4), {1.0, 5.0, 3.0}, 0.0).gain, 0.0);
  // Range 2.0 reaches the near layer's centres (x = 2.75, distance 1.79) but not the far
  // layer's (x = 3.25, distance 2.28).
  EXPECT_DOUBLE_EQ(view_gain(m.grid, square_frustum(2.0), {1.0, 5.0, 3.0}, 0.0).gain, 4.0);
}

TEST(ViewGainTest, OccupiedVoxelsHideWhatIsBehindThem) {
  BlockMap m;
  // A wall at x = 2.25 across the view hides the block.
  for (double y = 0.25; y < 10.0; y += kRes) {
    for (double z = 0.25; z < 6.0; z += kRes) test::set_occupied(*m.tree, {2.25, y, z});
  }
  m.grid.rebuild(*m.tree);
  EXPECT_DOUBLE_EQ(view_gain(m.grid, square_frustum(6.0), {1.0, 5.0, 3.0}, 0.0).gain, 0.0);
  // Unknown voxels do not hide: with the wall gone, a second unknown block behind the
  // first one is seen through it.
  BlockMap n;
  for (double y : {4.75, 5.25}) {
    for (double z : {2.75, 3.25}) n.tree->deleteNode(test::key_at({4.25, y, z}));
  }
  n.grid.rebuild(*n.tree);
  EXPECT_DOUBLE_EQ(view_gain(n.grid, square_frustum(6.0), {1.0, 5.0, 3.0}, 0.0).gain, 12.0);
}

TEST(ViewGainTest, LineOfSightStopsAtOccupiedCellsOnly) {
  BlockMap m;
  test::set_occupied(*m.tree, {2.25, 5.25, 3.25});
  m.grid.rebuild(*m.tree);
  EXPECT_FALSE(line_of_sight(m.grid, {1.0, 5.2, 3.2}, {7, 10, 6}));  // through the occupied cell
  EXPECT_TRUE(line_of_sight(m.grid, {1.0, 5.2, 3.2}, {4, 10, 6}));   // the occupied cell itself
  EXPECT_TRUE(line_of_sight(m.grid, {1.0, 5.2, 3.2}, {7, 4, 6}));    // beside it
}

TEST(ViewGainTest, LineOfSightFromACellBoundaryHeadingDownIgnoresTheCellAbove) {
  BlockMap m;
  // Occupied voxel just above x = 2.0, the start's boundary; the ray goes towards -x.
  test::set_occupied(*m.tree, {2.25, 5.25, 3.25});
  m.grid.rebuild(*m.tree);
  EXPECT_TRUE(line_of_sight(m.grid, {2.0, 5.25, 3.25}, {1, 10, 6}));   // towards -x
  EXPECT_FALSE(line_of_sight(m.grid, {1.9, 5.25, 3.25}, {6, 10, 6}));  // through it, +x
}

TEST(ViewGainTest, BestYawLooksAtTheUnknownBlock) {
  BlockMap m;
  const ViewFrustum f = square_frustum(6.0);
  // From (3, 8, 3) the block (y = 5) lies at -90 degrees.
  const double yaw = best_view_yaw(m.grid, f, {3.0, 8.0, 3.0}, 8);
  EXPECT_NEAR(yaw, -std::numbers::pi / 2, 1e-9);
  EXPECT_DOUBLE_EQ(view_gain(m.grid, f, {3.0, 8.0, 3.0}, yaw).gain, 8.0);
}

TEST(ViewGainTest, FrustumFromCameraUsesPixelEdges) {
  const PinholeCamera cam = PinholeCamera::from_hfov(512, 288, 90.0, 0.3, 10.0);
  const ViewFrustum f = ViewFrustum::of_camera(cam, Eigen::Isometry3d::Identity(), 20.0);
  EXPECT_NEAR(f.x_max, 1.0, 1e-12);
  EXPECT_NEAR(f.x_min, -1.0, 1e-12);
  EXPECT_NEAR(f.y_max, 0.5625, 1e-12);
  EXPECT_DOUBLE_EQ(f.gain_range, 10.0);  // clamped to the camera's range
  EXPECT_TRUE(f.contains({0.9, 0.5, 1.0}));
  EXPECT_FALSE(f.contains({1.1, 0.0, 1.0}));
  EXPECT_FALSE(f.contains({0.0, 0.0, 0.2}));  // nearer than min_range
  EXPECT_FALSE(f.contains({0.0, 0.0, -1.0}));
}

}  // namespace
}  // namespace semex
