#pragma once
// Class-probability planes from a label image: the true class gets `confidence`, the other
// K - 1 classes share the rest evenly. The ground-truth ("oracle") segmentation of the
// simulator, and the input of the map tests and benchmarks before a network is involved.

#include <opencv2/core.hpp>
#include <vector>

namespace semex {

// labels: CV_8UC1 class ids in [0, num_classes). confidence in [1/K, 1]. Throws
// std::invalid_argument for a wrong label type, an id >= num_classes or a bad confidence.
[[nodiscard]] std::vector<cv::Mat> label_probabilities(const cv::Mat& labels, int num_classes,
                                                       float confidence);

}  // namespace semex
