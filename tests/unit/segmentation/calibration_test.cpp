#include "semex/segmentation/calibration.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>

namespace semex {
namespace {

// Two classes, one row of pixels: probabilities of class 0 and class 1, and the truth.
struct Pixels {
  std::vector<cv::Mat> probs;
  cv::Mat truth;
};

Pixels pixels(const std::vector<std::array<float, 3>>& rows) {  // {p0, p1, truth}
  Pixels p{{cv::Mat(1, static_cast<int>(rows.size()), CV_32FC1),
            cv::Mat(1, static_cast<int>(rows.size()), CV_32FC1)},
           cv::Mat(1, static_cast<int>(rows.size()), CV_8UC1)};
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const int c = static_cast<int>(i);
    p.probs[0].at<float>(0, c) = rows[i][0];
    p.probs[1].at<float>(0, c) = rows[i][1];
    p.truth.at<std::uint8_t>(0, c) = static_cast<std::uint8_t>(rows[i][2]);
  }
  return p;
}

// By hand, 4 bins of width 0.25 (values exact in binary so no pixel sits on a rounded edge):
//   (0.875, 0.125) truth 0: confidence 0.875, bin 3, right
//   (0.75,  0.25)  truth 1: confidence 0.75,  bin 3, wrong
//   (0.375, 0.625) truth 1: confidence 0.625, bin 2, right
//   (0.5,   0.5)   truth 1: confidence 0.5,   bin 2, wrong (a tie goes to class 0)
// bin 3: |1 - 1.625| = 0.625, bin 2: |1 - 1.125| = 0.125, ECE = 0.75 / 4.
// Brier: 2 (0.125^2 + 0.75^2 + 0.375^2 + 0.5^2) / 4 = 1.9375 / 4.
const std::vector<std::array<float, 3>> kHandRows = {
    {0.875F, 0.125F, 0}, {0.75F, 0.25F, 1}, {0.375F, 0.625F, 1}, {0.5F, 0.5F, 1}};

TEST(CalibrationStats, ScoresMatchHandComputedValues) {
  CalibrationStats s(2, 4);
  const Pixels p = pixels(kHandRows);
  s.add(p.probs, p.truth);
  EXPECT_EQ(s.pixels(), 4u);
  EXPECT_DOUBLE_EQ(s.expected_calibration_error(), 0.1875);
  EXPECT_NEAR(s.mean_nll(),
              -(std::log(0.875) + std::log(0.25) + std::log(0.625) + std::log(0.5)) / 4.0, 1e-12);
  EXPECT_DOUBLE_EQ(s.brier_score(), 1.9375 / 4.0);
  const auto bins = s.bins();
  ASSERT_EQ(bins.size(), 4u);
  EXPECT_DOUBLE_EQ(bins[2].lower, 0.5);
  EXPECT_DOUBLE_EQ(bins[2].upper, 0.75);
  EXPECT_EQ(bins[0].pixels, 0u);
  EXPECT_TRUE(std::isnan(bins[0].accuracy));
  EXPECT_TRUE(std::isnan(bins[1].mean_confidence));
  EXPECT_EQ(bins[2].pixels, 2u);
  EXPECT_DOUBLE_EQ(bins[2].mean_confidence, 0.5625);
  EXPECT_DOUBLE_EQ(bins[2].accuracy, 0.5);
  EXPECT_EQ(bins[3].pixels, 2u);
  EXPECT_DOUBLE_EQ(bins[3].mean_confidence, 0.8125);
  EXPECT_DOUBLE_EQ(bins[3].accuracy, 0.5);
}

TEST(CalibrationStats, OneHotRightAnswersAreCalibratedAndFullConfidenceIsInTheLastBin) {
  CalibrationStats s(2, 4);
  const Pixels p = pixels({{1.0F, 0.0F, 0}, {0.0F, 1.0F, 1}});
  s.add(p.probs, p.truth);
  EXPECT_DOUBLE_EQ(s.expected_calibration_error(), 0.0);
  EXPECT_DOUBLE_EQ(s.mean_nll(), 0.0);
  EXPECT_DOUBLE_EQ(s.brier_score(), 0.0);
  EXPECT_EQ(s.bins()[3].pixels, 2u);
}

TEST(CalibrationStats, ZeroProbabilityForTheTruthCostsTheFloorNotInfinity) {
  CalibrationStats s(2);
  const Pixels p = pixels({{1.0F, 0.0F, 1}});
  s.add(p.probs, p.truth);
  EXPECT_NEAR(s.mean_nll(), -std::log(1e-12), 1e-9);
  EXPECT_DOUBLE_EQ(s.expected_calibration_error(), 1.0);
  EXPECT_DOUBLE_EQ(s.brier_score(), 2.0);
}

TEST(CalibrationStats, UnlabelledPixelsAndValuesThatAreNotProbabilitiesAreNotScored) {
  CalibrationStats s(2, 4);
  auto rows = kHandRows;
  rows.push_back({0.875F, 0.125F, 255});  // no truth
  rows.push_back({std::numeric_limits<float>::quiet_NaN(), 0.5F, 0});
  rows.push_back({std::numeric_limits<float>::infinity(), 0.0F, 1});
  rows.push_back({1e30F, 0.0F, 0});  // not a probability (and past int's range in a bin index)
  rows.push_back({-0.25F, 1.25F, 1});
  const Pixels p = pixels(rows);
  s.add(p.probs, p.truth);
  EXPECT_EQ(s.pixels(), 4u);
  EXPECT_DOUBLE_EQ(s.expected_calibration_error(), 0.1875);
  EXPECT_DOUBLE_EQ(s.brier_score(), 1.9375 / 4.0);
}

// eval-seg adds one image at a time: the sums run on across add() calls.
TEST(CalibrationStats, AddingTwoHalvesEqualsAddingTheWhole) {
  CalibrationStats whole(2, 4), halves(2, 4);
  const Pixels all = pixels(kHandRows);
  whole.add(all.probs, all.truth);
  const Pixels a = pixels({kHandRows[0], kHandRows[3]});
  const Pixels b = pixels({kHandRows[1], kHandRows[2]});
  halves.add(a.probs, a.truth);
  halves.add(b.probs, b.truth);
  EXPECT_EQ(halves.pixels(), whole.pixels());
  EXPECT_DOUBLE_EQ(halves.expected_calibration_error(), 0.1875);
  EXPECT_DOUBLE_EQ(halves.mean_nll(), whole.mean_nll());
  EXPECT_DOUBLE_EQ(halves.brier_score(), whole.brier_score());
}

TEST(CalibrationStats, EmptyIsNanAndBadInputIsRefused) {
  CalibrationStats s(2);
  EXPECT_TRUE(std::isnan(s.expected_calibration_error()));
  EXPECT_TRUE(std::isnan(s.mean_nll()));
  EXPECT_TRUE(std::isnan(s.brier_score()));
  EXPECT_THROW(CalibrationStats(0), std::invalid_argument);
  EXPECT_THROW(CalibrationStats(2, 0), std::invalid_argument);
  const Pixels p = pixels(kHandRows);
  EXPECT_THROW(s.add({p.probs[0]}, p.truth), std::invalid_argument);  // one plane of two
  EXPECT_THROW(s.add(p.probs, cv::Mat(1, 3, CV_8UC1)), std::invalid_argument);
  std::vector<cv::Mat> doubles{cv::Mat(1, 4, CV_64FC1), cv::Mat(1, 4, CV_64FC1)};
  EXPECT_THROW(s.add(doubles, p.truth), std::invalid_argument);
}

}  // namespace
}  // namespace semex
