#pragma once
// On-disk segmentation dataset (written by semex dataset, read by semex eval-seg and by
// tools/train_bisenet.py): a directory with
//   dataset.json  split, count, width, height, class names, seed, scene, and per sample its
//                 seed, pose and class pixel counts; written last, so its presence means the
//                 arrays are complete;
//   rgb.u8        count x height x width x 3 bytes, BGR, row-major (numpy.memmap-able);
//   labels.u8     count x height x width bytes, class ids.
// Raw arrays rather than PNG files: the training script reads them with numpy alone, and any
// sample is one seek away.

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "semex/sim/dataset_sampler.hpp"

namespace semex {

struct SegmentationDatasetInfo {
  std::string split;
  std::string scene;
  std::uint64_t seed = 0;
  int count = 0;
  int width = 0;
  int height = 0;
  std::vector<std::string> class_names;
  std::vector<std::uint64_t> class_pixels;  // per class, over the whole split
};

class SegmentationDatasetWriter {
 public:
  // Creates `dir` and opens the arrays as temporaries; nothing is visible under the final
  // names until finish(), and a set already in `dir` stays whole until then (a failed or
  // interrupted render loses nothing). Throws IoError naming the file.
  SegmentationDatasetWriter(std::filesystem::path dir, SegmentationDatasetInfo info);
  ~SegmentationDatasetWriter();
  SegmentationDatasetWriter(const SegmentationDatasetWriter&) = delete;
  SegmentationDatasetWriter& operator=(const SegmentationDatasetWriter&) = delete;

  // Throws Error if the images do not have the dataset's size and types.
  void append(const DatasetSample& sample);
  // Renames the arrays into place and writes dataset.json. Returns the final info.
  const SegmentationDatasetInfo& finish();

 private:
  std::filesystem::path dir_;
  SegmentationDatasetInfo info_;
  std::ofstream rgb_, labels_;
  std::vector<std::string> sample_json_;
  bool finished_ = false;
};

class SegmentationDataset {
 public:
  // Reads dataset.json and checks the arrays' sizes against it. Throws IoError naming the
  // file on anything missing, malformed (a count, size or seed that is not a whole number in
  // range; class_pixels not one per class) or truncated.
  explicit SegmentationDataset(const std::filesystem::path& dir);

  [[nodiscard]] const SegmentationDatasetInfo& info() const { return info_; }
  // Sample i's images (CV_8UC3 BGR, CV_8UC1 labels). Throws IoError naming labels.u8, the
  // sample and the pixel on a label that is no class id, and on a read failure.
  void read(int index, cv::Mat& bgr, cv::Mat& labels) const;

 private:
  std::filesystem::path dir_;
  SegmentationDatasetInfo info_;
};

}  // namespace semex
