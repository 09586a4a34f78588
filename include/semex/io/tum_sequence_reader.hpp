#pragma once
// Replays a sequence in the TUM RGB-D layout (see tum_layout.hpp): ours, written by
// TumSequenceWriter, or one of TUM's own with a calibration.yaml added.
//
// Association as TUM does it: rgb.txt is the master list; each rgb stamp is matched to the
// nearest depth stamp (and labels stamp, when labels.txt exists) within the tolerance,
// each depth image used once (stamp_association.hpp); the pose is interpolated from
// groundtruth.txt at the rgb stamp (pose_interpolation.hpp). Rgb frames without a partner
// or outside the ground truth's span by more than the tolerance are skipped and counted.
//
// open() reads the index files and the calibration and checks that every associated image
// exists; read() loads one frame's images. Every problem is an IoError naming the file and,
// for text files, the 1-based line. Errors in calibration.yaml's content are ConfigErrors
// (from the config loader) naming the sequence directory, the file and the key.

#include <Eigen/Geometry>
#include <cstddef>
#include <filesystem>
#include <memory>
#include <optional>
#include <vector>

#include "semex/core/frame.hpp"
#include "semex/core/pinhole_camera.hpp"
#include "semex/io/camera_calibration.hpp"
#include "semex/io/image_file.hpp"

namespace semex {

struct TumReadOptions {
  // Seconds: the most an rgb stamp may differ from its depth (and labels) stamp, and lie
  // outside the ground truth's time span. TUM's associate.py default.
  double max_time_difference = 0.02;
};

// What open() found; every rgb.txt entry is either a frame or counted in one skipped_*.
struct TumReadStats {
  std::size_t rgb_entries = 0;
  std::size_t skipped_no_depth = 0;
  std::size_t skipped_no_labels = 0;
  std::size_t skipped_no_pose = 0;  // outside the ground truth's span
  // Index files that ended in a partial line (an interrupted recording); the line is ignored.
  std::size_t dropped_unterminated_lines = 0;

  [[nodiscard]] std::size_t skipped() const {
    return skipped_no_depth + skipped_no_labels + skipped_no_pose;
  }
};

class TumSequenceReader {
 public:
  // Throws IoError (see above); options.max_time_difference must be finite and >= 0
  // (std::invalid_argument otherwise).
  [[nodiscard]] static TumSequenceReader open(const std::filesystem::path& dir,
                                              const TumReadOptions& options = {});

  // Number of frames after association.
  [[nodiscard]] std::size_t size() const { return frames_.size(); }
  [[nodiscard]] const PinholeCamera& camera() const { return calibration_.camera; }
  [[nodiscard]] const CameraCalibration& calibration() const { return calibration_; }
  [[nodiscard]] bool has_labels() const { return has_labels_; }
  [[nodiscard]] const TumReadStats& stats() const { return stats_; }
  // Rgb entries skipped by the association (stats().skipped()).
  [[nodiscard]] std::size_t skipped_frames() const { return stats_.skipped(); }
  [[nodiscard]] const std::filesystem::path& directory() const { return dir_; }
  // Stamp and pose of frame `index` without loading its images.
  [[nodiscard]] double stamp(std::size_t index) const { return frames_.at(index).stamp; }
  [[nodiscard]] const Eigen::Isometry3d& pose(std::size_t index) const {
    return frames_.at(index).T_W_C;
  }

  // Loads frame `index` (0 <= index < size(), else std::out_of_range): bgr CV_8UC3, depth
  // CV_32FC1 metres (0 = no return), labels CV_8UC1 or empty, T_W_C, stamp, id = index.
  // Throws IoError for a corrupt image, a wrong image type or a size other than the
  // calibration's. Safe to call from several threads.
  [[nodiscard]] std::unique_ptr<Frame> read(std::size_t index) const;

 private:
  struct Entry {
    double stamp = 0.0;
    Eigen::Isometry3d T_W_C = Eigen::Isometry3d::Identity();
    ImageRef rgb;
    ImageRef depth;
    std::optional<ImageRef> labels;
  };

  TumSequenceReader() = default;

  std::filesystem::path dir_;
  CameraCalibration calibration_;
  bool has_labels_ = false;
  TumReadStats stats_;
  std::vector<Entry> frames_;
};

}  // namespace semex
