#include "semex/io/line_plot.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "plot_style.hpp"
#include "semex/core/atomic_file.hpp"
#include "semex/core/errors.hpp"
#include "semex/io/image_file.hpp"

namespace semex {
namespace {

using namespace plot_style;  // NOLINT: the shared plot look

constexpr int kLineThickness = 2;
// Sub-pixel drawing: coordinates carry 3 fractional bits, so lines between nearby points of a
// long curve do not snap to whole pixels and look jagged.
constexpr int kShift = 3;
constexpr double kShiftScale = 1 << kShift;
constexpr int kLegendSwatch = 24;

void check_series(const std::vector<PlotSeries>& series) {
  for (std::size_t i = 0; i < series.size(); ++i) {
    const PlotSeries& s = series[i];
    const std::string name = "plot series " + std::to_string(i) + " ('" + s.label + "')";
    if (s.x.size() != s.y.size()) {
      throw std::invalid_argument(name + ": x has " + std::to_string(s.x.size()) +
                                  " values, y has " + std::to_string(s.y.size()));
    }
    const bool no_band = s.y_low.empty() && s.y_high.empty();
    if (!no_band && (s.y_low.size() != s.y.size() || s.y_high.size() != s.y.size())) {
      throw std::invalid_argument(name + ": the band (y_low " + std::to_string(s.y_low.size()) +
                                  ", y_high " + std::to_string(s.y_high.size()) +
                                  " values) must be as long as y (" + std::to_string(s.y.size()) +
                                  ") or empty");
    }
  }
}

void check_options(const PlotOptions& o) {
  if (o.width < kMinPlotWidth || o.height < kMinPlotHeight) {
    throw std::invalid_argument("plot size " + std::to_string(o.width) + "x" +
                                std::to_string(o.height) + " is under the minimum " +
                                std::to_string(kMinPlotWidth) + "x" +
                                std::to_string(kMinPlotHeight));
  }
  if (o.y_min && o.y_max && !(*o.y_min < *o.y_max)) {
    throw std::invalid_argument("plot y_min must be below y_max");
  }
  if ((o.y_min && !std::isfinite(*o.y_min)) || (o.y_max && !std::isfinite(*o.y_max))) {
    throw std::invalid_argument("plot y_min and y_max must be finite");
  }
  if (!(o.band_opacity > 0.0 && o.band_opacity <= 1.0)) {
    throw std::invalid_argument("plot band_opacity must be in (0, 1]");
  }
}

struct DataRange {
  double x_low = std::numeric_limits<double>::infinity();
  double x_high = -std::numeric_limits<double>::infinity();
  double y_low = std::numeric_limits<double>::infinity();
  double y_high = -std::numeric_limits<double>::infinity();
  [[nodiscard]] bool empty() const { return !(x_low <= x_high); }
  void add_x(double x) {
    x_low = std::min(x_low, x);
    x_high = std::max(x_high, x);
  }
  void add_y(double y) {
    if (!std::isfinite(y)) return;
    y_low = std::min(y_low, y);
    y_high = std::max(y_high, y);
  }
};

DataRange data_range(const std::vector<PlotSeries>& series) {
  DataRange r;
  for (const PlotSeries& s : series) {
    const bool band = !s.y_low.empty();
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i])) continue;
      const bool point = std::isfinite(s.y[i]);
      const bool bounds = band && std::isfinite(s.y_low[i]) && std::isfinite(s.y_high[i]);
      if (!point && !bounds) continue;
      r.add_x(s.x[i]);
      if (point) r.add_y(s.y[i]);
      if (bounds) {
        r.add_y(s.y_low[i]);
        r.add_y(s.y_high[i]);
      }
    }
  }
  return r;
}

// A span that is zero (one value) is widened around it, so the axis has a range to divide.
std::pair<double, double> widen_if_flat(double low, double high) {
  if (high > low) return {low, high};
  const double half = std::max(std::abs(low) * 0.1, 0.5);
  return {low - half, high + half};
}

