#include "semex/segmentation/onnx_segmenter.hpp"

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/dnn.hpp>
#include <opencv2/imgproc.hpp>

#include "semex/core/errors.hpp"

namespace semex {
namespace {

struct Sidecar {
  std::vector<std::string> classes;
  int width = 0;
  int height = 0;
};

std::filesystem::path sidecar_of(const std::filesystem::path& model) {
  std::filesystem::path p = model;
  return p.replace_extension(".json");
}

Sidecar read_sidecar(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) {
    throw IoError(file,
                  "cannot open the model's sidecar (class names and input size, written "
                  "by tools/train_bisenet.py --export beside the .onnx)");
  }
  Sidecar s;
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    s.classes = j.at("classes").get<std::vector<std::string>>();
    const nlohmann::json& input = j.at("input");  // N, C, H, W
    // Whole numbers only: get<int>() would take 288.7 for 288 and 4294967584 for 288.
    const auto whole = [](const nlohmann::json& v, std::uint64_t lo, std::uint64_t hi) {
      return v.is_number_unsigned() && v.get<std::uint64_t>() >= lo && v.get<std::uint64_t>() <= hi;
    };
    if (!input.is_array() || input.size() != 4 || !whole(input[0], 1, 1) ||
        !whole(input[1], 3, 3)) {
      throw IoError(file, "\"input\" must be [1, 3, height, width], not " + input.dump());
    }
    if (!whole(input[2], 8, 8192) || !whole(input[3], 8, 8192)) {
      throw IoError(file, "input size " + input.dump() +
                              ": height and width must be whole numbers from 8 to 8192");
    }
    s.height = input[2].get<int>();
    s.width = input[3].get<int>();
  } catch (const nlohmann::json::exception& e) {
    throw IoError(file, std::string("malformed: ") + e.what());
  }
  return s;
}

}  // namespace

void OnnxConfig::validate() const {
  check_field(!model.empty(), "model", "must name the .onnx file");
  check_field(threads >= 0 && threads <= 256, "threads",
              "must be in [0, 256] (0 = OpenCV's default)");
}

OnnxSegmenter::OnnxSegmenter(const OnnxConfig& config, const ClassSet& classes)
    : model_(config.model), num_classes_(classes.size()) {
  config.validate();
  const std::filesystem::path model(config.model);
  if (!std::filesystem::is_regular_file(model))
    throw IoError(model, "segmentation model not found");
  const Sidecar sidecar = read_sidecar(sidecar_of(model));
  std::vector<std::string> names;
  for (const auto& c : classes.all()) names.push_back(c.name);
  if (sidecar.classes != names) {
    std::string want, got;
    for (const auto& n : names) want += (want.empty() ? "" : ", ") + n;
    for (const auto& n : sidecar.classes) got += (got.empty() ? "" : ", ") + n;
    throw IoError(sidecar_of(model), "the model's classes [" + got +
                                         "] do not match the configured classes [" + want + "]");
  }
  input_width_ = sidecar.width;
  input_height_ = sidecar.height;
  if (config.threads > 0) cv::setNumThreads(config.threads);
  try {
    net_ = std::make_unique<cv::dnn::Net>(cv::dnn::readNetFromONNX(model.string()));
  } catch (const cv::Exception& e) {
    throw IoError(model, std::string("OpenCV DNN cannot import this ONNX model: ") + e.what());
  }
  if (net_->empty()) throw IoError(model, "OpenCV DNN imported an empty network");
  net_->setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  net_->setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
  // One pass on a grey image checks the output shape now rather than on the first frame.
  cv::Mat probe(input_height_, input_width_, CV_8UC3, cv::Scalar(128, 128, 128));
  std::vector<cv::Mat> planes;
  try {
    planes = infer(probe);
  } catch (const cv::Exception& e) {
    throw IoError(model, std::string("the model fails on a ") + std::to_string(input_width_) +
                             " x " + std::to_string(input_height_) + " input: " + e.what());
  }
  // checkRange, not minMaxLoc: minMaxLoc skips NaN, so an all-NaN output (corrupt weights)
  // would pass a test of the minimum and maximum. A NaN in any plane makes the sum NaN.
  const auto where = [](cv::Point at) {
    return " at pixel (" + std::to_string(at.x) + ", " + std::to_string(at.y) + ")";
  };
  cv::Mat sum = cv::Mat::zeros(input_height_, input_width_, CV_32FC1);
  for (const auto& p : planes) sum += p;
  cv::Point at;
  if (!cv::checkRange(sum, true, &at, 0.99, 1.01)) {
    throw IoError(model, "the model's output does not sum to one per pixel (" +
                             std::to_string(sum.at<float>(at)) + where(at) +
                             "): is softmax missing from the graph, or are its weights corrupt?");
  }
  for (std::size_t k = 0; k < planes.size(); ++k) {
    if (!cv::checkRange(planes[k], true, &at, 0.0, 1.0 + 1e-5)) {
      throw IoError(model, "the model's output for class " + std::to_string(k) + " is " +
                               std::to_string(planes[k].at<float>(at)) + where(at) +
                               ", not a probability");
    }
  }
}

