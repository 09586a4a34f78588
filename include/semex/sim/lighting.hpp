#pragma once
// Sun, sky and atmosphere of a scene (linear RGB).

#include <Eigen/Core>

namespace semex {

class ConfigReader;

struct Lighting {
  float sun_azimuth_deg = 135.0f;   // from +x towards +y
  float sun_elevation_deg = 50.0f;  // above the horizon
  Eigen::Vector3f sun_colour{1.0f, 0.96f, 0.88f};
  float sun_intensity = 1.0f;
  Eigen::Vector3f ambient{0.33f, 0.36f, 0.40f};
  Eigen::Vector3f sky_zenith{0.28f, 0.45f, 0.75f};
  Eigen::Vector3f sky_horizon{0.75f, 0.82f, 0.90f};
  float haze_density = 0.002f;  // extinction per metre; colour -> haze_colour with distance
  Eigen::Vector3f haze_colour{0.78f, 0.82f, 0.86f};
  float exposure = 1.0f;  // linear gain before the display curve
  bool shadows = true;    // sun shadows from a shadow map

  [[nodiscard]] Eigen::Vector3f sun_direction() const;  // unit vector towards the sun
  void validate() const;
  [[nodiscard]] static Lighting from_config(ConfigReader r);
};

}  // namespace semex
