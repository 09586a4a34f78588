#include "semex/sim/segmentation_dataset.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "semex/core/errors.hpp"
#include "support/error_message.hpp"
#include "support/file_text.hpp"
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

// A finished one-sample set in `dir` whose dataset.json then has `key` set to `value`.
void write_set_with(const test::TempDir& dir, const std::string& key, const std::string& value) {
  {
    SegmentationDatasetWriter w(dir.path(), info());
    w.append(sample(1));
    w.finish();
  }
  const std::string was = test::read_text(dir.path() / "dataset.json");
  const std::string field = "\"" + key + "\": ";
  const auto at = was.find(field);
  ASSERT_NE(at, std::string::npos) << key;
  const auto end = was.find(",\n", at);
  std::string now = was;
  now.replace(at + field.size(), end - at - field.size(), value);
  std::ofstream(dir.path() / "dataset.json") << now;
}

TEST(SegmentationDataset, NumbersThatAreNotWholeOrInRangeNameTheFileAndTheKey) {
  // Each would be read as another, plausible number by nlohmann's get<int>() or
  // get<uint64_t>(): 2^32 + 1 as 1, 1.5 as 1, -1 as 2^64 - 1.
  for (const auto& [key, value] :
       std::vector<std::pair<std::string, std::string>>{{"count", "4294967297"},
                                                        {"count", "1.5"},
                                                        {"count", "-1"},
                                                        {"width", "4294967300"},
                                                        {"width", "4.0"},
                                                        {"height", "0"},
                                                        {"height", "20000"},
                                                        {"seed", "-1"},
                                                        {"seed", "\"7\""}}) {
    test::TempDir dir;
    write_set_with(dir, key, value);
    const std::string error = test::io_error_of([&] { SegmentationDataset d(dir.path()); });
    EXPECT_NE(error.find("dataset.json"), std::string::npos)
        << key << " " << value << ": " << error;
    EXPECT_NE(error.find(key), std::string::npos) << key << " " << value << ": " << error;
  }
  test::TempDir dir;
  write_set_with(dir, "count", "1");  // as written: the check is not a blanket refusal
  EXPECT_EQ(SegmentationDataset(dir.path()).info().count, 1);
}

TEST(SegmentationDataset, ClassPixelsMustBeOnePerClass) {
  test::TempDir dir;
  write_set_with(dir, "class_pixels", "[11, 1]");
  const std::string error = test::io_error_of([&] { SegmentationDataset d(dir.path()); });
  EXPECT_NE(error.find("class_pixels has 2 entries for 3 classes"), std::string::npos) << error;
}

TEST(SegmentationDataset, ALabelThatIsNoClassNamesTheFileTheSampleAndThePixel) {
  test::TempDir dir;
  {
    SegmentationDatasetWriter w(dir.path(), info());
    w.append(sample(1));
    DatasetSample bad = sample(2);
    bad.labels.at<std::uint8_t>(2, 1) = 200;
    w.append(bad);
    w.finish();
  }
  const SegmentationDataset d(dir.path());
  cv::Mat bgr, labels;
  EXPECT_NO_THROW(d.read(0, bgr, labels));
  const std::string error = test::io_error_of([&] { d.read(1, bgr, labels); });
  EXPECT_NE(error.find("labels.u8"), std::string::npos) << error;
  EXPECT_NE(error.find("sample 1: label 200 at row 2, column 1"), std::string::npos) << error;
  EXPECT_NE(error.find("3 classes"), std::string::npos) << error;
}

TEST(SegmentationDataset, ASetStaysWholeUntilTheRenderReplacingItFinishes) {
  test::TempDir dir;
  {
    SegmentationDatasetWriter w(dir.path(), info());
    w.append(sample(1));
    w.append(sample(2));
    w.finish();
  }
  {
    SegmentationDatasetWriter w(dir.path(), info());
    w.append(sample(3));
    // Halfway through the new render the old set still reads, sample for sample.
    const SegmentationDataset during(dir.path());
    EXPECT_EQ(during.info().count, 2);
    cv::Mat bgr, labels;
    during.read(1, bgr, labels);
    EXPECT_EQ(bgr.at<cv::Vec3b>(0, 0), cv::Vec3b(2, 3, 4));
  }  // abandoned: the old set is untouched
  EXPECT_EQ(SegmentationDataset(dir.path()).info().count, 2);
  {
    SegmentationDatasetWriter w(dir.path(), info());
    w.append(sample(3));
    w.finish();
  }
  const SegmentationDataset after(dir.path());
  EXPECT_EQ(after.info().count, 1);
  cv::Mat bgr, labels;
  after.read(0, bgr, labels);
  EXPECT_EQ(bgr.at<cv::Vec3b>(0, 0), cv::Vec3b(3, 4, 5));
}

}  // namespace
}  // namespace semex
