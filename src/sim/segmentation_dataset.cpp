#include "semex/sim/segmentation_dataset.hpp"

#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "semex/core/atomic_file.hpp"
#include "semex/core/errors.hpp"

namespace semex {
namespace {

constexpr const char* kRgbFile = "rgb.u8";
constexpr const char* kLabelsFile = "labels.u8";
constexpr const char* kInfoFile = "dataset.json";
constexpr std::uint64_t kMaxSide = 16384;

std::filesystem::path temp_of(const std::filesystem::path& file) {
  return file.string() + ".partial";
}

void write_rows(std::ofstream& out, const cv::Mat& image, const std::filesystem::path& file) {
  const std::size_t row_bytes = image.cols * image.elemSize();
  for (int r = 0; r < image.rows; ++r) {
    out.write(reinterpret_cast<const char*>(image.ptr(r)), static_cast<std::streamsize>(row_bytes));
  }
  if (!out) throw IoError(file, "write failed (disk full?)");
}

// A whole number in [0, max] under `key`. nlohmann's get<int>() would take 4294967299 for 3,
// 3.7 for 3 and -1 for 2^64 - 1 without a word.
std::uint64_t whole_number(const nlohmann::json& j, const char* key, std::uint64_t max,
                           const std::filesystem::path& file) {
  const nlohmann::json& v = j.at(key);
  if (!v.is_number_unsigned() || v.get<std::uint64_t>() > max) {
    throw IoError(file, std::string(key) + " is " + v.dump() + ", not a whole number from 0 to " +
                            std::to_string(max));
  }
  return v.get<std::uint64_t>();
}

}  // namespace

SegmentationDatasetWriter::SegmentationDatasetWriter(std::filesystem::path dir,
                                                     SegmentationDatasetInfo info)
    : dir_(std::move(dir)), info_(std::move(info)) {
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec) throw IoError(dir_, "cannot create directory: " + ec.message());
  // A set already in `dir` stays whole and readable until finish() replaces it: a render
  // that fails or is killed halfway loses nothing.
  info_.count = 0;
  info_.class_pixels.assign(info_.class_names.size(), 0);
  rgb_.open(temp_of(dir_ / kRgbFile), std::ios::binary | std::ios::trunc);
  if (!rgb_) throw IoError(temp_of(dir_ / kRgbFile), "cannot open for writing");
  labels_.open(temp_of(dir_ / kLabelsFile), std::ios::binary | std::ios::trunc);
  if (!labels_) throw IoError(temp_of(dir_ / kLabelsFile), "cannot open for writing");
}

SegmentationDatasetWriter::~SegmentationDatasetWriter() {
  if (finished_) return;
  rgb_.close();
  labels_.close();
  std::error_code ec;
  std::filesystem::remove(temp_of(dir_ / kRgbFile), ec);
  std::filesystem::remove(temp_of(dir_ / kLabelsFile), ec);
}

void SegmentationDatasetWriter::append(const DatasetSample& s) {
  if (s.bgr.type() != CV_8UC3 || s.bgr.cols != info_.width || s.bgr.rows != info_.height ||
      s.labels.type() != CV_8UC1 || s.labels.size() != s.bgr.size()) {
    throw Error("dataset sample " + std::to_string(info_.count) + ": images must be " +
                std::to_string(info_.width) + " x " + std::to_string(info_.height) +
                " CV_8UC3 + CV_8UC1");
  }
  write_rows(rgb_, s.bgr, temp_of(dir_ / kRgbFile));
  write_rows(labels_, s.labels, temp_of(dir_ / kLabelsFile));
  std::vector<std::uint64_t> pixels(info_.class_names.size(), 0);
  for (int r = 0; r < s.labels.rows; ++r) {
    const auto* row = s.labels.ptr<std::uint8_t>(r);
    for (int c = 0; c < s.labels.cols; ++c) {
      if (row[c] < pixels.size()) ++pixels[row[c]];
    }
  }
  for (std::size_t k = 0; k < pixels.size(); ++k) info_.class_pixels[k] += pixels[k];
  nlohmann::json j;
  j["index"] = info_.count;
  j["seed"] = s.seed;
  j["position"] = {s.pose.position.x(), s.pose.position.y(), s.pose.position.z()};
  j["yaw_deg"] = s.pose.yaw * 180.0 / M_PI;
  j["pitch_deg"] = s.pose.pitch * 180.0 / M_PI;
  j["class_pixels"] = pixels;
  sample_json_.push_back(j.dump());
  ++info_.count;
}

