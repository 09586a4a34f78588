// Bar plots: bar heights proportional to the values on a y axis from zero, bars drawn in
// their colour, label thinning, empty input, bad input, the PNG file.

#include "semex/io/bar_plot.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <stdexcept>
#include <string>

#include "support/temp_dir.hpp"

namespace semex {
namespace {

const RgbColour kGreen{20, 180, 20};

BarPlotOptions options() {
  BarPlotOptions o;
  o.width = 640;
  o.height = 400;
  o.title = "t";
  o.x_label = "x";
  o.y_label = "y";
  o.colour = kGreen;
  return o;
}

bool is_colour(const cv::Mat& image, cv::Point p, RgbColour c) {
  const cv::Vec3b v = image.at<cv::Vec3b>(p);
  return v == cv::Vec3b(c.b, c.g, c.r);
}

int count_colour(const cv::Mat& image, const cv::Rect& area, RgbColour c) {
  int n = 0;
  for (int y = area.y; y < area.y + area.height; ++y) {
    for (int x = area.x; x < area.x + area.width; ++x) n += is_colour(image, {x, y}, c);
  }
  return n;
}

TEST(BarPlotTest, BarHeightsAreProportionalOnAnAxisFromZero) {
  const BarPlotLayout layout = bar_plot_layout({"a", "b", "c", "d"}, {10, 5, 0, 2.5}, options());
  ASSERT_TRUE(layout.has_data);
  EXPECT_DOUBLE_EQ(layout.y_axis.low, 0.0);
  EXPECT_DOUBLE_EQ(layout.y_axis.high, 10.0);
  ASSERT_EQ(layout.bars.size(), 4u);
  const int full = layout.area.height;  // the value 10 spans the whole data area
  EXPECT_EQ(layout.bars[0].height, full);
  EXPECT_NEAR(layout.bars[1].height, full / 2.0, 1.0);
  EXPECT_EQ(layout.bars[2].height, 0);
  EXPECT_NEAR(layout.bars[3].height, full / 4.0, 1.0);
  // Equal widths, left to right, inside the data area, all resting on the baseline.
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(layout.bars[i].width, layout.bars[0].width, 1) << i;
    EXPECT_GE(layout.bars[i].x, layout.area.x);
    EXPECT_LE(layout.bars[i].x + layout.bars[i].width, layout.area.x + layout.area.width);
    if (i > 0) {
      EXPECT_GT(layout.bars[i].x, layout.bars[i - 1].x + layout.bars[i - 1].width);
    }
    if (layout.bars[i].height > 0) {
      EXPECT_EQ(layout.bars[i].y + layout.bars[i].height, layout.area.y + layout.area.height);
    }
    EXPECT_TRUE(layout.labelled[i]);  // four short labels fit
  }
}

TEST(BarPlotTest, BarsAreDrawnInTheirColourAndNothingElseIs) {
  const std::vector<std::string> labels = {"a", "b", "c"};
  const std::vector<double> values = {4, 1, 0};
  const cv::Mat image = render_bar_plot(labels, values, options());
  ASSERT_EQ(image.rows, 400);
  ASSERT_EQ(image.cols, 640);
  ASSERT_EQ(image.type(), CV_8UC3);
  const BarPlotLayout layout = bar_plot_layout(labels, values, options());
  const cv::Rect& tall = layout.bars[0];
  const cv::Rect& short_bar = layout.bars[1];
  EXPECT_TRUE(is_colour(image, {tall.x + tall.width / 2, tall.y + tall.height / 2}, kGreen));
  EXPECT_TRUE(is_colour(image, {short_bar.x + short_bar.width / 2, short_bar.y + 2}, kGreen));
  // Above the short bar is background, as is the slot of the zero bar.
  EXPECT_FALSE(is_colour(image, {short_bar.x + short_bar.width / 2, short_bar.y - 10}, kGreen));
  const int bar_pixels = tall.area() + short_bar.area();
  EXPECT_EQ(count_colour(image, layout.area, kGreen), bar_pixels);
}

TEST(BarPlotTest, ManyBarsThinTheirLabels) {
  std::vector<std::string> labels;
  std::vector<double> values;
  for (int i = 0; i < 120; ++i) {
    labels.push_back(std::to_string(1000 + i));
    values.push_back(i);
  }
  const BarPlotLayout layout = bar_plot_layout(labels, values, options());
  ASSERT_EQ(layout.labelled.size(), 120u);
  EXPECT_TRUE(layout.labelled[0]);
  std::size_t step = 1;
  while (!layout.labelled[step]) ++step;
  EXPECT_GT(step, 1u);
  // Labels at 0, step, 2 step, ... and their slots are wide enough for a label each.
  for (std::size_t i = 0; i < 120; ++i) EXPECT_EQ(layout.labelled[i], i % step == 0) << i;
  const double slot = static_cast<double>(layout.area.width) / 120.0;
  EXPECT_GE(slot * static_cast<double>(step), 4 * 8.0);  // four digits at least 8 px each
}

TEST(BarPlotTest, NoValuesDrawsTheEmptyNote) {
  BarPlotOptions o = options();
  o.empty_note = "no samples";
  const BarPlotLayout layout = bar_plot_layout({}, {}, o);
  EXPECT_FALSE(layout.has_data);
  EXPECT_TRUE(layout.bars.empty());
  const cv::Mat image = render_bar_plot({}, {}, o);
  EXPECT_EQ(image.size(), cv::Size(640, 400));
  EXPECT_EQ(count_colour(image, layout.area, kGreen), 0);
  // The note is drawn: the data area is not all white.
  int dark = 0;
  for (int y = layout.area.y; y < layout.area.y + layout.area.height; ++y) {
    for (int x = layout.area.x; x < layout.area.x + layout.area.width; ++x) {
      dark += image.at<cv::Vec3b>(y, x)[0] < 200;
    }
  }
  EXPECT_GT(dark, 20);
}

TEST(BarPlotTest, AllZeroValuesGetAUnitAxis) {
  const BarPlotLayout layout = bar_plot_layout({"a", "b"}, {0, 0}, options());
  EXPECT_TRUE(layout.has_data);
  EXPECT_DOUBLE_EQ(layout.y_axis.low, 0.0);
  EXPECT_DOUBLE_EQ(layout.y_axis.high, 1.0);
  EXPECT_EQ(layout.bars[0].height, 0);
}

TEST(BarPlotTest, RejectsBadInput) {
  EXPECT_THROW((void)bar_plot_layout({"a"}, {1, 2}, options()), std::invalid_argument);
  EXPECT_THROW((void)bar_plot_layout({"a"}, {-1}, options()), std::invalid_argument);
  EXPECT_THROW((void)bar_plot_layout({"a"}, {std::nan("")}, options()), std::invalid_argument);
  BarPlotOptions small = options();
  small.width = 100;
  EXPECT_THROW((void)bar_plot_layout({"a"}, {1}, small), std::invalid_argument);
}

TEST(BarPlotTest, WritesAPngOfTheRequestedSize) {
  const test::TempDir dir;
  const auto png = dir.path() / "bars.png";
  write_bar_plot(png, {"a", "b"}, {1, 2}, options());
  const cv::Mat read = cv::imread(png.string(), cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(read.empty());
  EXPECT_EQ(read.size(), cv::Size(640, 400));
  EXPECT_EQ(read.type(), CV_8UC3);
  const cv::Mat rendered = render_bar_plot({"a", "b"}, {1, 2}, options());
  EXPECT_EQ(cv::norm(read, rendered, cv::NORM_INF), 0.0);
}

}  // namespace
}  // namespace semex
