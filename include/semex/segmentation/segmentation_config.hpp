#pragma once
// The `segmentation` section: which segmenter runs and the settings of each, and the
// factory that builds it (docs/architecture.md, Segmentation).

#include <cstdint>
#include <memory>
#include <string>

#include "semex/core/class_set.hpp"
#include "semex/segmentation/onnx_segmenter.hpp"
#include "semex/segmentation/oracle_segmenter.hpp"

namespace semex {

class ConfigReader;

struct SegmentationConfig {
  // `onnx`: the network (the default); `oracle`: the simulator's ground truth.
  std::string backend = "onnx";
  OracleConfig oracle;
  OnnxConfig onnx;

  void validate() const;
  // Reads the `segmentation` map; onnx.model is resolved against the file that set it.
  [[nodiscard]] static SegmentationConfig from_config(const ConfigReader& root);
};

// The configured segmenter. `seed` drives the oracle's confusion. Throws what the
// segmenter's constructor throws (a missing or mismatched model names its file).
[[nodiscard]] std::unique_ptr<Segmenter> make_segmenter(const SegmentationConfig& config,
                                                        const ClassSet& classes,
                                                        std::uint64_t seed);

}  // namespace semex
