#include "semex/segmentation/confusion_matrix.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace semex {

ConfusionMatrix::ConfusionMatrix(int num_classes) : k_(num_classes) {
  if (num_classes < 1 || num_classes > 255) {
    throw std::invalid_argument("ConfusionMatrix: num_classes must be in [1, 255]");
  }
  counts_.assign(static_cast<std::size_t>(k_) * k_, 0);
}

void ConfusionMatrix::add(const cv::Mat& truth, const cv::Mat& predicted, const cv::Mat& mask) {
  if (truth.type() != CV_8UC1 || predicted.type() != CV_8UC1 || truth.size() != predicted.size() ||
      (!mask.empty() && (mask.type() != CV_8UC1 || mask.size() != truth.size()))) {
    throw std::invalid_argument(
        "ConfusionMatrix::add: truth, prediction (and mask) must be CV_8UC1 of one size");
  }
  for (int r = 0; r < truth.rows; ++r) {
    const auto* t = truth.ptr<std::uint8_t>(r);
    const auto* p = predicted.ptr<std::uint8_t>(r);
    const auto* m = mask.empty() ? nullptr : mask.ptr<std::uint8_t>(r);
    for (int c = 0; c < truth.cols; ++c) {
      if ((m && !m[c]) || t[c] >= k_ || p[c] >= k_) continue;
      ++counts_[t[c] * k_ + p[c]];
    }
  }
}

void ConfusionMatrix::add(int truth, int predicted, std::uint64_t count) {
  if (truth < 0 || truth >= k_ || predicted < 0 || predicted >= k_) return;
  counts_[truth * k_ + predicted] += count;
}

void ConfusionMatrix::merge(const ConfusionMatrix& other) {
  if (other.k_ != k_) throw std::invalid_argument("ConfusionMatrix::merge: class counts differ");
  for (std::size_t i = 0; i < counts_.size(); ++i) counts_[i] += other.counts_[i];
}

std::uint64_t ConfusionMatrix::total() const {
  std::uint64_t n = 0;
  for (auto c : counts_) n += c;
  return n;
}

double ConfusionMatrix::overall_accuracy() const {
  const std::uint64_t n = total();
  if (n == 0) return std::numeric_limits<double>::quiet_NaN();
  std::uint64_t tp = 0;
  for (int k = 0; k < k_; ++k) tp += at(k, k);
  return static_cast<double>(tp) / static_cast<double>(n);
}

double ConfusionMatrix::mean_accuracy() const {
  double sum = 0.0;
  int present = 0;
  for (int t = 0; t < k_; ++t) {
    std::uint64_t row = 0;
    for (int p = 0; p < k_; ++p) row += at(t, p);
    if (row == 0) continue;
    sum += static_cast<double>(at(t, t)) / static_cast<double>(row);
    ++present;
  }
  return present ? sum / present : std::numeric_limits<double>::quiet_NaN();
}

double ConfusionMatrix::iou(int k) const {
  std::uint64_t row = 0, col = 0;
  for (int j = 0; j < k_; ++j) {
    row += at(k, j);
    col += at(j, k);
  }
  const std::uint64_t uni = row + col - at(k, k);
  if (uni == 0) return std::numeric_limits<double>::quiet_NaN();
  return static_cast<double>(at(k, k)) / static_cast<double>(uni);
}

double ConfusionMatrix::mean_iou() const {
  double sum = 0.0;
  int n = 0;
  for (int k = 0; k < k_; ++k) {
    const double v = iou(k);
    if (std::isnan(v)) continue;
    sum += v;
    ++n;
  }
  return n ? sum / n : std::numeric_limits<double>::quiet_NaN();
}

cv::Mat argmax_labels(const std::vector<cv::Mat>& planes) {
  if (planes.empty() || planes.size() > 255) {
    throw std::invalid_argument("argmax_labels: need 1..255 planes");
  }
  const cv::Size size = planes[0].size();
  for (const auto& p : planes) {
    if (p.type() != CV_32FC1 || p.size() != size) {
      throw std::invalid_argument("argmax_labels: planes must be CV_32FC1 of one size");
    }
  }
  cv::Mat labels(size, CV_8UC1);
  for (int r = 0; r < size.height; ++r) {
    auto* out = labels.ptr<std::uint8_t>(r);
    for (int c = 0; c < size.width; ++c) {
      int best = 0;
      float best_p = planes[0].ptr<float>(r)[c];
      for (std::size_t k = 1; k < planes.size(); ++k) {
        const float v = planes[k].ptr<float>(r)[c];
        if (v > best_p) {
          best_p = v;
          best = static_cast<int>(k);
        }
      }
      out[c] = static_cast<std::uint8_t>(best);
    }
  }
  return labels;
}

}  // namespace semex
