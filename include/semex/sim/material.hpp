#pragma once
// Surface appearance of a scene object: colours (linear RGB in [0, 1]), a procedural
// texture and roughness. Used only for the RGB image; labels and depth ignore it.

#include <Eigen/Core>
#include <limits>
#include <string>

namespace semex {

class ConfigReader;

enum class TextureKind { kNone, kPaint, kRust, kConcrete, kBrick, kMetal };

struct Material {
  std::string name;
  Eigen::Vector3f base_colour{0.5f, 0.5f, 0.5f};
  // Second colour of the texture: rust patches, mortar, paint wear.
  Eigen::Vector3f secondary_colour{0.3f, 0.3f, 0.3f};
  TextureKind texture = TextureKind::kNone;
  float texture_scale = 1.0f;  // metres per texture feature (brick length, rust patch size)
  float roughness = 0.7f;      // 0 = mirror-like highlight, 1 = fully diffuse
  // Below this world height the lower colour is used (a hull's antifouling band); NaN = off.
  float band_below_z = std::numeric_limits<float>::quiet_NaN();
  Eigen::Vector3f band_colour{0.45f, 0.1f, 0.08f};

  void validate() const;
  // Reads one material map (`name` comes from the map key). Colours are written as 0-255 RGB.
  [[nodiscard]] static Material from_config(ConfigReader r, const std::string& name);
};

}  // namespace semex
