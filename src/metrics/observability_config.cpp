#include "semex/metrics/observability_config.hpp"

#include <limits>

#include "semex/core/collision_box.hpp"
#include "semex/core/config/config_reader.hpp"
#include "semex/mapping/sensor_model.hpp"

namespace semex {

void ObservabilityConfig::validate() const {
  validate_observability_search(min_incidence_deg, pose_spacing, samples_per_face);
}

std::filesystem::path ObservabilityConfig::cache_directory() const {
  return cache_dir.empty() ? default_cache_dir() : std::filesystem::path(cache_dir);
}

ObservabilityConfig ObservabilityConfig::from_config(const ConfigReader& root) {
  ObservabilityConfig c;
  const ConfigReader metrics = root.child("metrics");
  ConfigReader r = metrics.child("observable");
  r.get("min_incidence_deg", c.min_incidence_deg)
      .get("pose_spacing", c.pose_spacing)
      .get("samples_per_face", c.samples_per_face)
      .get("cache_dir", c.cache_dir);
  r.finish();
  metrics.finish();
  r.validate(c);
  return c;
}

double occupied_marking_range(double lambda_a, double voxel_edge) {
  if (!(lambda_a > 0.0)) return std::numeric_limits<double>::infinity();
  // p_in falls with the range: bisect for the last range where it is above one half.
  double lo = 0.0, hi = 1.0;
  while (endpoint_in_voxel_probability(hi, lambda_a, voxel_edge) > 0.5 && hi < 1e9) hi *= 2.0;
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    (endpoint_in_voxel_probability(mid, lambda_a, voxel_edge) > 0.5 ? lo : hi) = mid;
  }
  return lo;
}

ObservabilityParams make_observability_params(
    const ObservabilityConfig& config, const CameraConfig& camera,
    const Eigen::Vector3d& body_half_extents, double safety_margin,
    const Eigen::Vector3d& bounds_min, const Eigen::Vector3d& bounds_max, double resolution) {
  ObservabilityParams p;
  p.bounds_min = bounds_min;
  p.bounds_max = bounds_max;
  const Eigen::Vector3d box = collision_half_extents(body_half_extents, safety_margin);
  p.box_half_horizontal = box.x();
  p.box_half_vertical = box.z();
  p.camera = camera.intrinsics();
  p.T_B_C = camera.T_B_C();
  p.max_range =
      std::fmin(camera.max_range, occupied_marking_range(camera.depth_noise_lambda_a, resolution));
  p.min_incidence_deg = config.min_incidence_deg;
  p.pose_spacing = config.pose_spacing;
  p.samples_per_face = config.samples_per_face;
  return p;
}

}  // namespace semex
