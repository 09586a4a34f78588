#pragma once
// The text files of a TUM RGB-D sequence: `# comment` lines, then one record per line.
//   rgb.txt, depth.txt, labels.txt:  `timestamp filename`
//   groundtruth.txt:                 `timestamp tx ty tz qx qy qz qw` (T_W_C, optical frame)
// Fields are separated by blanks (commas are accepted too, as TUM's associate.py does).
// Stamps must increase strictly within a file. A last line without its newline is what an
// interrupted recording leaves; it is dropped (and reported), never half-trusted.
// Numbers are read and written locale-independently (std::from_chars / std::to_chars).

#include <Eigen/Geometry>
#include <cstddef>
#include <filesystem>
#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

namespace semex {

struct TumImageEntry {
  double stamp = 0.0;    // seconds
  std::string file;      // as written, relative to the sequence directory
  std::size_t line = 0;  // 1-based line in the index file
};

struct TumPoseEntry {
  double stamp = 0.0;
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();         // t_W_C
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();  // R_W_C, unit norm
  std::size_t line = 0;
};

template <class Entry>
struct TumIndex {
  std::vector<Entry> entries;
  bool dropped_unterminated_line = false;  // the file ended in a partial line
};
using TumImageIndex = TumIndex<TumImageEntry>;
using TumPoseIndex = TumIndex<TumPoseEntry>;

// A quaternion whose norm is further than this from 1 is an error; closer ones are
// normalised (TUM files print quaternions with 4 decimals).
inline constexpr double kQuaternionNormTolerance = 1e-3;

// Parse a whole index file from `in`; `file` names it in IoErrors ("<file>:<line>: ...").
[[nodiscard]] TumImageIndex parse_image_index(std::istream& in, const std::filesystem::path& file);
[[nodiscard]] TumPoseIndex parse_groundtruth(std::istream& in, const std::filesystem::path& file);
// The same from disk; a missing or unreadable file is an IoError naming it.
[[nodiscard]] TumImageIndex read_image_index(const std::filesystem::path& file);
[[nodiscard]] TumPoseIndex read_groundtruth(const std::filesystem::path& file);

// Writing. Lines carry no trailing newline.
// Header comment lines (each ending in '\n'), as TUM writes them.
[[nodiscard]] std::string image_index_header(std::string_view description);
[[nodiscard]] std::string groundtruth_header();
// The stamp with 6 decimals: "1.100000". Also the stem of the image file names.
[[nodiscard]] std::string format_stamp(double stamp);
// "1.100000 rgb/1.100000.png"
[[nodiscard]] std::string format_image_line(double stamp, std::string_view file);
// "1.100000 tx ty tz qx qy qz qw": the shortest text that reads back as the same doubles;
// the quaternion normalised with qw >= 0.
[[nodiscard]] std::string format_pose_line(double stamp, const Eigen::Isometry3d& T_W_C);

}  // namespace semex
