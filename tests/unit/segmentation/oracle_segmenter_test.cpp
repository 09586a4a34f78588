#include "semex/segmentation/oracle_segmenter.hpp"

#include <gtest/gtest.h>

#include "semex/core/errors.hpp"
#include "semex/segmentation/confusion_matrix.hpp"

namespace semex {
namespace {

Frame labelled_frame(int rows, int cols) {
  Frame f;
  f.id = 3;
  f.labels = cv::Mat(rows, cols, CV_8UC1);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c)
      f.labels.at<std::uint8_t>(r, c) = static_cast<std::uint8_t>((r + c) % 5);
  }
  return f;
}

TEST(OracleSegmenter, GivesTheLabelledClassItsConfidence) {
  OracleSegmenter oracle(OracleConfig{0.8, 0.0, 16}, 5, 1);
  Frame f = labelled_frame(4, 6);
  ASSERT_TRUE(oracle.segment(f).ok());
  ASSERT_EQ(f.class_probs.size(), 5u);
  EXPECT_FLOAT_EQ(f.class_probs[2].at<float>(1, 1), 0.8f);  // (1 + 1) % 5 = 2
  EXPECT_FLOAT_EQ(f.class_probs[0].at<float>(1, 1), 0.05f);
  ConfusionMatrix m(5);
  m.add(f.labels, argmax_labels(f.class_probs));
  EXPECT_DOUBLE_EQ(m.overall_accuracy(), 1.0);
}

TEST(OracleSegmenter, ConfusionMislabelsWholeTilesReproducibly) {
  OracleSegmenter oracle(OracleConfig{1.0, 0.5, 4}, 5, 9);
  Frame a = labelled_frame(32, 32), b = labelled_frame(32, 32);
  ASSERT_TRUE(oracle.segment(a).ok());
  ASSERT_TRUE(oracle.segment(b).ok());
  const cv::Mat la = argmax_labels(a.class_probs), lb = argmax_labels(b.class_probs);
  EXPECT_EQ(cv::countNonZero(la != lb), 0);
  const int wrong = cv::countNonZero(la != a.labels);
  EXPECT_EQ(wrong % 16, 0);  // whole 4 x 4 tiles
  EXPECT_GT(wrong, 16 * 64 / 4);
  EXPECT_LT(wrong, 16 * 64 * 3 / 4);
}

TEST(OracleSegmenter, RejectsFramesWithoutUsableLabels) {
  OracleSegmenter oracle(OracleConfig{}, 5, 1);
  Frame none;
  EXPECT_EQ(oracle.segment(none).reason, SegmentationReject::kNoLabels);
  Frame bad = labelled_frame(4, 4);
  bad.labels.at<std::uint8_t>(0, 0) = 7;
  EXPECT_EQ(oracle.segment(bad).reason, SegmentationReject::kBadLabels);
  EXPECT_TRUE(bad.class_probs.empty());
  EXPECT_THROW(OracleSegmenter(OracleConfig{0.1, 0.0, 16}, 5, 1), InvalidField);
}

}  // namespace
}  // namespace semex
