#include "pipeline/app/scoring_segmenter.hpp"

#include <utility>

#include "semex/core/errors.hpp"

namespace semex::app {
namespace {

int classes_of(const std::unique_ptr<Segmenter>& inner) {
  if (!inner) throw Error("ScoringSegmenter: no segmenter given");
  return inner->num_classes();
}

}  // namespace

ScoringSegmenter::ScoringSegmenter(std::unique_ptr<Segmenter> inner)
    : inner_(std::move(inner)), all_(classes_of(inner_)), returned_(inner_->num_classes()) {}

SegmentationResult ScoringSegmenter::segment(Frame& frame) {
  SegmentationResult result = inner_->segment(frame);
  if (!result.ok()) return result;
  // Frames without labels (unlabelled recordings, the network's input) are not scored.
  if (frame.labels.empty() || frame.labels.type() != CV_8UC1) return result;
  const cv::Mat predicted = argmax_labels(frame.class_probs);
  if (predicted.size() != frame.labels.size()) return result;
  all_.add(frame.labels, predicted);
  if (frame.depth.type() == CV_32FC1 && frame.depth.size() == frame.labels.size()) {
    // NaN compares false, so it is not a return either.
    const cv::Mat mask = frame.depth > 0.0f;
    returned_.add(frame.labels, predicted, mask);
  }
  return result;
}

}  // namespace semex::app
