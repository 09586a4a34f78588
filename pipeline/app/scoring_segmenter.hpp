#pragma once
// A Segmenter decorator for `semex map`: forwards segment() to the wrapped segmenter and,
// for every frame it accepts that carries ground-truth labels, scores the prediction (the
// per-pixel argmax of the class planes) per pixel into two confusion matrices: over every
// pixel, and over the pixels with a depth return (the ones that reach the map).
//
// Threads: the pipeline calls segment() from its segmentation stage only (one thread, or the
// caller's in sequential mode), so the matrices need no lock. Read them after the run has
// returned (its threads are joined then), never while it runs.

#include <memory>
#include <string_view>

#include "semex/segmentation/confusion_matrix.hpp"
#include "semex/segmentation/segmenter.hpp"

namespace semex::app {

class ScoringSegmenter final : public Segmenter {
 public:
  // Throws semex::Error for a null segmenter.
  explicit ScoringSegmenter(std::unique_ptr<Segmenter> inner);

  [[nodiscard]] SegmentationResult segment(Frame& frame) override;
  [[nodiscard]] int num_classes() const override { return inner_->num_classes(); }
  [[nodiscard]] std::string_view name() const override { return inner_->name(); }

  // Every scored pixel, and the scored pixels with a depth return (depth > 0, not NaN).
  [[nodiscard]] const ConfusionMatrix& all_pixels() const { return all_; }
  [[nodiscard]] const ConfusionMatrix& pixels_with_return() const { return returned_; }

 private:
  std::unique_ptr<Segmenter> inner_;
  ConfusionMatrix all_;
  ConfusionMatrix returned_;
};

}  // namespace semex::app
