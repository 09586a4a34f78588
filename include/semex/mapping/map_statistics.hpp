#pragma once
// Whole-map statistics of a semantic octree inside the workspace (the entropies the gains use):
// total occupancy and semantic entropy, and voxel counts (unknown / free / occupied, and
// occupied per most likely class), all in finest-resolution voxels whose centre lies in
// the bounds.

#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <vector>

#include "semex/core/aabb.hpp"
#include "semex/mapping/semantic_octree.hpp"

namespace semex {

// The paper's occupancy threshold P_occ: a voxel is occupied when its probability is
// strictly greater than this.
inline constexpr double kDefaultOccupiedThreshold = 0.7;

struct MapStatistics {
  double resolution = 0.0;
  int num_classes = 0;
  double occupied_threshold = kDefaultOccupiedThreshold;

  // Sums over every voxel in bounds, in nats. A voxel with no node (never observed)
  // counts as p = 0.5 with uniform classes: ln 2 and ln K.
  double occupancy_entropy = 0.0;  // sum of H_o(p) = -p ln p - (1-p) ln(1-p)
  double semantic_entropy = 0.0;   // sum of H_s = sum_k -P_k ln P_k

  // voxels_in_bounds = unknown + free + occupied. "free" is every observed voxel that is
  // not occupied (p <= occupied_threshold), so it includes the uncertain ones with
  // 0.5 < p <= P_occ: the three counts partition the workspace.
  std::uint64_t voxels_in_bounds = 0;
  std::uint64_t unknown = 0;   // no node in the map
  std::uint64_t free = 0;      // node with p <= occupied_threshold
  std::uint64_t occupied = 0;  // node with p > occupied_threshold
  // Occupied voxels by most likely class (SemanticOcTreeNode::most_likely), size K.
  std::vector<std::uint64_t> occupied_per_class;

  // Keys: resolution, num_classes, occupied_threshold, occupancy_entropy, semantic_entropy,
  // voxels_in_bounds, unknown, free, occupied, occupied_per_class (array of K).
  // (The header only declares nlohmann::json; include <nlohmann/json.hpp> to use it.)
  [[nodiscard]] nlohmann::json to_json() const;
};

// Walks the tree's leaves that intersect the bounds (subtrees outside are skipped); a
// pruned leaf of depth d stands for 8^(16-d) voxels and counts only those whose centres lie
// in the bounds, without expanding it. Unknown voxels are counted as (voxels in bounds -
// voxels with a node), never visited one by one. Cost: O(leaves in bounds).
// Throws semex::Error unless occupied_threshold is in [0, 1].
[[nodiscard]] MapStatistics compute_map_statistics(
    const SemanticOcTree& tree, const Aabb& bounds,
    double occupied_threshold = kDefaultOccupiedThreshold);

// Binary entropy -p ln p - (1-p) ln(1-p) in nats, 0 at p = 0 and p = 1.
[[nodiscard]] double occupancy_entropy(double p);

// sum_k -P_k ln P_k of a node's class distribution (ln K when never observed).
[[nodiscard]] double semantic_entropy(const SemanticOcTreeNode& node, int num_classes);

}  // namespace semex
