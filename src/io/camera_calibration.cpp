#include "semex/io/camera_calibration.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <string>
#include <system_error>

#include "semex/core/atomic_file.hpp"
#include "semex/core/config/config_document.hpp"
#include "semex/core/config/config_reader.hpp"
#include "semex/core/errors.hpp"
#include "semex/core/number_text.hpp"

namespace semex {
void CameraCalibration::validate() const {
  const PinholeCamera& c = camera;
  // 16-bit PNG dimensions are not the limit here; these bound a plausible depth camera.
  check_field(c.width >= 1 && c.width <= 16384, "width", "must be in [1, 16384]");
  check_field(c.height >= 1 && c.height <= 16384, "height", "must be in [1, 16384]");
  check_field(is_positive_finite(c.fx), "fx", "must be finite and > 0");
  check_field(is_positive_finite(c.fy), "fy", "must be finite and > 0");
  check_field(std::isfinite(c.cx), "cx", "must be finite");
  check_field(std::isfinite(c.cy), "cy", "must be finite");
  check_field(std::isfinite(c.min_range) && c.min_range >= 0.0, "min_range",
              "must be finite and >= 0");
  check_field(std::isfinite(c.max_range) && c.max_range > c.min_range, "max_range",
              "must be finite and greater than min_range");
  check_field(is_positive_finite(depth_scale), "depth_scale", "must be finite and > 0");
}

CameraCalibration CameraCalibration::from_config(const ConfigReader& root) {
  CameraCalibration cal;
  PinholeCamera& c = cal.camera;
  ConfigReader r = root.child(kCameraCalibrationKey);
  r.require("width", c.width)
      .require("height", c.height)
      .require("fx", c.fx)
      .require("fy", c.fy)
      .require("cx", c.cx)
      .require("cy", c.cy)
      .get("min_range", c.min_range)
      .get("max_range", c.max_range)
      .get("depth_scale", cal.depth_scale);
  r.finish();
  root.finish();
  r.validate(cal);
  return cal;
}

CameraCalibration CameraCalibration::load(const std::filesystem::path& file) {
  return from_config(ConfigDocument::load(file).reader());
}

void CameraCalibration::save(const std::filesystem::path& file) const {
  try {
    validate();
  } catch (const InvalidField& e) {
    throw IoError(file, std::string(kCameraCalibrationKey) + "." + e.field() + ": " + e.what());
  }
  const PinholeCamera& c = camera;
  std::string text =
      "# Camera of this sequence: pinhole intrinsics (pixels; pixel (u, v) has its centre at\n"
      "# (u, v)), valid range (metres) and depth PNG units per metre.\n";
  text += std::string(kCameraCalibrationKey) + ":\n";
  text += "  width: " + std::to_string(c.width) + "\n";
  text += "  height: " + std::to_string(c.height) + "\n";
  const std::array<std::pair<const char*, double>, 7> values = {{{"fx", c.fx},
                                                                 {"fy", c.fy},
                                                                 {"cx", c.cx},
                                                                 {"cy", c.cy},
                                                                 {"min_range", c.min_range},
                                                                 {"max_range", c.max_range},
                                                                 {"depth_scale", depth_scale}}};
  for (const auto& [key, value] : values)
    text += std::string("  ") + key + ": " + format_double(value) + "\n";

  // Complete or absent after a crash: a reader never sees half a calibration.
  write_file_atomically(file, text);
}

}  // namespace semex
