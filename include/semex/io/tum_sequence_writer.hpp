#pragma once
// Records frames as a TUM RGB-D sequence (see tum_layout.hpp), so that data from a real
// camera or the simulator can be replayed with TumSequenceReader.
//
// Crash safety: each frame's images are written before its index lines, and the index
// lines in the order groundtruth, depth, labels, rgb (the reader's master list), each
// flushed. So every complete rgb.txt line of an interrupted recording refers to images and
// a pose that are on disk, and the reader replays the complete prefix.

#include <cstddef>
#include <filesystem>
#include <fstream>
#include <optional>

#include "semex/core/frame.hpp"
#include "semex/core/pinhole_camera.hpp"

namespace semex {

struct TumWriteOptions {
  bool write_labels = true;  // a real camera has no labels
  // Replace a sequence already in the directory: its index files, calibration and the
  // rgb/, depth/ and labels/ folders are deleted first. Without it, such a directory is
  // refused.
  bool overwrite = false;
};

class TumSequenceWriter {
 public:
  // Creates `dir` if missing and writes calibration.yaml and the index headers. Throws
  // IoError when `dir` already holds a sequence (unless options.overwrite), cannot be
  // written, or the camera is invalid (naming calibration.yaml and the field).
  TumSequenceWriter(std::filesystem::path dir, const PinholeCamera& camera,
                    TumWriteOptions options = {});
  // Closes; never throws (a failure is logged).
  ~TumSequenceWriter();
  TumSequenceWriter(const TumSequenceWriter&) = delete;
  TumSequenceWriter& operator=(const TumSequenceWriter&) = delete;
  TumSequenceWriter(TumSequenceWriter&&) = delete;
  TumSequenceWriter& operator=(TumSequenceWriter&&) = delete;

  // Writes the frame's images and appends its index lines. The frame must match the
  // calibration (bgr CV_8UC3, depth CV_32FC1 metres, labels CV_8UC1 when written; all of the
  // camera's size), have a finite pose with an orthonormal rotation and a finite stamp later
  // than the previous frame's at 6 decimals. Otherwise throws IoError naming the frame id
  // and the problem, and writes nothing. Also IoError when writing fails or after close().
  // A failed image write leaves the sequence as it was; a failed index append leaves the
  // writer refusing further frames (the index files would no longer agree).
  void write(const Frame& frame);
  // Flushes and closes the index files; idempotent. Throws IoError if a write failed.
  void close();

  [[nodiscard]] std::size_t frames_written() const { return frames_written_; }
  [[nodiscard]] const std::filesystem::path& directory() const { return dir_; }
  [[nodiscard]] bool is_open() const { return open_; }

 private:
  void validate(const Frame& frame) const;
  void append(std::ofstream& out, const std::filesystem::path& file, const std::string& line);

  std::filesystem::path dir_;
  PinholeCamera camera_;
  TumWriteOptions options_;
  std::ofstream rgb_index_;
  std::ofstream depth_index_;
  std::ofstream labels_index_;
  std::ofstream groundtruth_;
  std::optional<double> last_stamp_;  // rounded to 6 decimals, as written
  std::size_t frames_written_ = 0;
  bool open_ = false;
  bool failed_ = false;  // an index append failed
};

}  // namespace semex