OnnxSegmenter::~OnnxSegmenter() = default;

std::vector<cv::Mat> OnnxSegmenter::infer(const cv::Mat& bgr) {
  const cv::Mat blob =
      cv::dnn::blobFromImage(bgr, 1.0, cv::Size(), cv::Scalar(), false, false, CV_32F);
  net_->setInput(blob);
  const cv::Mat out = net_->forward();
  if (out.dims != 4 || out.size[0] != 1 || out.size[1] != num_classes_ ||
      out.size[2] != input_height_ || out.size[3] != input_width_) {
    std::string shape;
    for (int d = 0; d < out.dims; ++d) shape += (d ? " x " : "") + std::to_string(out.size[d]);
    throw IoError(model_, "output is " + shape + ", expected 1 x " + std::to_string(num_classes_) +
                              " x " + std::to_string(input_height_) + " x " +
                              std::to_string(input_width_));
  }
  std::vector<cv::Mat> planes(num_classes_);
  for (int k = 0; k < num_classes_; ++k) {
    // Views into `out`, cloned: the next forward() reuses its memory.
    planes[k] =
        cv::Mat(input_height_, input_width_, CV_32FC1, const_cast<float*>(out.ptr<float>(0, k)))
            .clone();
  }
  return planes;
}

std::vector<LayerTime> OnnxSegmenter::last_layer_times() {
  std::vector<double> ticks;
  net_->getPerfProfile(ticks);
  // Layer ids start at 1 (0 is the input); getLayerNames() and the timings follow them.
  const std::vector<std::string> names = net_->getLayerNames();
  if (ticks.size() != names.size()) {
    throw IoError(model_, "OpenCV profiled " + std::to_string(ticks.size()) + " layers of " +
                              std::to_string(names.size()));
  }
  const double ms_per_tick = 1000.0 / cv::getTickFrequency();
  std::vector<LayerTime> layers;
  layers.reserve(names.size());
  for (std::size_t i = 0; i < names.size(); ++i) {
    const int id = static_cast<int>(i) + 1;
    layers.push_back({names[i], net_->getLayer(id)->type, ticks[i] * ms_per_tick});
  }
  return layers;
}

SegmentationResult OnnxSegmenter::segment(Frame& frame) {
  frame.class_probs.clear();
  if (frame.bgr.empty() || frame.bgr.type() != CV_8UC3) {
    return {SegmentationReject::kBadImage,
            "frame " + std::to_string(frame.id) + ": no CV_8UC3 colour image"};
  }
  const cv::Size input(input_width_, input_height_);
  cv::Mat image = frame.bgr;
  if (image.size() != input) {
    const bool shrink = image.cols > input.width || image.rows > input.height;
    cv::resize(frame.bgr, image, input, 0, 0, shrink ? cv::INTER_AREA : cv::INTER_LINEAR);
  }
  std::vector<cv::Mat> planes = infer(image);
  if (frame.bgr.size() != input) {
    for (auto& p : planes) cv::resize(p, p, frame.bgr.size(), 0, 0, cv::INTER_LINEAR);
  }
  frame.class_probs = std::move(planes);
  return {};
}

}  // namespace semex
