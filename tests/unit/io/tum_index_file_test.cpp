#include "semex/io/tum_index_file.hpp"

#include <gtest/gtest.h>

#include <charconv>
#include <random>
#include <sstream>
#include <string>

#include "semex/core/errors.hpp"
#include "support/error_message.hpp"

namespace semex {
namespace {

using test::io_error_of;

TumImageIndex parse_images(const std::string& text) {
  std::istringstream in(text);
  return parse_image_index(in, "seq/rgb.txt");
}

TumPoseIndex parse_poses(const std::string& text) {
  std::istringstream in(text);
  return parse_groundtruth(in, "seq/groundtruth.txt");
}

constexpr const char* kHeader = "# color images\n# file: 'x.bag'\n# timestamp filename\n";
constexpr const char* kPoseHeader = "# ground truth trajectory\n# timestamp tx ty tz qx qy qz qw\n";

TEST(TumIndexFile, ParsesImageEntriesSkippingCommentsAndBlankLines) {
  const auto index = parse_images(std::string(kHeader) +
                                  "1.100000 rgb/1.100000.png\n"
                                  "\n"
                                  "  # a comment in between\n"
                                  "1.200000 rgb/1.200000.png\n");
  ASSERT_EQ(index.entries.size(), 2u);
  EXPECT_DOUBLE_EQ(index.entries[0].stamp, 1.1);
  EXPECT_EQ(index.entries[0].file, "rgb/1.100000.png");
  EXPECT_EQ(index.entries[0].line, 4u);
  EXPECT_EQ(index.entries[1].line, 7u);
  EXPECT_FALSE(index.dropped_unterminated_line);
}

TEST(TumIndexFile, AcceptsCrlfTabsAndCommas) {
  const auto index = parse_images("1.1,rgb/a.png\r\n1.2\trgb/b.png\r\n");
  ASSERT_EQ(index.entries.size(), 2u);
  EXPECT_EQ(index.entries[0].file, "rgb/a.png");
  EXPECT_EQ(index.entries[1].file, "rgb/b.png");
}

TEST(TumIndexFile, DropsUnterminatedLastLineOfInterruptedWrite) {
  const auto images = parse_images("1.1 rgb/a.png\n1.2 rgb/b.p");
  ASSERT_EQ(images.entries.size(), 1u);
  EXPECT_TRUE(images.dropped_unterminated_line);
  // Cut inside a number, the pose would parse; it must not be used.
  const auto poses = parse_poses("1.1 0 0 0 0 0 0 1\n1.2 0.5 0 0 0 0 0 1\n1.3 0.12");
  ASSERT_EQ(poses.entries.size(), 2u);
  EXPECT_TRUE(poses.dropped_unterminated_line);
}

TEST(TumIndexFile, WrongFieldCountNamesFileAndLine) {
  const auto message = io_error_of(
      [] { (void)parse_images(std::string(kHeader) + "1.1 a.png\n1.2 b.png extra\n"); });
  EXPECT_NE(message.find("rgb.txt:5"), std::string::npos) << message;
  EXPECT_NE(message.find("expected 2 fields"), std::string::npos) << message;
  const auto pose_message = io_error_of([] { (void)parse_poses("1.1 0 0 0 0 0 1\n"); });
  EXPECT_NE(pose_message.find("groundtruth.txt:1"), std::string::npos) << pose_message;
}

TEST(TumIndexFile, NonNumericFieldNamesFileAndLine) {
  const auto message = io_error_of([] { (void)parse_images("1.1 a.png\n1.2x b.png\n"); });
  EXPECT_NE(message.find("rgb.txt:2"), std::string::npos) << message;
  EXPECT_NE(message.find("'1.2x' is not a number"), std::string::npos) << message;
  const auto pose_message =
      io_error_of([] { (void)parse_poses(std::string(kPoseHeader) + "1.1 0 0 zero 0 0 0 1\n"); });
  EXPECT_NE(pose_message.find("groundtruth.txt:3"), std::string::npos) << pose_message;
}

TEST(TumIndexFile, NonFinitePoseNamesFileAndLine) {
  const auto message = io_error_of([] {
    (void)parse_poses(std::string(kPoseHeader) + "1.0 0 0 0 0 0 0 1\n1.1 nan 0 0 0 0 0 1\n");
  });
  EXPECT_NE(message.find("groundtruth.txt:4"), std::string::npos) << message;
  EXPECT_NE(message.find("not finite"), std::string::npos) << message;
}

TEST(TumIndexFile, NonUnitQuaternionNamesFileAndLine) {
  const auto message =
      io_error_of([] { (void)parse_poses(std::string(kPoseHeader) + "1.0 0 0 0 0 0 0 0.99\n"); });
  EXPECT_NE(message.find("groundtruth.txt:3"), std::string::npos) << message;
  EXPECT_NE(message.find("norm"), std::string::npos) << message;
}

TEST(TumIndexFile, NormalisesNearlyUnitQuaternion) {
  // Four decimals, as TUM prints them: norm 1.00005.
  const auto index = parse_poses("1.0 1 2 3 0.7071 0 0 0.7072\n");
  ASSERT_EQ(index.entries.size(), 1u);
  EXPECT_NEAR(index.entries[0].rotation.norm(), 1.0, 1e-15);
  EXPECT_EQ(index.entries[0].translation, Eigen::Vector3d(1, 2, 3));
}

TEST(TumIndexFile, NonIncreasingStampsNameFileAndLine) {
  const auto message =
      io_error_of([] { (void)parse_images(std::string(kHeader) + "1.1 a.png\n1.1 b.png\n"); });
  EXPECT_NE(message.find("rgb.txt:5"), std::string::npos) << message;
  EXPECT_NE(message.find("line 4"), std::string::npos) << message;
  const auto pose_message =
      io_error_of([] { (void)parse_poses("2.0 0 0 0 0 0 0 1\n1.0 0 0 0 0 0 0 1\n"); });
  EXPECT_NE(pose_message.find("groundtruth.txt:2"), std::string::npos) << pose_message;
}

TEST(TumIndexFile, MissingFileIsNamed) {
  const auto message = io_error_of([] { (void)read_image_index("/nonexistent/semex/depth.txt"); });
  EXPECT_NE(message.find("/nonexistent/semex/depth.txt"), std::string::npos) << message;
}

TEST(TumIndexFile, FormatsStampsWithSixDecimals) {
  EXPECT_EQ(format_stamp(1.1), "1.100000");
  EXPECT_EQ(format_stamp(1305031102.1753039), "1305031102.175304");
  EXPECT_EQ(format_image_line(0.5, "rgb/0.500000.png"), "0.500000 rgb/0.500000.png");
}

TEST(TumIndexFile, PoseLineReadsBackAsTheSameDoubles) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-100.0, 100.0);
  for (int i = 0; i < 200; ++i) {
    Eigen::Matrix<double, 7, 1> v;  // one draw per element: argument order is unspecified
    for (int k = 0; k < 7; ++k) v[k] = u(rng);
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::Quaterniond(Eigen::Vector4d(v.head<4>())).normalized().toRotationMatrix();
    T.translation() = v.tail<3>();
    const auto line = format_pose_line(1.0, T);
    const auto index = parse_poses(line + "\n");
    ASSERT_EQ(index.entries.size(), 1u);
    const TumPoseEntry& e = index.entries[0];
    EXPECT_EQ(e.translation, T.translation()) << line;  // exact: shortest round-trip text
    EXPECT_GE(e.rotation.w(), 0.0) << line;
    EXPECT_LT((e.rotation.toRotationMatrix() - T.linear()).cwiseAbs().maxCoeff(), 1e-14) << line;
  }
}

TEST(TumIndexFile, PoseLineWritesQuaternionWithNonNegativeQw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  // 270 degrees about z: Eigen's conversion may give qw < 0; TUM's convention wants qw >= 0.
  T.linear() = Eigen::AngleAxisd(1.5 * M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const auto line = format_pose_line(2.0, T);
  const double qw = std::stod(line.substr(line.rfind(' ') + 1));
  EXPECT_GE(qw, 0.0) << line;
}

}  // namespace
}  // namespace semex
