#include "semex/sim/procedural_texture.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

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

// floor() for texture coordinates (|x| < 2^31): without SSE4.1 the compiler calls libm's
// floorf, which dominated the texture lookups.
inline int fast_floor(float x) {
  const int i = static_cast<int>(x);
  return i - (static_cast<float>(i) > x ? 1 : 0);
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

namespace {

// fbm baked into a tileable 2D tile, so shading a pixel costs one bilinear lookup per noise
// term instead of dozens of lattice hashes (the renderer's budget is ~60 ns per pixel).
// The tile repeats every kPeriod texture units (kPeriod * texture_scale metres).
class NoiseTile {
 public:
  static constexpr int kSize = 512;          // texels, power of two
  static constexpr int kTexelsPerUnit = 32;  // so the tile spans kPeriod = 16 units
  static constexpr int kPeriod = kSize / kTexelsPerUnit;

  static const NoiseTile& instance() {
    static const NoiseTile tile;  // immutable after construction; thread-safe init
    return tile;
  }

  [[nodiscard]] float sample(float u, float v) const {
    const float x = u * kTexelsPerUnit, y = v * kTexelsPerUnit;
    const int x0 = fast_floor(x), y0 = fast_floor(y);
    const float fx = static_cast<float>(x0), fy = static_cast<float>(y0);
    const int ix = x0 & (kSize - 1), iy = y0 & (kSize - 1);
    const int jx = (ix + 1) & (kSize - 1), jy = (iy + 1) & (kSize - 1);
    const float tx = x - fx, ty = y - fy;
    const float a = texels_[iy * kSize + ix], b = texels_[iy * kSize + jx];
    const float c = texels_[jy * kSize + ix], d = texels_[jy * kSize + jx];
    return (lerp(a, b, tx) + (lerp(c, d, tx) - lerp(a, b, tx)) * ty) * (1.0f / 255.0f);
  }

 private:
  NoiseTile() : texels_(static_cast<std::size_t>(kSize) * kSize) {
    // Periodic value noise: lattice coordinates wrap at the octave's period, so the tile
    // joins seamlessly with itself.
    auto periodic = [](float u, float v, int period, std::uint32_t seed) {
      const float fu = std::floor(u), fv = std::floor(v);
      const int iu = static_cast<int>(fu), iv = static_cast<int>(fv);
      auto at = [&](int a, int b) {
        return lattice(((a % period) + period) % period, ((b % period) + period) % period, 0, seed);
      };
      const float tu = smooth(u - fu), tv = smooth(v - fv);
      return lerp(lerp(at(iu, iv), at(iu + 1, iv), tu),
                  lerp(at(iu, iv + 1), at(iu + 1, iv + 1), tu), tv);
    };
    for (int y = 0; y < kSize; ++y) {
      for (int x = 0; x < kSize; ++x) {
        const float u = static_cast<float>(x) / kTexelsPerUnit,
                    v = static_cast<float>(y) / kTexelsPerUnit;
        float sum = 0.0f, amplitude = 1.0f, norm = 0.0f;
        for (int o = 0; o < 4; ++o) {
          const int f = 1 << o;
          sum += amplitude * periodic(u * f, v * f, kPeriod * f, 7u + o);
          norm += amplitude;
          amplitude *= 0.5f;
        }
        // Stretch the fbm's narrow distribution back towards [0, 1].
        const float n = std::clamp((sum / norm - 0.5f) * 1.8f + 0.5f, 0.0f, 1.0f);
        texels_[static_cast<std::size_t>(y) * kSize + x] =
            static_cast<std::uint8_t>(std::lround(n * 255.0f));
      }
    }
  }
  std::vector<std::uint8_t> texels_;
};

// Independent-looking noise terms from one tile: each term samples it at its own offset.
inline float tile_noise(const Eigen::Vector2f& uv, float frequency, float offset) {
  return NoiseTile::instance().sample(uv.x() * frequency + offset,
                                      uv.y() * frequency - 0.61f * offset);
}

// Fine grain: one hashed value per grain cell, no interpolation (at this frequency a pixel
// spans about a cell, so smoothing would be invisible), and no tile lookup to miss cache.
inline float grain(const Eigen::Vector2f& uv, float frequency, std::uint32_t seed) {
  return lattice(fast_floor(uv.x() * frequency), fast_floor(uv.y() * frequency), 0, seed);
}

}  // namespace

Eigen::Vector3f surface_albedo(const Material& m, const Eigen::Vector3f& p,
                               const Eigen::Vector3f& n) {
  const Eigen::Vector3f q = p / m.texture_scale;
  const Eigen::Vector2f uv = planar_coords(q, n);
  Eigen::Vector3f base = m.base_colour;
  if (!std::isnan(m.band_below_z) && p.z() < m.band_below_z) base = m.band_colour;
  switch (m.texture) {
    case TextureKind::kNone:
      return base;
    case TextureKind::kPaint: {
      // Even paint with faint large-scale blotches and fine grain.
      const float v = 0.92f + 0.12f * tile_noise(uv, 0.5f, 1.3f) + 0.04f * grain(uv, 8.0f, 29u);
      return base * v;
    }
    case TextureKind::kRust: {
      // Paint broken by rust patches and vertical streaks (rust runs down).
      const float patches = tile_noise(uv, 1.0f, 3.7f);
      const float streaks = NoiseTile::instance().sample(uv.x() * 3.0f + 5.1f, uv.y() * 0.25f);
      const float rust = std::clamp((patches + 0.3f * streaks - 0.86f) * 5.0f, 0.0f, 1.0f);
      const float speckle = 0.9f + 0.2f * grain(uv, 6.0f, 63u);
      return (base * (1.0f - rust) + m.secondary_colour * rust) * speckle;
    }
    case TextureKind::kConcrete: {
      const float v = tile_noise(uv, 2.0f, 7.7f);
      const float stain = std::clamp((tile_noise(uv, 0.3f, 8.9f) - 0.55f) * 3.0f, 0.0f, 1.0f);
      return (base * (0.8f + 0.35f * v)) * (1.0f - 0.4f * stain) +
             m.secondary_colour * 0.4f * stain;
    }
    case TextureKind::kBrick: {
      // Running bond: bricks 1 x 0.5 texture units, mortar lines of 0.04 / 0.08 units.
      const float row = std::floor(uv.y() * 2.0f);
      const float shifted = uv.x() + 0.5f * std::fmod(std::abs(row), 2.0f);
      const float fu = shifted - std::floor(shifted);
      const float fv = uv.y() * 2.0f - row;
      const bool mortar = fu < 0.04f || fv < 0.08f;
      if (mortar) return m.secondary_colour * (0.9f + 0.2f * grain(uv, 10.0f, 91u));
      const float brick_tone = 0.8f + 0.4f * lattice(static_cast<std::int32_t>(std::floor(shifted)),
                                                     static_cast<std::int32_t>(row), 0, 42u);
      return base * brick_tone * (0.9f + 0.15f * grain(uv, 5.0f, 103u));
    }
    case TextureKind::kMetal: {
      // Corrugated panels: periodic ridges along the panel plus mild weathering.
      const float ridge = 0.85f + 0.15f * std::cos(uv.x() * 2.0f * static_cast<float>(M_PI) * 4.0f);
      const float wear = tile_noise(uv, 1.0f, 11.9f);
      return (base * ridge) * (0.85f + 0.25f * wear);
    }
  }
  return base;
}

}  // namespace semex
