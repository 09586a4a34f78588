#pragma once
// config/camera.yaml: the RGB-D camera's image size, field of view, range, rate, depth
// noise and its mounting on the body (T_B_C).

#include <Eigen/Geometry>

#include "semex/core/pinhole_camera.hpp"

namespace semex {

class ConfigReader;

struct CameraConfig {
  int width = 512;  // the paper's 512 x 288
  int height = 288;
  double hfov_deg = 90.0;
  double min_range = 0.3;  // metres
  double max_range = 10.0;
  double rate_hz = 10.0;  // frames per second the camera delivers
  // Axial depth noise sigma_a = lambda_a * r^2 (docs/architecture.md, Sensor model); 0 renders
  // exact depth.
  double depth_noise_lambda_a = 0.005;
  // Mount: camera position in the body frame and its roll/pitch/yaw (degrees, applied
  // about body x/y/z) relative to looking straight forward. Positive pitch looks down.
  Eigen::Vector3d mount_translation{0.1, 0.0, 0.0};
  Eigen::Vector3d mount_rpy_deg{0.0, 0.0, 0.0};

  void validate() const;  // throws InvalidField
  [[nodiscard]] PinholeCamera intrinsics() const;
  // T_B_C: optical frame (z forward, x right, y down) to body (x forward, z up).
  [[nodiscard]] Eigen::Isometry3d T_B_C() const;
  // Reads the `camera` map of the document root.
  [[nodiscard]] static CameraConfig from_config(const ConfigReader& root);
};

// Rotation taking optical-frame axes to body axes for a camera looking along body +x.
[[nodiscard]] Eigen::Matrix3d R_body_optical();

}  // namespace semex
