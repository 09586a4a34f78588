#pragma once
// The finest-resolution voxels whose centres lie inside an axis-aligned box (the workspace),
// as an inclusive range of OctoMap keys per axis. Metrics count voxels through this range
// arithmetically instead of visiting every voxel, so a 145 x 30 x 8 m workspace at 0.4 m
// (~550k voxels) costs nothing beyond the map's own leaves.

#include <array>
#include <cstdint>

#include "semex/core/aabb.hpp"
#include "semex/mapping/voxel_key.hpp"  // OcTreeKey, kKeyOffset

namespace semex {

// OctoMap keys hold 16 bits per axis: voxel index = key - kKeyOffset, in [-32768, 32767].

struct VoxelBox {
  std::array<int, 3> min{0, 0, 0};     // inclusive key per axis
  std::array<int, 3> max{-1, -1, -1};  // inclusive key per axis; max < min: empty

  [[nodiscard]] bool empty() const { return max[0] < min[0] || max[1] < min[1] || max[2] < min[2]; }
  // Number of voxels in the box (0 when empty); uint64 because a box may span the whole
  // key range (2^48 voxels).
  [[nodiscard]] std::uint64_t count() const;
  [[nodiscard]] bool contains(const octomap::OcTreeKey& key) const {
    for (int a = 0; a < 3; ++a) {
      if (static_cast<int>(key[a]) < min[a] || static_cast<int>(key[a]) > max[a]) return false;
    }
    return true;
  }
  // Voxels of this box inside the axis-aligned key block [block_min, block_min + size - 1]
  // (an octree node of edge `size` keys): the product of the per-axis overlaps.
  [[nodiscard]] std::uint64_t overlap(const std::array<int, 3>& block_min, int size) const;
};

// The voxels (index = floor(p / resolution)) whose centre (index + 0.5) * resolution lies
// inside `bounds`, faces included. The centre is rounded to float and compared with the
// float bounds exactly as Aabb::contains and compute_surface_voxels do, so the box holds
// every ground-truth voxel of that workspace and nothing more. Clipped to the OctoMap key
// range. An invalid (min > max) or NaN box gives an empty VoxelBox.
// Throws semex::Error unless resolution is finite and positive.
[[nodiscard]] VoxelBox voxel_box_in_bounds(const Aabb& bounds, double resolution);

}  // namespace semex
