#pragma once
// Merges the returns of a semantic cloud that fall into one world-aligned voxel, so the
// fusion sees one endpoint per voxel per frame, as it applies its updates
// (docs/architecture.md, Fusion).

#include <cstddef>

#include "semex/projection/semantic_cloud.hpp"

namespace semex {

// Groups points by the voxel key floor(p / voxel) and replaces each group of two or more by
// one point: the centroid, the nearest member's range (the fusion's p_hit is taken at a
// voxel's nearest return), the normalised geometric mean of the group's class
// distributions (docs/architecture.md, Fusion), and in cloud.returns the number of returns merged,
// which the fusion weighs the point by (a group of 9 outvotes a single return in a map voxel, as
// the 9 returns would). Singletons stay exactly as they are (returns 1). The result is sorted by
// voxel key (x, then y, then z), so it does not depend on input order. free_ray_ends are untouched.
// Returns the number of points merged away; voxel <= 0 does nothing and returns 0.
std::size_t downsample_voxels(SemanticCloud& cloud, double voxel);

}  // namespace semex
