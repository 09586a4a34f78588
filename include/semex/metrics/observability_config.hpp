#pragma once
// config `metrics.observable`: how the observable ground truth is computed (which surface
// voxels some allowed pose sees, sim/observable_surface.hpp) and where its cache lives, and
// the glue that turns the camera, vehicle, planner bounds and sensor model into its params.

#include <Eigen/Core>
#include <filesystem>
#include <string>

#include "semex/core/camera_config.hpp"
#include "semex/sim/observable_surface.hpp"

namespace semex {

class ConfigReader;

struct ObservabilityConfig {
  // The viewing ray must meet a face at least this far from its plane (degrees): a return
  // at grazing incidence lands in a neighbouring voxel as often as in its own.
  double min_incidence_deg = 10.0;
  double pose_spacing = 0.5;  // m, lattice step of the vehicle centres searched
  int samples_per_face = 4;   // face samples tried per voxel and face normal
  // Directory of the cache files; empty: default_cache_dir() ($SEMEX_CACHE_DIR,
  // $XDG_CACHE_HOME/semex, ~/.cache/semex).
  std::string cache_dir;

  void validate() const;  // throws InvalidField
  [[nodiscard]] std::filesystem::path cache_directory() const;
  // Reads `metrics.observable` of the document root (absent: the defaults).
  [[nodiscard]] static ObservabilityConfig from_config(const ConfigReader& root);
};

// The largest range at which a return still marks its voxel occupied under the sensor
// model: the largest r with endpoint_in_voxel_probability(r, lambda_a, voxel_edge) > 0.5.
// Infinite for exact depth (lambda_a = 0).
[[nodiscard]] double occupied_marking_range(double lambda_a, double voxel_edge);

// The params for a mission: vehicle centres in [bounds_min, bounds_max], the planner's
// collision box (collision_half_extents: the body at every yaw grown by the planner's
// safety_margin), the camera's intrinsics and mount, and a range of
// min(camera.max_range, occupied_marking_range(lambda_a, resolution)).
[[nodiscard]] ObservabilityParams make_observability_params(
    const ObservabilityConfig& config, const CameraConfig& camera,
    const Eigen::Vector3d& body_half_extents, double safety_margin,
    const Eigen::Vector3d& bounds_min, const Eigen::Vector3d& bounds_max, double resolution);

}  // namespace semex
