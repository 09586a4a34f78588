#pragma once
// What the ground-truth surface metrics share (surface_coverage.cpp, fusion_versus_frames.cpp):
// the checks of their inputs, the map key of a ground-truth voxel index, and their ratios.

#include <cstdint>

#include "semex/mapping/semantic_octree.hpp"
#include "semex/sim/ground_truth.hpp"

namespace semex::detail {

// Throws semex::Error unless occupied_threshold is in [0, 1], the ground truth's resolution
// is the tree's (within 1e-9: otherwise the indices name other voxels) and every GT class id
// is in [0, K) of the tree.
void check_surface_inputs(const SemanticOcTree& tree, const GroundTruthSurface& gt,
                          double occupied_threshold);

// False for an index an OctoMap key cannot hold (the GT allows +-2^20 per axis).
[[nodiscard]] bool surface_voxel_key(const Eigen::Vector3i& index, octomap::OcTreeKey& key);

// num / den, NaN when den is 0: "nothing to measure" must not read as "measured and failed".
[[nodiscard]] double ratio(std::uint64_t num, std::uint64_t den);

}  // namespace semex::detail
