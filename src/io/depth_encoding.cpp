#include "semex/io/depth_encoding.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>

namespace semex {
namespace {

void check_scale(double depth_scale) {
  if (!(depth_scale > 0.0) || !std::isfinite(depth_scale)) {
    throw std::invalid_argument("depth scale must be finite and > 0");
  }
}

}  // namespace

cv::Mat encode_depth(const cv::Mat& depth_m, double depth_scale) {
  if (depth_m.type() != CV_32FC1) throw std::invalid_argument("encode_depth expects CV_32FC1");
  check_scale(depth_scale);
  // Everything that rounds to at most 65535 fits. The bound is on the rounded value, not on
  // 65535 / scale metres: the float nearest 13.107 m is slightly above it and must map back
  // to 65535 for decode -> encode to be lossless.
  constexpr double kMaxUnits = std::numeric_limits<std::uint16_t>::max() + 0.5;
  cv::Mat out(depth_m.size(), CV_16UC1);
  for (int v = 0; v < depth_m.rows; ++v) {
    const float* in_row = depth_m.ptr<float>(v);
    auto* out_row = out.ptr<std::uint16_t>(v);
    for (int u = 0; u < depth_m.cols; ++u) {
      // In double, so that decode -> encode gives back the same units (see header).
      const double units = static_cast<double>(in_row[u]) * depth_scale;
      // The negated test also maps NaN to 0; depths too far for 16 bits are no return
      // rather than clamped, since a clamped value would be a wrong, confident range.
      out_row[u] = !(units > 0.0 && units < kMaxUnits)
                       ? std::uint16_t{0}
                       : static_cast<std::uint16_t>(std::lround(units));
    }
  }
  return out;
}

cv::Mat decode_depth(const cv::Mat& depth_u16, double depth_scale) {
  if (depth_u16.type() != CV_16UC1) throw std::invalid_argument("decode_depth expects CV_16UC1");
  check_scale(depth_scale);
  cv::Mat out(depth_u16.size(), CV_32FC1);
  for (int v = 0; v < depth_u16.rows; ++v) {
    const auto* in_row = depth_u16.ptr<std::uint16_t>(v);
    float* out_row = out.ptr<float>(v);
    for (int u = 0; u < depth_u16.cols; ++u) {
      out_row[u] = static_cast<float>(static_cast<double>(in_row[u]) / depth_scale);
    }
  }
  return out;
}

}  // namespace semex
