#include "semex/io/segmentation_dataset.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "semex/core/errors.hpp"
#include "support/error_message.hpp"
#include "support/temp_dir.hpp"

namespace semex {
namespace {

DatasetSample sample(int value) {
  DatasetSample s;
  s.seed = 100 + value;
  s.bgr = cv::Mat(3, 4, CV_8UC3, cv::Scalar(value, value + 1, value + 2));
  s.labels = cv::Mat(3, 4, CV_8UC1, cv::Scalar(value % 2));
  s.labels.at<std::uint8_t>(0, 0) = 2;
  return s;
}

SegmentationDatasetInfo info() {
  SegmentationDatasetInfo i;
  i.split = "val";
  i.scene = "scene.yaml";
  i.width = 4;
  i.height = 3;
  i.class_names = {"a", "b", "c"};
  return i;
}

TEST(SegmentationDataset, WritesAndReadsBackEverySample) {
  test::TempDir dir;
  {
    SegmentationDatasetWriter w(dir.path(), info());
    w.append(sample(10));
    w.append(sample(21));
    const SegmentationDatasetInfo& done = w.finish();
    EXPECT_EQ(done.count, 2);
    // Class pixels: sample 10 -> 11 of class 0, 1 of class 2; sample 21 -> 11 of 1, 1 of 2.
    EXPECT_EQ(done.class_pixels, (std::vector<std::uint64_t>{11, 11, 2}));
  }
  const SegmentationDataset d(dir.path());
  EXPECT_EQ(d.info().count, 2);
  EXPECT_EQ(d.info().class_names, info().class_names);
  cv::Mat bgr, labels;
  d.read(1, bgr, labels);
  EXPECT_EQ(bgr.at<cv::Vec3b>(2, 3), cv::Vec3b(21, 22, 23));
  EXPECT_EQ(labels.at<std::uint8_t>(0, 0), 2);
  EXPECT_EQ(labels.at<std::uint8_t>(1, 1), 1);
  EXPECT_THROW(d.read(2, bgr, labels), Error);
}

TEST(SegmentationDataset, AnUnfinishedWriterLeavesNoDataset) {
  test::TempDir dir;
  {
    SegmentationDatasetWriter w(dir.path(), info());
    w.append(sample(1));
  }
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "dataset.json"));
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "rgb.u8.partial"));
  EXPECT_NE(test::io_error_of([&] { SegmentationDataset d(dir.path()); }).find("dataset.json"),
            std::string::npos);
}

TEST(SegmentationDataset, RejectsSamplesOfTheWrongSize) {
  test::TempDir dir;
  SegmentationDatasetWriter w(dir.path(), info());
  DatasetSample s = sample(1);
  s.bgr = cv::Mat(3, 5, CV_8UC3);
  EXPECT_THROW(w.append(s), Error);
}

TEST(SegmentationDataset, TruncatedOrMalformedFilesNameTheFile) {
  test::TempDir dir;
  {
    SegmentationDatasetWriter w(dir.path(), info());
    w.append(sample(1));
    w.finish();
  }
  std::filesystem::resize_file(dir.path() / "labels.u8", 5);
  const std::string truncated = test::io_error_of([&] { SegmentationDataset d(dir.path()); });
  EXPECT_NE(truncated.find("labels.u8"), std::string::npos) << truncated;
  EXPECT_NE(truncated.find("truncated"), std::string::npos) << truncated;
  dir.write("dataset.json", "{\"split\": \"val\"");
  const std::string malformed = test::io_error_of([&] { SegmentationDataset d(dir.path()); });
  EXPECT_NE(malformed.find("dataset.json"), std::string::npos) << malformed;
  EXPECT_NE(malformed.find("malformed"), std::string::npos) << malformed;
}

}  // namespace
}  // namespace semex