AxisRange y_axis_of(const DataRange& data, const PlotOptions& o) {
  double low = 0.0, high = 1.0;
  if (data.y_low <= data.y_high) {
    low = data.y_low;
    high = data.y_high;
    // A small margin keeps a curve off the frame, but never pushes an axis of non-negative
    // data (coverage, counts) below zero.
    const double margin = 0.02 * (high - low);
    low = (low >= 0.0 && low - margin < 0.0) ? 0.0 : low - margin;
    high = (high <= 0.0 && high + margin > 0.0) ? 0.0 : high + margin;
  }
  if (o.y_min) low = *o.y_min;
  if (o.y_max) high = *o.y_max;
  if (o.y_min && !o.y_max && high <= low) high = low + 1.0;
  if (o.y_max && !o.y_min && low >= high) low = high - 1.0;
  if (o.y_min && o.y_max) {
    AxisRange fixed{low, high, nice_tick_step(high - low), {}};
    fixed.ticks = ticks_between(low, high, fixed.step);
    return fixed;
  }
  AxisRange nice = nice_axis(low, high);
  if (o.y_min) nice.low = low;
  if (o.y_max) nice.high = high;
  nice.ticks = ticks_between(nice.low, nice.high, nice.step);
  return nice;
}

AxisRange x_axis_of(const DataRange& data) {
  double low = 0.0, high = 1.0;
  if (!data.empty()) std::tie(low, high) = widen_if_flat(data.x_low, data.x_high);
  AxisRange axis{low, high, nice_tick_step(high - low), {}};
  axis.ticks = ticks_between(low, high, axis.step);
  return axis;
}

std::string legend_text(const PlotSeries& s) {
  const bool any = std::any_of(s.y.begin(), s.y.end(), [](double v) { return std::isfinite(v); });
  return any ? s.label : s.label + " (no data)";
}

struct Margins {
  int left = 0, right = 0, top = 0, bottom = 0;
};

Margins margins_of(const std::vector<PlotSeries>& series, const PlotOptions& o,
                   const AxisRange& y_axis) {
  Margins m;
  const int tick_height = text_size("0", kTickScale).height;
  const int label_height = text_size("Ag", kLabelScale).height;
  int widest_tick = 0;
  for (double t : y_axis.ticks) {
    widest_tick = std::max(widest_tick, text_size(tick_label(t, y_axis.step), kTickScale).width);
  }
  m.left = kGap + widest_tick + kGap + (o.y_label.empty() ? 0 : label_height + 2 * kGap);
  m.top = o.title.empty() ? 2 * kGap : text_size(o.title, kTitleScale).height + 3 * kGap;
  m.bottom = kGap + tick_height + 2 * kGap + (o.x_label.empty() ? 0 : label_height + 2 * kGap);
  int widest_legend = 0;
  for (const PlotSeries& s : series) {
    if (!s.label.empty()) {
      widest_legend = std::max(widest_legend, text_size(legend_text(s), kLabelScale).width);
    }
  }
  // The legend sits beside the data, so it can never hide a curve; a very long label is
  // clipped rather than allowed to squeeze the data area away.
  m.right = widest_legend == 0
                ? 2 * kGap
                : std::min(2 * kGap + kLegendSwatch + kGap + widest_legend + kGap, o.width / 3);
  return m;
}

// Pixel coordinates relative to the data area, scaled for cv's `shift` drawing. Far-off
// values are clamped so the fixed-point conversion cannot overflow; cv clips the rest.
cv::Point shifted(const cv::Point2d& p, const cv::Rect& area) {
  const double limit = 1e5;
  const double x = std::clamp(p.x - area.x, -limit, limit);
  const double y = std::clamp(p.y - area.y, -limit, limit);
  return {static_cast<int>(std::lround(x * kShiftScale)),
          static_cast<int>(std::lround(y * kShiftScale))};
}

