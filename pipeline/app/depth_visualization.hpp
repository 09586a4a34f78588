#pragma once
#include <opencv2/core.hpp>

namespace semex::app {

// Depth (CV_32FC1 metres) as a colour image for people: near = warm, far = cool over
// [min_range, max_range]; no return (0 / NaN) is black.
[[nodiscard]] cv::Mat colourise_depth(const cv::Mat& depth, double min_range, double max_range);

}  // namespace semex::app
