#pragma once
// Pinhole intrinsics and range limits. Pixel (u, v) has its centre at (u, v): the ray
// through it in the optical frame C is ((u - cx) / fx, (v - cy) / fy, 1).

#include <Eigen/Core>
#include <cmath>

namespace semex {

struct PinholeCamera {
  int width = 512;
  int height = 288;
  double fx = 256.0;
  double fy = 256.0;
  double cx = 255.5;
  double cy = 143.5;
  double min_range = 0.3;   // metres; closer returns are invalid
  double max_range = 10.0;  // metres; farther returns are "no return"

  // Symmetric frustum with square pixels from a horizontal field of view.
  [[nodiscard]] static PinholeCamera from_hfov(int width, int height, double hfov_deg,
                                               double min_range, double max_range) {
    PinholeCamera c;
    c.width = width;
    c.height = height;
    c.fx = 0.5 * width / std::tan(0.5 * hfov_deg * M_PI / 180.0);
    c.fy = c.fx;
    c.cx = 0.5 * (width - 1);
    c.cy = 0.5 * (height - 1);
    c.min_range = min_range;
    c.max_range = max_range;
    return c;
  }

  // Direction (not normalised, z = 1) of the ray through pixel (u, v), optical frame.
  [[nodiscard]] Eigen::Vector3d ray(double u, double v) const {
    return {(u - cx) / fx, (v - cy) / fy, 1.0};
  }
  // Pixel coordinates of an optical-frame point with z > 0.
  [[nodiscard]] Eigen::Vector2d project(const Eigen::Vector3d& p_C) const {
    return {fx * p_C.x() / p_C.z() + cx, fy * p_C.y() / p_C.z() + cy};
  }
  [[nodiscard]] double hfov_deg() const { return 2.0 * std::atan(0.5 * width / fx) * 180.0 / M_PI; }
};

}  // namespace semex
