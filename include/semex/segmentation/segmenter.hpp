#pragma once
// The segmentation stage (docs/architecture.md, Stages and threads): a frame's colour image (and,
// for the oracle, its ground-truth labels) -> K per-pixel class probability planes in
// frame.class_probs.

#include <string>
#include <string_view>

#include "semex/core/frame.hpp"

namespace semex {

enum class SegmentationReject {
  kNone,
  kNoLabels,   // the oracle needs ground-truth labels and the frame has none
  kBadLabels,  // labels of the wrong type, size, or with ids >= K
  kBadImage,   // no colour image, or one of the wrong type
};

[[nodiscard]] std::string_view to_string(SegmentationReject reason);

struct SegmentationResult {
  SegmentationReject reason = SegmentationReject::kNone;
  std::string detail;  // names the frame when rejected
  [[nodiscard]] bool ok() const { return reason == SegmentationReject::kNone; }
};

class Segmenter {
 public:
  virtual ~Segmenter() = default;
  // Fills frame.class_probs with num_classes() CV_32FC1 planes of the frame's size that
  // sum to 1 per pixel. A rejected frame keeps no planes. Never throws for bad content.
  [[nodiscard]] virtual SegmentationResult segment(Frame& frame) = 0;
  [[nodiscard]] virtual int num_classes() const = 0;
  [[nodiscard]] virtual std::string_view name() const = 0;
};

}  // namespace semex
