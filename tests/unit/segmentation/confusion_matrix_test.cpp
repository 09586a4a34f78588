#include "semex/segmentation/confusion_matrix.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace semex {
namespace {

// Truth / prediction over 3 classes, by hand:
//          pred 0  pred 1  pred 2
// truth 0     3       1       0
// truth 1     0       2       2
// truth 2     0       0       0    (class 2 only predicted)
ConfusionMatrix hand_example() {
  ConfusionMatrix m(3);
  m.add(0, 0, 3);
  m.add(0, 1, 1);
  m.add(1, 1, 2);
  m.add(1, 2, 2);
  return m;
}

TEST(ConfusionMatrix, ScoresMatchHandComputedValues) {
  const ConfusionMatrix m = hand_example();
  EXPECT_EQ(m.total(), 8u);
  EXPECT_DOUBLE_EQ(m.overall_accuracy(), 5.0 / 8.0);
  // Classes in the truth: 0 (3/4) and 1 (2/4).
  EXPECT_DOUBLE_EQ(m.mean_accuracy(), (0.75 + 0.5) / 2.0);
  EXPECT_DOUBLE_EQ(m.iou(0), 3.0 / (4 + 3 - 3));  // row 4, col 3
  EXPECT_DOUBLE_EQ(m.iou(1), 2.0 / (4 + 3 - 2));  // row 4, col 3
  EXPECT_DOUBLE_EQ(m.iou(2), 0.0);                // row 0, col 2
  EXPECT_DOUBLE_EQ(m.mean_iou(), (0.75 + 0.4 + 0.0) / 3.0);
}

TEST(ConfusionMatrix, ClassInNeitherTruthNorPredictionIsLeftOutOfTheMean) {
  ConfusionMatrix m(4);
  m.add(0, 0, 2);
  m.add(1, 1, 2);
  EXPECT_TRUE(std::isnan(m.iou(3)));
  EXPECT_DOUBLE_EQ(m.mean_iou(), 1.0);
  EXPECT_TRUE(std::isnan(ConfusionMatrix(2).overall_accuracy()));
}

TEST(ConfusionMatrix, CountsImagesUnderTheMaskAndSkipsIdsOutOfRange) {
  const cv::Mat truth = (cv::Mat_<std::uint8_t>(2, 3) << 0, 1, 2, 1, 1, 9);
  const cv::Mat pred = (cv::Mat_<std::uint8_t>(2, 3) << 0, 2, 2, 1, 0, 1);
  const cv::Mat mask = (cv::Mat_<std::uint8_t>(2, 3) << 1, 1, 1, 1, 0, 1);
  ConfusionMatrix m(3);
  m.add(truth, pred, mask);
  // Counted: (0,0) (1,2) (2,2) (1,1); masked: (1,0); out of range: truth 9.
  EXPECT_EQ(m.total(), 4u);
  EXPECT_EQ(m.at(0, 0), 1u);
  EXPECT_EQ(m.at(1, 2), 1u);
  EXPECT_EQ(m.at(2, 2), 1u);
  EXPECT_EQ(m.at(1, 1), 1u);
  EXPECT_THROW(m.add(truth, cv::Mat(3, 3, CV_8UC1)), std::invalid_argument);
}

TEST(ConfusionMatrix, MergeAddsCounts) {
  ConfusionMatrix a = hand_example();
  a.merge(hand_example());
  EXPECT_EQ(a.total(), 16u);
  EXPECT_EQ(a.at(1, 2), 4u);
  EXPECT_THROW(a.merge(ConfusionMatrix(2)), std::invalid_argument);
}

TEST(ArgmaxLabels, PicksTheLargestPlaneAndTheLowestIdOnTies) {
  std::vector<cv::Mat> planes = {(cv::Mat_<float>(1, 3) << 0.2f, 0.5f, 0.1f),
                                 (cv::Mat_<float>(1, 3) << 0.7f, 0.5f, 0.2f),
                                 (cv::Mat_<float>(1, 3) << 0.1f, 0.0f, 0.7f)};
  const cv::Mat labels = argmax_labels(planes);
  EXPECT_EQ(labels.at<std::uint8_t>(0, 0), 1);
  EXPECT_EQ(labels.at<std::uint8_t>(0, 1), 0);
  EXPECT_EQ(labels.at<std::uint8_t>(0, 2), 2);
}

}  // namespace
}  // namespace semex