void draw_band(cv::Mat& plot, const PlotLayout& layout, const PlotSeries& s, double opacity) {
  if (s.y_low.empty()) return;
  std::vector<std::vector<cv::Point>> polygons;
  std::vector<cv::Point> upper, lower;
  const auto flush = [&] {
    if (upper.size() >= 2) {
      std::vector<cv::Point> polygon = upper;
      polygon.insert(polygon.end(), lower.rbegin(), lower.rend());
      polygons.push_back(std::move(polygon));
    }
    upper.clear();
    lower.clear();
  };
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    if (!std::isfinite(s.x[i]) || !std::isfinite(s.y_low[i]) || !std::isfinite(s.y_high[i])) {
      flush();
      continue;
    }
    upper.push_back(shifted(layout.to_pixel(s.x[i], s.y_high[i]), layout.area));
    lower.push_back(shifted(layout.to_pixel(s.x[i], s.y_low[i]), layout.area));
  }
  flush();
  if (polygons.empty()) return;
  cv::Mat overlay = plot.clone();
  cv::fillPoly(overlay, polygons, to_bgr(s.colour), cv::LINE_AA, kShift);
  cv::addWeighted(overlay, opacity, plot, 1.0 - opacity, 0.0, plot);
}

void draw_line(cv::Mat& plot, const PlotLayout& layout, const PlotSeries& s) {
  const cv::Scalar colour = to_bgr(s.colour);
  std::vector<cv::Point> run;
  const auto flush = [&] {
    if (run.size() == 1) {
      cv::circle(plot, run.front(), static_cast<int>(2 * kShiftScale), colour, cv::FILLED,
                 cv::LINE_AA, kShift);
    } else if (run.size() > 1) {
      cv::polylines(plot, run, false, colour, kLineThickness, cv::LINE_AA, kShift);
    }
    run.clear();
  };
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) {
      flush();
      continue;
    }
    run.push_back(shifted(layout.to_pixel(s.x[i], s.y[i]), layout.area));
  }
  flush();
}

void draw_axes(cv::Mat& image, const PlotLayout& layout) {
  const cv::Rect& a = layout.area;
  for (double t : layout.x_axis.ticks) {
    const int px = static_cast<int>(std::lround(layout.to_pixel(t, 0.0).x));
    cv::line(image, {px, a.y}, {px, a.y + a.height - 1}, kGrid, 1);
  }
  for (double t : layout.y_axis.ticks) {
    const int py = static_cast<int>(std::lround(layout.to_pixel(0.0, t).y));
    cv::line(image, {a.x, py}, {a.x + a.width - 1, py}, kGrid, 1);
  }
}

void draw_frame_and_ticks(cv::Mat& image, const PlotLayout& layout) {
  const cv::Rect& a = layout.area;
  cv::rectangle(image, {a.x - 1, a.y - 1}, {a.x + a.width, a.y + a.height}, kBlack, 1);
  const int bottom = a.y + a.height;
  for (double t : layout.x_axis.ticks) {
    const int px = static_cast<int>(std::lround(layout.to_pixel(t, 0.0).x));
    cv::line(image, {px, bottom}, {px, bottom + 4}, kBlack, 1);
    const std::string text = tick_label(t, layout.x_axis.step);
    const cv::Size size = text_size(text, kTickScale);
    put_text(image, text, {px - size.width / 2, bottom + kGap + size.height}, kTickScale);
  }
  for (double t : layout.y_axis.ticks) {
    const int py = static_cast<int>(std::lround(layout.to_pixel(0.0, t).y));
    cv::line(image, {a.x - 5, py}, {a.x - 1, py}, kBlack, 1);
    const std::string text = tick_label(t, layout.y_axis.step);
    const cv::Size size = text_size(text, kTickScale);
    put_text(image, text, {a.x - kGap - size.width, py + size.height / 2}, kTickScale);
  }
}

