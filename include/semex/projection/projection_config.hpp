#pragma once
// config/projection.yaml: how depth + class-probability planes become a semantic cloud.
// Range limits are the camera's (PinholeCamera::min_range / max_range), not repeated here.

namespace semex {

class ConfigReader;

struct ProjectionConfig {
  int pixel_stride = 1;  // use every n-th pixel in u and v (1 = all)
  // Edge of the world-aligned voxel grid that merges returns (metres); 0 = keep every point.
  double downsample_voxel = 0.0;
  // Whether no-return pixels (depth 0, NaN, +inf) clear free space up to max range. True:
  // in the simulator no return means sky or a surface beyond max range, and without it
  // the space towards the sky is never observed. False suits a sensor that also loses
  // returns on dark or specular surfaces.
  bool no_return_as_free = true;
  // Whether a frame without a single return whose depth holds NaN, inf or negative values is
  // rejected (no_valid_depth) rather than turned into free rays only: such a frame is a sensor
  // dropout, and with no_return_as_free it would clear the whole frustum. A frame of zeros
  // only is kept: the simulator's camera legitimately sees nothing within range (the sky,
  // open water), and its free rays are what maps the space towards the sky.
  bool reject_without_returns = true;
  // Largest accepted |sum_k P_k - 1| at a pixel; beyond it the frame is rejected.
  double probability_tolerance = 1e-3;

  void validate() const;  // throws InvalidField
  // Reads the `projection` map of the document root.
  [[nodiscard]] static ProjectionConfig from_config(const ConfigReader& root);
};

}  // namespace semex
