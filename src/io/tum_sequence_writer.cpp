#include "semex/io/tum_sequence_writer.hpp"

#include <spdlog/spdlog.h>

#include <array>
#include <charconv>
#include <cmath>
#include <system_error>

#include "semex/core/errors.hpp"
#include "semex/core/size_text.hpp"
#include "semex/io/camera_calibration.hpp"
#include "semex/io/depth_encoding.hpp"
#include "semex/io/image_file.hpp"
#include "semex/io/tum_index_file.hpp"
#include "semex/io/tum_layout.hpp"

namespace semex {
namespace {

// A frame's rotation must be orthonormal to this (float-derived poses are good to ~1e-7);
// otherwise its quaternion would silently describe another rotation.
constexpr double kRotationTolerance = 1e-5;

constexpr std::array<const char*, 5> kSequenceFiles = {tum::kCalibrationFile, tum::kRgbIndexFile,
                                                       tum::kDepthIndexFile, tum::kLabelsIndexFile,
                                                       tum::kGroundtruthFile};
constexpr std::array<const char*, 3> kImageDirs = {tum::kRgbDir, tum::kDepthDir, tum::kLabelsDir};

// Empty when `image` is fine, else the problem.
std::string check_image(const cv::Mat& image, const char* name, int type, const PinholeCamera& c) {
  if (image.empty()) return std::string(name) + " image is empty";
  if (image.type() != type) {
    return std::string(name) + " image is " + describe_image_type(image.type()) + ", expected " +
           describe_image_type(type);
  }
  if (image.cols != c.width || image.rows != c.height) {
    return std::string(name) + " image is " + size_text(image.size()) + ", the calibration " +
           size_text(cv::Size(c.width, c.height));
  }
  return {};
}

std::string check_pose(const Eigen::Isometry3d& T) {
  if (!T.matrix().allFinite()) return "pose T_W_C is not finite";
  const Eigen::Matrix3d R = T.linear();
  const double error = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (error > kRotationTolerance || R.determinant() <= 0.0) {
    return "pose T_W_C has no proper rotation (|R^T R - I| = " + std::to_string(error) +
           ", det = " + std::to_string(R.determinant()) + ")";
  }
  return {};
}

double parse_back(const std::string& text) {
  double v = 0.0;
  std::from_chars(text.data(), text.data() + text.size(), v);
  return v;
}

void remove_existing_sequence(const std::filesystem::path& dir) {
  std::error_code ec;
  for (const char* name : kSequenceFiles) {
    std::filesystem::remove(dir / name, ec);
    if (ec) throw IoError(dir / name, "cannot remove for overwrite: " + ec.message());
  }
  for (const char* name : kImageDirs) {
    std::filesystem::remove_all(dir / name, ec);
    if (ec) throw IoError(dir / name, "cannot remove for overwrite: " + ec.message());
  }
}

void open_index(std::ofstream& out, const std::filesystem::path& file, const std::string& header) {
  out.open(file, std::ios::binary | std::ios::trunc);
  if (!out) throw IoError(file, "cannot create index file");
  out << header;
  out.flush();
  if (!out) throw IoError(file, "cannot write index file");
}

}  // namespace

TumSequenceWriter::TumSequenceWriter(std::filesystem::path dir, const PinholeCamera& camera,
                                     TumWriteOptions options)
    : dir_(std::move(dir)), camera_(camera), options_(options) {
  std::error_code ec;
  if (std::filesystem::exists(dir_, ec) && !std::filesystem::is_directory(dir_, ec)) {
    throw IoError(dir_, "exists and is not a directory");
  }
  bool holds_sequence = false;
  for (const char* name : kSequenceFiles) {
    holds_sequence |= std::filesystem::exists(dir_ / name, ec);
  }
  if (holds_sequence) {
    if (!options_.overwrite) {
      throw IoError(dir_, "already holds a sequence; refusing to write into it (set overwrite)");
    }
    remove_existing_sequence(dir_);
  }
  for (const char* name : kImageDirs) {
    if (std::string(name) == tum::kLabelsDir && !options_.write_labels) continue;
    std::filesystem::create_directories(dir_ / name, ec);
    if (ec) throw IoError(dir_ / name, "cannot create directory: " + ec.message());
  }
  CameraCalibration calibration;
  calibration.camera = camera_;
  calibration.depth_scale = kTumDepthScale;
  calibration.save(dir_ / tum::kCalibrationFile);

  open_index(groundtruth_, dir_ / tum::kGroundtruthFile, groundtruth_header());
  open_index(depth_index_, dir_ / tum::kDepthIndexFile, image_index_header("depth maps"));
  if (options_.write_labels) {
    open_index(labels_index_, dir_ / tum::kLabelsIndexFile, image_index_header("class labels"));
  }
  open_index(rgb_index_, dir_ / tum::kRgbIndexFile, image_index_header("color images"));
  open_ = true;
}

TumSequenceWriter::~TumSequenceWriter() {
  try {
    close();
  } catch (const std::exception& e) {
    spdlog::error("closing the sequence in {}: {}", dir_.string(), e.what());
  }
}

void TumSequenceWriter::validate(const Frame& frame) const {
  std::string problem = check_image(frame.bgr, "bgr", CV_8UC3, camera_);
  if (problem.empty()) problem = check_image(frame.depth, "depth", CV_32FC1, camera_);
  if (problem.empty() && options_.write_labels) {
    problem = check_image(frame.labels, "labels", CV_8UC1, camera_);
  }
  if (problem.empty()) problem = check_pose(frame.T_W_C);
  if (problem.empty() && !std::isfinite(frame.stamp)) problem = "stamp is not finite";
  if (problem.empty() && last_stamp_ && !(parse_back(format_stamp(frame.stamp)) > *last_stamp_)) {
    // Stamps name the image files and must increase in the index, at the 6 decimals written.
    problem = "stamp " + format_stamp(frame.stamp) + " is not after the previous frame's " +
              format_stamp(*last_stamp_);
  }
  if (!problem.empty()) {
    throw IoError(dir_, "frame " + std::to_string(frame.id) + ": " + problem);
  }
}

void TumSequenceWriter::append(std::ofstream& out, const std::filesystem::path& file,
                               const std::string& line) {
  out << line << '\n';
  // Flushed per line: a crash leaves complete lines, at most one partial last line, which
  // the reader drops.
  out.flush();
  if (!out) {
    failed_ = true;
    throw IoError(file, "cannot append to index file");
  }
}

void TumSequenceWriter::write(const Frame& frame) {
  if (!open_) throw IoError(dir_, "frame " + std::to_string(frame.id) + ": writer is closed");
  if (failed_) {
    throw IoError(dir_, "frame " + std::to_string(frame.id) +
                            ": an earlier index append failed; the recording ends there");
  }
  validate(frame);
  const std::string stem = format_stamp(frame.stamp);
  const std::string rgb_name = std::string(tum::kRgbDir) + "/" + stem + ".png";
  const std::string depth_name = std::string(tum::kDepthDir) + "/" + stem + ".png";
  const std::string labels_name = std::string(tum::kLabelsDir) + "/" + stem + ".png";

  // Images first, then the index lines with rgb.txt (the reader's master list) last: see
  // the header on crash safety.
  write_png(dir_ / rgb_name, frame.bgr);
  write_png(dir_ / depth_name, encode_depth(frame.depth, kTumDepthScale));
  if (options_.write_labels) write_png(dir_ / labels_name, frame.labels);

  append(groundtruth_, dir_ / tum::kGroundtruthFile, format_pose_line(frame.stamp, frame.T_W_C));
  append(depth_index_, dir_ / tum::kDepthIndexFile, format_image_line(frame.stamp, depth_name));
  if (options_.write_labels) {
    append(labels_index_, dir_ / tum::kLabelsIndexFile,
           format_image_line(frame.stamp, labels_name));
  }
  append(rgb_index_, dir_ / tum::kRgbIndexFile, format_image_line(frame.stamp, rgb_name));
  last_stamp_ = parse_back(stem);
  ++frames_written_;
}

void TumSequenceWriter::close() {
  if (!open_) return;
  open_ = false;
  std::string failed;
  const std::array<std::pair<std::ofstream*, const char*>, 4> streams = {
      {{&groundtruth_, tum::kGroundtruthFile},
       {&depth_index_, tum::kDepthIndexFile},
       {&labels_index_, tum::kLabelsIndexFile},
       {&rgb_index_, tum::kRgbIndexFile}}};
  for (const auto& [stream, name] : streams) {
    if (!stream->is_open()) continue;
    stream->close();
    if (stream->fail() && failed.empty()) failed = name;
  }
  if (!failed.empty()) throw IoError(dir_ / failed, "cannot close index file");
}

}  // namespace semex
