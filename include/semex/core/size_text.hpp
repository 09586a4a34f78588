#pragma once
// An image size in messages, "640x480" (width first, as the calibration files write it).

#include <opencv2/core/types.hpp>
#include <string>

namespace semex {

[[nodiscard]] inline std::string size_text(cv::Size size) {
  return std::to_string(size.width) + "x" + std::to_string(size.height);
}

}  // namespace semex
