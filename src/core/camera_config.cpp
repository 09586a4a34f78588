#include "semex/core/camera_config.hpp"

#include <cmath>

#include "semex/core/config/config_reader.hpp"
#include "semex/core/errors.hpp"

namespace semex {

Eigen::Matrix3d R_body_optical() {
  Eigen::Matrix3d R;
  // columns: optical x (right) = body -y, optical y (down) = body -z, optical z = body +x
  R << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  return R;
}

void CameraConfig::validate() const {
  check_field(width >= 8 && width <= 8192, "width", "must be in [8, 8192]");
  check_field(height >= 8 && height <= 8192, "height", "must be in [8, 8192]");
  check_field(hfov_deg > 1.0 && hfov_deg < 179.0, "hfov_deg", "must be in (1, 179) degrees");
  check_field(std::isfinite(min_range) && min_range >= 0.0, "min_range", "must be finite, >= 0");
  // 1 km: past any RGB-D sensor, and a ray cast that long through the map is a typo's cost.
  check_field(std::isfinite(max_range) && max_range > min_range && max_range <= 1000.0, "max_range",
              "must be greater than min_range and at most 1000 m");
  // 0.01 Hz (a frame every 100 s) at the least: a period far longer overflowed the camera's
  // nanosecond clock and it ran flat out.
  check_field(rate_hz >= 0.01 && rate_hz <= 1000.0, "rate_hz", "must be in [0.01, 1000] Hz");
  check_field(depth_noise_lambda_a >= 0.0 && depth_noise_lambda_a < 1.0, "depth_noise_lambda_a",
              "must be in [0, 1)");
  check_field(mount_translation.allFinite(), "mount.translation", "must be finite");
  check_field(mount_rpy_deg.allFinite() && mount_rpy_deg.cwiseAbs().maxCoeff() <= 180.0,
              "mount.rpy_deg", "angles must be in [-180, 180]");
}

PinholeCamera CameraConfig::intrinsics() const {
  return PinholeCamera::from_hfov(width, height, hfov_deg, min_range, max_range);
}

Eigen::Isometry3d CameraConfig::T_B_C() const {
  const Eigen::Vector3d rpy = mount_rpy_deg * M_PI / 180.0;
  const Eigen::Matrix3d R_mount = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                                   Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                                   Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                                      .toRotationMatrix();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R_mount * R_body_optical();
  T.translation() = mount_translation;
  return T;
}

CameraConfig CameraConfig::from_config(const ConfigReader& root) {
  CameraConfig c;
  ConfigReader r = root.child("camera");
  r.get("width", c.width)
      .get("height", c.height)
      .get("hfov_deg", c.hfov_deg)
      .get("min_range", c.min_range)
      .get("max_range", c.max_range)
      .get("rate_hz", c.rate_hz)
      .get("depth_noise_lambda_a", c.depth_noise_lambda_a);
  ConfigReader mount = r.child("mount");
  mount.get("translation", c.mount_translation).get("rpy_deg", c.mount_rpy_deg);
  mount.finish();
  r.finish();
  r.validate(c);
  return c;
}

}  // namespace semex
