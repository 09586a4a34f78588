#pragma once
// What the closed loop's planning needs to know of the world and the vehicle, without a
// simulator: the camera (the planner's view frustum), the map's resolution and thresholds,
// the planner's configuration, the mapped workspace and the vehicle's collision box. The
// simulated missions fill it from their MissionConfig (closed_loop_config); a drone fills it
// from its own configuration.

#include <Eigen/Core>
#include <vector>

#include "semex/core/aabb.hpp"
#include "semex/core/camera_config.hpp"
#include "semex/core/waypoint.hpp"
#include "semex/mapping/mapping_config.hpp"
#include "semex/planning/exploration_grid.hpp"
#include "semex/planning/planner_config.hpp"
#include "semex/planning/view_gain.hpp"

namespace semex {

struct ClosedLoopConfig {
  CameraConfig camera;
  MappingConfig mapping;
  PlannerConfig planner;
  Aabb workspace;  // what the planner's grid covers (and the map metrics count)
  Eigen::Vector3d body_half_extents{0.3, 0.3, 0.15};  // the vehicle's collision box
};

// The planner's dense grid over the workspace, with the configured gain.
[[nodiscard]] ExplorationGrid make_exploration_grid(const Aabb& workspace,
                                                    const MappingConfig& mapping,
                                                    const PlannerConfig& planner);
// The camera's frustum out to the planner's gain range.
[[nodiscard]] ViewFrustum make_view_frustum(const CameraConfig& camera,
                                            const PlannerConfig& planner);
[[nodiscard]] Waypoint mission_start_pose(const PlannerConfig& planner);
// Turns of at most 90 degrees each, adding up to `degrees`, at `from`'s position.
[[nodiscard]] std::vector<Waypoint> turn_on_spot(const Waypoint& from, double degrees);

}  // namespace semex
