#include "semex/io/camera_calibration.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "semex/core/errors.hpp"
#include "support/temp_dir.hpp"

namespace semex {
namespace {

// A fresh directory per test (tests run in parallel processes), removed afterwards.
class CameraCalibrationTest : public ::testing::Test {
 protected:
  std::filesystem::path write(const std::string& text) {
    const auto file = dir_ / "calibration.yaml";
    std::ofstream(file) << text;
    return file;
  }

  // The ConfigError message of loading `text`, or "" when it loads.
  std::string load_error(const std::string& text) {
    try {
      (void)CameraCalibration::load(write(text));
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  }

  test::TempDir temp_;  // removed with everything in it after the test
  const std::filesystem::path dir_ = temp_.path();
};

constexpr const char* kValid =
    "camera_calibration:\n  width: 640\n  height: 480\n  fx: 525.0\n  fy: 525.5\n"
    "  cx: 319.5\n  cy: 239.5\n";

TEST_F(CameraCalibrationTest, SaveThenLoadGivesTheSameValues) {
  CameraCalibration cal;
  cal.camera = PinholeCamera::from_hfov(64, 48, 73.3, 0.25, 8.5);
  cal.camera.cy = 23.123456789012345;
  cal.depth_scale = 1000.0;
  const auto file = dir_ / "calibration.yaml";
  cal.save(file);
  const auto back = CameraCalibration::load(file);
  EXPECT_EQ(back.camera.width, 64);
  EXPECT_EQ(back.camera.height, 48);
  EXPECT_EQ(back.camera.fx, cal.camera.fx);  // exact: written as shortest round-trip text
  EXPECT_EQ(back.camera.fy, cal.camera.fy);
  EXPECT_EQ(back.camera.cx, cal.camera.cx);
  EXPECT_EQ(back.camera.cy, cal.camera.cy);
  EXPECT_EQ(back.camera.min_range, 0.25);
  EXPECT_EQ(back.camera.max_range, 8.5);
  EXPECT_EQ(back.depth_scale, 1000.0);
  // Written through a temporary that is renamed into place: nothing else is left behind.
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir_),
                          std::filesystem::directory_iterator()),
            1);
}

TEST_F(CameraCalibrationTest, OptionalKeysTakeDefaults) {
  const auto cal = CameraCalibration::load(write(kValid));
  EXPECT_EQ(cal.camera.fy, 525.5);
  EXPECT_EQ(cal.camera.min_range, PinholeCamera{}.min_range);
  EXPECT_EQ(cal.camera.max_range, PinholeCamera{}.max_range);
  EXPECT_EQ(cal.depth_scale, kTumDepthScale);
}

TEST_F(CameraCalibrationTest, MissingKeyNamesFileAndKey) {
  const auto message = load_error("camera_calibration:\n  width: 640\n  height: 480\n");
  EXPECT_NE(message.find("calibration.yaml"), std::string::npos) << message;
  EXPECT_NE(message.find("camera_calibration.fx"), std::string::npos) << message;
}

TEST_F(CameraCalibrationTest, UnknownKeyNamesFileAndKey) {
  const auto message = load_error(std::string(kValid) + "  k1: 0.1\n");
  EXPECT_NE(message.find("calibration.yaml"), std::string::npos) << message;
  EXPECT_NE(message.find("camera_calibration.k1: unknown key"), std::string::npos) << message;
  const auto top = load_error(std::string(kValid) + "distortion: [0, 0]\n");
  EXPECT_NE(top.find("distortion: unknown key"), std::string::npos) << top;
}

TEST_F(CameraCalibrationTest, InvalidValueNamesFileAndKey) {
  const auto message = load_error(
      "camera_calibration:\n  width: 640\n  height: 480\n  fx: -1\n  fy: 1\n  cx: 1\n  cy: 1\n");
  EXPECT_NE(message.find("calibration.yaml"), std::string::npos) << message;
  EXPECT_NE(message.find("camera_calibration.fx"), std::string::npos) << message;
  const auto wrong_type = load_error(
      "camera_calibration:\n  width: wide\n  height: 480\n  fx: 1\n  fy: 1\n  cx: 1\n  cy: 1\n");
  EXPECT_NE(wrong_type.find("camera_calibration.width"), std::string::npos) << wrong_type;
}

TEST_F(CameraCalibrationTest, SaveRefusesInvalidCalibration) {
  CameraCalibration cal;
  cal.depth_scale = 0.0;
  try {
    cal.save(dir_ / "calibration.yaml");
    FAIL() << "expected IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("camera_calibration.depth_scale"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace semex
