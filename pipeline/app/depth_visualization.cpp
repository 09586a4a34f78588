#include "pipeline/app/depth_visualization.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>

namespace semex::app {

cv::Mat colourise_depth(const cv::Mat& depth, double min_range, double max_range) {
  CV_Assert(depth.type() == CV_32FC1 && max_range > min_range);
  cv::Mat scaled(depth.size(), CV_8UC1);
  cv::Mat valid(depth.size(), CV_8UC1);
  for (int v = 0; v < depth.rows; ++v) {
    const float* d = depth.ptr<float>(v);
    auto* s = scaled.ptr<uchar>(v);
    auto* ok = valid.ptr<uchar>(v);
    for (int u = 0; u < depth.cols; ++u) {
      ok[u] = std::isfinite(d[u]) && d[u] > 0.0f ? 255 : 0;
      const double t = std::clamp((d[u] - min_range) / (max_range - min_range), 0.0, 1.0);
      s[u] = static_cast<uchar>(std::lround(255.0 * (1.0 - t)));
    }
  }
  cv::Mat colour;
  cv::applyColorMap(scaled, colour, cv::COLORMAP_TURBO);
  colour.setTo(cv::Scalar::all(0), valid == 0);
  return colour;
}

}  // namespace semex::app
