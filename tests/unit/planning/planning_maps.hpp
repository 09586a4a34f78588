#pragma once
// Hand-made maps for the planner tests: a semantic octree with chosen voxels free or
// occupied (with a class), and the planner's grid over it.

#include <Eigen/Core>
#include <memory>
#include <stdexcept>

#include "semex/core/camera_config.hpp"
#include "semex/mapping/map_fuser.hpp"
#include "semex/mapping/voxel_key.hpp"
#include "semex/planning/exploration_grid.hpp"
#include "semex/planning/planner_config.hpp"
#include "semex/planning/view_gain.hpp"
#include "support/class_log_probs.hpp"

namespace semex::test {

inline constexpr double kRes = 0.5;  // exact in binary: cell boundaries at k / 2

[[nodiscard]] inline std::unique_ptr<SemanticOcTree> empty_tree(int classes = 5) {
  MappingConfig c;
  c.resolution = kRes;
  return make_semantic_octree(c, classes);
}

[[nodiscard]] inline octomap::OcTreeKey key_at(const Eigen::Vector3d& p) {
  octomap::OcTreeKey k;
  if (!VoxelGrid(kRes).point_to_key(p.x(), p.y(), p.z(), k)) throw std::out_of_range("key_at");
  return k;
}

// A grid over [0, size] at kRes with the bircher gain (uniform weights, no prior).
[[nodiscard]] inline ExplorationGrid bircher_grid(const Eigen::Vector3d& size) {
  return ExplorationGrid(Eigen::Vector3d::Zero(), size, kRes, 0.7,
                         VoxelGainModel(GainKind::kBircher, {0.2, 0.2, 0.2, 0.2, 0.2}), 0);
}

// Every voxel whose centre lies in [lo, hi] becomes free (log-odds -2).
inline void set_free_box(SemanticOcTree& tree, const Eigen::Vector3d& lo,
                         const Eigen::Vector3d& hi) {
  for (double z = lo.z(); z <= hi.z() + 1e-9; z += kRes) {
    for (double y = lo.y(); y <= hi.y() + 1e-9; y += kRes) {
      for (double x = lo.x(); x <= hi.x() + 1e-9; x += kRes) {
        tree.updateNode(key_at({x, y, z}), -2.0f);
      }
    }
  }
}

// The voxel at p becomes occupied (log-odds +2) with the class distribution `probs`.
inline void set_occupied(SemanticOcTree& tree, const Eigen::Vector3d& p,
                         std::initializer_list<float> probs = {0.1f, 0.1f, 0.6f, 0.1f, 0.1f}) {
  const octomap::OcTreeKey k = key_at(p);
  SemanticOcTreeNode* n = tree.search(k);
  const float current = n != nullptr ? n->getLogOdds() : 0.0f;
  tree.updateNode(k, 2.0f - current);
  (void)tree.integrate_class_log_likelihood(k, log_of(probs));
}

// The planner tests' camera: 512 x 288, 90 degrees, counting voxels up to 4 m.
[[nodiscard]] inline ViewFrustum planner_test_frustum() {
  const PinholeCamera cam = PinholeCamera::from_hfov(512, 288, 90.0, 0.3, 10.0);
  Eigen::Isometry3d T_B_C = Eigen::Isometry3d::Identity();
  T_B_C.linear() = R_body_optical();
  return ViewFrustum::of_camera(cam, T_B_C, 4.0);
}

// The planner tests' settings: Bircher's gain in a 20 x 10 x 5 m world, short edges.
[[nodiscard]] inline PlannerConfig planner_test_config() {
  PlannerConfig c;
  c.gain = GainKind::kBircher;
  c.class_weights = {0.2, 0.2, 0.2, 0.2, 0.2};
  c.bounds_min = {0.5, 0.5, 0.5};
  c.bounds_max = {19.5, 9.5, 4.5};
  c.extension_range = 1.0;
  c.initial_nodes = 20;
  c.max_nodes = 200;
  c.gain_range = 4.0;
  c.gain_threshold = 2.0;
  return c;
}

inline const Eigen::Vector3d kPlannerTestBody{0.3, 0.3, 0.15};

}  // namespace semex::test
