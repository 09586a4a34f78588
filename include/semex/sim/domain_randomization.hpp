#pragma once
// Domain randomisation for dataset rendering (config key `domain_randomization`): each
// switch perturbs one aspect of appearance, never geometry, so labels and depth stay true.
// Seeded: the same (scene, config, seed) always gives the same variant.

#include <cstdint>

#include "semex/sim/scene.hpp"

namespace semex {

class ConfigReader;

struct DomainRandomizationConfig {
  bool texture_colours = true;  // per material: brightness, tint and secondary colour jitter
  float colour_jitter = 0.15f;  // relative, per channel
  bool texture_scales = true;   // per material: texture_scale times a factor in the range
  float texture_scale_min = 0.6f;
  float texture_scale_max = 1.6f;
  bool lighting = true;  // sun azimuth anywhere, elevation in range, intensity and ambient
  float sun_elevation_min_deg = 20.0f;
  float sun_elevation_max_deg = 80.0f;
  float sun_intensity_min = 0.6f;
  float sun_intensity_max = 1.3f;
  float ambient_scale_min = 0.7f;
  float ambient_scale_max = 1.3f;
  bool haze = true;
  float haze_density_max = 0.02f;  // uniform in [0, max]
  bool exposure = true;
  float exposure_min = 0.7f;
  float exposure_max = 1.4f;

  void validate() const;
  [[nodiscard]] static DomainRandomizationConfig from_config(const ConfigReader& root);
};

// A copy of `base` (sharing its geometry) with randomised materials and lighting.
[[nodiscard]] Scene randomize_appearance(const Scene& base, const DomainRandomizationConfig& config,
                                         std::uint64_t seed);

}  // namespace semex
