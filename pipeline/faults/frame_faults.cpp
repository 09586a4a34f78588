#include "pipeline/faults/frame_faults.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "semex/core/size_text.hpp"

namespace semex::pipeline {
namespace {

int patch_side(int side, double fraction) {
  return std::clamp(static_cast<int>(std::lround(side * fraction)), 1, side);
}

}  // namespace

std::string add_depth_patch(Frame& frame, float value, double fraction, std::mt19937_64& rng) {
  if (frame.depth.empty()) return "no depth to patch";
  const int w = patch_side(frame.depth.cols, fraction);
  const int h = patch_side(frame.depth.rows, fraction);
  const int x = std::uniform_int_distribution<int>(0, frame.depth.cols - w)(rng);
  const int y = std::uniform_int_distribution<int>(0, frame.depth.rows - h)(rng);
  frame.depth(cv::Rect(x, y, w, h)).setTo(cv::Scalar(value));
  std::ostringstream s;
  s << "depth " << value << " in " << w << "x" << h << " at (" << x << ", " << y << ")";
  return s.str();
}

std::string invalidate_depth(Frame& frame, std::mt19937_64& rng) {
  if (frame.depth.empty() || frame.depth.type() != CV_32FC1) return "no float depth";
  constexpr std::array<float, 3> kInvalid = {std::numeric_limits<float>::quiet_NaN(), 0.0f,
                                             std::numeric_limits<float>::infinity()};
  std::uniform_int_distribution<int> pick(0, 2);
  for (int v = 0; v < frame.depth.rows; ++v) {
    auto* row = frame.depth.ptr<float>(v);
    for (int u = 0; u < frame.depth.cols; ++u)
      row[u] = kInvalid[static_cast<std::size_t>(pick(rng))];
  }
  return "every depth pixel NaN, 0 or inf";
}

std::string resize_images(Frame& frame, std::mt19937_64& rng) {
  const bool smaller = std::bernoulli_distribution(0.5)(rng);
  const auto resized = [smaller](cv::Mat& m) {
    if (m.empty()) return;
    const cv::Size size = smaller ? cv::Size(std::max(1, m.cols / 2), std::max(1, m.rows / 2))
                                  : cv::Size(m.cols * 3 / 2, m.rows * 3 / 2);
    cv::Mat out;
    cv::resize(m, out, size, 0, 0, cv::INTER_NEAREST);
    m = out;
  };
  resized(frame.bgr);
  resized(frame.depth);
  resized(frame.labels);
  return "images resized to " + size_text(frame.depth.size());
}

std::string spoil_pose(Frame& frame, std::mt19937_64& rng) {
  switch (std::uniform_int_distribution<int>(0, 2)(rng)) {
    case 0:
      frame.T_W_C.translation().x() = std::numeric_limits<double>::quiet_NaN();
      return "NaN translation";
    case 1:
      frame.T_W_C.linear()(1, 2) = std::numeric_limits<double>::quiet_NaN();
      return "NaN rotation entry";
    default:
      frame.T_W_C.linear() *= 1.05;
      return "rotation scaled by 1.05 (not rigid)";
  }
}

std::string teleport(Frame& frame, double distance_m, std::mt19937_64& rng) {
  const double a = std::uniform_real_distribution<double>(0.0, 2.0 * M_PI)(rng);
  frame.T_W_C.translation() += distance_m * Eigen::Vector3d(std::cos(a), std::sin(a), 0.0);
  std::ostringstream s;
  s << "teleported " << distance_m << " m towards " << a * 180.0 / M_PI << " degrees";
  return s.str();
}

std::string scale_probabilities(Frame& frame, std::mt19937_64& rng) {
  const bool low = std::bernoulli_distribution(0.5)(rng);
  const double factor = low ? std::uniform_real_distribution<double>(0.5, 0.8)(rng)
                            : std::uniform_real_distribution<double>(1.25, 2.0)(rng);
  for (cv::Mat& plane : frame.class_probs) plane *= factor;
  std::ostringstream s;
  s << "class probabilities scaled by " << factor;
  return s.str();
}

Frame copy_frame(const Frame& frame) {
  Frame c;
  c.id = frame.id;
  c.stamp = frame.stamp;
  c.T_W_C = frame.T_W_C;
  c.bgr = frame.bgr.clone();
  c.depth = frame.depth.clone();
  c.labels = frame.labels.clone();
  c.class_probs.reserve(frame.class_probs.size());
  for (const cv::Mat& p : frame.class_probs) c.class_probs.push_back(p.clone());
  return c;
}

}  // namespace semex::pipeline
