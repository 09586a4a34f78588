#pragma once
// How far the class probabilities a segmenter gives can be trusted as probabilities: the map
// multiplies them frame after frame (docs/architecture.md, Fusion) and the planner's semantic gain
// is their entropy, so a network that says 0.99 where it is right 80 % of the time misleads both.
// Per pixel, with p the K probabilities and t the true class:
//   confidence   c = max_k p_k, right when argmax_k p_k == t (ties: the lowest id)
//   ECE          = sum over B equal-width bins of c in [0, 1] (the last closed) of
//                  (n_b / N) |accuracy_b - mean confidence_b|   (Guo et al. 2017, top label)
//   NLL          = mean of -ln max(p_t, 1e-12)   (the floor keeps an underflowed 0 finite)
//   Brier score  = mean of sum_k (p_k - [k == t])^2, in [0, 2]

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

namespace semex {

class CalibrationStats {
 public:
  struct Bin {
    double lower = 0.0, upper = 0.0;  // confidence range
    std::uint64_t pixels = 0;
    double mean_confidence = 0.0;  // NaN when empty
    double accuracy = 0.0;         // NaN when empty
  };

  // num_bins in [1, 1000]; throws std::invalid_argument otherwise.
  explicit CalibrationStats(int num_classes, int num_bins = 15);

  // `probs`: K CV_32FC1 planes, `truth`: CV_8UC1 of their size; pixels whose truth is >= K or
  // with a value that is not a probability (NaN, outside [0, 1]) are not scored. Throws
  // std::invalid_argument on another plane count, type or size.
  void add(const std::vector<cv::Mat>& probs, const cv::Mat& truth);

  [[nodiscard]] std::uint64_t pixels() const { return pixels_; }
  [[nodiscard]] double expected_calibration_error() const;  // NaN when empty
  [[nodiscard]] double mean_nll() const;                    // NaN when empty
  [[nodiscard]] double brier_score() const;                 // NaN when empty
  [[nodiscard]] std::vector<Bin> bins() const;

 private:
  struct BinSums {
    std::uint64_t pixels = 0, right = 0;
    double confidence = 0.0;
  };
  int k_;
  std::vector<BinSums> bins_;
  std::uint64_t pixels_ = 0;
  double nll_sum_ = 0.0, brier_sum_ = 0.0;
};

}  // namespace semex
