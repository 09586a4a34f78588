#pragma once
// What the vehicle does next, each planning iteration: the local receding-horizon step
// (NbvPlanner) while its tree finds a view worth flying to, global re-positioning
// (GlobalPlanner) when it does not, and the end of the mission when neither finds anything.
// Both closed loops (the sequential ExplorationMission and the threaded planning stage)
// call step() and fly what it returns, so they decide alike.
//
// One step:
// - In transit to a global goal: the next edge of the path (at most extension_range, so an
//   iteration stays one step of the same length as a local one), checked against the
//   current map. The transit ends when the goal is reached, when its view no longer gains
//   more than gain_threshold (seen on the way), or when the edge is blocked (then it counts
//   against the goal and a new plan is made at once).
// - Otherwise the local plan; kPlanned is flown, unless this is a comparison step (every
//   global.compare_every local steps) and the global goal's utility beats the local tree's
//   best: then the global plan's first edge.
// - Otherwise (done or stuck locally) a global plan; found: its first edge is flown.
// - Otherwise: kComplete when the local tree was fully grown, or kStuck when it had no
//   collision-free extension at all (the mission backs off).
//
// Thread safety: one per thread (plan() parallelises with oneTBB inside). Not copyable:
// the global planner refers to the local one.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "semex/core/waypoint.hpp"
#include "semex/planning/exploration_grid.hpp"
#include "semex/planning/global_planner.hpp"
#include "semex/planning/nbv_planner.hpp"

namespace semex {

enum class StepKind {
  kLocal,     // fly `next`, the first edge of the local plan's best branch
  kGlobal,    // fly `next`, an edge of the path to the global goal
  kComplete,  // no reachable view gains more than gain_threshold
  kStuck,     // nowhere to go from here: back off
};

[[nodiscard]] const char* to_string(StepKind kind);

struct PlanStep {
  StepKind kind = StepKind::kStuck;
  Waypoint next;
  // The local plan of this step; local.nodes == 0 when none was made (in transit).
  PlanResult local;
  // The global plan made in this step, if any (global_planned).
  bool global_planned = false;
  GlobalPlan global;
  double view_gain = 0.0;  // of `next` (local), or of the goal (global)
  std::int64_t total_ns = 0;
};

class ExplorationPlanner {
 public:
  // Throws InvalidField for a bad config (as NbvPlanner).
  ExplorationPlanner(PlannerConfig config, ViewFrustum frustum, Eigen::Vector3d body_half_extents,
                     std::uint64_t seed);
  ExplorationPlanner(const ExplorationPlanner&) = delete;
  ExplorationPlanner& operator=(const ExplorationPlanner&) = delete;

  [[nodiscard]] PlanStep step(const ExplorationGrid& grid, const Eigen::Vector3d& position,
                              double yaw);
  // The vehicle went somewhere else than planned (backed off): forget the kept branch and
  // any transit.
  void after_backoff();

  [[nodiscard]] bool in_transit() const { return !transit_.empty(); }
  [[nodiscard]] const Waypoint& goal() const { return goal_; }
  [[nodiscard]] const NbvPlanner& local() const { return local_; }
  // Global plans made so far.
  [[nodiscard]] std::size_t global_plans() const { return global_plans_; }

 private:
  // The next edge of the transit from `position`, or false (transit ended) when the goal's
  // view is spent or the edge is blocked.
  [[nodiscard]] bool transit_edge(const ExplorationGrid& grid, const Eigen::Vector3d& position,
                                  PlanStep& step);
  // Takes step.global as the transit (the local branch is dropped) and its first edge.
  [[nodiscard]] bool start_transit(const ExplorationGrid& grid, const Eigen::Vector3d& position,
                                   PlanStep& step);

  NbvPlanner local_;
  GlobalPlanner global_;
  std::vector<Waypoint> transit_;  // the rest of the path to goal_, goal last
  Waypoint goal_;
  std::size_t global_plans_ = 0;
  int local_steps_since_compare_ = 0;
};

// The best node of a local tree by the global planner's utility: view gain times
// exp(-distance_lambda * path length from the root); 0 for a tree of the root alone.
[[nodiscard]] double best_local_utility(const std::vector<PlannerNode>& tree,
                                        double distance_lambda);

}  // namespace semex
