#include "semex/mapping/voxel_box.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "semex/core/errors.hpp"

namespace semex {

namespace {

constexpr int kMinIndex = -kKeyOffset;     // lowest voxel index an OctoMap key holds
constexpr int kMaxIndex = kKeyOffset - 1;  // highest

// The predicate of compute_surface_voxels: centre computed in double, rounded to float.
bool centre_inside(int index, double resolution, float lo, float hi) {
  const auto c = static_cast<float>((static_cast<double>(index) + 0.5) * resolution);
  return c >= lo && c <= hi;
}

// Inclusive index range [first, last] of one axis (first > last: empty). The closed form
// gives the answer up to round-off; a step or two of the exact predicate settles voxels
// whose centre lies on a face.
void axis_range(float lo, float hi, double resolution, int& first, int& last) {
  first = 0;
  last = -1;
  if (!(lo <= hi)) return;  // also rejects NaN
  const double f = std::ceil(static_cast<double>(lo) / resolution - 0.5);
  const double l = std::floor(static_cast<double>(hi) / resolution - 0.5);
  first = static_cast<int>(std::clamp(f, double{kMinIndex}, double{kMaxIndex} + 1.0));
  last = static_cast<int>(std::clamp(l, double{kMinIndex} - 1.0, double{kMaxIndex}));
  while (first > kMinIndex && centre_inside(first - 1, resolution, lo, hi)) --first;
  while (first <= last && !centre_inside(first, resolution, lo, hi)) ++first;
  while (last < kMaxIndex && centre_inside(last + 1, resolution, lo, hi)) ++last;
  while (last >= first && !centre_inside(last, resolution, lo, hi)) --last;
}

}  // namespace

std::uint64_t VoxelBox::count() const {
  if (empty()) return 0;
  std::uint64_t n = 1;
  for (int a = 0; a < 3; ++a) n *= static_cast<std::uint64_t>(max[a] - min[a] + 1);
  return n;
}

std::uint64_t VoxelBox::overlap(const std::array<int, 3>& block_min, int size) const {
  std::uint64_t n = 1;
  for (int a = 0; a < 3; ++a) {
    const int lo = std::max(min[a], block_min[a]);
    const int hi = std::min(max[a], block_min[a] + size - 1);
    if (hi < lo) return 0;
    n *= static_cast<std::uint64_t>(hi - lo + 1);
  }
  return n;
}

VoxelBox voxel_box_in_bounds(const Aabb& bounds, double resolution) {
  if (!(resolution > 0.0) || !std::isfinite(resolution)) {
    throw Error("metrics: resolution must be finite and positive, got " +
                std::to_string(resolution));
  }
  VoxelBox box;
  for (int a = 0; a < 3; ++a) {
    int first = 0;
    int last = -1;
    axis_range(bounds.min[a], bounds.max[a], resolution, first, last);
    if (first > last) return VoxelBox{};  // empty on one axis: empty box
    box.min[a] = first + kKeyOffset;
    box.max[a] = last + kKeyOffset;
  }
  return box;
}

}  // namespace semex
