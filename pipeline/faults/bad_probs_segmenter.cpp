#include "pipeline/faults/bad_probs_segmenter.hpp"

#include <spdlog/spdlog.h>

#include <utility>

#include "pipeline/faults/frame_faults.hpp"
#include "semex/core/errors.hpp"

namespace semex::pipeline {

BadProbsSegmenter::BadProbsSegmenter(std::unique_ptr<Segmenter> inner, const FaultPlan& plan,
                                     FaultCounts& counts)
    : inner_(std::move(inner)), plan_(plan), counts_(counts) {
  if (!inner_) throw Error("BadProbsSegmenter: no segmenter to wrap");
  name_ = std::string(inner_->name()) + "+bad_probs";
}

SegmentationResult BadProbsSegmenter::segment(Frame& frame) {
  SegmentationResult r = inner_->segment(frame);
  if (!r.ok() || plan_.fault_for(frame.id) != FaultKind::kBadProbs) return r;
  std::mt19937_64 rng = plan_.rng_for(frame.id);
  const std::string what = scale_probabilities(frame, rng);
  counts_.add(FaultKind::kBadProbs);
  spdlog::debug("fault bad_probs: frame {}: {}", frame.id, what);
  return r;
}

}  // namespace semex::pipeline
