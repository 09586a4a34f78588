#pragma once
// The network: our BiSeNet (tools/train_bisenet.py) exported to ONNX, run with OpenCV DNN
// (backend OPENCV, target CPU). The graph takes a fixed 1x3xHxW raw BGR 0-255 blob and
// returns 1xKxHxW softmax probabilities (normalisation and softmax are inside the graph).
//
// Frames of another size are resized to the network's input (INTER_AREA when shrinking,
// INTER_LINEAR when enlarging) and the K planes resized back bilinearly; bilinear weights
// are the same for every plane, so the planes still sum to one per pixel.
//
// Beside the model, `<model>.json` (written by the export) names its classes and input size;
// the constructor checks both against the configuration and runs one forward pass to check
// the output shape, so a missing, corrupt or mismatched model fails at start, never mid-run.

#include <memory>
#include <opencv2/dnn.hpp>
#include <string>
#include <vector>

#include "semex/core/class_set.hpp"
#include "semex/core/data_directory.hpp"
#include "semex/segmentation/segmenter.hpp"

namespace semex {

// One layer of the imported network and its time in the last forward pass.
struct LayerTime {
  std::string name;  // as the ONNX node names it (OpenCV prefixes "onnx_node!")
  std::string type;  // OpenCV's layer type: Convolution, Deconvolution, Resize, ...
  double ms = 0.0;   // 0 for a layer OpenCV fused into the one before it
};

struct OnnxConfig {
  // Path to the .onnx file (its .json sidecar beside it); by default the shipped model in the
  // data directory (semex/core/data_directory.hpp).
  std::string model = data_file("models/bisenet_shipyard.onnx").string();
  int threads = 2;  // OpenCV's worker threads (process-wide: cv::setNumThreads)

  void validate() const;  // throws InvalidField
};

class OnnxSegmenter final : public Segmenter {
 public:
  // Throws Error naming the file for a missing or unreadable model or sidecar, a graph
  // OpenCV cannot import, or classes / input size / output shape that do not match.
  OnnxSegmenter(const OnnxConfig& config, const ClassSet& classes);
  ~OnnxSegmenter() override;
  OnnxSegmenter(const OnnxSegmenter&) = delete;
  OnnxSegmenter& operator=(const OnnxSegmenter&) = delete;

  [[nodiscard]] SegmentationResult segment(Frame& frame) override;
  [[nodiscard]] int num_classes() const override { return num_classes_; }
  [[nodiscard]] std::string_view name() const override { return "onnx"; }

  [[nodiscard]] int input_width() const { return input_width_; }
  [[nodiscard]] int input_height() const { return input_height_; }
  // The network's probabilities for a BGR image of exactly the input size (no resizing):
  // K planes, CV_32FC1. For the benchmark and tests.
  [[nodiscard]] std::vector<cv::Mat> infer(const cv::Mat& bgr);
  // OpenCV's per-layer times of the last forward pass (cv::dnn::Net::getPerfProfile), one
  // per layer in the network's order (the constructor's check made the first pass). For the
  // benchmark.
  [[nodiscard]] std::vector<LayerTime> last_layer_times();

 private:
  std::unique_ptr<cv::dnn::Net> net_;
  std::string model_;
  int num_classes_ = 0;
  int input_width_ = 0;
  int input_height_ = 0;
};

}  // namespace semex
