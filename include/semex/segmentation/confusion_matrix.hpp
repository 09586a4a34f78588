#pragma once
// Per-pixel segmentation scores (semex eval-seg, semex map): a K x K confusion matrix,
// rows = ground truth, columns = prediction, and the paper's Table II measures from it.
//   overall accuracy  = trace / total
//   mean accuracy     = mean over classes present in the ground truth of TP_k / row_k
//   IoU_k             = TP_k / (row_k + col_k - TP_k), NaN for a class in neither
//   mean IoU          = mean of the IoUs that are not NaN

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

namespace semex {

class ConfusionMatrix {
 public:
  explicit ConfusionMatrix(int num_classes);

  // Counts every pixel whose truth and prediction are both < K (others are not scored).
  // Both CV_8UC1 of the same size; throws std::invalid_argument otherwise. `mask`, if not
  // empty, is CV_8UC1 of the same size and selects the pixels that count (non-zero).
  void add(const cv::Mat& truth, const cv::Mat& predicted, const cv::Mat& mask = cv::Mat());
  void add(int truth, int predicted, std::uint64_t count = 1);
  void merge(const ConfusionMatrix& other);

  [[nodiscard]] int num_classes() const { return k_; }
  [[nodiscard]] std::uint64_t at(int truth, int predicted) const {
    return counts_[truth * k_ + predicted];
  }
  [[nodiscard]] std::uint64_t total() const;
  [[nodiscard]] double overall_accuracy() const;  // NaN when empty
  [[nodiscard]] double mean_accuracy() const;
  [[nodiscard]] double iou(int k) const;
  [[nodiscard]] double mean_iou() const;

 private:
  int k_;
  std::vector<std::uint64_t> counts_;
};

// Per-pixel argmax of K CV_32FC1 planes -> CV_8UC1 class ids (ties: the lowest id).
[[nodiscard]] cv::Mat argmax_labels(const std::vector<cv::Mat>& planes);

}  // namespace semex
