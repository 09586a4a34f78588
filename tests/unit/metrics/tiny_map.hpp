#pragma once
// A hand-made map shared by the metrics tests: resolution 1 m, K = 3, workspace of 4 x 4 x 4
// voxels (indices 0..3 per axis, 64 voxels), and these nodes:
//   (0,0,0) p = 0.9, classes (0.7, 0.2, 0.1)   occupied, class 0
//   (1,0,0) p = 0.8, classes (0.1, 0.1, 0.8)   occupied, class 2
//   (2,0,0) p = 0.2, never given classes        free, uniform classes
//   (3,3,3) p = 0.6, classes (0.5, 0.25, 0.25)  free at P_occ = 0.7 (occupied at 0.5)
//   (5,0,0) and (-1,0,0) p = 0.9                outside the workspace
// Every other voxel of the workspace is unknown (60 voxels).

#include <cmath>
#include <initializer_list>

#include "semex/mapping/semantic_octree.hpp"
#include "semex/sim/bvh.hpp"
#include "support/class_log_probs.hpp"

namespace semex::test {

inline constexpr int kTinyClasses = 3;

inline octomap::OcTreeKey key_at(int x, int y, int z) {
  return octomap::OcTreeKey(static_cast<octomap::key_type>(32768 + x),
                            static_cast<octomap::key_type>(32768 + y),
                            static_cast<octomap::key_type>(32768 + z));
}

inline float logit(double p) { return static_cast<float>(std::log(p / (1.0 - p))); }

inline Aabb box(float x0, float y0, float z0, float x1, float y1, float z1) {
  Aabb b;
  b.min = {x0, y0, z0};
  b.max = {x1, y1, z1};
  return b;
}

// Occupancy p at voxel (x, y, z) of a fresh node (log-odds start at 0), then classes.
inline void set_voxel(SemanticOcTree& tree, int x, int y, int z, double p) {
  tree.updateNode(key_at(x, y, z), logit(p));
}
inline void set_voxel(SemanticOcTree& tree, int x, int y, int z, double p,
                      std::initializer_list<float> classes) {
  set_voxel(tree, x, y, z, p);
  [[maybe_unused]] const bool ok =
      tree.integrate_class_log_likelihood(key_at(x, y, z), log_of(classes));
}

inline void fill_tiny_map(SemanticOcTree& tree) {
  set_voxel(tree, 0, 0, 0, 0.9, {0.7f, 0.2f, 0.1f});
  set_voxel(tree, 1, 0, 0, 0.8, {0.1f, 0.1f, 0.8f});
  set_voxel(tree, 2, 0, 0, 0.2);
  set_voxel(tree, 3, 3, 3, 0.6, {0.5f, 0.25f, 0.25f});
  set_voxel(tree, 5, 0, 0, 0.9, {0.1f, 0.8f, 0.1f});
  set_voxel(tree, -1, 0, 0, 0.9, {0.1f, 0.8f, 0.1f});
}

inline Aabb tiny_workspace() { return box(0, 0, 0, 4, 4, 4); }

// The 8 voxels of the depth-15 block at indices {0,1}^3, all with occupancy p and the same
// classes; OctoMap prunes them into one leaf when the last one is written.
inline void fill_pruned_block(SemanticOcTree& tree, double p, std::initializer_list<float> cls) {
  for (int i = 0; i < 8; ++i) set_voxel(tree, i & 1, (i >> 1) & 1, (i >> 2) & 1, p, cls);
}

}  // namespace semex::test
