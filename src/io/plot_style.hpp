#pragma once
// The look shared by our plots (line_plot.cpp, bar_plot.cpp): font, text scales, colours and
// the text helpers. Private to src/io.

#include <opencv2/imgproc.hpp>
#include <string>

#include "semex/io/line_plot.hpp"

namespace semex::plot_style {

inline constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
inline constexpr double kTickScale = 0.45;
inline constexpr double kLabelScale = 0.5;
inline constexpr double kTitleScale = 0.6;
inline constexpr int kGap = 8;

inline const cv::Scalar kWhite(255, 255, 255);
inline const cv::Scalar kBlack(0, 0, 0);
inline const cv::Scalar kGrid(225, 225, 225);
inline const cv::Scalar kTextGrey(110, 110, 110);

[[nodiscard]] inline cv::Scalar to_bgr(const RgbColour& c) {
  return {double(c.b), double(c.g), double(c.r)};
}

[[nodiscard]] inline cv::Size text_size(const std::string& text, double scale) {
  int baseline = 0;
  return cv::getTextSize(text, kFont, scale, 1, &baseline);
}

inline void put_text(cv::Mat& image, const std::string& text, cv::Point bottom_left, double scale,
                     const cv::Scalar& colour = kBlack) {
  cv::putText(image, text, bottom_left, kFont, scale, colour, 1, cv::LINE_AA);
}

}  // namespace semex::plot_style
