#pragma once
// Depth images as TUM RGB-D stores them: 16-bit unsigned, value = metres * depth_scale,
// 0 = no return. Conversions only; reading and writing the files is image_file.hpp's job.

#include <opencv2/core.hpp>

namespace semex {

// TUM's scale: 5000 units per metre, so 1/5000 m resolution and at most 65535/5000 = 13.1 m.
inline constexpr double kTumDepthScale = 5000.0;

// CV_32FC1 metres -> CV_16UC1, rounded to the nearest unit. NaN, inf, zero and negative
// depths, and depths that do not fit in 16 bits (rounding to more than 65535 units, i.e.
// above 65535 / depth_scale metres), become 0 (no return) rather than a clamped, wrong range.
// Throws std::invalid_argument for another image type or a non-positive scale.
[[nodiscard]] cv::Mat encode_depth(const cv::Mat& depth_m, double depth_scale = kTumDepthScale);

// CV_16UC1 -> CV_32FC1 metres (0 stays 0). Decoding and encoding again gives back the same
// 16-bit values, so a second write/read cycle is lossless. Throws std::invalid_argument for
// another image type or a non-positive scale.
[[nodiscard]] cv::Mat decode_depth(const cv::Mat& depth_u16, double depth_scale = kTumDepthScale);

}  // namespace semex
