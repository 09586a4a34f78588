// `semex dataset` and `semex eval-seg` end to end with the real binary, on a small camera:
// the split is written, readable and complete; the oracle scores perfectly; the network runs
// on frames of another size; bad arguments and files give a clear error.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "semex/sim/segmentation_dataset.hpp"
#include "support/cli_test.hpp"
#include "support/file_text.hpp"
#include "support/spawned_cli.hpp"

namespace semex {
namespace {

namespace fs = std::filesystem;

const std::string kSmallSegFrame = "--set camera.width=64 --set camera.height=36 ";

class SegmentationCommands : public test::CliTest {};

TEST_F(SegmentationCommands, DatasetWritesACompleteReadableSplit) {
  const fs::path data = dir_ / "val";
  ASSERT_EQ(
      run(kSmallSegFrame + "dataset --out " + data.string() + " --count 3 --split val --png 1"), 0)
      << log();
  const SegmentationDataset d(data);
  EXPECT_EQ(d.info().count, 3);
  EXPECT_EQ(d.info().width, 64);
  EXPECT_EQ(d.info().height, 36);
  EXPECT_EQ(d.info().split, "val");
  EXPECT_EQ(fs::file_size(data / "rgb.u8"), 3u * 64 * 36 * 3);
  EXPECT_TRUE(fs::exists(data / "png" / "000000_rgb.png"));
  EXPECT_TRUE(fs::exists(data / "png" / "000000_labels.png"));
  EXPECT_FALSE(fs::exists(data / "png" / "000001_rgb.png"));
  std::uint64_t pixels = 0;
  for (auto n : d.info().class_pixels) pixels += n;
  EXPECT_EQ(pixels, 3u * 64 * 36);
}

TEST_F(SegmentationCommands, TestSplitRendersTheSeparateTestScene) {
  const fs::path data = dir_ / "test";
  ASSERT_EQ(run(kSmallSegFrame + "dataset --out " + data.string() + " --count 1 --split test"), 0)
      << log();
  const auto j = nlohmann::json::parse(test::read_text(data / "dataset.json"));
  EXPECT_NE(j["scene"].get<std::string>().find("shipyard_test.yaml"), std::string::npos);
}

// The extra training docks (config/scenes/training/) and the validation dock
// (config/scenes/validation/): --scene on a train split renders that scene, randomised, with
// every class in view over a few samples, and other pictures than the default dock for the
// same seed.
TEST_F(SegmentationCommands, TrainSplitRendersAnotherSceneWhenNamed) {
  const fs::path base = dir_ / "default";
  ASSERT_EQ(
      run(kSmallSegFrame + "dataset --out " + base.string() + " --count 6 --split train --seed 3"),
      0)
      << log();
  const SegmentationDataset default_dock(base);
  // Every scene file of both folders, so that a dock added there is checked without editing
  // this test.
  std::vector<std::string> scenes;
  for (const char* folder : {"training", "validation"}) {
    for (const auto& e :
         fs::directory_iterator(fs::path(SEMEX_SOURCE_DIR "/config/scenes") / folder)) {
      if (e.path().extension() == ".yaml") scenes.push_back(e.path().string());
    }
  }
  std::sort(scenes.begin(), scenes.end());
  ASSERT_GE(scenes.size(), 6u);
  for (const std::string& scene : scenes) {
    const std::string name = fs::path(scene).stem().string();
    const fs::path data = dir_ / name;
    ASSERT_EQ(run(kSmallSegFrame + "dataset --out " + data.string() +
                  " --count 6 --split train --seed 3 --scene " + scene),
              0)
        << log();
    const SegmentationDataset d(data);
    EXPECT_EQ(d.info().scene, scene);
    EXPECT_EQ(d.info().split, "train");
    for (std::size_t k = 0; k < d.info().class_pixels.size(); ++k) {
      EXPECT_GT(d.info().class_pixels[k], 0u) << name << ": no pixel of class " << k;
    }
    EXPECT_NE(test::read_text(data / "rgb.u8"), test::read_text(base / "rgb.u8")) << name;
  }
  EXPECT_EQ(default_dock.info().count, 6);
}

TEST_F(SegmentationCommands, DatasetStoppedBySigtermWritesTheSamplesRenderedSoFar) {
  const fs::path data = dir_ / "stopped";
  // A million samples would take hours: only the signal ends it. It is sent once the first
  // progress line (100 samples, after the handler is installed) has come through the pipe.
  test::SpawnedCli cli({SEMEX_CLI_PATH, "--set", "camera.width=64", "--set", "camera.height=36",
                        "dataset", "--out", data.string(), "--count", "1000000", "--split", "val"});
  ASSERT_TRUE(cli.started());
  const bool ready = cli.wait_for_output("100/1000000 samples");
  if (ready) {
    EXPECT_TRUE(cli.signal(SIGTERM));
  }
  const int status = cli.wait();
  const std::string& output = cli.output();
  ASSERT_TRUE(ready) << output;
  ASSERT_TRUE(WIFEXITED(status)) << output;
  EXPECT_EQ(WEXITSTATUS(status), 0) << output;
  EXPECT_NE(output.find("stop requested after"), std::string::npos) << output;
  const SegmentationDataset d(data);
  EXPECT_GE(d.info().count, 100);
  EXPECT_LT(d.info().count, 1000000);
  cv::Mat bgr, labels;
  EXPECT_NO_THROW(d.read(d.info().count - 1, bgr, labels));
  EXPECT_FALSE(fs::exists(data / "rgb.u8.partial"));
}

TEST_F(SegmentationCommands, DatasetThatFailsLeavesTheSetInItsDirectoryAsItWas) {
  const fs::path data = dir_ / "val";
  ASSERT_EQ(run(kSmallSegFrame + "dataset --out " + data.string() + " --count 2 --split val"), 0)
      << log();
  const std::string before = test::read_text(data / "dataset.json");
  // png/ cannot be made where a file of that name stands: the render fails before it starts.
  std::ofstream(data / "png") << "not a directory";
  EXPECT_EQ(run(kSmallSegFrame + "dataset --out " + data.string() + " --count 3 --png 1"), 1)
      << log();
  EXPECT_NE(log().find("png"), std::string::npos) << log();
  EXPECT_EQ(test::read_text(data / "dataset.json"), before);
  EXPECT_EQ(SegmentationDataset(data).info().count, 2);
}

TEST_F(SegmentationCommands, EvalSegScoresTheOracleAsPerfect) {
  const fs::path data = dir_ / "val", out = dir_ / "eval";
  ASSERT_EQ(run(kSmallSegFrame + "dataset --out " + data.string() + " --count 2 --split val"), 0)
      << log();
  ASSERT_EQ(run(kSmallSegFrame + "--set segmentation.backend=oracle eval-seg --data " +
                data.string() + " --out " + out.string() + " --examples 1"),
            0)
      << log();
  const auto j = nlohmann::json::parse(test::read_text(out / "seg_eval.json"));
  EXPECT_DOUBLE_EQ(j["overall_acc"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(j["mean_acc"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(j["miou"].get<double>(), 1.0);
  for (const char* c : {"sky", "floor", "vessel", "harbor_wall", "unknown"}) {
    EXPECT_TRUE(j["per_class_iou"].contains(c)) << c;
  }
  EXPECT_EQ(j["count"].get<int>(), 2);
  EXPECT_TRUE(j.contains("paper_table_ii"));
  // The oracle is always right and says 0.8 for the truth, 0.05 for each other class
  // (segmentation.oracle.confidence): ECE |1 - 0.8|, NLL -ln 0.8, Brier 0.2^2 + 4 x 0.05^2.
  const auto& cal = j["calibration"];
  EXPECT_NEAR(cal["ece"].get<double>(), 0.2, 1e-6);
  EXPECT_NEAR(cal["nll"].get<double>(), -std::log(0.8), 1e-6);
  EXPECT_NEAR(cal["brier"].get<double>(), 0.05, 1e-6);
  ASSERT_EQ(cal["bins"].size(), 15u);
  EXPECT_EQ(cal["bins"][12]["pixels"].get<std::uint64_t>(), cal["pixels"].get<std::uint64_t>());
  EXPECT_TRUE(cal["bins"][0]["accuracy"].is_null());
  const std::string reliability = test::read_text(out / "reliability.csv");
  EXPECT_EQ(reliability.rfind("lower,upper,pixels,mean_confidence,accuracy\n", 0), 0u);
  EXPECT_EQ(std::count(reliability.begin(), reliability.end(), '\n'), 16);
  const std::string csv = test::read_text(out / "confusion.csv");
  EXPECT_EQ(csv.rfind("truth\\predicted,sky,floor,vessel,harbor_wall,unknown\n", 0), 0u);
  EXPECT_TRUE(fs::exists(out / "confusion.png"));
  EXPECT_TRUE(fs::exists(out / "examples" / "000.png"));
}

TEST_F(SegmentationCommands, EvalSegRunsTheNetworkOnRenderedFramesOfAnotherSize) {
  const fs::path out = dir_ / "eval";
  ASSERT_EQ(run(kSmallSegFrame + "eval-seg --split test --count 2 --out " + out.string()), 0)
      << log();
  const auto j = nlohmann::json::parse(test::read_text(out / "seg_eval.json"));
  EXPECT_EQ(j["backend"], "onnx");
  // The network on two 64x36 test-dock frames scores 0.85 overall (mIoU 0.70); a broken
  // resize of the input or of the probability planes scores far less.
  EXPECT_GT(j["overall_acc"].get<double>(), 0.7);
  EXPECT_LE(j["overall_acc"].get<double>(), 1.0);
  EXPECT_GT(j["miou"].get<double>(), 0.5);
  EXPECT_EQ(j["rejected"].get<int>(), 0);
}

TEST_F(SegmentationCommands, BadArgumentsAndFilesGiveAClearError) {
  EXPECT_EQ(run("dataset --out " + (dir_ / "d").string() + " --count 0"), 2) << log();
  EXPECT_EQ(run("dataset --out " + (dir_ / "d").string() + " --count 1 --split training"), 2);
  EXPECT_NE(log().find("training"), std::string::npos) << log();
  const std::string missing = (dir_ / "no_such_dataset").string();
  EXPECT_EQ(run("eval-seg --data " + missing + " --out " + (dir_ / "e").string()), 1);
  EXPECT_NE(log().find(missing), std::string::npos) << log();
  EXPECT_EQ(run("--set segmentation.onnx.model=" + (dir_ / "none.onnx").string() +
                " eval-seg --count 1 --out " + (dir_ / "e").string()),
            1);
  EXPECT_NE(log().find("none.onnx"), std::string::npos) << log();
}

}  // namespace
}  // namespace semex
