#include <spdlog/spdlog.h>

#include <utility>

#include "pipeline/exploration_mission.hpp"
#include "semex/metrics/observability_config.hpp"
#include "semex/sim/observable_surface.hpp"

namespace semex {

MissionGroundTruth load_mission_ground_truth(const MissionConfig& config) {
  const ObservabilityParams params = make_observability_params(
      config.observability, config.camera, config.vehicle.body_half_extents,
      config.planner.safety_margin, config.planner.bounds_min, config.planner.bounds_max,
      config.mapping.resolution);
  ObservableLoad load = load_or_compute_observable_surface(
      config.scene, config.mapping.resolution, params, config.observability.cache_directory());
  const std::size_t seen = load.result.observable_count();
  const std::size_t all = load.result.surface.voxels.size();
  if (load.from_cache) {
    spdlog::info("observable ground truth: {} of {} surface voxels (from {})", seen, all,
                 load.file.string());
  } else {
    spdlog::info("observable ground truth: {} of {} surface voxels, computed in {:.1f} s ({})",
                 seen, all, load.compute_s, load.file.string());
  }
  MissionGroundTruth gt;
  gt.observable = load.result.observable_surface();
  gt.surface = std::move(load.result.surface);
  return gt;
}

}  // namespace semex
