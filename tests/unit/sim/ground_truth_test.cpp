#include "semex/sim/ground_truth.hpp"

#include <gtest/gtest.h>

#include <set>

#include "pipeline/app_config.hpp"
#include "semex/core/errors.hpp"
#include "semex/sim/primitive_meshes.hpp"
#include "support/box_scene.hpp"

namespace semex {
namespace {

using test::add_box;

// A 4 x 4 x 2 m workspace over a floor (class 1), with a 0.8 m box (class 2) resting on it
// at x, y in [1.1, 1.9], 0.9 m tall. At 0.5 m resolution (hand count):
// - floor top z = 0 lies in voxel layer iz = 0: 8 x 8 = 64 voxels, of which the four with
//   ix, iy in {2, 3} mostly hold the box's sides, so they take class 2 (by sample count);
// - the box's sides and top (z up to 0.9) add layer iz = 1 over ix, iy in {2, 3}: 4 voxels;
// - the box's bottom and the floor under it are hidden, every floor face outside the
//   workspace is dropped. Total 68: 60 floor, 8 box.
Scene floor_and_box_scene() {
  Scene s;
  s.workspace.min = Eigen::Vector3f(0, 0, 0);
  s.workspace.max = Eigen::Vector3f(4, 4, 2);
  s.materials.push_back(Material{});
  add_box(s, {-1, -1, -1}, {5, 5, 0}, 1);
  add_box(s, {1.1, 1.1, 0.0}, {1.9, 1.9, 0.9}, 2);
  s.build();
  return s;
}

TEST(GroundTruth, CountsSurfaceVoxelsOfFloorAndBoxByHand) {
  const Scene scene = floor_and_box_scene();
  const GroundTruthSurface gt = compute_surface_voxels(scene, 0.5);
  ASSERT_EQ(gt.voxels.size(), 68u);
  const auto counts = gt.count_per_class(3);
  EXPECT_EQ(counts[0], 0u);
  EXPECT_EQ(counts[1], 60u);
  EXPECT_EQ(counts[2], 8u);
  for (const auto& v : gt.voxels) {
    const bool under_box =
        v.index.x() >= 2 && v.index.x() <= 3 && v.index.y() >= 2 && v.index.y() <= 3;
    EXPECT_EQ(v.class_id, under_box ? 2 : 1) << v.index.transpose();
    EXPECT_GE(v.index.z(), 0);
    EXPECT_LE(v.index.z(), under_box ? 1 : 0);
  }
}

TEST(GroundTruth, VoxelsAreSortedUniqueAndInsideTheWorkspace) {
  const Scene scene = floor_and_box_scene();
  const GroundTruthSurface gt = compute_surface_voxels(scene, 0.25);
  std::set<std::tuple<int, int, int>> seen;
  for (std::size_t i = 0; i < gt.voxels.size(); ++i) {
    const auto& idx = gt.voxels[i].index;
    EXPECT_TRUE(seen.insert({idx.x(), idx.y(), idx.z()}).second);
    if (i > 0) {
      const auto& p = gt.voxels[i - 1].index;
      EXPECT_TRUE(std::tie(p.x(), p.y(), p.z()) < std::tie(idx.x(), idx.y(), idx.z()));
    }
    EXPECT_TRUE(scene.workspace.contains(gt.centre(gt.voxels[i]).cast<float>()));
  }
}

TEST(GroundTruth, HidesFacesRestingOnOtherObjects) {
  // A second box stacked exactly on the first: the touching faces are hidden, so the
  // layer between them holds only the side faces, and no voxel at the contact plane z = 0.9
  // takes a sample from a top or bottom face (checked by comparing with the single box).
  Scene s;
  s.workspace.min = Eigen::Vector3f(0, 0, 0);
  s.workspace.max = Eigen::Vector3f(4, 4, 4);
  s.materials.push_back(Material{});
  add_box(s, {-1, -1, -1}, {5, 5, 0}, 1);
  add_box(s, {1.1, 1.1, 0.0}, {1.9, 1.9, 0.9}, 2);
  add_box(s, {1.1, 1.1, 0.9}, {1.9, 1.9, 1.8}, 3);
  s.build();
  const GroundTruthSurface gt = compute_surface_voxels(s, 0.5);
  // Layers over the stack: iz 0 (box 2 sides), 1 (z 0.5..1.0: box 2 to 0.9, box 3 from 0.9),
  // 2 (box 3 sides), 3 (box 3 top at 1.8 -> iz 3). 4 columns each.
  std::size_t stack_voxels = 0;
  for (const auto& v : gt.voxels) {
    if (v.index.x() >= 2 && v.index.x() <= 3 && v.index.y() >= 2 && v.index.y() <= 3) {
      ++stack_voxels;
      if (v.index.z() >= 2) {
        EXPECT_EQ(v.class_id, 3);
      }
      if (v.index.z() == 0) {
        EXPECT_EQ(v.class_id, 2);
      }
    }
  }
  EXPECT_EQ(stack_voxels, 16u);
  // Layer iz = 1 holds 0.4 m of box 2 sides and 0.1 m of box 3 sides: box 2 wins.
  for (const auto& v : gt.voxels) {
    if (v.index.z() == 1) {
      EXPECT_EQ(v.class_id, 2);
    }
  }
}

TEST(GroundTruth, RejectsNonPositiveResolution) {
  const Scene scene = floor_and_box_scene();
  EXPECT_THROW((void)compute_surface_voxels(scene, 0.0), Error);
  EXPECT_THROW((void)compute_surface_voxels(scene, -1.0), Error);
}

TEST(GroundTruth, ShipyardHasEveryMappableClass) {
  const auto config = app::load_app_config(SEMEX_SOURCE_DIR "/config/default.yaml", {});
  const GroundTruthSurface gt = compute_surface_voxels(config.scene, 0.4);
  const auto counts = gt.count_per_class(config.classes.size());
  EXPECT_EQ(counts[*config.classes.find("sky")], 0u);
  // Floor: 145 x 30 m at 0.4 m is ~27,000 voxels, less what stands on it.
  EXPECT_GT(counts[*config.classes.find("floor")], 20000u);
  EXPECT_LT(counts[*config.classes.find("floor")], 28000u);
  EXPECT_GT(counts[*config.classes.find("vessel")], 5000u);
  EXPECT_GT(counts[*config.classes.find("harbor_wall")], 5000u);
  EXPECT_GT(counts[*config.classes.find("unknown")], 500u);
}

TEST(GroundTruth, OppositeWallsGetTheSameVoxelCountAtEveryResolution) {
  // A 6 x 3 x 2 m dock: the south wall's face is y = 0 and the north wall's y = 3, both on
  // voxel boundaries at these resolutions. Each face must map to the voxel row on its free
  // side, inside the workspace, so the two walls count the same (the shipyard's walls at
  // y = 0 and y = 30 once differed by 100x at 0.1 m).
  Scene s;
  s.workspace.min = Eigen::Vector3f(0, 0, 0);
  s.workspace.max = Eigen::Vector3f(6, 3, 2);
  s.materials.push_back(Material{});
  add_box(s, {-1, -1, -1}, {7, 4, 0}, 1);
  add_box(s, {-1, -1, -1}, {7, 0, 3}, 3);
  add_box(s, {-1, 3, -1}, {7, 4, 3}, 3);
  s.build();
  for (const double res : {0.1, 0.2, 0.25, 0.5}) {
    const GroundTruthSurface gt = compute_surface_voxels(s, res);
    const int last_row = static_cast<int>(std::lround(3.0 / res)) - 1;
    std::size_t south = 0, north = 0;
    for (const auto& v : gt.voxels) {
      // Above the first layer: the floor/wall junction voxels are a tie between two classes.
      if (v.class_id != 3 || v.index.z() < 1) continue;
      if (v.index.y() == 0) ++south;
      if (v.index.y() == last_row) ++north;
    }
    // Columns along x times layers above the first: (6 / res) * (2 / res - 1).
    const auto expected = static_cast<std::size_t>(std::lround((6.0 / res) * (2.0 / res - 1.0)));
    EXPECT_EQ(south, expected) << "resolution " << res;
    EXPECT_EQ(north, expected) << "resolution " << res;
  }
}

}  // namespace
}  // namespace semex
