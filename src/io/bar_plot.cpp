#include "semex/io/bar_plot.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "plot_style.hpp"
#include "semex/io/image_file.hpp"

namespace semex {
namespace {

using namespace plot_style;  // NOLINT: the shared plot look

constexpr double kBarFill = 0.8;  // of a bar's slot; the rest is the gap between bars

void check_input(const std::vector<std::string>& labels, const std::vector<double>& values,
                 const BarPlotOptions& o) {
  if (labels.size() != values.size()) {
    throw std::invalid_argument("bar plot: " + std::to_string(labels.size()) + " labels for " +
                                std::to_string(values.size()) + " values");
  }
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i]) || values[i] < 0.0) {
      throw std::invalid_argument("bar plot: value " + std::to_string(i) + " ('" + labels[i] +
                                  "') must be finite and >= 0");
    }
  }
  if (o.width < kMinPlotWidth || o.height < kMinPlotHeight) {
    throw std::invalid_argument("plot size " + std::to_string(o.width) + "x" +
                                std::to_string(o.height) + " is under the minimum " +
                                std::to_string(kMinPlotWidth) + "x" +
                                std::to_string(kMinPlotHeight));
  }
}

int y_of(const BarPlotLayout& layout, double value) {
  const double f = (value - layout.y_axis.low) / (layout.y_axis.high - layout.y_axis.low);
  return layout.area.y + static_cast<int>(std::lround((1.0 - f) * (layout.area.height - 1)));
}

}  // namespace

BarPlotLayout bar_plot_layout(const std::vector<std::string>& labels,
                              const std::vector<double>& values, const BarPlotOptions& options) {
  check_input(labels, values, options);
  BarPlotLayout layout;
  layout.has_data = !values.empty();
  const double top = values.empty() ? 0.0 : *std::max_element(values.begin(), values.end());
  layout.y_axis = nice_axis(0.0, top > 0.0 ? top : 1.0);

  const int tick_height = text_size("0", kTickScale).height;
  const int label_height = text_size("Ag", kLabelScale).height;
  int widest_tick = 0;
  for (double t : layout.y_axis.ticks) {
    widest_tick =
        std::max(widest_tick, text_size(tick_label(t, layout.y_axis.step), kTickScale).width);
  }
  const int left =
      kGap + widest_tick + kGap + (options.y_label.empty() ? 0 : label_height + 2 * kGap);
  const int top_margin =
      options.title.empty() ? 2 * kGap : text_size(options.title, kTitleScale).height + 3 * kGap;
  const int bottom =
      kGap + tick_height + 2 * kGap + (options.x_label.empty() ? 0 : label_height + 2 * kGap);
  const int right = 2 * kGap;
  layout.area = cv::Rect(left, top_margin, options.width - left - right,
                         options.height - top_margin - bottom);
  if (layout.area.width < 20 || layout.area.height < 20) {
    throw std::invalid_argument("bar plot of " + std::to_string(options.width) + "x" +
                                std::to_string(options.height) +
                                " leaves no room for the data beside its labels");
  }
  if (values.empty()) return layout;

  const double slot = static_cast<double>(layout.area.width) / static_cast<double>(values.size());
  const int baseline = y_of(layout, 0.0);
  int widest_label = 0;
  for (const std::string& l : labels) {
    widest_label = std::max(widest_label, text_size(l, kTickScale).width);
  }
  const auto every =
      std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil((widest_label + kGap) / slot)));
  for (std::size_t i = 0; i < values.size(); ++i) {
    const double x0 = layout.area.x + (static_cast<double>(i) + 0.5 * (1.0 - kBarFill)) * slot;
    const int left_px = static_cast<int>(std::lround(x0));
    const int width_px = std::max(1, static_cast<int>(std::lround(x0 + kBarFill * slot)) - left_px);
    const int top_px = y_of(layout, values[i]);
    layout.bars.emplace_back(left_px, top_px, width_px, baseline - top_px + 1);
    if (values[i] == 0.0) layout.bars.back().height = 0;
    layout.labelled.push_back(i % every == 0);
  }
  return layout;
}

