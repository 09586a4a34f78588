#pragma once
// The bad_probs fault: a Segmenter decorator that, on the frames the FaultPlan gives
// bad_probs, scales every class probability plane the real segmenter made by one factor
// away from 1 (frame_faults.hpp: scale_probabilities), so the planes no longer sum to one.
// Projection is to reject such a frame (probability_not_normalised). Counts each injection.

#include <memory>
#include <string>

#include "pipeline/faults/fault_plan.hpp"
#include "semex/segmentation/segmenter.hpp"

namespace semex::pipeline {

class BadProbsSegmenter final : public Segmenter {
 public:
  // `plan` and `counts` must outlive this segmenter. Throws semex::Error for a null inner.
  BadProbsSegmenter(std::unique_ptr<Segmenter> inner, const FaultPlan& plan, FaultCounts& counts);

  [[nodiscard]] SegmentationResult segment(Frame& frame) override;
  [[nodiscard]] int num_classes() const override { return inner_->num_classes(); }
  [[nodiscard]] std::string_view name() const override { return name_; }

 private:
  std::unique_ptr<Segmenter> inner_;
  const FaultPlan& plan_;
  FaultCounts& counts_;
  std::string name_;
};

}  // namespace semex::pipeline
