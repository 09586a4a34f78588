#include "semex/io/depth_encoding.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>

namespace semex {
namespace {

TEST(DepthEncoding, StoresMetresTimesFiveThousandRounded) {
  cv::Mat depth(1, 4, CV_32FC1);
  depth.at<float>(0) = 1.0f;
  depth.at<float>(1) = 0.3f;
  depth.at<float>(2) = 2.00011f;  // 10000.55 units -> 10001
  depth.at<float>(3) = 10.0f;
  const cv::Mat u16 = encode_depth(depth);
  ASSERT_EQ(u16.type(), CV_16UC1);
  EXPECT_EQ(u16.at<std::uint16_t>(0), 5000);
  EXPECT_EQ(u16.at<std::uint16_t>(1), 1500);
  EXPECT_EQ(u16.at<std::uint16_t>(2), 10001);
  EXPECT_EQ(u16.at<std::uint16_t>(3), 50000);
}

TEST(DepthEncoding, MapsNoReturnAndUnrepresentableDepthsToZero) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const float max_m = static_cast<float>(65535.0 / kTumDepthScale);
  // 13.1072 m is 65536 units; 1e-5 m rounds to 0 units.
  const float values[] = {nan, inf, -inf, -1.0f, 0.0f, 13.1072f, 1e-5f, max_m};
  cv::Mat depth(1, 8, CV_32FC1);
  for (int i = 0; i < 8; ++i) depth.at<float>(i) = values[i];
  const cv::Mat u16 = encode_depth(depth);
  for (int i = 0; i < 7; ++i) EXPECT_EQ(u16.at<std::uint16_t>(i), 0) << "value " << values[i];
  EXPECT_EQ(u16.at<std::uint16_t>(7), 65535);  // the largest representable depth is kept
}

TEST(DepthEncoding, DecodeThenEncodeGivesBackEveryValue) {
  cv::Mat u16(256, 256, CV_16UC1);
  for (int i = 0; i < 65536; ++i)
    u16.at<std::uint16_t>(i / 256, i % 256) = static_cast<std::uint16_t>(i);
  const cv::Mat metres = decode_depth(u16);
  ASSERT_EQ(metres.type(), CV_32FC1);
  EXPECT_EQ(metres.at<float>(0, 0), 0.0f);
  EXPECT_FLOAT_EQ(metres.at<float>(19, 136), 5000.0f / 5000.0f);  // 19 * 256 + 136 = 5000
  const cv::Mat again = encode_depth(metres);
  EXPECT_EQ(cv::countNonZero(again != u16), 0);
}

TEST(DepthEncoding, RejectsWrongImageTypeAndScale) {
  EXPECT_THROW((void)encode_depth(cv::Mat(2, 2, CV_16UC1)), std::invalid_argument);
  EXPECT_THROW((void)decode_depth(cv::Mat(2, 2, CV_32FC1)), std::invalid_argument);
  EXPECT_THROW((void)encode_depth(cv::Mat(2, 2, CV_32FC1), 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace semex