const SegmentationDatasetInfo& SegmentationDatasetWriter::finish() {
  rgb_.close();
  labels_.close();
  if (!rgb_ || !labels_) throw IoError(dir_, "closing the arrays failed");
  // The old dataset.json goes first: it must never describe the new arrays. Only the three
  // renames lie between it and the new one.
  std::error_code ec;
  std::filesystem::remove(dir_ / kInfoFile, ec);
  if (ec) throw IoError(dir_ / kInfoFile, "cannot replace: " + ec.message());
  std::filesystem::rename(temp_of(dir_ / kRgbFile), dir_ / kRgbFile);
  std::filesystem::rename(temp_of(dir_ / kLabelsFile), dir_ / kLabelsFile);
  nlohmann::json j;
  j["format"] =
      "rgb.u8: count x height x width x 3 uint8 BGR; labels.u8: count x height x "
      "width uint8 class ids; row-major";
  j["split"] = info_.split;
  j["scene"] = info_.scene;
  j["seed"] = info_.seed;
  j["count"] = info_.count;
  j["width"] = info_.width;
  j["height"] = info_.height;
  j["classes"] = info_.class_names;
  j["class_pixels"] = info_.class_pixels;
  std::ostringstream text;
  text << "{\n";
  for (auto it = j.begin(); it != j.end(); ++it)
    text << "  \"" << it.key() << "\": " << it->dump() << ",\n";
  text << "  \"samples\": [\n";
  for (std::size_t i = 0; i < sample_json_.size(); ++i) {
    text << "    " << sample_json_[i] << (i + 1 < sample_json_.size() ? ",\n" : "\n");
  }
  text << "  ]\n}\n";
  write_file_atomically(dir_ / kInfoFile, text.str());
  finished_ = true;
  return info_;
}

SegmentationDataset::SegmentationDataset(const std::filesystem::path& dir) : dir_(dir) {
  const auto info_file = dir / kInfoFile;
  std::ifstream in(info_file);
  if (!in) throw IoError(info_file, "cannot open (not a dataset written by semex dataset?)");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
    info_.split = j.at("split").get<std::string>();
    info_.scene = j.at("scene").get<std::string>();
    info_.seed = whole_number(j, "seed", std::numeric_limits<std::uint64_t>::max(), info_file);
    info_.count =
        static_cast<int>(whole_number(j, "count", std::numeric_limits<int>::max(), info_file));
    info_.width = static_cast<int>(whole_number(j, "width", kMaxSide, info_file));
    info_.height = static_cast<int>(whole_number(j, "height", kMaxSide, info_file));
    info_.class_names = j.at("classes").get<std::vector<std::string>>();
    info_.class_pixels = j.at("class_pixels").get<std::vector<std::uint64_t>>();
  } catch (const nlohmann::json::exception& e) {
    throw IoError(info_file, std::string("malformed: ") + e.what());
  }
  if (info_.width == 0 || info_.height == 0)
    throw IoError(info_file, "width and height must be > 0");
  if (info_.class_names.empty() || info_.class_names.size() > 256) {
    throw IoError(info_file, "classes must name 1 to 256 classes (labels are bytes)");
  }
  if (info_.class_pixels.size() != info_.class_names.size()) {
    throw IoError(info_file, "class_pixels has " + std::to_string(info_.class_pixels.size()) +
                                 " entries for " + std::to_string(info_.class_names.size()) +
                                 " classes");
  }
  const auto pixels = static_cast<std::uintmax_t>(info_.width) * info_.height * info_.count;
  for (const auto& [name, bytes] :
       {std::pair{kRgbFile, pixels * 3}, std::pair{kLabelsFile, pixels}}) {
    std::error_code ec;
    const auto size = std::filesystem::file_size(dir / name, ec);
    if (ec) throw IoError(dir / name, "cannot read: " + ec.message());
    if (size != bytes) {
      throw IoError(dir / name, std::to_string(size) + " bytes, " + info_file.filename().string() +
                                    " implies " + std::to_string(bytes) +
                                    " (truncated or mismatched)");
    }
  }
}

void SegmentationDataset::read(int index, cv::Mat& bgr, cv::Mat& labels) const {
  if (index < 0 || index >= info_.count) {
    throw Error("dataset " + dir_.string() + ": sample " + std::to_string(index) +
                " out of range [0, " + std::to_string(info_.count) + ")");
  }
  const auto pixels = static_cast<std::streamoff>(info_.width) * info_.height;
  bgr.create(info_.height, info_.width, CV_8UC3);
  labels.create(info_.height, info_.width, CV_8UC1);
  for (const auto& [name, mat, channels] :
       {std::tuple{kRgbFile, &bgr, 3}, std::tuple{kLabelsFile, &labels, 1}}) {
    std::ifstream in(dir_ / name, std::ios::binary);
    in.seekg(pixels * channels * index);
    in.read(reinterpret_cast<char*>(mat->data), pixels * channels);
    if (!in) throw IoError(dir_ / name, "read of sample " + std::to_string(index) + " failed");
  }
  // A label that is no class would drop out of every score unseen.
  const auto classes = info_.class_names.size();
  for (int r = 0; r < labels.rows; ++r) {
    const auto* row = labels.ptr<std::uint8_t>(r);
    for (int c = 0; c < labels.cols; ++c) {
      if (row[c] >= classes) {
        throw IoError(dir_ / kLabelsFile, "sample " + std::to_string(index) + ": label " +
                                              std::to_string(row[c]) + " at row " +
                                              std::to_string(r) + ", column " + std::to_string(c) +
                                              " is not a class id (the set has " +
                                              std::to_string(classes) + " classes)");
      }
    }
  }
}

}  // namespace semex
