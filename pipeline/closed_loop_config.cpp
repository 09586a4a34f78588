#include "pipeline/closed_loop_config.hpp"

#include <cmath>
#include <numbers>

#include "semex/planning/information_gain.hpp"

namespace semex {

ExplorationGrid make_exploration_grid(const Aabb& workspace, const MappingConfig& mapping,
                                      const PlannerConfig& planner) {
  return ExplorationGrid(workspace.min.cast<double>(), workspace.max.cast<double>(),
                         mapping.resolution, mapping.occupied_threshold,
                         VoxelGainModel(planner.gain, planner.class_weights),
                         planner.surface_radius);
}

ViewFrustum make_view_frustum(const CameraConfig& camera, const PlannerConfig& planner) {
  return ViewFrustum::of_camera(camera.intrinsics(), camera.T_B_C(), planner.gain_range);
}

Waypoint mission_start_pose(const PlannerConfig& p) {
  return {p.start_position, p.start_yaw_deg * std::numbers::pi / 180.0};
}

std::vector<Waypoint> turn_on_spot(const Waypoint& from, double degrees) {
  std::vector<Waypoint> path;
  const int steps = static_cast<int>(std::ceil(degrees / 90.0 - 1e-9));
  for (int i = 1; i <= steps; ++i) {
    const double yaw = from.yaw + degrees * std::numbers::pi / 180.0 * i / steps;
    path.push_back({from.position, std::remainder(yaw, 2.0 * std::numbers::pi)});
  }
  return path;
}

}  // namespace semex
