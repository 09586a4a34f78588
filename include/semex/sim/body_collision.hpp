#pragma once
// Did the simulated vehicle fly into the scene? The kinematic vehicle flies through solids
// without noticing, so a planner that trusts a wrong map (a hull cleared by its own rays)
// can fly into the vessel and map its inside; this check makes such a flight visible in
// the run's figures instead of letting it count as coverage.
//
// A pose collides when the body's box at the pose's yaw (body frame: x forward, y left, z
// up; half sizes body_half_extents; roll and pitch ignored, the vehicle flies level)
// overlaps a triangle of the scene, or its centre lies inside a solid object. This is the
// body itself, without the planner's safety margin. Thread safety: const after
// construction.

#include <Eigen/Geometry>
#include <cstddef>
#include <optional>
#include <vector>

#include "semex/core/waypoint.hpp"
#include "semex/sim/scene.hpp"
#include "semex/sim/triangle_box_grid.hpp"

namespace semex {

struct CollisionReport {
  std::size_t poses = 0;             // poses checked
  std::size_t colliding_poses = 0;   // of those, poses in collision
  std::optional<StampedPose> first;  // the first pose in collision
};

class BodyCollisionChecker {
 public:
  // `scene` must be built and outlive the checker. Throws semex::Error for a body box
  // that is not finite and positive.
  BodyCollisionChecker(const Scene& scene, const Eigen::Vector3d& body_half_extents);

  [[nodiscard]] bool collides(const Eigen::Isometry3d& T_W_B) const;
  [[nodiscard]] CollisionReport check(const std::vector<StampedPose>& poses) const;

 private:
  const Scene& scene_;
  Eigen::Vector3f half_;
  TriangleBoxGrid grid_;
};

}  // namespace semex
