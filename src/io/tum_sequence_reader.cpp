#include "semex/io/tum_sequence_reader.hpp"

#include <cmath>
#include <stdexcept>
#include <system_error>

#include "semex/core/errors.hpp"
#include "semex/io/depth_encoding.hpp"
#include "semex/io/pose_interpolation.hpp"
#include "semex/io/stamp_association.hpp"
#include "semex/io/tum_index_file.hpp"
#include "semex/io/tum_layout.hpp"

namespace semex {
namespace {

std::vector<double> stamps_of(const std::vector<TumImageEntry>& entries) {
  std::vector<double> stamps;
  stamps.reserve(entries.size());
  for (const auto& e : entries) stamps.push_back(e.stamp);
  return stamps;
}

ImageRef image_ref(const std::filesystem::path& dir, const std::filesystem::path& index_file,
                   const TumImageEntry& entry) {
  return {dir / entry.file, index_file, entry.line};
}

}  // namespace

TumSequenceReader TumSequenceReader::open(const std::filesystem::path& dir,
                                          const TumReadOptions& options) {
  if (!std::isfinite(options.max_time_difference) || options.max_time_difference < 0.0) {
    throw std::invalid_argument("TumReadOptions::max_time_difference must be finite and >= 0");
  }
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) throw IoError(dir, "sequence directory not found");

  TumSequenceReader reader;
  reader.dir_ = dir;
  const auto calibration_file = dir / tum::kCalibrationFile;
  if (!std::filesystem::is_regular_file(calibration_file, ec)) {
    throw IoError(calibration_file,
                  "calibration file not found (the sequence needs it for the camera intrinsics)");
  }
  try {
    reader.calibration_ = CameraCalibration::load(calibration_file);
  } catch (const ConfigError& e) {
    // The config loader names the file relative to itself; say which sequence it belongs to.
    throw ConfigError("sequence " + dir.string() + ": " + e.what());
  }

  const auto rgb_file = dir / tum::kRgbIndexFile;
  const auto depth_file = dir / tum::kDepthIndexFile;
  const auto labels_file = dir / tum::kLabelsIndexFile;
  const auto groundtruth_file = dir / tum::kGroundtruthFile;
  const TumImageIndex rgb = read_image_index(rgb_file);
  const TumImageIndex depth = read_image_index(depth_file);
  const TumPoseIndex groundtruth = read_groundtruth(groundtruth_file);
  reader.has_labels_ = std::filesystem::exists(labels_file, ec);
  const TumImageIndex labels = reader.has_labels_ ? read_image_index(labels_file) : TumImageIndex{};

  TumReadStats& stats = reader.stats_;
  stats.rgb_entries = rgb.entries.size();
  stats.dropped_unterminated_lines =
      static_cast<std::size_t>(rgb.dropped_unterminated_line) + depth.dropped_unterminated_line +
      labels.dropped_unterminated_line + groundtruth.dropped_unterminated_line;

  const double tolerance = options.max_time_difference;
  const std::vector<double> rgb_stamps = stamps_of(rgb.entries);
  const auto depth_match = associate_stamps(rgb_stamps, stamps_of(depth.entries), tolerance);
  const auto labels_match = reader.has_labels_
                                ? associate_stamps(rgb_stamps, stamps_of(labels.entries), tolerance)
                                : std::vector<std::optional<std::size_t>>{};

  for (std::size_t i = 0; i < rgb.entries.size(); ++i) {
    const TumImageEntry& r = rgb.entries[i];
    if (!depth_match[i]) {
      ++stats.skipped_no_depth;
      continue;
    }
    if (reader.has_labels_ && !labels_match[i]) {
      ++stats.skipped_no_labels;
      continue;
    }
    const auto T_W_C = interpolate_pose(groundtruth.entries, r.stamp, tolerance);
    if (!T_W_C) {
      ++stats.skipped_no_pose;
      continue;
    }
    Entry entry;
    entry.stamp = r.stamp;
    entry.T_W_C = *T_W_C;
    entry.rgb = image_ref(dir, rgb_file, r);
    entry.depth = image_ref(dir, depth_file, depth.entries[*depth_match[i]]);
    if (reader.has_labels_)
      entry.labels = image_ref(dir, labels_file, labels.entries[*labels_match[i]]);
    // Checked here so that a missing image fails open(), not a replay at its 900th frame.
    require_image_exists(entry.rgb);
    require_image_exists(entry.depth);
    if (entry.labels) require_image_exists(*entry.labels);
    reader.frames_.push_back(std::move(entry));
  }
  return reader;
}

std::unique_ptr<Frame> TumSequenceReader::read(std::size_t index) const {
  if (index >= frames_.size()) {
    throw std::out_of_range("TumSequenceReader::read: frame " + std::to_string(index) + " of " +
                            std::to_string(frames_.size()));
  }
  const Entry& e = frames_[index];
  const cv::Size size(calibration_.camera.width, calibration_.camera.height);
  auto frame = std::make_unique<Frame>();
  frame->id = index;
  frame->stamp = e.stamp;
  frame->T_W_C = e.T_W_C;
  frame->bgr = read_png(e.rgb, CV_8UC3, size);
  frame->depth = decode_depth(read_png(e.depth, CV_16UC1, size), calibration_.depth_scale);
  if (e.labels) frame->labels = read_png(*e.labels, CV_8UC1, size);
  return frame;
}

}  // namespace semex
