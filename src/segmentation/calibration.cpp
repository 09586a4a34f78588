#include "semex/segmentation/calibration.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace semex {

CalibrationStats::CalibrationStats(int num_classes, int num_bins) : k_(num_classes) {
  if (num_classes < 1 || num_classes > 255) {
    throw std::invalid_argument("CalibrationStats: num_classes must be in [1, 255]");
  }
  if (num_bins < 1 || num_bins > 1000) {
    throw std::invalid_argument("CalibrationStats: num_bins must be in [1, 1000]");
  }
  bins_.resize(static_cast<std::size_t>(num_bins));
}

void CalibrationStats::add(const std::vector<cv::Mat>& probs, const cv::Mat& truth) {
  if (static_cast<int>(probs.size()) != k_ || truth.type() != CV_8UC1) {
    throw std::invalid_argument(
        "CalibrationStats::add: need K probability planes and CV_8UC1 truth");
  }
  for (const auto& p : probs) {
    if (p.type() != CV_32FC1 || p.size() != truth.size()) {
      throw std::invalid_argument(
          "CalibrationStats::add: probability planes must be CV_32FC1 of the truth's size");
    }
  }
  const int num_bins = static_cast<int>(bins_.size());
  std::vector<const float*> row(static_cast<std::size_t>(k_));
  for (int r = 0; r < truth.rows; ++r) {
    for (int k = 0; k < k_; ++k) row[k] = probs[k].ptr<float>(r);
    const auto* t = truth.ptr<std::uint8_t>(r);
    for (int c = 0; c < truth.cols; ++c) {
      if (t[c] >= k_) continue;
      bool probability = true;  // every value in [0, 1]
      int best = 0;
      double best_p = row[0][c], brier = 0.0;
      for (int k = 0; k < k_; ++k) {
        const double p = row[k][c];
        probability = probability && p >= 0.0 && p <= 1.0;  // false for NaN and infinities too
        if (p > best_p) {
          best_p = p;
          best = k;
        }
        const double e = p - (k == t[c] ? 1.0 : 0.0);
        brier += e * e;
      }
      if (!probability) continue;
      const int b = std::clamp(static_cast<int>(best_p * num_bins), 0, num_bins - 1);
      BinSums& bin = bins_[b];
      ++bin.pixels;
      bin.right += best == t[c] ? 1 : 0;
      bin.confidence += best_p;
      nll_sum_ -= std::log(std::max(static_cast<double>(row[t[c]][c]), 1e-12));
      brier_sum_ += brier;
      ++pixels_;
    }
  }
}

double CalibrationStats::expected_calibration_error() const {
  if (pixels_ == 0) return std::numeric_limits<double>::quiet_NaN();
  double ece = 0.0;
  for (const BinSums& b : bins_) {
    // n_b / N * |right_b / n_b - confidence_b / n_b| = |right_b - confidence_b| / N
    ece += std::abs(static_cast<double>(b.right) - b.confidence);
  }
  return ece / static_cast<double>(pixels_);
}

double CalibrationStats::mean_nll() const {
  return pixels_ ? nll_sum_ / static_cast<double>(pixels_)
                 : std::numeric_limits<double>::quiet_NaN();
}

double CalibrationStats::brier_score() const {
  return pixels_ ? brier_sum_ / static_cast<double>(pixels_)
                 : std::numeric_limits<double>::quiet_NaN();
}

std::vector<CalibrationStats::Bin> CalibrationStats::bins() const {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double width = 1.0 / static_cast<double>(bins_.size());
  std::vector<Bin> out;
  out.reserve(bins_.size());
  for (std::size_t b = 0; b < bins_.size(); ++b) {
    const BinSums& s = bins_[b];
    const double n = static_cast<double>(s.pixels);
    out.push_back({static_cast<double>(b) * width, static_cast<double>(b + 1) * width, s.pixels,
                   s.pixels ? s.confidence / n : nan,
                   s.pixels ? static_cast<double>(s.right) / n : nan});
  }
  return out;
}

}  // namespace semex
