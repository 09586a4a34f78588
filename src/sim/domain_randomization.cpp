#include "semex/sim/domain_randomization.hpp"

#include <algorithm>
#include <random>

#include "semex/core/config/config_reader.hpp"
#include "semex/core/errors.hpp"

namespace semex {
namespace {

void check_range(float lo, float hi, const char* field, float floor_value, float ceiling) {
  check_field(lo >= floor_value && hi <= ceiling && lo <= hi, field,
              "range must satisfy " + std::to_string(floor_value) +
                  " <= min <= max <= " + std::to_string(ceiling));
}

}  // namespace

void DomainRandomizationConfig::validate() const {
  check_field(colour_jitter >= 0.0f && colour_jitter <= 1.0f, "colour_jitter", "must be in [0, 1]");
  check_range(texture_scale_min, texture_scale_max, "texture_scale_min", 0.05f, 20.0f);
  check_range(sun_elevation_min_deg, sun_elevation_max_deg, "sun_elevation_min_deg", 1.0f, 90.0f);
  check_range(sun_intensity_min, sun_intensity_max, "sun_intensity_min", 0.0f, 10.0f);
  check_range(ambient_scale_min, ambient_scale_max, "ambient_scale_min", 0.0f, 10.0f);
  check_field(haze_density_max >= 0.0f && haze_density_max <= 1.0f, "haze_density_max",
              "must be in [0, 1]");
  check_range(exposure_min, exposure_max, "exposure_min", 0.05f, 10.0f);
}

DomainRandomizationConfig DomainRandomizationConfig::from_config(const ConfigReader& root) {
  DomainRandomizationConfig c;
  ConfigReader r = root.child("domain_randomization");
  r.get("texture_colours", c.texture_colours)
      .get("colour_jitter", c.colour_jitter)
      .get("texture_scales", c.texture_scales)
      .get("texture_scale_min", c.texture_scale_min)
      .get("texture_scale_max", c.texture_scale_max)
      .get("lighting", c.lighting)
      .get("sun_elevation_min_deg", c.sun_elevation_min_deg)
      .get("sun_elevation_max_deg", c.sun_elevation_max_deg)
      .get("sun_intensity_min", c.sun_intensity_min)
      .get("sun_intensity_max", c.sun_intensity_max)
      .get("ambient_scale_min", c.ambient_scale_min)
      .get("ambient_scale_max", c.ambient_scale_max)
      .get("haze", c.haze)
      .get("haze_density_max", c.haze_density_max)
      .get("exposure", c.exposure)
      .get("exposure_min", c.exposure_min)
      .get("exposure_max", c.exposure_max);
  r.finish();
  r.validate(c);
  return c;
}

Scene randomize_appearance(const Scene& base, const DomainRandomizationConfig& c,
                           std::uint64_t seed) {
  Scene scene = base;
  std::mt19937_64 rng(seed);
  auto uniform = [&rng](float lo, float hi) {
    return std::uniform_real_distribution<float>(lo, hi)(rng);
  };
  for (Material& m : scene.materials) {
    // Draw every number whether or not its switch is on, so turning one switch off does not
    // change what the others draw for the same seed.
    const float brightness = 1.0f + uniform(-c.colour_jitter, c.colour_jitter);
    Eigen::Vector3f tint, tint2;
    for (int k = 0; k < 3; ++k) tint[k] = 1.0f + uniform(-c.colour_jitter, c.colour_jitter);
    for (int k = 0; k < 3; ++k) tint2[k] = 1.0f + uniform(-c.colour_jitter, c.colour_jitter);
    const float scale = uniform(c.texture_scale_min, c.texture_scale_max);
    if (c.texture_colours) {
      m.base_colour = (m.base_colour.cwiseProduct(tint) * brightness).cwiseMin(1.0f).cwiseMax(0.0f);
      m.secondary_colour =
          (m.secondary_colour.cwiseProduct(tint2) * brightness).cwiseMin(1.0f).cwiseMax(0.0f);
      m.band_colour = (m.band_colour.cwiseProduct(tint) * brightness).cwiseMin(1.0f).cwiseMax(0.0f);
    }
    if (c.texture_scales) m.texture_scale *= scale;
  }
  Lighting& l = scene.lighting;
  const float azimuth = uniform(0.0f, 360.0f);
  const float elevation = uniform(c.sun_elevation_min_deg, c.sun_elevation_max_deg);
  const float intensity = uniform(c.sun_intensity_min, c.sun_intensity_max);
  const float ambient = uniform(c.ambient_scale_min, c.ambient_scale_max);
  const float haze = uniform(0.0f, c.haze_density_max);
  const float exposure = uniform(c.exposure_min, c.exposure_max);
  if (c.lighting) {
    l.sun_azimuth_deg = azimuth;
    l.sun_elevation_deg = elevation;
    l.sun_intensity = intensity;
    l.ambient *= ambient;
  }
  if (c.haze) l.haze_density = haze;
  if (c.exposure) l.exposure = exposure;
  return scene;
}

}  // namespace semex
