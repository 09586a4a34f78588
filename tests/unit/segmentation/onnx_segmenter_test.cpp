#include "semex/segmentation/onnx_segmenter.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "pipeline/app_config.hpp"
#include "semex/segmentation/confusion_matrix.hpp"
#include "semex/segmentation/segmentation_config.hpp"
#include "semex/sim/renderer.hpp"
#include "support/error_message.hpp"
#include "support/temp_dir.hpp"

namespace semex {
namespace {

const std::string kShippedModel = SEMEX_SOURCE_DIR "/models/bisenet_shipyard.onnx";
const std::string kTestModels = SEMEX_SOURCE_DIR "/tests/data/segmentation/";

OnnxConfig config_for(const std::string& model) {
  OnnxConfig c;
  c.model = model;
  c.threads = 2;
  return c;
}

void expect_planes_sum_to_one(const std::vector<cv::Mat>& planes, cv::Size size) {
  ASSERT_EQ(planes.size(), 5u);
  cv::Mat sum = cv::Mat::zeros(size, CV_32FC1);
  for (const auto& p : planes) {
    ASSERT_EQ(p.type(), CV_32FC1);
    ASSERT_EQ(p.size(), size);
    sum += p;
  }
  double lo = 0, hi = 0;
  cv::minMaxLoc(sum, &lo, &hi);
  EXPECT_NEAR(lo, 1.0, 1e-4);
  EXPECT_NEAR(hi, 1.0, 1e-4);
}

TEST(OnnxSegmenter, ShippedModelLoadsAndItsOutputSumsToOne) {
  OnnxSegmenter net(config_for(kShippedModel), ClassSet::shipyard_default());
  EXPECT_EQ(net.num_classes(), 5);
  EXPECT_EQ(net.input_width(), 512);
  EXPECT_EQ(net.input_height(), 288);
  Frame f;
  f.bgr = cv::Mat(288, 512, CV_8UC3);
  cv::randu(f.bgr, 0, 255);
  ASSERT_TRUE(net.segment(f).ok());
  expect_planes_sum_to_one(f.class_probs, {512, 288});
}

TEST(OnnxSegmenter, ReportsEachLayersTimeAndTheShippedGraphsDeconvolutions) {
  OnnxSegmenter net(config_for(kShippedModel), ClassSet::shipyard_default());
  cv::Mat bgr(288, 512, CV_8UC3, cv::Scalar(90, 120, 150));
  (void)net.infer(bgr);
  const std::vector<LayerTime> layers = net.last_layer_times();
  ASSERT_GT(layers.size(), 50u);
  double total = 0.0;
  int convolutions = 0, deconvolutions = 0;
  for (const LayerTime& l : layers) {
    EXPECT_FALSE(l.name.empty());
    EXPECT_GE(l.ms, 0.0) << l.name;
    total += l.ms;
    convolutions += l.type == "Convolution";
    deconvolutions += l.type == "Deconvolution";
  }
  EXPECT_GT(total, 0.0);
  EXPECT_GT(convolutions, 30);
  // The export writes the context path's two upsampled refinements as transposed convolutions
  // (tools/bisenet.py upsample_as_deconvolution).
  EXPECT_EQ(deconvolutions, 2);
}

TEST(OnnxSegmenter, ShippedModelAgreesWithGroundTruthOnARenderedFrame) {
  const auto config = app::load_app_config(SEMEX_SOURCE_DIR "/config/default.yaml", {});
  const Renderer renderer(config.scene, config.camera, config.sky_class);
  OnnxSegmenter net(config_for(kShippedModel), config.classes);
  const Waypoint& v = config.scene.default_viewpoint;
  Frame f;
  renderer.render_frame(
      Eigen::Translation3d(v.position) * Eigen::AngleAxisd(v.yaw, Eigen::Vector3d::UnitZ()), 1, f);
  ASSERT_TRUE(net.segment(f).ok());
  ConfusionMatrix m(5);
  m.add(f.labels, argmax_labels(f.class_probs));
  EXPECT_GE(m.overall_accuracy(), 0.90);
}

TEST(OnnxSegmenter, OpenCvOutputMatchesPyTorchOnTheReferenceInput) {
  // tools/onnx_export.py stores PyTorch's probabilities for a fixed pattern input.
  std::ifstream in(SEMEX_SOURCE_DIR "/models/bisenet_shipyard.reference.json");
  ASSERT_TRUE(in.good());
  const nlohmann::json ref = nlohmann::json::parse(in);
  OnnxSegmenter net(config_for(kShippedModel), ClassSet::shipyard_default());
  cv::Mat bgr(288, 512, CV_8UC3);
  for (int y = 0; y < bgr.rows; ++y) {
    for (int x = 0; x < bgr.cols; ++x) {
      for (int c = 0; c < 3; ++c) bgr.at<cv::Vec3b>(y, x)[c] = (7 * x + 13 * y + 71 * c) % 256;
    }
  }
  const std::vector<cv::Mat> planes = net.infer(bgr);
  const auto& pixels = ref.at("pixels");
  const auto& probs = ref.at("probabilities");
  ASSERT_EQ(pixels.size(), probs.size());
  ASSERT_GE(pixels.size(), 32u);
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    const int y = pixels[i][0], x = pixels[i][1];
    for (int k = 0; k < 5; ++k) {
      EXPECT_NEAR(planes[k].at<float>(y, x), probs[i][k].get<double>(), 2e-3)
          << "pixel (" << x << ", " << y << ") class " << k;
    }
  }
}

TEST(OnnxSegmenter, ResizesOtherFrameSizesAndKeepsTheSumAtOne) {
  OnnxSegmenter net(config_for(kTestModels + "tiny_five.onnx"), ClassSet::shipyard_default());
  for (const cv::Size size : {cv::Size(64, 36), cv::Size(20, 10)}) {
    Frame f;
    f.bgr = cv::Mat(size, CV_8UC3);
    cv::randu(f.bgr, 0, 255);
    ASSERT_TRUE(net.segment(f).ok());
    expect_planes_sum_to_one(f.class_probs, size);
  }
}

TEST(OnnxSegmenter, LoadsWeightsStoredAsInt8AndComputesTheirFunction) {
  // tools/make_test_models.py: tiny_five's weights rounded to their int8 grid, stored as fp32
  // (on_grid) and as int8 under a Cast with a Mul by the scale (onnx_export.py --weights int8).
  const std::string int8_path = kTestModels + "tiny_five_int8.onnx";
  std::ifstream file(int8_path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  ASSERT_NE(bytes.find("Cast"), std::string::npos) << "the int8 model has no Cast of its weights";
  ASSERT_NE(bytes.find("_from_int8"), std::string::npos);

  const ClassSet classes = ClassSet::shipyard_default();
  OnnxSegmenter int8(config_for(int8_path), classes);
  OnnxSegmenter on_grid(config_for(kTestModels + "tiny_five_on_grid.onnx"), classes);
  OnnxSegmenter unrounded(config_for(kTestModels + "tiny_five.onnx"), classes);
  cv::Mat bgr(16, 32, CV_8UC3);
  cv::randu(bgr, 0, 255);
  const std::vector<cv::Mat> a = int8.infer(bgr);
  const std::vector<cv::Mat> b = on_grid.infer(bgr);
  const std::vector<cv::Mat> c = unrounded.infer(bgr);
  ASSERT_EQ(a.size(), 5u);
  double int8_vs_grid = 0.0;
  double grid_vs_unrounded = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    int8_vs_grid = std::max(int8_vs_grid, cv::norm(a[k], b[k], cv::NORM_INF));
    grid_vs_unrounded = std::max(grid_vs_unrounded, cv::norm(b[k], c[k], cv::NORM_INF));
  }
  EXPECT_LT(int8_vs_grid, 1e-6);
  // The rounding is visible, so the agreement above is not that of one set of weights.
  EXPECT_GT(grid_vs_unrounded, 1e-5);
}

TEST(OnnxSegmenter, RejectsFramesWithoutAColourImage) {
  OnnxSegmenter net(config_for(kTestModels + "tiny_five.onnx"), ClassSet::shipyard_default());
  Frame none;
  none.id = 42;
  const SegmentationResult r = net.segment(none);
  EXPECT_EQ(r.reason, SegmentationReject::kBadImage);
  EXPECT_NE(r.detail.find("frame 42"), std::string::npos);
  Frame grey;
  grey.bgr = cv::Mat(16, 32, CV_8UC1, cv::Scalar(0));
  EXPECT_EQ(net.segment(grey).reason, SegmentationReject::kBadImage);
}

TEST(OnnxSegmenter, BadModelFilesGiveAClearErrorNamingTheFile) {
  const ClassSet classes = ClassSet::shipyard_default();
  test::TempDir dir;
  const auto missing = (dir.path() / "missing.onnx").string();
  EXPECT_NE(test::io_error_of([&] { OnnxSegmenter(config_for(missing), classes); }).find(missing),
            std::string::npos);

  // Corrupt bytes with a valid sidecar.
  const auto corrupt = dir.write("corrupt.onnx", "this is not a protobuf").string();
  std::filesystem::copy_file(kTestModels + "tiny_five.json", dir.path() / "corrupt.json");
  const std::string corrupt_error =
      test::io_error_of([&] { OnnxSegmenter(config_for(corrupt), classes); });
  EXPECT_NE(corrupt_error.find(corrupt), std::string::npos) << corrupt_error;
  EXPECT_NE(corrupt_error.find("cannot import"), std::string::npos) << corrupt_error;

  // A model without its sidecar.
  std::filesystem::copy_file(kTestModels + "tiny_five.onnx", dir.path() / "lonely.onnx");
  EXPECT_NE(test::io_error_of([&] {
              OnnxSegmenter(config_for((dir.path() / "lonely.onnx").string()), classes);
            }).find("sidecar"),
            std::string::npos);

  // Three output planes for five configured classes.
  const std::string three = test::io_error_of(
      [&] { OnnxSegmenter(config_for(kTestModels + "three_classes.onnx"), classes); });
  EXPECT_NE(three.find("three_classes.onnx"), std::string::npos) << three;
  EXPECT_NE(three.find("1 x 3 x 16 x 32"), std::string::npos) << three;

  // No softmax in the graph.
  EXPECT_NE(test::io_error_of([&] {
              OnnxSegmenter(config_for(kTestModels + "no_softmax.onnx"), classes);
            }).find("sum to one"),
            std::string::npos);

  // Corrupt weights: every output NaN, which minMaxLoc would let through.
  const std::string nan = test::io_error_of(
      [&] { OnnxSegmenter(config_for(kTestModels + "nan_weights.onnx"), classes); });
  EXPECT_NE(nan.find("nan_weights.onnx"), std::string::npos) << nan;
  EXPECT_NE(nan.find("does not sum to one per pixel"), std::string::npos) << nan;
  EXPECT_NE(nan.find("nan at pixel (0, 0)"), std::string::npos) << nan;  // or -nan

  // A sidecar whose input size is not whole numbers in range: 288.7 or 2^32 + 16 would be
  // read as 288 and 16 by a plain get<int>().
  for (const std::string input : {"[1, 3, 16.7, 32]", "[1, 3, 4294967312, 32]", "[1, 3, 16]",
                                  "[1, 3, -16, 32]", "[1, 3, 16, 9000]"}) {
    std::filesystem::copy_file(kTestModels + "tiny_five.onnx", dir.path() / "sized.onnx",
                               std::filesystem::copy_options::overwrite_existing);
    dir.write("sized.json",
              "{\"classes\": [\"sky\", \"floor\", \"vessel\", \"harbor_wall\", \"unknown\"], "
              "\"input\": " +
                  input + "}");
    const std::string sized = test::io_error_of(
        [&] { OnnxSegmenter(config_for((dir.path() / "sized.onnx").string()), classes); });
    EXPECT_NE(sized.find("sized.json"), std::string::npos) << input << ": " << sized;
    EXPECT_NE(sized.find("input"), std::string::npos) << input << ": " << sized;
  }

  // Configured classes other than the sidecar's.
  const ClassSet other({{0, "sky", {0, 0, 0}},
                        {1, "ground", {0, 0, 0}},
                        {2, "vessel", {0, 0, 0}},
                        {3, "harbor_wall", {0, 0, 0}},
                        {4, "unknown", {0, 0, 0}}});
  EXPECT_NE(test::io_error_of([&] {
              OnnxSegmenter(config_for(kTestModels + "tiny_five.onnx"), other);
            }).find("do not match the configured classes"),
            std::string::npos);
}

TEST(SegmentationConfig, DefaultUsesTheNetworkAndResolvesTheModelPath) {
  const auto config = app::load_app_config(SEMEX_SOURCE_DIR "/config/default.yaml", {});
  EXPECT_EQ(config.segmentation.backend, "onnx");
  EXPECT_TRUE(std::filesystem::equivalent(config.segmentation.onnx.model, kShippedModel));
  auto segmenter = make_segmenter(config.segmentation, config.classes, 1);
  EXPECT_EQ(segmenter->name(), "onnx");
  EXPECT_THROW(
      app::load_app_config(SEMEX_SOURCE_DIR "/config/default.yaml", {"segmentation.backend=magic"}),
      ConfigError);
}

}  // namespace
}  // namespace semex
