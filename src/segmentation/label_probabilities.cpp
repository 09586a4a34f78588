#include "semex/segmentation/label_probabilities.hpp"

#include <stdexcept>
#include <string>

namespace semex {

std::vector<cv::Mat> label_probabilities(const cv::Mat& labels, int num_classes, float confidence) {
  if (labels.type() != CV_8UC1) {
    throw std::invalid_argument("label_probabilities: labels must be CV_8UC1");
  }
  if (num_classes < 2) throw std::invalid_argument("label_probabilities: need 2 or more classes");
  if (!(confidence >= 1.0f / static_cast<float>(num_classes) && confidence <= 1.0f)) {
    throw std::invalid_argument("label_probabilities: confidence must be in [1/K, 1]");
  }
  const float rest = (1.0f - confidence) / static_cast<float>(num_classes - 1);
  std::vector<cv::Mat> planes;
  planes.reserve(static_cast<std::size_t>(num_classes));
  for (int k = 0; k < num_classes; ++k)
    planes.emplace_back(labels.size(), CV_32FC1, cv::Scalar(rest));
  for (int v = 0; v < labels.rows; ++v) {
    const auto* row = labels.ptr<std::uint8_t>(v);
    for (int u = 0; u < labels.cols; ++u) {
      if (row[u] >= num_classes) {
        throw std::invalid_argument("label_probabilities: label " + std::to_string(row[u]) +
                                    " at pixel (u=" + std::to_string(u) +
                                    ", v=" + std::to_string(v) + ") is not below " +
                                    std::to_string(num_classes));
      }
      planes[row[u]].at<float>(v, u) = confidence;
    }
  }
  return planes;
}

}  // namespace semex
