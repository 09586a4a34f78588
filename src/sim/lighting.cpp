#include "semex/sim/lighting.hpp"

#include <cmath>

#include "semex/core/config/config_reader.hpp"
#include "semex/core/errors.hpp"
#include "semex/sim/colour.hpp"

namespace semex {
Eigen::Vector3f Lighting::sun_direction() const {
  const float az = sun_azimuth_deg * static_cast<float>(M_PI) / 180.0f;
  const float el = sun_elevation_deg * static_cast<float>(M_PI) / 180.0f;
  return {std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)};
}

void Lighting::validate() const {
  check_field(sun_elevation_deg > 0.0f && sun_elevation_deg <= 90.0f, "sun_elevation_deg",
              "must be in (0, 90]");
  check_field(std::isfinite(sun_azimuth_deg), "sun_azimuth_deg", "must be finite");
  check_field(sun_intensity >= 0.0f && sun_intensity <= 10.0f, "sun_intensity",
              "must be in [0, 10]");
  check_field(haze_density >= 0.0f && haze_density <= 1.0f, "haze_density", "must be in [0, 1]");
  check_field(exposure > 0.0f && exposure <= 10.0f, "exposure", "must be in (0, 10]");
}

Lighting Lighting::from_config(ConfigReader r) {
  Lighting l;
  r.get("sun_azimuth_deg", l.sun_azimuth_deg)
      .get("sun_elevation_deg", l.sun_elevation_deg)
      .get("sun_intensity", l.sun_intensity)
      .get("haze_density", l.haze_density)
      .get("exposure", l.exposure)
      .get("shadows", l.shadows);
  read_srgb_colour(r, "sun_colour", l.sun_colour);
  read_srgb_colour(r, "ambient", l.ambient);
  read_srgb_colour(r, "sky_zenith_colour", l.sky_zenith);
  read_srgb_colour(r, "sky_horizon_colour", l.sky_horizon);
  read_srgb_colour(r, "haze_colour", l.haze_colour);
  r.finish();
  r.validate(l);
  return l;
}

}  // namespace semex
