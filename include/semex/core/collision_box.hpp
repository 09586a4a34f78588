#pragma once
// The box the planner keeps free of obstacles around the vehicle's centre, and the one the
// observable ground truth places its poses with: the body at every yaw (the vehicle turns
// about the world z axis, so the axis-aligned box that holds it has the diagonal of the
// horizontal half sizes as both horizontal half sizes) grown by a safety margin on every
// side (tracking and control error, and a map whose voxels place a surface only to within
// their size).

#include <Eigen/Core>
#include <cmath>

namespace semex {

[[nodiscard]] inline Eigen::Vector3d collision_half_extents(
    const Eigen::Vector3d& body_half_extents, double safety_margin) {
  const double r = std::hypot(body_half_extents.x(), body_half_extents.y());
  return Eigen::Vector3d(r, r, body_half_extents.z()) + Eigen::Vector3d::Constant(safety_margin);
}

}  // namespace semex
