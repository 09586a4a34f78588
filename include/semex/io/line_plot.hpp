#pragma once
// Line plots of per-iteration curves (coverage, entropy, ...) as PNG, drawn with OpenCV only
// (no plotting library on the target): axes with 1-2-5 ticks, grid, legend, and an optional
// shaded band per series (e.g. min..max over seeds) under its line. For reports, not for
// measurement: the numbers behind a plot are written as CSV beside it.

#include <cstddef>
#include <filesystem>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "semex/core/class_colours.hpp"

namespace semex {

struct PlotSeries {
  std::string label;  // legend text; an empty label has no legend entry
  std::vector<double> x, y;
  // Optional shaded band, same size as y, or both empty. Non-finite bounds break the band.
  std::vector<double> y_low, y_high;
  RgbColour colour;  // RGB, as the class colours
};

struct PlotOptions {
  std::string title, x_label, y_label;
  int width = 960, height = 540;  // pixels; at least kMinPlotWidth x kMinPlotHeight
  // Default: the data's range with a small margin, widened to whole tick steps.
  std::optional<double> y_min, y_max;
  double band_opacity = 0.25;  // (0, 1]
};

inline constexpr int kMinPlotWidth = 200;
inline constexpr int kMinPlotHeight = 150;

// The default colour of series i when it has no class colour: ten distinct hues, repeating.
[[nodiscard]] RgbColour plot_palette(std::size_t i);

// The tick step for an axis spanning `span` (> 0) with about `target_intervals` intervals:
// 1, 2 or 5 times a power of ten, rounded to the nearest (Heckbert's "nice numbers"), so the
// axis gets between about 3 and 7 intervals. E.g. 0.93 -> 0.2, 2000 -> 500, 7 -> 1.
[[nodiscard]] double nice_tick_step(double span, int target_intervals = 5);

// The multiples of `step` inside [low, high] (with a tolerance of 1e-9 steps, so rounding
// never loses the end ticks), in increasing order.
[[nodiscard]] std::vector<double> ticks_between(double low, double high, double step);

struct AxisRange {
  double low = 0.0, high = 1.0, step = 0.2;
  std::vector<double> ticks;
};

// [low, high] widened outwards to whole multiples of its nice step, with the ticks: the
// default y axis. E.g. [0, 0.93] -> [0, 1] with ticks 0, 0.2, ..., 1.0. A zero span is first
// widened around its value (by 10 % of it, at least 0.5 each way).
[[nodiscard]] AxisRange nice_axis(double low, double high, int target_intervals = 5);

// The text of tick value `value` on an axis with step `step`: as many decimals as the step
// needs ("0.2", "500", "0.05"), scientific for very large or small magnitudes.
[[nodiscard]] std::string tick_label(double value, double step);

// Where things land in a plot: the data area in image pixels and the axis ranges it shows.
struct PlotLayout {
  cv::Rect area;  // the data area (inside the frame)
  AxisRange x_axis, y_axis;
  bool has_data = false;  // false: no finite point in any series (the plot says so)

  // The pixel of data point (x, y); outside `area` when the point is outside the ranges.
  [[nodiscard]] cv::Point2d to_pixel(double x, double y) const;
};

// The layout render_line_plot uses for these inputs. The x axis spans the data exactly (runs
// start at iteration 0 and end where they end); the y axis is nice_axis of the data (points
// and bands) with a 2 % margin that does not cross zero, unless y_min / y_max fix it.
// Throws std::invalid_argument on bad input (see render_line_plot).
[[nodiscard]] PlotLayout line_plot_layout(const std::vector<PlotSeries>& series,
                                          const PlotOptions& options);

// CV_8UC3 (BGR), options.height x options.width, white background. Non-finite x or y break
// a series' line (a gap); an isolated finite point is drawn as a dot. No finite data at all
// gives empty axes with a "no data" note. Throws std::invalid_argument when a series' x and
// y (or band and y) sizes differ, for a size under the minimum, y_min >= y_max, or an
// opacity outside (0, 1].
[[nodiscard]] cv::Mat render_line_plot(const std::vector<PlotSeries>& series,
                                       const PlotOptions& options);

// render_line_plot, written as PNG atomically. Throws IoError naming `png` when it cannot be
// written, std::invalid_argument as render_line_plot.
void write_line_plot(const std::filesystem::path& png, const std::vector<PlotSeries>& series,
                     const PlotOptions& options);

}  // namespace semex
