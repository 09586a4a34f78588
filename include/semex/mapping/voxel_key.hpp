#pragma once
// OctoMap's voxel addressing, reproduced for the fusion's ray casting so that it runs without
// a tree: key = floor(coordinate / resolution) + 32768 per axis (16 bits, depth 16), and the
// Morton code that orders keys as a depth-first walk of the octree visits them.

// OctoMap's OcTreeKey.h uses uint16_t, size_t and std::vector without including them.
// clang-format off
#include <cstddef>
#include <cstdint>
#include <vector>
#include <octomap/OcTreeKey.h>
// clang-format on

#include <cmath>

namespace semex {

inline constexpr int kTreeDepth = 16;
inline constexpr int kKeyOffset = 32768;  // OctoMap's tree_max_val

// Spreads the low 16 bits of v so that bit b lands at bit 3b.
[[nodiscard]] constexpr std::uint64_t spread_bits_3d(std::uint64_t v) {
  v &= 0xFFFFu;
  v = (v | (v << 16)) & 0x0000FF0000FFull;
  v = (v | (v << 8)) & 0x00F00F00F00Full;
  v = (v | (v << 4)) & 0x0C30C30C30C3ull;
  v = (v | (v << 2)) & 0x249249249249ull;
  return v;
}

// Inverse of spread_bits_3d: gathers bits 0, 3, 6, ... into the low 16 bits.
[[nodiscard]] constexpr std::uint32_t compact_bits_3d(std::uint64_t v) {
  v &= 0x249249249249ull;
  v = (v | (v >> 2)) & 0x0C30C30C30C3ull;
  v = (v | (v >> 4)) & 0x00F00F00F00Full;
  v = (v | (v >> 8)) & 0x0000FF0000FFull;
  v = (v | (v >> 16)) & 0xFFFFull;
  return static_cast<std::uint32_t>(v);
}

// Interleaves x, y, z as OctoMap's child index does at every level (x bit 0, y bit 1, z
// bit 2), so sorting by it lists voxels in depth-first order with children 0..7 in turn.
[[nodiscard]] inline std::uint64_t morton_code(const octomap::OcTreeKey& k) {
  return spread_bits_3d(k[0]) | (spread_bits_3d(k[1]) << 1) | (spread_bits_3d(k[2]) << 2);
}

[[nodiscard]] inline octomap::OcTreeKey key_of_morton(std::uint64_t m) {
  return octomap::OcTreeKey(static_cast<octomap::key_type>(compact_bits_3d(m)),
                            static_cast<octomap::key_type>(compact_bits_3d(m >> 1)),
                            static_cast<octomap::key_type>(compact_bits_3d(m >> 2)));
}

// Coordinate <-> key for one resolution, with OctoMap's arithmetic (double, floor), so a
// point gets the same key here as in an OcTree of that resolution.
class VoxelGrid {
 public:
  explicit VoxelGrid(double resolution) : resolution_(resolution), factor_(1.0 / resolution) {}

  [[nodiscard]] double resolution() const { return resolution_; }

  // False for a coordinate outside the tree's key range, NaN or inf (never undefined
  // behaviour: the range check comes before the integer conversion).
  [[nodiscard]] bool coord_to_key(double coordinate, octomap::key_type& key) const {
    const double scaled = factor_ * coordinate;
    if (!(scaled >= -kKeyOffset && scaled < kKeyOffset)) return false;
    // floor() by truncation and correction: the same value as std::floor for the range
    // checked above, without the libm call that x86-64's baseline ISA (no SSE4.1) needs.
    int index = static_cast<int>(scaled);
    if (scaled < static_cast<double>(index)) --index;
    key = static_cast<octomap::key_type>(index + kKeyOffset);
    return true;
  }
  [[nodiscard]] bool point_to_key(double x, double y, double z, octomap::OcTreeKey& key) const {
    return coord_to_key(x, key[0]) && coord_to_key(y, key[1]) && coord_to_key(z, key[2]);
  }
  // Centre of the voxel along one axis.
  [[nodiscard]] double key_to_coord(octomap::key_type key) const {
    return (static_cast<double>(static_cast<int>(key) - kKeyOffset) + 0.5) * resolution_;
  }

 private:
  double resolution_;
  double factor_;
};

}  // namespace semex
