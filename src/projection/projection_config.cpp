#include "semex/projection/projection_config.hpp"

#include <cmath>

#include "semex/core/config/config_reader.hpp"
#include "semex/core/errors.hpp"

namespace semex {

void ProjectionConfig::validate() const {
  check_field(pixel_stride >= 1 && pixel_stride <= 64, "pixel_stride", "must be in [1, 64]");
  check_field(
      std::isfinite(downsample_voxel) && downsample_voxel >= 0.0 && downsample_voxel <= 10.0,
      "downsample_voxel", "must be in [0, 10] metres (0 = off)");
  // Above 0.5 a "distribution" could be almost anything; 0 would reject float round-off.
  check_field(std::isfinite(probability_tolerance) && probability_tolerance > 0.0 &&
                  probability_tolerance <= 0.5,
              "probability_tolerance", "must be in (0, 0.5]");
}

ProjectionConfig ProjectionConfig::from_config(const ConfigReader& root) {
  ProjectionConfig c;
  ConfigReader r = root.child("projection");
  r.get("pixel_stride", c.pixel_stride)
      .get("downsample_voxel", c.downsample_voxel)
      .get("no_return_as_free", c.no_return_as_free)
      .get("reject_without_returns", c.reject_without_returns)
      .get("probability_tolerance", c.probability_tolerance);
  r.finish();
  r.validate(c);
  return c;
}

}  // namespace semex
