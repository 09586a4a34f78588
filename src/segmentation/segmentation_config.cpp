#include "semex/segmentation/segmentation_config.hpp"

#include "semex/core/config/config_reader.hpp"
#include "semex/core/errors.hpp"

namespace semex {

std::string_view to_string(SegmentationReject reason) {
  switch (reason) {
    case SegmentationReject::kNone:
      return "none";
    case SegmentationReject::kNoLabels:
      return "no_labels";
    case SegmentationReject::kBadLabels:
      return "bad_labels";
    case SegmentationReject::kBadImage:
      return "bad_image";
  }
  return "none";
}

void SegmentationConfig::validate() const {
  check_field(backend == "oracle" || backend == "onnx", "backend",
              "must be `onnx` (the network) or `oracle` (ground truth), got '" + backend + "'");
  oracle.validate();
  if (backend == "onnx") onnx.validate();
}

SegmentationConfig SegmentationConfig::from_config(const ConfigReader& root) {
  SegmentationConfig c;
  ConfigReader r = root.child("segmentation");
  r.get("backend", c.backend);
  ConfigReader o = r.child("oracle");
  o.get("confidence", c.oracle.confidence)
      .get("confusion", c.oracle.confusion)
      .get("confusion_block", c.oracle.confusion_block);
  o.finish();
  o.validate(c.oracle);
  ConfigReader n = r.child("onnx");
  std::string model;
  n.get("model", model).get("threads", c.onnx.threads);
  if (!model.empty()) c.onnx.model = n.resolve_path("model", model);
  n.finish();
  if (c.backend == "onnx") n.validate(c.onnx);
  r.finish();
  r.validate(c);
  return c;
}

std::unique_ptr<Segmenter> make_segmenter(const SegmentationConfig& config, const ClassSet& classes,
                                          std::uint64_t seed) {
  if (config.backend == "oracle") {
    return std::make_unique<OracleSegmenter>(config.oracle, classes.size(), seed);
  }
  return std::make_unique<OnnxSegmenter>(config.onnx, classes);
}

}  // namespace semex
