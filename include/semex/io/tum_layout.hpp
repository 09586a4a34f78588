#pragma once
// Names of the files and folders of a recorded sequence in the TUM RGB-D layout, shared by
// the writer and the reader so the two cannot drift apart.
//
//   calibration.yaml   camera_calibration: {width, height, fx, fy, cx, cy, min_range, ...}
//   rgb.txt            `timestamp filename`, one per line; the master list of frames
//   depth.txt          the same for the 16-bit depth PNGs
//   labels.txt         the same for the CV_8UC1 class-id PNGs (optional)
//   groundtruth.txt    `timestamp tx ty tz qx qy qz qw`: T_W_C, camera optical frame
//   rgb/ depth/ labels/   <stamp>.png, stamp with 6 decimals

namespace semex::tum {

inline constexpr const char* kCalibrationFile = "calibration.yaml";
inline constexpr const char* kRgbIndexFile = "rgb.txt";
inline constexpr const char* kDepthIndexFile = "depth.txt";
inline constexpr const char* kLabelsIndexFile = "labels.txt";
inline constexpr const char* kGroundtruthFile = "groundtruth.txt";
inline constexpr const char* kRgbDir = "rgb";
inline constexpr const char* kDepthDir = "depth";
inline constexpr const char* kLabelsDir = "labels";

}  // namespace semex::tum
