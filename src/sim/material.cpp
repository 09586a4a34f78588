#include "semex/sim/material.hpp"

#include <cmath>
#include <limits>

#include "semex/core/config/config_reader.hpp"
#include "semex/core/errors.hpp"
#include "semex/sim/colour.hpp"

namespace semex {
namespace {

constexpr std::pair<TextureKind, const char*> kTextureNames[] = {
    {TextureKind::kNone, "none"},   {TextureKind::kPaint, "paint"},
    {TextureKind::kRust, "rust"},   {TextureKind::kConcrete, "concrete"},
    {TextureKind::kBrick, "brick"}, {TextureKind::kMetal, "metal"}};

}  // namespace

void Material::validate() const {
  check_field(texture_scale > 0.01f && texture_scale < 1000.0f, "texture_scale",
              "must be in (0.01, 1000) metres");
  check_field(roughness >= 0.0f && roughness <= 1.0f, "roughness", "must be in [0, 1]");
}

Material Material::from_config(ConfigReader r, const std::string& name) {
  Material m;
  m.name = name;
  read_srgb_colour(r, "base_colour", m.base_colour);
  m.secondary_colour = m.base_colour * 0.5f;
  read_srgb_colour(r, "secondary_colour", m.secondary_colour);
  read_srgb_colour(r, "band_colour", m.band_colour);
  std::string texture = "none";
  r.get("texture", texture).get("texture_scale", m.texture_scale).get("roughness", m.roughness);
  bool known = false;
  for (const auto& [k, n] : kTextureNames) {
    if (texture == n) {
      m.texture = k;
      known = true;
    }
  }
  if (!known)
    r.fail("texture",
           "unknown texture '" + texture + "' (none, paint, rust, concrete, brick, metal)");
  if (r.has("band_below_z")) {
    double z = 0;
    r.get("band_below_z", z);
    // NaN would compare false everywhere (no band), silently; 1e300 is no float.
    if (!std::isfinite(z) || std::abs(z) > std::numeric_limits<float>::max()) {
      r.fail("band_below_z", "must be a finite height (m)");
    }
    m.band_below_z = static_cast<float>(z);
  }
  r.finish();
  r.validate(m);
  return m;
}

}  // namespace semex