// cv::putText draws horizontally only: the y label is drawn on its own strip, rotated, and
// pasted left of the tick labels.
void draw_y_label(cv::Mat& image, const std::string& label, const cv::Rect& area) {
  if (label.empty()) return;
  const cv::Size size = text_size(label, kLabelScale);
  cv::Mat strip(size.height + 2 * kGap, size.width + 2 * kGap, CV_8UC3, kWhite);
  put_text(strip, label, {kGap, kGap + size.height}, kLabelScale);
  cv::Mat rotated;
  cv::rotate(strip, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
  int top = area.y + area.height / 2 - rotated.rows / 2;
  top = std::clamp(top, 0, std::max(0, image.rows - rotated.rows));
  const int rows = std::min(rotated.rows, image.rows - top);
  const int cols = std::min(rotated.cols, image.cols);
  rotated(cv::Rect(0, 0, cols, rows)).copyTo(image(cv::Rect(0, top, cols, rows)));
}

void draw_labels(cv::Mat& image, const PlotLayout& layout, const PlotOptions& o) {
  const cv::Rect& a = layout.area;
  if (!o.title.empty()) {
    const cv::Size size = text_size(o.title, kTitleScale);
    put_text(image, o.title, {a.x + a.width / 2 - size.width / 2, 2 * kGap + size.height},
             kTitleScale);
  }
  if (!o.x_label.empty()) {
    const cv::Size size = text_size(o.x_label, kLabelScale);
    put_text(image, o.x_label, {a.x + a.width / 2 - size.width / 2, image.rows - kGap - 2},
             kLabelScale);
  }
  draw_y_label(image, o.y_label, a);
  if (!layout.has_data) {
    const std::string note = "no data";
    const cv::Size size = text_size(note, kLabelScale);
    put_text(image, note,
             {a.x + a.width / 2 - size.width / 2, a.y + a.height / 2 + size.height / 2},
             kLabelScale, kTextGrey);
  }
}

void draw_legend(cv::Mat& image, const std::vector<PlotSeries>& series, const cv::Rect& area) {
  const int x = area.x + area.width + 2 * kGap;
  int y = area.y + kGap;
  const int row = text_size("Ag", kLabelScale).height + kGap;
  for (const PlotSeries& s : series) {
    if (s.label.empty()) continue;
    const int middle = y + row / 2;
    cv::line(image, {x, middle}, {x + kLegendSwatch, middle}, to_bgr(s.colour), kLineThickness,
             cv::LINE_AA);
    put_text(image, legend_text(s), {x + kLegendSwatch + kGap, middle + row / 2 - kGap / 2},
             kLabelScale);
    y += row;
  }
}

}  // namespace

RgbColour plot_palette(std::size_t i) {
  // Colour-blind-friendly-ish categorical hues (matplotlib's "tab10").
  static constexpr std::array<RgbColour, 10> kPalette = {{{31, 119, 180},
                                                          {255, 127, 14},
                                                          {44, 160, 44},
                                                          {214, 39, 40},
                                                          {148, 103, 189},
                                                          {140, 86, 75},
                                                          {227, 119, 194},
                                                          {127, 127, 127},
                                                          {188, 189, 34},
                                                          {23, 190, 207}}};
  return kPalette[i % kPalette.size()];
}

double nice_tick_step(double span, int target_intervals) {
  if (!(span > 0.0) || !std::isfinite(span) || target_intervals < 1) {
    throw std::invalid_argument("nice_tick_step needs a finite span > 0 and >= 1 interval");
  }
  const double raw = span / target_intervals;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double fraction = raw / magnitude;  // in [1, 10)
  double nice = 10.0;
  if (fraction < 1.5) {
    nice = 1.0;
  } else if (fraction < 3.0) {
    nice = 2.0;
  } else if (fraction < 7.0) {
    nice = 5.0;
  }
  return nice * magnitude;
}

