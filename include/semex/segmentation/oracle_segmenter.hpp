#pragma once
// The oracle: the simulator's ground-truth labels as class probabilities, standing in for
// the network. The labelled class gets `confidence`, the others share the rest. With
// `confusion` > 0 it also makes mistakes the way a network does, in patches rather than
// salt noise: each confusion_block x confusion_block tile of the image is, with that
// probability, labelled as another class (the true id shifted by a random offset in
// [1, K-1]), still with full confidence. Seeded: the same (seed, frame id) gives the same
// mistakes, so runs are reproducible.

#include <cstdint>

#include "semex/segmentation/segmenter.hpp"

namespace semex {

struct OracleConfig {
  double confidence = 0.8;   // in [1/K, 1]
  double confusion = 0.0;    // probability that a tile is mislabelled, in [0, 1]
  int confusion_block = 16;  // tile size in pixels, in [1, 4096]

  void validate() const;  // throws InvalidField (confidence against K: OracleSegmenter)
};

class OracleSegmenter final : public Segmenter {
 public:
  // Throws InvalidField for a bad config or a confidence below 1/num_classes.
  OracleSegmenter(OracleConfig config, int num_classes, std::uint64_t seed);

  [[nodiscard]] SegmentationResult segment(Frame& frame) override;
  [[nodiscard]] int num_classes() const override { return num_classes_; }
  [[nodiscard]] std::string_view name() const override { return "oracle"; }

 private:
  OracleConfig config_;
  int num_classes_;
  std::uint64_t seed_;
};

}  // namespace semex