cv::Mat render_bar_plot(const std::vector<std::string>& labels, const std::vector<double>& values,
                        const BarPlotOptions& options) {
  const BarPlotLayout layout = bar_plot_layout(labels, values, options);
  cv::Mat image(options.height, options.width, CV_8UC3, kWhite);
  const cv::Rect& a = layout.area;
  for (double t : layout.y_axis.ticks) {
    const int py = y_of(layout, t);
    cv::line(image, {a.x, py}, {a.x + a.width - 1, py}, kGrid, 1);
  }
  for (const cv::Rect& bar : layout.bars) {
    if (bar.height > 0) cv::rectangle(image, bar, to_bgr(options.colour), cv::FILLED);
  }
  cv::rectangle(image, {a.x - 1, a.y - 1}, {a.x + a.width, a.y + a.height}, kBlack, 1);
  for (double t : layout.y_axis.ticks) {
    const int py = y_of(layout, t);
    cv::line(image, {a.x - 5, py}, {a.x - 1, py}, kBlack, 1);
    const std::string text = tick_label(t, layout.y_axis.step);
    const cv::Size size = text_size(text, kTickScale);
    put_text(image, text, {a.x - kGap - size.width, py + size.height / 2}, kTickScale);
  }
  const int bottom = a.y + a.height;
  for (std::size_t i = 0; i < layout.bars.size(); ++i) {
    if (!layout.labelled[i]) continue;
    const cv::Rect& bar = layout.bars[i];
    const int cx = bar.x + bar.width / 2;
    cv::line(image, {cx, bottom}, {cx, bottom + 4}, kBlack, 1);
    const cv::Size size = text_size(labels[i], kTickScale);
    put_text(image, labels[i], {cx - size.width / 2, bottom + kGap + size.height}, kTickScale);
  }
  if (!options.title.empty()) {
    const cv::Size size = text_size(options.title, kTitleScale);
    put_text(image, options.title, {a.x + a.width / 2 - size.width / 2, 2 * kGap + size.height},
             kTitleScale);
  }
  if (!options.x_label.empty()) {
    const cv::Size size = text_size(options.x_label, kLabelScale);
    put_text(image, options.x_label, {a.x + a.width / 2 - size.width / 2, image.rows - kGap - 2},
             kLabelScale);
  }
  if (!options.y_label.empty()) {
    // putText draws horizontally only: the label is drawn on a strip, rotated and pasted.
    const cv::Size size = text_size(options.y_label, kLabelScale);
    cv::Mat strip(size.height + 2 * kGap, size.width + 2 * kGap, CV_8UC3, kWhite);
    put_text(strip, options.y_label, {kGap, kGap + size.height}, kLabelScale);
    cv::Mat rotated;
    cv::rotate(strip, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
    const int y0 = std::clamp(a.y + a.height / 2 - rotated.rows / 2, 0,
                              std::max(0, image.rows - rotated.rows));
    const int rows = std::min(rotated.rows, image.rows - y0);
    const int cols = std::min(rotated.cols, image.cols);
    rotated(cv::Rect(0, 0, cols, rows)).copyTo(image(cv::Rect(0, y0, cols, rows)));
  }
  if (!layout.has_data) {
    const cv::Size size = text_size(options.empty_note, kLabelScale);
    put_text(image, options.empty_note,
             {a.x + a.width / 2 - size.width / 2, a.y + a.height / 2 + size.height / 2},
             kLabelScale, kTextGrey);
  }
  return image;
}

void write_bar_plot(const std::filesystem::path& png, const std::vector<std::string>& labels,
                    const std::vector<double>& values, const BarPlotOptions& options) {
  write_png_atomically(png, render_bar_plot(labels, values, options));
}

}  // namespace semex
