#pragma once
// View gain of a candidate pose (after nbvplanner): the sum of the per-voxel
// gains of the grid cells visible from it, where visible means the cell's centre lies in
// the camera frustum, at a distance in [min_range, gain_range] from the camera, and the
// straight line from the camera to it crosses no cell that blocks sight (occupied) before
// it. Unknown cells do not block sight: what lies behind unknown space may be seen.
//
// Cells are enumerated (not rays sampled) so a block of N unknown voxels in view counts
// exactly N; the line of sight is a 3-D DDA through the grid (Amanatides & Woo).
// Thread safety: const and stateless, so any number of threads may evaluate at once on
// one grid (the planner evaluates its nodes in parallel).

#include <Eigen/Geometry>
#include <cstddef>

#include "semex/core/pinhole_camera.hpp"
#include "semex/planning/exploration_grid.hpp"

namespace semex {

struct ViewFrustum {
  // Field of view as tangent bounds in the optical frame: x/z in [x_min, x_max], y/z in
  // [y_min, y_max] (from the pixel edges of the image).
  double x_min = -1.0, x_max = 1.0, y_min = -0.5625, y_max = 0.5625;
  double min_range = 0.3;  // m, from the camera's minimum range
  double gain_range = 6.0;
  Eigen::Isometry3d T_B_C = Eigen::Isometry3d::Identity();

  // The frustum of `camera` mounted at T_B_C, counting voxels up to gain_range (clamped to
  // the camera's max_range: the map learns nothing farther).
  [[nodiscard]] static ViewFrustum of_camera(const PinholeCamera& camera,
                                             const Eigen::Isometry3d& T_B_C, double gain_range);
  // True when the optical-frame point p_C lies in the frustum (range included).
  [[nodiscard]] bool contains(const Eigen::Vector3d& p_C) const;
};

struct ViewGain {
  double gain = 0.0;         // sum of the visible cells' gains
  std::size_t visible = 0;   // visible cells
  std::size_t examined = 0;  // cells in the frustum's range (before the line-of-sight test)
};

// The camera pose of a vehicle at `position` with `yaw` (the vehicle does not roll or pitch).
[[nodiscard]] Eigen::Isometry3d camera_pose(const ViewFrustum& frustum,
                                            const Eigen::Vector3d& position, double yaw);

// True when no cell on the straight line from `from` to the centre of to_cell blocks sight,
// from `from`'s own cell up to to_cell excluded (cells outside the grid do not block).
[[nodiscard]] bool line_of_sight(const ExplorationGrid& grid, const Eigen::Vector3d& from,
                                 const Eigen::Vector3i& to_cell);

[[nodiscard]] ViewGain view_gain(const ExplorationGrid& grid, const ViewFrustum& frustum,
                                 const Eigen::Vector3d& position, double yaw);

// The yaw, of `sectors` evenly spaced ones (k * 2 pi / sectors, wrapped to (-pi, pi]), whose
// view holds the most gain; the lowest k on ties. One pass: each cell's line of sight is
// tested once, from the vehicle position (not each yaw's camera centre, a few centimetres
// away), and its gain added to every sector that sees it. Compute the exact gain of the
// chosen yaw with view_gain().
[[nodiscard]] double best_view_yaw(const ExplorationGrid& grid, const ViewFrustum& frustum,
                                   const Eigen::Vector3d& position, int sectors);

}  // namespace semex
