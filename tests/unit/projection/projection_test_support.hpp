#pragma once
// Small frames for the projection tests: a 4 x 3 camera whose rays are easy to work by hand,
// ray(u, v) = (u - 1.5, v - 1, 1), and frames built from literal depth and class values.

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "semex/core/frame.hpp"
#include "semex/core/pinhole_camera.hpp"

namespace semex::test {

inline PinholeCamera small_camera() {
  PinholeCamera c;
  c.width = 4;
  c.height = 3;
  c.fx = 1.0;
  c.fy = 1.0;
  c.cx = 1.5;
  c.cy = 1.0;
  c.min_range = 0.3;
  c.max_range = 10.0;
  return c;
}

// Depth in row-major order (12 values); every pixel gets class distribution [p0, 1 - p0].
inline Frame small_frame(const std::array<float, 12>& depth, float p0 = 0.7f,
                         std::uint64_t id = 42) {
  Frame f;
  f.id = id;
  f.stamp = 1.5;
  f.depth = cv::Mat(3, 4, CV_32FC1);
  for (int i = 0; i < 12; ++i) f.depth.at<float>(i / 4, i % 4) = depth[static_cast<std::size_t>(i)];
  f.class_probs = {cv::Mat(3, 4, CV_32FC1, cv::Scalar(p0)),
                   cv::Mat(3, 4, CV_32FC1, cv::Scalar(1.0f - p0))};
  return f;
}

inline void set_probs(Frame& f, int u, int v, float p0, float p1) {
  f.class_probs[0].at<float>(v, u) = p0;
  f.class_probs[1].at<float>(v, u) = p1;
}

}  // namespace semex::test
