// Line plots: 1-2-5 tick steps and axis ranges with hand-computed values, tick labels, the
// layout's data-to-pixel mapping, a series' colour where its points are (and not in a NaN
// gap), bands, empty and all-NaN data, bad input, the PNG file.

#include "semex/io/line_plot.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>

#include "semex/core/errors.hpp"
#include "support/temp_dir.hpp"

namespace semex {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
const RgbColour kRed{220, 20, 20};
const RgbColour kBlue{20, 20, 220};

cv::Vec3b bgr(const RgbColour& c) { return {c.b, c.g, c.r}; }

// Whether some pixel within `radius` of `at` is within `tolerance` (per channel) of `colour`.
// Anti-aliased lines blend at their edges, so the test looks for the line's core nearby.
bool colour_near(const cv::Mat& image, cv::Point2d at, RgbColour colour, int radius = 2,
                 int tolerance = 40) {
  const cv::Vec3b want = bgr(colour);
  const int cx = static_cast<int>(std::lround(at.x));
  const int cy = static_cast<int>(std::lround(at.y));
  for (int y = cy - radius; y <= cy + radius; ++y) {
    for (int x = cx - radius; x <= cx + radius; ++x) {
      if (x < 0 || y < 0 || x >= image.cols || y >= image.rows) continue;
      const cv::Vec3b got = image.at<cv::Vec3b>(y, x);
      bool close = true;
      for (int c = 0; c < 3; ++c)
        close = close && std::abs(int(got[c]) - int(want[c])) <= tolerance;
      if (close) return true;
    }
  }
  return false;
}

// Pixels of the data area within `tolerance` of `colour`.
int count_colour_in(const cv::Mat& image, const cv::Rect& area, RgbColour colour,
                    int tolerance = 40) {
  const cv::Vec3b want = bgr(colour);
  int n = 0;
  for (int y = area.y; y < area.y + area.height; ++y) {
    for (int x = area.x; x < area.x + area.width; ++x) {
      const cv::Vec3b got = image.at<cv::Vec3b>(y, x);
      bool close = true;
      for (int c = 0; c < 3; ++c)
        close = close && std::abs(int(got[c]) - int(want[c])) <= tolerance;
      n += close;
    }
  }
  return n;
}

PlotSeries line(std::vector<double> x, std::vector<double> y, RgbColour colour,
                std::string label = "s") {
  PlotSeries s;
  s.label = std::move(label);
  s.x = std::move(x);
  s.y = std::move(y);
  s.colour = colour;
  return s;
}

std::vector<double> iota(int n) {
  std::vector<double> v(n);
  for (int i = 0; i < n; ++i) v[i] = i;
  return v;
}

// -- ticks ------------------------------------------------------------------------------------

TEST(NiceTicks, StepIsOneTwoOrFiveTimesAPowerOfTen) {
  // span / 5 = raw step; its leading digits round to 1 (< 1.5), 2 (< 3), 5 (< 7), else 10.
  EXPECT_DOUBLE_EQ(nice_tick_step(0.93), 0.2);   // raw 0.186 -> 2 x 0.1
  EXPECT_DOUBLE_EQ(nice_tick_step(2000), 500);   // raw 400 -> 5 x 100
  EXPECT_DOUBLE_EQ(nice_tick_step(7), 1);        // raw 1.4 -> 1
  EXPECT_DOUBLE_EQ(nice_tick_step(4.0), 1);      // raw 0.8 -> 10 x 0.1
  EXPECT_DOUBLE_EQ(nice_tick_step(1234), 200);   // raw 246.8 -> 2 x 100
  EXPECT_DOUBLE_EQ(nice_tick_step(0.05), 0.01);  // raw 0.01 -> 1 x 0.01
  EXPECT_DOUBLE_EQ(nice_tick_step(100, 10), 10);
  EXPECT_THROW((void)nice_tick_step(0.0), std::invalid_argument);
  EXPECT_THROW((void)nice_tick_step(kNan), std::invalid_argument);
}

TEST(NiceTicks, AxisWidensToWholeStepsAroundTheData) {
  const AxisRange a = nice_axis(0.0, 0.93);
  EXPECT_DOUBLE_EQ(a.low, 0.0);
  EXPECT_NEAR(a.high, 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(a.step, 0.2);
  const std::vector<double> want = {0.0, 0.2, 0.4, 0.6, 0.8, 1.0};
  ASSERT_EQ(a.ticks.size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) EXPECT_NEAR(a.ticks[i], want[i], 1e-12) << i;

  // [-3.2, 41]: span 44.2, raw 8.84 -> 10: [-10, 50].
  const AxisRange b = nice_axis(-3.2, 41.0);
  EXPECT_DOUBLE_EQ(b.step, 10.0);
  EXPECT_DOUBLE_EQ(b.low, -10.0);
  EXPECT_DOUBLE_EQ(b.high, 50.0);
  EXPECT_EQ(b.ticks.size(), 7u);
  EXPECT_EQ(b.ticks[1], 0.0);
  EXPECT_FALSE(std::signbit(b.ticks[1]));  // "0", never "-0"
}

TEST(NiceTicks, FlatDataGetsARangeAroundItsValue) {
  const AxisRange zero = nice_axis(0.0, 0.0);  // +-0.5 -> step 0.2
  EXPECT_LT(zero.low, 0.0);
  EXPECT_GT(zero.high, 0.0);
  const AxisRange big = nice_axis(1000.0, 1000.0);  // +-100 -> step 50
  EXPECT_DOUBLE_EQ(big.step, 50.0);
  EXPECT_DOUBLE_EQ(big.low, 900.0);
  EXPECT_DOUBLE_EQ(big.high, 1100.0);
}

TEST(NiceTicks, TicksBetweenKeepTheEndsDespiteRounding) {
  const std::vector<double> t = ticks_between(0.1, 0.7, 0.1);  // 0.7 / 0.1 = 6.9999999999
  ASSERT_EQ(t.size(), 7u);
  EXPECT_NEAR(t.front(), 0.1, 1e-12);
  EXPECT_NEAR(t.back(), 0.7, 1e-12);
  EXPECT_EQ(ticks_between(0.05, 0.15, 0.2).size(), 0u);
}

TEST(NiceTicks, LabelsCarryTheDecimalsTheStepNeeds) {
  EXPECT_EQ(tick_label(0.6000000000000001, 0.2), "0.6");
  EXPECT_EQ(tick_label(1500, 500), "1500");
  EXPECT_EQ(tick_label(0.05, 0.01), "0.05");
  EXPECT_EQ(tick_label(-10, 10), "-10");
  EXPECT_EQ(tick_label(2e8, 5e7), "2.00e+08");
}

TEST(PlotPalette, GivesDistinctColoursThatRepeatAfterTen) {
  for (std::size_t i = 0; i < 10; ++i) {
    for (std::size_t j = i + 1; j < 10; ++j) EXPECT_FALSE(plot_palette(i) == plot_palette(j));
  }
  EXPECT_EQ(plot_palette(3), plot_palette(13));
}

// -- rendering --------------------------------------------------------------------------------

TEST(LinePlot, HasTheRequestedSizeAndType) {
  PlotOptions options;
  options.width = 640;
  options.height = 360;
  options.title = "coverage";
  options.x_label = "iteration";
  options.y_label = "fraction";
  const cv::Mat image = render_line_plot({line({0, 1, 2}, {0.1, 0.5, 0.3}, kRed)}, options);
  EXPECT_EQ(image.cols, 640);
  EXPECT_EQ(image.rows, 360);
  EXPECT_EQ(image.type(), CV_8UC3);
}

TEST(LinePlot, LayoutMapsTheAxisRangeOntoTheDataArea) {
  PlotOptions options;
  options.y_min = 0.0;
  options.y_max = 1.0;
  const PlotLayout layout =
      line_plot_layout({line(iota(11), std::vector<double>(11, 0.5), kRed)}, options);
  EXPECT_TRUE(layout.has_data);
  EXPECT_DOUBLE_EQ(layout.x_axis.low, 0.0);  // x spans the data exactly
  EXPECT_DOUBLE_EQ(layout.x_axis.high, 10.0);
  EXPECT_DOUBLE_EQ(layout.y_axis.low, 0.0);
  EXPECT_DOUBLE_EQ(layout.y_axis.high, 1.0);
  const cv::Rect& a = layout.area;
  EXPECT_GT(a.x, 0);
  EXPECT_LT(a.x + a.width, options.width);
  EXPECT_DOUBLE_EQ(layout.to_pixel(0, 0).x, a.x);
  EXPECT_DOUBLE_EQ(layout.to_pixel(0, 0).y, a.y + a.height - 1);  // y grows upwards
  EXPECT_DOUBLE_EQ(layout.to_pixel(10, 1).x, a.x + a.width - 1);
  EXPECT_DOUBLE_EQ(layout.to_pixel(10, 1).y, a.y);
}

TEST(LinePlot, DefaultYAxisHoldsTheDataWithoutGoingBelowZeroForCounts) {
  const PlotLayout layout = line_plot_layout({line({0, 1, 2}, {0.0, 0.4, 0.93}, kRed)}, {});
  EXPECT_DOUBLE_EQ(layout.y_axis.low, 0.0);
  EXPECT_NEAR(layout.y_axis.high, 1.0, 1e-12);
}

TEST(LinePlot, DrawsEachSeriesWhereItsPointsAre) {
  PlotOptions options;
  options.y_min = 0.0;
  options.y_max = 1.0;
  const std::vector<PlotSeries> series = {
      line(iota(11), std::vector<double>(11, 0.8), kRed, "high"),
      line(iota(11), std::vector<double>(11, 0.2), kBlue, "low")};
  const cv::Mat image = render_line_plot(series, options);
  const PlotLayout layout = line_plot_layout(series, options);
  for (double x : {1.0, 5.0, 9.0}) {
    EXPECT_TRUE(colour_near(image, layout.to_pixel(x, 0.8), kRed)) << x;
    EXPECT_TRUE(colour_near(image, layout.to_pixel(x, 0.2), kBlue)) << x;
    EXPECT_FALSE(colour_near(image, layout.to_pixel(x, 0.5), kRed, 6)) << x;
    EXPECT_FALSE(colour_near(image, layout.to_pixel(x, 0.5), kBlue, 6)) << x;
  }
  // A horizontal line across the area: about one area width of core pixels per series.
  EXPECT_GT(count_colour_in(image, layout.area, kRed), layout.area.width / 2);
}

TEST(LinePlot, NanPointsBreakTheLine) {
  PlotOptions options;
  options.y_min = 0.0;
  options.y_max = 1.0;
  std::vector<double> y(21, 0.5);
  for (int i = 8; i <= 12; ++i) y[i] = kNan;  // gap over x in (7, 13)
  const std::vector<PlotSeries> series = {line(iota(21), y, kRed)};
  const cv::Mat image = render_line_plot(series, options);
  const PlotLayout layout = line_plot_layout(series, options);
  EXPECT_TRUE(colour_near(image, layout.to_pixel(4, 0.5), kRed));
  EXPECT_TRUE(colour_near(image, layout.to_pixel(16, 0.5), kRed));
  EXPECT_FALSE(colour_near(image, layout.to_pixel(9, 0.5), kRed, 4));
  EXPECT_FALSE(colour_near(image, layout.to_pixel(10, 0.5), kRed, 4));
  EXPECT_FALSE(colour_near(image, layout.to_pixel(11, 0.5), kRed, 4));
}

TEST(LinePlot, AnIsolatedPointIsADot) {
  PlotOptions options;
  options.y_min = 0.0;
  options.y_max = 1.0;
  const std::vector<PlotSeries> series = {
      line({0, 1, 2, 3, 4}, {kNan, kNan, 0.5, kNan, 0.1}, kRed)};
  const cv::Mat image = render_line_plot(series, options);
  const PlotLayout layout = line_plot_layout(series, options);
  EXPECT_TRUE(colour_near(image, layout.to_pixel(2, 0.5), kRed));
}

TEST(LinePlot, BandIsShadedLighterUnderTheLine) {
  PlotOptions options;
  options.y_min = 0.0;
  options.y_max = 1.0;
  PlotSeries s = line(iota(11), std::vector<double>(11, 0.5), kBlue);
  s.y_low.assign(11, 0.3);
  s.y_high.assign(11, 0.7);
  const cv::Mat image = render_line_plot({s}, options);
  const PlotLayout layout = line_plot_layout({s}, options);
  const cv::Point2d inside = layout.to_pixel(5, 0.55);  // off the grid lines
  const cv::Vec3b band =
      image.at<cv::Vec3b>(int(std::lround(inside.y)), int(std::lround(inside.x)));
  // 25 % blue over white: (255 - 0.25 * (255 - 220), ..., ...) in BGR = (246, 196, 196).
  EXPECT_NEAR(band[0], 246, 3);
  EXPECT_NEAR(band[1], 196, 3);
  EXPECT_NEAR(band[2], 196, 3);
  const cv::Point2d outside = layout.to_pixel(5, 0.85);
  const cv::Vec3b white =
      image.at<cv::Vec3b>(int(std::lround(outside.y)), int(std::lround(outside.x)));
  EXPECT_EQ(white, cv::Vec3b(255, 255, 255));
  EXPECT_TRUE(colour_near(image, layout.to_pixel(5, 0.5), kBlue));
}

TEST(LinePlot, EmptyOrAllNanDataGivesEmptyAxes) {
  PlotOptions options;
  for (const std::vector<PlotSeries>& series :
       {std::vector<PlotSeries>{}, std::vector<PlotSeries>{line({}, {}, kRed)},
        std::vector<PlotSeries>{line({0, 1, 2}, {kNan, kNan, kNan}, kRed, "nothing")}}) {
    const PlotLayout layout = line_plot_layout(series, options);
    EXPECT_FALSE(layout.has_data);
    const cv::Mat image = render_line_plot(series, options);
    EXPECT_EQ(image.size(), cv::Size(options.width, options.height));
    EXPECT_EQ(count_colour_in(image, layout.area, kRed, 10), 0);
    // The note "no data" is drawn in grey inside the area.
    EXPECT_GT(count_colour_in(image, layout.area, {110, 110, 110}, 30), 0);
  }
}

TEST(LinePlot, RejectsMismatchedSizesAndBadOptions) {
  EXPECT_THROW((void)render_line_plot({line({0, 1, 2}, {0, 1}, kRed)}, {}), std::invalid_argument);
  PlotSeries band = line({0, 1}, {0, 1}, kRed);
  band.y_low = {0, 0};  // y_high missing
  EXPECT_THROW((void)render_line_plot({band}, {}), std::invalid_argument);
  PlotOptions tiny;
  tiny.width = 50;
  EXPECT_THROW((void)render_line_plot({}, tiny), std::invalid_argument);
  PlotOptions inverted;
  inverted.y_min = 1.0;
  inverted.y_max = 0.0;
  EXPECT_THROW((void)render_line_plot({}, inverted), std::invalid_argument);
  try {
    (void)render_line_plot({line({0}, {}, kRed, "vessel")}, {});
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("vessel"), std::string::npos) << e.what();
  }
}

TEST(LinePlot, WritesAPngAndNamesTheFileOnFailure) {
  const test::TempDir dir;
  const auto png = dir.path() / "coverage.png";
  PlotOptions options;
  options.width = 400;
  options.height = 300;
  write_line_plot(png, {line({0, 1, 2}, {0.1, 0.5, 0.3}, kRed)}, options);
  const cv::Mat read = cv::imread(png.string(), cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(read.empty());
  EXPECT_EQ(read.size(), cv::Size(400, 300));
  EXPECT_EQ(read.type(), CV_8UC3);

  const auto missing = dir.path() / "no_such_dir" / "plot.png";
  try {
    write_line_plot(missing, {}, options);
    FAIL() << "no exception";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(missing.string()), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(missing));
}

}  // namespace
}  // namespace semex
