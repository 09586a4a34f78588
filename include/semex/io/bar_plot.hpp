#pragma once
// Bar charts (histograms of latency bins, counts per category) as PNG, drawn with OpenCV only,
// in the style of line_plot.hpp: one bar per value, equal widths, a y axis from zero with 1-2-5
// ticks and a grid, a label under each bar (thinned out so labels never overlap). For
// reports, not for measurement.

#include <filesystem>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "semex/core/class_colours.hpp"
#include "semex/io/line_plot.hpp"

namespace semex {

struct BarPlotOptions {
  std::string title, x_label, y_label;
  int width = 960, height = 540;  // pixels; at least kMinPlotWidth x kMinPlotHeight
  RgbColour colour = plot_palette(0);
  std::string empty_note = "no data";  // drawn in the data area when there are no bars
};

// Where things land: the data area and y axis (as PlotLayout's), each bar's rectangle in
// image pixels (zero height for a value of 0) and which bars have their label drawn.
struct BarPlotLayout {
  cv::Rect area;
  AxisRange y_axis;
  std::vector<cv::Rect> bars;
  std::vector<bool> labelled;
  bool has_data = false;  // false: no bars (the plot shows empty_note)
};

// The layout render_bar_plot uses. The y axis is nice_axis(0, max value) ([0, 1] when every
// value is 0). Every k-th label is drawn, k the smallest that keeps the widest label within k
// bar slots. Throws std::invalid_argument when labels and values differ in size, a value is
// negative or not finite, or the size is under the minimum or leaves no data area.
[[nodiscard]] BarPlotLayout bar_plot_layout(const std::vector<std::string>& labels,
                                            const std::vector<double>& values,
                                            const BarPlotOptions& options);

// CV_8UC3 (BGR), options.height x options.width, white background. Throws as bar_plot_layout.
[[nodiscard]] cv::Mat render_bar_plot(const std::vector<std::string>& labels,
                                      const std::vector<double>& values,
                                      const BarPlotOptions& options);

// render_bar_plot, written as PNG atomically. Throws IoError naming `png` when it cannot be
// written, std::invalid_argument as bar_plot_layout.
void write_bar_plot(const std::filesystem::path& png, const std::vector<std::string>& labels,
                    const std::vector<double>& values, const BarPlotOptions& options);

}  // namespace semex
