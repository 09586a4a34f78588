#pragma once
// The voxels a ray traverses (Amanatides & Woo's 3-D DDA), as OctoMap's computeRayKeys
// visits them: the origin's voxel first, then each voxel the segment enters, excluding the
// voxel of the end point. The arithmetic (float direction and length, double crossing
// distances, strict comparisons that break ties towards z, then y) follows OctoMap's so
// the `octomap` fusion mode and OctoMap's insertPointCloud clear exactly the same voxels
// (RayKeys.MatchesOctomapComputeRayKeys checks it on random rays). Written as a template
// with a visitor so the fusion marks voxels in its own buffers without a key list.

#include <algorithm>
#include <cmath>
#include <limits>

#include "semex/mapping/voxel_key.hpp"

namespace semex {

// Length of the segment origin -> end (m).
[[nodiscard]] inline float ray_length(const float origin[3], const float end[3]) {
  const float d[3] = {end[0] - origin[0], end[1] - origin[1], end[2] - origin[2]};
  return std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
}

// Moves `end` towards `origin` by `margin` metres, so that a free ray stops short of where
// its return (or its range limit) may lie. False, `end` unchanged, when the segment is not
// longer than the margin: nothing of it is left to clear.
[[nodiscard]] inline bool shorten_ray(const float origin[3], float end[3], float margin) {
  const float length = ray_length(origin, end);
  if (!(length > margin)) return false;
  const float keep = (length - margin) / length;
  for (int d = 0; d < 3; ++d) end[d] = origin[d] + (end[d] - origin[d]) * keep;
  return true;
}

// Calls visit(const octomap::OcTreeKey&) for every traversed voxel. Returns false, visiting
// nothing, when either point has no key (outside the map, or not finite). Origin and end
// in the same voxel: true, nothing visited.
template <class Visit>
bool for_each_ray_key(const VoxelGrid& grid, const float origin[3], const float end[3],
                      Visit&& visit) {
  octomap::OcTreeKey key_origin, key_end;
  if (!grid.coord_to_key(origin[0], key_origin[0]) ||
      !grid.coord_to_key(origin[1], key_origin[1]) ||
      !grid.coord_to_key(origin[2], key_origin[2]) || !grid.coord_to_key(end[0], key_end[0]) ||
      !grid.coord_to_key(end[1], key_end[1]) || !grid.coord_to_key(end[2], key_end[2])) {
    return false;
  }
  if (key_origin == key_end) return true;
  visit(key_origin);

  float direction[3] = {end[0] - origin[0], end[1] - origin[1], end[2] - origin[2]};
  // OctoMap: float products summed in float, square root in double, length kept as float.
  const float length = static_cast<float>(std::sqrt(static_cast<double>(
      direction[0] * direction[0] + direction[1] * direction[1] + direction[2] * direction[2])));
  for (float& d : direction) d /= length;

  int step[3];
  double t_max[3];
  double t_delta[3];
  const double resolution = grid.resolution();
  for (int i = 0; i < 3; ++i) {
    step[i] = direction[i] > 0.0f ? 1 : (direction[i] < 0.0f ? -1 : 0);
    if (step[i] != 0) {
      double border = grid.key_to_coord(key_origin[i]);
      border += static_cast<float>(step[i] * resolution * 0.5);
      t_max[i] = (border - origin[i]) / direction[i];
      t_delta[i] = resolution / std::fabs(direction[i]);
    } else {
      t_max[i] = std::numeric_limits<double>::max();
      t_delta[i] = std::numeric_limits<double>::max();
    }
  }

  octomap::OcTreeKey current = key_origin;
  while (true) {
    int dim;
    if (t_max[0] < t_max[1]) {
      dim = t_max[0] < t_max[2] ? 0 : 2;
    } else {
      dim = t_max[1] < t_max[2] ? 1 : 2;
    }
    current[dim] = static_cast<octomap::key_type>(current[dim] + step[dim]);
    t_max[dim] += t_delta[dim];
    if (current == key_end) return true;
    // Past the segment's end without meeting its voxel (round-off at a corner): stop.
    // std::min, not std::fmin: fmin's NaN rules make it a libm call per step.
    if (std::min(std::min(t_max[0], t_max[1]), t_max[2]) > length) return true;
    visit(current);
  }
}

}  // namespace semex
