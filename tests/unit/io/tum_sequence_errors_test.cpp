// Every way a sequence on disk or a frame to record can be wrong, and that the error names
// the file and, for text files, the 1-based line.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "semex/core/errors.hpp"
#include "semex/io/tum_sequence_reader.hpp"
#include "semex/io/tum_sequence_writer.hpp"

namespace semex {
namespace {

Frame make_frame(std::uint64_t id, double stamp, const PinholeCamera& c) {
  Frame f;
  f.id = id;
  f.stamp = stamp;
  f.bgr = cv::Mat(c.height, c.width, CV_8UC3, cv::Scalar(10, 20, 30));
  f.depth = cv::Mat(c.height, c.width, CV_32FC1, cv::Scalar(2.5));
  f.labels = cv::Mat(c.height, c.width, CV_8UC1, cv::Scalar(2));
  f.T_W_C.translation() = Eigen::Vector3d(1.0, 2.0, 3.0);
  return f;
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

class TumSequenceErrorsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           ("semex_io_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir_);
    TumSequenceWriter writer(dir_, camera_);
    for (int i = 0; i < 3; ++i) writer.write(make_frame(i, 1.0 + 0.1 * i, camera_));
  }
  void TearDown() override {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }

  // Replaces 1-based line `line` of `name` (each index file has 3 header lines, so frame i
  // is on line 4 + i).
  void replace_line(const std::string& name, std::size_t line, const std::string& text) {
    std::ifstream in(dir_ / name);
    std::vector<std::string> lines;
    for (std::string l; std::getline(in, l);) lines.push_back(l);
    in.close();
    ASSERT_LE(line, lines.size());
    lines[line - 1] = text;
    std::ofstream out(dir_ / name, std::ios::trunc);
    for (const auto& l : lines) out << l << '\n';
  }

  // The IoError message of open(), or "" when it opens.
  std::string open_error() {
    try {
      (void)TumSequenceReader::open(dir_);
    } catch (const IoError& e) {
      return e.what();
    }
    return "";
  }
  // The IoError message of read(index), or "" when it reads.
  std::string read_error(std::size_t index) {
    const auto reader = TumSequenceReader::open(dir_);
    try {
      (void)reader.read(index);
    } catch (const IoError& e) {
      return e.what();
    }
    return "";
  }
  // The IoError message of writing `frame` to a fresh sequence, or "" when it writes.
  std::string write_error(const Frame& frame) {
    TumWriteOptions options;
    options.overwrite = true;
    TumSequenceWriter writer(dir_, camera_, options);
    try {
      writer.write(frame);
    } catch (const IoError& e) {
      return e.what();
    }
    return "";
  }

  PinholeCamera camera_ = PinholeCamera::from_hfov(16, 12, 90.0, 0.3, 10.0);
  std::filesystem::path dir_;
};

TEST_F(TumSequenceErrorsTest, MissingDirectoryIsNamed) {
  std::filesystem::remove_all(dir_);
  const auto message = open_error();
  EXPECT_TRUE(contains(message, dir_.string())) << message;
  EXPECT_TRUE(contains(message, "not found")) << message;
}

TEST_F(TumSequenceErrorsTest, MissingCalibrationIsNamed) {
  std::filesystem::remove(dir_ / "calibration.yaml");
  const auto message = open_error();
  EXPECT_TRUE(contains(message, "calibration.yaml: calibration file not found")) << message;
}

TEST_F(TumSequenceErrorsTest, MissingIndexFilesAreNamed) {
  for (const char* name : {"rgb.txt", "depth.txt", "groundtruth.txt"}) {
    std::filesystem::rename(dir_ / name, dir_ / "moved");
    const auto message = open_error();
    EXPECT_TRUE(contains(message, std::string(name) + ": index file not found")) << message;
    std::filesystem::rename(dir_ / "moved", dir_ / name);
  }
}

TEST_F(TumSequenceErrorsTest, MissingImageNamesImageAndIndexLine) {
  std::filesystem::remove(dir_ / "depth" / "1.100000.png");
  const auto message = open_error();
  EXPECT_TRUE(contains(message, "depth.txt:5")) << message;
  EXPECT_TRUE(contains(message, "depth/1.100000.png")) << message;
}

TEST_F(TumSequenceErrorsTest, WrongFieldCountNamesFileAndLine) {
  replace_line("rgb.txt", 5, "1.100000");
  const auto message = open_error();
  EXPECT_TRUE(contains(message, "rgb.txt:5")) << message;
  EXPECT_TRUE(contains(message, "expected 2 fields")) << message;
}

TEST_F(TumSequenceErrorsTest, NonNumericFieldNamesFileAndLine) {
  replace_line("groundtruth.txt", 4, "1.000000 1 2 three 0 0 0 1");
  const auto message = open_error();
  EXPECT_TRUE(contains(message, "groundtruth.txt:4")) << message;
  EXPECT_TRUE(contains(message, "'three' is not a number")) << message;
}

TEST_F(TumSequenceErrorsTest, NonFinitePoseNamesFileAndLine) {
  replace_line("groundtruth.txt", 5, "1.100000 inf 2 3 0 0 0 1");
  const auto message = open_error();
  EXPECT_TRUE(contains(message, "groundtruth.txt:5")) << message;
  EXPECT_TRUE(contains(message, "not finite")) << message;
}

TEST_F(TumSequenceErrorsTest, NonUnitQuaternionNamesFileAndLine) {
  replace_line("groundtruth.txt", 6, "1.200000 1 2 3 0 0 0.1 0.9");
  const auto message = open_error();
  EXPECT_TRUE(contains(message, "groundtruth.txt:6")) << message;
  EXPECT_TRUE(contains(message, "norm")) << message;
}

TEST_F(TumSequenceErrorsTest, NonIncreasingStampsNameFileAndLine) {
  replace_line("depth.txt", 6, "1.050000 depth/1.200000.png");
  const auto message = open_error();
  EXPECT_TRUE(contains(message, "depth.txt:6")) << message;
  EXPECT_TRUE(contains(message, "is not after the previous one")) << message;
}

TEST_F(TumSequenceErrorsTest, ImageSizeMismatchNamesImageFile) {
  cv::imwrite((dir_ / "rgb" / "1.100000.png").string(), cv::Mat(8, 8, CV_8UC3, cv::Scalar(0)));
  const auto message = read_error(1);
  EXPECT_TRUE(contains(message, "rgb/1.100000.png")) << message;
  EXPECT_TRUE(contains(message, "8x8 does not match the calibration's 16x12")) << message;
  EXPECT_TRUE(contains(message, "rgb.txt:5")) << message;
}

TEST_F(TumSequenceErrorsTest, CalibrationSizeMismatchNamesImageFile) {
  std::ofstream(dir_ / "calibration.yaml", std::ios::trunc)
      << "camera_calibration: {width: 20, height: 12, fx: 8, fy: 8, cx: 7.5, cy: 5.5}\n";
  const auto message = read_error(0);
  EXPECT_TRUE(contains(message, "rgb/1.000000.png")) << message;
  EXPECT_TRUE(contains(message, "16x12 does not match the calibration's 20x12")) << message;
}

TEST_F(TumSequenceErrorsTest, EightBitDepthPngIsRejected) {
  cv::imwrite((dir_ / "depth" / "1.200000.png").string(), cv::Mat(12, 16, CV_8UC1, cv::Scalar(9)));
  const auto message = read_error(2);
  EXPECT_TRUE(contains(message, "depth/1.200000.png")) << message;
  EXPECT_TRUE(contains(message, "8-bit unsigned, 1 channel, expected 16-bit unsigned")) << message;
}

TEST_F(TumSequenceErrorsTest, CorruptPngIsRejected) {
  std::ofstream(dir_ / "labels" / "1.000000.png", std::ios::binary | std::ios::trunc)
      << "\x89PNG\r\n\x1a\n truncated garbage";
  const auto message = read_error(0);
  EXPECT_TRUE(contains(message, "labels/1.000000.png")) << message;
  EXPECT_TRUE(contains(message, "cannot decode image")) << message;
}

TEST_F(TumSequenceErrorsTest, CalibrationContentErrorNamesFileAndKey) {
  std::ofstream(dir_ / "calibration.yaml", std::ios::trunc)
      << "camera_calibration:\n  width: 16\n  height: 12\n  fx: abc\n  fy: 8\n  cx: 7.5\n"
         "  cy: 5.5\n";
  try {
    (void)TumSequenceReader::open(dir_);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_TRUE(contains(e.what(), dir_.string())) << e.what();
    EXPECT_TRUE(contains(e.what(), "calibration.yaml")) << e.what();
    EXPECT_TRUE(contains(e.what(), "camera_calibration.fx")) << e.what();
  }
}

TEST_F(TumSequenceErrorsTest, ReadOutOfRangeIsOutOfRange) {
  const auto reader = TumSequenceReader::open(dir_);
  EXPECT_THROW((void)reader.read(3), std::out_of_range);
}

TEST_F(TumSequenceErrorsTest, WriterRejectsImageSizeMismatchNamingFrame) {
  Frame f = make_frame(7, 1.0, camera_);
  f.bgr = cv::Mat(10, 10, CV_8UC3);
  const auto message = write_error(f);
  EXPECT_TRUE(contains(message, "frame 7: bgr image is 10x10, the calibration 16x12")) << message;
}

TEST_F(TumSequenceErrorsTest, WriterRejectsWrongImageTypes) {
  Frame f = make_frame(3, 1.0, camera_);
  f.depth = cv::Mat(12, 16, CV_16UC1, cv::Scalar(0));
  EXPECT_TRUE(contains(write_error(f), "frame 3: depth image is 16-bit unsigned, 1 channel"));
  f = make_frame(4, 1.0, camera_);
  f.labels = cv::Mat();
  EXPECT_TRUE(contains(write_error(f), "frame 4: labels image is empty"));
  f = make_frame(5, 1.0, camera_);
  f.bgr = cv::Mat(12, 16, CV_8UC4);
  EXPECT_TRUE(contains(write_error(f), "frame 5: bgr image is 8-bit unsigned, 4 channels"));
}

TEST_F(TumSequenceErrorsTest, WriterRejectsBadPoseAndStamp) {
  Frame f = make_frame(11, 1.0, camera_);
  f.T_W_C.translation().x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(contains(write_error(f), "frame 11: pose T_W_C is not finite"));
  f = make_frame(12, 1.0, camera_);
  f.T_W_C.linear() *= 1.1;
  EXPECT_TRUE(contains(write_error(f), "frame 12: pose T_W_C has no proper rotation"));
  f = make_frame(13, std::numeric_limits<double>::infinity(), camera_);
  EXPECT_TRUE(contains(write_error(f), "frame 13: stamp is not finite"));
}

TEST_F(TumSequenceErrorsTest, WriterRejectsNonIncreasingStampAndWritesNothing) {
  TumWriteOptions options;
  options.overwrite = true;
  TumSequenceWriter writer(dir_, camera_, options);
  writer.write(make_frame(0, 2.0, camera_));
  try {
    writer.write(make_frame(1, 2.0000004, camera_));  // the same stamp at 6 decimals
    FAIL() << "expected IoError";
  } catch (const IoError& e) {
    EXPECT_TRUE(contains(e.what(), "frame 1: stamp 2.000000 is not after")) << e.what();
  }
  writer.close();
  EXPECT_EQ(TumSequenceReader::open(dir_).size(), 1u);
  EXPECT_EQ(writer.frames_written(), 1u);
}

TEST_F(TumSequenceErrorsTest, WriterRejectsWriteAfterClose) {
  TumWriteOptions options;
  options.overwrite = true;
  TumSequenceWriter writer(dir_, camera_, options);
  writer.close();
  EXPECT_THROW(writer.write(make_frame(0, 1.0, camera_)), IoError);
}

TEST_F(TumSequenceErrorsTest, WriterRejectsInvalidCameraNamingCalibration) {
  PinholeCamera bad = camera_;
  bad.fx = 0.0;
  try {
    TumSequenceWriter writer(dir_ / "other", bad);
    FAIL() << "expected IoError";
  } catch (const IoError& e) {
    EXPECT_TRUE(contains(e.what(), "calibration.yaml: camera_calibration.fx")) << e.what();
  }
}

}  // namespace
}  // namespace semex
