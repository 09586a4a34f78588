#pragma once
// The receding-horizon next-best-view planner (after Bircher et al.'s
// nbvplanner): grow an RRT of poses (position + yaw) from the vehicle inside the planner
// bounds, score each node by its view gain discounted with the path length to it, and
// return the first edge of the best branch; the rest of that branch seeds the next tree.
//
// Per plan():
// 1. The root is the vehicle's pose. The kept branch of the last plan is re-inserted as a
//    chain from the root, as long as its edges are still collision-free.
// 2. Growth: sample a point (the bounds, or a ball of sample_radius around the root), take
//    the nearest node (nanoflann kd-tree), step at most extension_range towards the sample,
//    and keep the node if the vehicle's box can fly the edge. Yaw: random, or the best
//    sector's. Nodes grow in rounds of initial_nodes; after each round the new nodes' view
//    gains are evaluated in parallel (oneTBB). Growth stops once a node's view gain exceeds
//    gain_threshold, or at max_nodes nodes (or 20 x max_nodes samples, when almost every
//    sample collides, so a plan always ends).
// 3. G(n) = G(parent) + view_gain(n) * exp(-lambda * cost(n)), cost = path length from the
//    root. The best node has the largest G; its branch is the plan.
// Outcomes: kPlanned (fly result.next), kDone (a tree grown to max_nodes has no node whose
// view gain exceeds the threshold: exploration is complete), kStuck (no collision-free
// extension at all, or samples ran out in a cramped spot before any node gained anything).
// When samples run out early but some node gains something, the plan goes there.
//
// Deterministic: the tree depends only on the seed, the grid and the inputs (the sampling
// is sequential, the parallel part writes one slot per node), not on the thread count.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <random>
#include <vector>

#include "semex/core/waypoint.hpp"
#include "semex/planning/exploration_grid.hpp"
#include "semex/planning/planner_config.hpp"
#include "semex/planning/view_gain.hpp"

namespace semex {

struct PlannerNode {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double yaw = 0.0;
  int parent = -1;         // index in the tree; -1 for the root
  double cost = 0.0;       // path length from the root (m)
  double view_gain = 0.0;  // gain of the view from this node
  double gain = 0.0;       // G(n): the branch's discounted gain up to this node
};

enum class PlanStatus { kPlanned, kDone, kStuck };

[[nodiscard]] const char* to_string(PlanStatus status);

struct PlanResult {
  PlanStatus status = PlanStatus::kStuck;
  Waypoint next;                 // kPlanned: the pose at the end of the first edge
  std::vector<Waypoint> branch;  // the best branch without the root (next == branch[0])
  double best_gain = 0.0;        // G of the best node
  double next_view_gain = 0.0;   // view gain of `next`
  double max_view_gain = 0.0;    // the largest view gain of any node (the done test)
  std::size_t nodes = 0;         // nodes in the tree (root included)
  std::size_t samples = 0;       // samples drawn
  std::size_t seeded = 0;        // nodes re-inserted from the last plan's branch
  std::int64_t total_ns = 0;
  std::int64_t gain_ns = 0;       // of total_ns, evaluating view gains
  std::vector<PlannerNode> tree;  // the whole tree, for inspection and pictures
};

class NbvPlanner {
 public:
  // body_half_extents: the vehicle's box in the body frame; edges are checked with the box
  // that contains it at every yaw, grown by config.safety_margin (collision_half_extents).
  // Throws InvalidField for a bad config.
  NbvPlanner(PlannerConfig config, ViewFrustum frustum, Eigen::Vector3d body_half_extents,
             std::uint64_t seed);

  [[nodiscard]] PlanResult plan(const ExplorationGrid& grid, const Eigen::Vector3d& position,
                                double yaw);
  // Forgets the kept branch (after the vehicle went elsewhere, e.g. backed off).
  void clear_branch() { kept_branch_.clear(); }
  [[nodiscard]] const std::vector<Waypoint>& kept_branch() const { return kept_branch_; }

  // Whether the vehicle's box can fly the straight segment a -> b: its centre stays inside
  // the planner bounds, its box on the grid, and every grid cell the swept box overlaps is
  // free for flight.
  [[nodiscard]] bool edge_is_free(const ExplorationGrid& grid, const Eigen::Vector3d& a,
                                  const Eigen::Vector3d& b) const;
  [[nodiscard]] bool box_is_free(const ExplorationGrid& grid, const Eigen::Vector3d& centre) const;

  [[nodiscard]] const PlannerConfig& config() const { return config_; }
  [[nodiscard]] const ViewFrustum& frustum() const { return frustum_; }
  // The yaw-independent box used for collision checks (half sizes, m; margin included).
  [[nodiscard]] const Eigen::Vector3d& check_half_extents() const { return check_half_; }
  // The grid cells [lo, hi] a box check from centre p to centre q examines: the box spanning
  // the collision box at both ends. False (a collision) when a centre is outside the bounds
  // or not finite, or the box leaves the grid. At p == q, the box is free exactly when none
  // of these cells blocks flight.
  [[nodiscard]] bool sweep_cells(const ExplorationGrid& grid, const Eigen::Vector3d& p,
                                 const Eigen::Vector3d& q, Eigen::Vector3i& lo,
                                 Eigen::Vector3i& hi) const;

 private:
  // Whether the vehicle's box moved straight from centre p to centre q (one step of an
  // edge) is free: both centres in the bounds, the box on the grid all the way, and no cell
  // that blocks flight met by the swept volume.
  [[nodiscard]] bool sweep_is_free(const ExplorationGrid& grid, const Eigen::Vector3d& p,
                                   const Eigen::Vector3d& q) const;
  [[nodiscard]] Eigen::Vector3d sample(const Eigen::Vector3d& root);
  [[nodiscard]] double random_yaw();

  PlannerConfig config_;
  ViewFrustum frustum_;
  Eigen::Vector3d check_half_;
  std::mt19937_64 rng_;
  std::vector<Waypoint> kept_branch_;
};

}  // namespace semex
