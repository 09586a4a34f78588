#pragma once
// Read-only questions asked of the semantic octree by the planner, the exports and the
// pictures: what is at a point, what does a ray see first, which voxels lie in a box.
//
// Thread safety: every function here takes the tree by const reference, keeps no state
// and allocates only its own result, so any number of them may run concurrently on one
// tree. None may run concurrently with a write to the tree (updateNode, integrate_*,
// pruning, reading a file into it): OctoMap's nodes are plain pointers and a write may
// free the node a query is standing on. The fusion stage is the only writer; the pipeline
// guards the tree with a reader-writer lock (queries hold it shared, fusion exclusive).
//
// None of these throws: bad input (NaN, points outside the map, a zero ray direction) gets
// the documented "nothing there" answer, because they run inside per-ray and per-voxel loops.

#include <optional>
#include <vector>

// Also brings OcTreeKey and point3d (OctoMap's OcTreeKey.h does not compile on its own).
#include "semex/mapping/semantic_octree.hpp"

namespace semex {

enum class VoxelState { kUnknown, kFree, kOccupied };

// -- point queries ------------------------------------------------------------------------

// kOccupied when the voxel's occupancy is above the tree's threshold (tree.getOccupancyThres(),
// compared in log-odds as OctoMap's isNodeOccupied does), kFree when it is in the map at or
// below it, kUnknown when no node covers it. A pruned leaf answers for every voxel inside
// it. Points outside the tree's key range, or with a NaN coordinate, are kUnknown.
[[nodiscard]] VoxelState voxel_state(const SemanticOcTree& tree, const octomap::OcTreeKey& key);
[[nodiscard]] VoxelState voxel_state(const SemanticOcTree& tree, const octomap::point3d& point);

// The node's class probabilities (first K slots; the rest 0). Uniform over K for an
// unknown voxel or one whose classes were never observed.
[[nodiscard]] ClassArray class_distribution(const SemanticOcTree& tree,
                                            const octomap::OcTreeKey& key);
[[nodiscard]] ClassArray class_distribution(const SemanticOcTree& tree,
                                            const octomap::point3d& point);

// Index of the most likely class (lowest index on ties, so 0 for unknown / never-observed).
[[nodiscard]] int most_likely_class(const SemanticOcTree& tree, const octomap::OcTreeKey& key);
[[nodiscard]] int most_likely_class(const SemanticOcTree& tree, const octomap::point3d& point);

// The state of a node found by tree.search (nullptr: unknown).
[[nodiscard]] VoxelState node_state(const SemanticOcTree& tree, const SemanticOcTreeNode* node);

// -- ray visibility -----------------------------------------------------------------------

struct RayCastOptions {
  // Voxels whose entry distance along the ray is <= max_range (metres) are examined. 0
  // examines only the voxel of the origin; +inf runs to the edge of the map. Negative or
  // NaN casts no ray (returns nullopt).
  double max_range = 10.0;
  // Stop at the first unknown voxel and report it (state kUnknown) instead of looking
  // through it: for "is this line of sight known to be clear" questions.
  bool stop_at_unknown = false;
};

struct RayHit {
  octomap::OcTreeKey key;   // the depth-16 voxel where the ray stopped
  octomap::point3d centre;  // its centre
  // Distance along the ray from the origin to where it enters the voxel (0 when the
  // origin lies inside it): where the line of sight ends, not the centre distance.
  double distance = 0.0;
  VoxelState state = VoxelState::kOccupied;  // kUnknown only with stop_at_unknown
  // An unknown voxel lies between the origin (included) and this voxel (excluded).
  bool crossed_unknown = false;
};

// Walks the depth-16 voxels the ray passes through, in order (a 3-D DDA, Amanatides & Woo,
// as OctoMap's computeRayKeys), starting with the origin's own voxel, and returns the
// first occupied one (or, with stop_at_unknown, the first occupied or unknown one).
// nullopt when nothing is hit within max_range, the ray leaves the map first, the origin
// is outside the map or not finite, or the direction is zero or not finite (no ray: a
// degenerate direction is treated as "sees nothing", never guessed). The direction need
// not be normalised. An origin inside an occupied voxel returns that voxel at distance 0.
[[nodiscard]] std::optional<RayHit> cast_ray(const SemanticOcTree& tree,
                                             const octomap::point3d& origin,
                                             const octomap::point3d& direction,
                                             const RayCastOptions& options = {});

// -- box queries --------------------------------------------------------------------------

// Inclusive depth-16 key range.
struct KeyBox {
  octomap::OcTreeKey min, max;
};

// The keys of the voxels that contain a point of the closed box [min, max], clamped to the
// tree's key range. nullopt when the box is empty (min > max on an axis, or NaN) or lies
// entirely outside the map.
[[nodiscard]] std::optional<KeyBox> key_box(const SemanticOcTree& tree, const octomap::point3d& min,
                                            const octomap::point3d& max);

struct VoxelInfo {
  octomap::OcTreeKey key;                   // the leaf's key at its depth (its centre)
  octomap::point3d centre;                  // metres
  double size = 0.0;                        // edge length, metres (resolution * 2^(16 - depth))
  unsigned depth = 0;                       // 16 for a single voxel, less for a pruned leaf
  VoxelState state = VoxelState::kUnknown;  // kFree or kOccupied (leaves are known)
  int most_likely_class = 0;
  float occupancy = 0.5f;  // probability
};

// Every leaf of the tree that intersects the box [min, max] (metres), once each: a pruned
// leaf is reported once with its size, even when it reaches outside the box. Unknown
// space has no leaves and is not reported. Order: OctoMap's depth-first leaf order.
// (OctoMap's leaf_bbx_iterator also yields a pruned leaf that ends one key before the
// box; such leaves are filtered out here.)
[[nodiscard]] std::vector<VoxelInfo> voxels_in_box(const SemanticOcTree& tree,
                                                   const octomap::point3d& min,
                                                   const octomap::point3d& max);

// The inclusive key range of a leaf at `depth` whose iterator key is `key`.
[[nodiscard]] KeyBox leaf_key_range(const octomap::OcTreeKey& key, unsigned depth);

// Whether two inclusive key ranges share a key.
[[nodiscard]] bool key_boxes_overlap(const KeyBox& a, const KeyBox& b);

}  // namespace semex