std::vector<double> ticks_between(double low, double high, double step) {
  std::vector<double> ticks;
  if (!(step > 0.0) || !(low <= high)) return ticks;
  const double first = std::ceil(low / step - 1e-9);
  const double last = std::floor(high / step + 1e-9);
  for (double k = first; k <= last; k += 1.0) {
    const double value = k * step;
    ticks.push_back(std::abs(value) < step * 1e-9 ? 0.0 : value);  // no "-0"
  }
  return ticks;
}

AxisRange nice_axis(double low, double high, int target_intervals) {
  if (!std::isfinite(low) || !std::isfinite(high) || low > high) {
    throw std::invalid_argument("nice_axis needs finite low <= high");
  }
  std::tie(low, high) = widen_if_flat(low, high);
  AxisRange axis;
  axis.step = nice_tick_step(high - low, target_intervals);
  axis.low = std::floor(low / axis.step + 1e-9) * axis.step;
  axis.high = std::ceil(high / axis.step - 1e-9) * axis.step;
  axis.ticks = ticks_between(axis.low, axis.high, axis.step);
  return axis;
}

std::string tick_label(double value, double step) {
  std::array<char, 64> buf{};
  const double magnitude = std::max(std::abs(value), step);
  std::to_chars_result result{};
  if (magnitude >= 1e7 || step < 1e-6) {
    result =
        std::to_chars(buf.data(), buf.data() + buf.size(), value, std::chars_format::scientific, 2);
  } else {
    const int decimals = std::max(0, -static_cast<int>(std::floor(std::log10(step) + 1e-9)));
    result = std::to_chars(buf.data(), buf.data() + buf.size(), value, std::chars_format::fixed,
                           decimals);
  }
  return result.ec == std::errc() ? std::string(buf.data(), result.ptr) : std::string("?");
}

cv::Point2d PlotLayout::to_pixel(double x, double y) const {
  const double fx = (x - x_axis.low) / (x_axis.high - x_axis.low);
  const double fy = (y - y_axis.low) / (y_axis.high - y_axis.low);
  return {area.x + fx * (area.width - 1), area.y + (1.0 - fy) * (area.height - 1)};
}

PlotLayout line_plot_layout(const std::vector<PlotSeries>& series, const PlotOptions& options) {
  check_series(series);
  check_options(options);
  const DataRange data = data_range(series);
  PlotLayout layout;
  layout.has_data = !data.empty();
  layout.x_axis = x_axis_of(data);
  layout.y_axis = y_axis_of(data, options);
  const Margins m = margins_of(series, options, layout.y_axis);
  layout.area =
      cv::Rect(m.left, m.top, options.width - m.left - m.right, options.height - m.top - m.bottom);
  if (layout.area.width < 20 || layout.area.height < 20) {
    throw std::invalid_argument("plot of " + std::to_string(options.width) + "x" +
                                std::to_string(options.height) +
                                " leaves no room for the data beside its labels and legend");
  }
  return layout;
}

cv::Mat render_line_plot(const std::vector<PlotSeries>& series, const PlotOptions& options) {
  const PlotLayout layout = line_plot_layout(series, options);
  cv::Mat image(options.height, options.width, CV_8UC3, kWhite);
  draw_axes(image, layout);
  // Drawing into the data area's view clips every curve and band to the axes for free.
  cv::Mat plot = image(layout.area);
  for (const PlotSeries& s : series) draw_band(plot, layout, s, options.band_opacity);
  for (const PlotSeries& s : series) draw_line(plot, layout, s);
  draw_frame_and_ticks(image, layout);
  draw_labels(image, layout, options);
  draw_legend(image, series, layout.area);
  return image;
}

void write_line_plot(const std::filesystem::path& png, const std::vector<PlotSeries>& series,
                     const PlotOptions& options) {
  write_png_atomically(png, render_line_plot(series, options));
}

}  // namespace semex
