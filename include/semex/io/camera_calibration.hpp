#pragma once
// calibration.yaml of a recorded sequence: the pinhole intrinsics and range limits of the
// camera that took it and the depth PNG scale, as a map under `camera_calibration`:
//
//   camera_calibration:
//     width: 640          # required: width, height, fx, fy, cx, cy
//     height: 480
//     fx: 525.0
//     ...
//     min_range: 0.3      # optional, metres (PinholeCamera's defaults)
//     max_range: 10.0
//     depth_scale: 5000   # optional, depth PNG units per metre (TUM's 5000)

#include <filesystem>

#include "semex/core/pinhole_camera.hpp"
#include "semex/io/depth_encoding.hpp"

namespace semex {

class ConfigReader;

inline constexpr const char* kCameraCalibrationKey = "camera_calibration";

struct CameraCalibration {
  PinholeCamera camera;
  double depth_scale = kTumDepthScale;

  void validate() const;  // throws InvalidField

  // Reads the `camera_calibration` map of the document root; unknown keys, here and at the
  // top level, are ConfigErrors naming the file and key.
  [[nodiscard]] static CameraCalibration from_config(const ConfigReader& root);
  // Loads a calibration file. Its content errors are ConfigErrors (file and key path).
  [[nodiscard]] static CameraCalibration load(const std::filesystem::path& file);
  // Writes the file atomically (core/atomic_file.hpp: complete or absent). Numbers
  // are written so that load() gives back the same doubles. Throws IoError.
  void save(const std::filesystem::path& file) const;
};

}  // namespace semex
