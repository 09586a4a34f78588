#include "semex/segmentation/oracle_segmenter.hpp"

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "semex/core/errors.hpp"
#include "semex/core/seed_hash.hpp"
#include "semex/segmentation/label_probabilities.hpp"

namespace semex {

void OracleConfig::validate() const {
  check_field(std::isfinite(confidence) && confidence > 0.0 && confidence <= 1.0, "confidence",
              "must be in (0, 1] (and at least 1/K)");
  check_field(std::isfinite(confusion) && confusion >= 0.0 && confusion <= 1.0, "confusion",
              "must be in [0, 1]");
  check_field(confusion_block >= 1 && confusion_block <= 4096, "confusion_block",
              "must be in [1, 4096] pixels");
}

OracleSegmenter::OracleSegmenter(OracleConfig config, int num_classes, std::uint64_t seed)
    : config_(config), num_classes_(num_classes), seed_(seed) {
  config_.validate();
  if (num_classes < 2) throw InvalidField("num_classes", "must be at least 2");
  if (config_.confidence < 1.0 / num_classes - 1e-9) {
    throw InvalidField("confidence", "must be at least 1/K = " + std::to_string(1.0 / num_classes));
  }
}

SegmentationResult OracleSegmenter::segment(Frame& frame) {
  frame.class_probs.clear();
  const std::string name = "frame " + std::to_string(frame.id) + ": ";
  if (frame.labels.empty()) return {SegmentationReject::kNoLabels, name + "no labels"};
  if (frame.labels.type() != CV_8UC1 ||
      (!frame.depth.empty() && frame.labels.size() != frame.depth.size())) {
    return {SegmentationReject::kBadLabels, name + "labels are not CV_8UC1 of the depth's size"};
  }
  cv::Mat labels = frame.labels;
  if (config_.confusion > 0.0) {
    labels = frame.labels.clone();
    std::mt19937_64 rng(frame_noise_seed(seed_ ^ 0x5E6D0C1Eull, frame.id));
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::uniform_int_distribution<int> offset(1, num_classes_ - 1);
    const int b = config_.confusion_block;
    for (int y0 = 0; y0 < labels.rows; y0 += b) {
      for (int x0 = 0; x0 < labels.cols; x0 += b) {
        if (unit(rng) >= config_.confusion) continue;
        const int shift = offset(rng);
        for (int y = y0; y < std::min(y0 + b, labels.rows); ++y) {
          auto* row = labels.ptr<std::uint8_t>(y);
          for (int x = x0; x < std::min(x0 + b, labels.cols); ++x) {
            if (row[x] < num_classes_)
              row[x] = static_cast<std::uint8_t>((row[x] + shift) % num_classes_);
          }
        }
      }
    }
  }
  try {
    frame.class_probs =
        label_probabilities(labels, num_classes_, static_cast<float>(config_.confidence));
  } catch (const std::invalid_argument& e) {
    return {SegmentationReject::kBadLabels, name + e.what()};
  }
  return {};
}

}  // namespace semex
