#include "semex/sim/procedural_texture.hpp"

#include <algorithm>
#include <cmath>

namespace semex {
namespace {

inline std::uint32_t hash3(std::int32_t x, std::int32_t y, std::int32_t z, std::uint32_t seed) {
  // Integer hash (xorshift-multiply) of the lattice point: cheap and well mixed.
  std::uint32_t h = seed ^ 0x9E3779B9u;
  h ^= static_cast<std::uint32_t>(x) * 0x85EBCA6Bu;
  h = (h << 13) | (h >> 19);
  h ^= static_cast<std::uint32_t>(y) * 0xC2B2AE35u;
  h = (h << 13) | (h >> 19);
  h ^= static_cast<std::uint32_t>(z) * 0x27D4EB2Fu;
  h ^= h >> 16;
  h *= 0x7FEB352Du;
  h ^= h >> 15;
  h *= 0x846CA68Bu;
  h ^= h >> 16;
  return h;
}

inline float lattice(std::int32_t x, std::int32_t y, std::int32_t z, std::uint32_t seed) {
  return static_cast<float>(hash3(x, y, z, seed) >> 8) * (1.0f / 16777216.0f);
}

inline float smooth(float t) { return t * t * (3.0f - 2.0f * t); }
inline float lerp(float a, float b, float t) { return a + (b - a) * t; }

// Projects the world point onto the plane most facing the normal, so 2D patterns (bricks,
// panels) lie flat on walls and floors alike.
inline Eigen::Vector2f planar_coords(const Eigen::Vector3f& p, const Eigen::Vector3f& n) {
  const Eigen::Vector3f a = n.cwiseAbs();
  if (a.z() >= a.x() && a.z() >= a.y()) return {p.x(), p.y()};
  if (a.x() >= a.y()) return {p.y(), p.z()};
  return {p.x(), p.z()};
}

}  // namespace

float value_noise(const Eigen::Vector3f& p, std::uint32_t seed) {
  const float fx = std::floor(p.x()), fy = std::floor(p.y()), fz = std::floor(p.z());
  const auto ix = static_cast<std::int32_t>(fx), iy = static_cast<std::int32_t>(fy),
             iz = static_cast<std::int32_t>(fz);
  const float tx = smooth(p.x() - fx), ty = smooth(p.y() - fy), tz = smooth(p.z() - fz);
  const float c00 = lerp(lattice(ix, iy, iz, seed), lattice(ix + 1, iy, iz, seed), tx);
  const float c10 = lerp(lattice(ix, iy + 1, iz, seed), lattice(ix + 1, iy + 1, iz, seed), tx);
  const float c01 = lerp(lattice(ix, iy, iz + 1, seed), lattice(ix + 1, iy, iz + 1, seed), tx);
  const float c11 =
      lerp(lattice(ix, iy + 1, iz + 1, seed), lattice(ix + 1, iy + 1, iz + 1, seed), tx);
  return lerp(lerp(c00, c10, ty), lerp(c01, c11, ty), tz);
}

float fbm(const Eigen::Vector3f& p, int octaves, std::uint32_t seed) {
  float sum = 0.0f, amplitude = 1.0f, norm = 0.0f, frequency = 1.0f;
  for (int i = 0; i < octaves; ++i) {
    sum += amplitude * value_noise(p * frequency, seed + static_cast<std::uint32_t>(i) * 101u);
    norm += amplitude;
    amplitude *= 0.5f;
    frequency *= 2.03f;
  }
  return sum / norm;
}

Eigen::Vector3f surface_albedo(const Material& m, const Eigen::Vector3f& p,
                               const Eigen::Vector3f& n) {
  const Eigen::Vector3f q = p / m.texture_scale;
  Eigen::Vector3f base = m.base_colour;
  if (!std::isnan(m.band_below_z) && p.z() < m.band_below_z) base = m.band_colour;
  switch (m.texture) {
    case TextureKind::kNone:
      return base;
    case TextureKind::kPaint: {
      // Even paint with faint large-scale blotches and fine grain.
      const float v = 0.92f + 0.12f * fbm(q * 0.5f, 2, 11u) + 0.04f * value_noise(q * 8.0f, 12u);
      return base * v;
    }
    case TextureKind::kRust: {
      // Paint broken by rust patches and vertical streaks (rust runs down).
      const float patches = fbm(q, 4, 21u);
      const float streaks = value_noise({q.x() * 3.0f, q.y() * 3.0f, q.z() * 0.25f}, 22u);
      const float rust = std::clamp((patches + 0.3f * streaks - 0.70f) * 5.0f, 0.0f, 1.0f);
      const float grain = 0.9f + 0.2f * value_noise(q * 6.0f, 23u);
      return (base * (1.0f - rust) + m.secondary_colour * rust) * grain;
    }
    case TextureKind::kConcrete: {
      const float v = fbm(q * 2.0f, 4, 31u);
      const float stain = std::clamp((fbm(q * 0.3f, 2, 32u) - 0.55f) * 3.0f, 0.0f, 1.0f);
      return (base * (0.8f + 0.35f * v)) * (1.0f - 0.4f * stain) + m.secondary_colour * 0.4f * stain;
    }
    case TextureKind::kBrick: {
      // Running bond: bricks 1 x 0.5 texture units, mortar lines of 0.06 units.
      const Eigen::Vector2f uv = planar_coords(q, n);
      const float row = std::floor(uv.y() * 2.0f);
      const float shifted = uv.x() + 0.5f * std::fmod(std::abs(row), 2.0f);
      const float fu = shifted - std::floor(shifted);
      const float fv = uv.y() * 2.0f - row;
      const bool mortar = fu < 0.04f || fv < 0.08f;
      if (mortar) return m.secondary_colour * (0.9f + 0.2f * value_noise(q * 10.0f, 41u));
      const float brick_tone =
          0.8f + 0.4f * lattice(static_cast<std::int32_t>(std::floor(shifted)),
                                static_cast<std::int32_t>(row), 0, 42u);
      return base * brick_tone * (0.9f + 0.15f * value_noise(q * 5.0f, 43u));
    }
    case TextureKind::kMetal: {
      // Corrugated panels: periodic ridges along the panel plus mild weathering.
      const Eigen::Vector2f uv = planar_coords(q, n);
      const float ridge = 0.85f + 0.15f * std::cos(uv.x() * 2.0f * static_cast<float>(M_PI) * 4.0f);
      const float wear = fbm(q, 3, 51u);
      return (base * ridge) * (0.85f + 0.25f * wear);
    }
  }
  return base;
}

}  // namespace semex
