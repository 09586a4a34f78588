#include "semex/planning/exploration_planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>

#include "semex/core/ns_since.hpp"
#include "semex/planning/view_gain.hpp"

namespace semex {

const char* to_string(StepKind kind) {
  switch (kind) {
    case StepKind::kLocal:
      return "planned";
    case StepKind::kGlobal:
      return "global";
    case StepKind::kComplete:
      return "complete";
    case StepKind::kStuck:
      return "stuck";
  }
  return "stuck";
}

ExplorationPlanner::ExplorationPlanner(PlannerConfig config, ViewFrustum frustum,
                                       Eigen::Vector3d body_half_extents, std::uint64_t seed)
    : local_(std::move(config), frustum, body_half_extents, seed), global_(local_) {}

void ExplorationPlanner::after_backoff() {
  local_.clear_branch();
  transit_.clear();
}

bool ExplorationPlanner::transit_edge(const ExplorationGrid& grid, const Eigen::Vector3d& position,
                                      PlanStep& step) {
  const PlannerConfig& pc = local_.config();
  const double goal_gain = view_gain(grid, local_.frustum(), goal_.position, goal_.yaw).gain;
  if (goal_gain <= pc.gain_threshold) {
    transit_.clear();  // seen on the way: the local planner takes over here
    return false;
  }
  Waypoint next = transit_.front();
  const Eigen::Vector3d leg = next.position - position;
  const double length = leg.norm();
  const bool whole_leg = length <= pc.extension_range + 1e-9;
  if (!whole_leg) {
    next = {position + leg * (pc.extension_range / length), std::atan2(leg.y(), leg.x())};
  }
  if (!local_.edge_is_free(grid, position, next.position)) {
    global_.count_use(goal_.position);
    transit_.clear();
    return false;
  }
  if (whole_leg) transit_.erase(transit_.begin());
  if (transit_.empty()) global_.count_use(goal_.position);  // the goal is reached
  step.kind = StepKind::kGlobal;
  step.next = next;
  step.view_gain = goal_gain;
  return true;
}

bool ExplorationPlanner::start_transit(const ExplorationGrid& grid, const Eigen::Vector3d& position,
                                       PlanStep& step) {
  local_.clear_branch();
  goal_ = step.global.goal;
  transit_ = step.global.path;
  return transit_edge(grid, position, step);
}

double best_local_utility(const std::vector<PlannerNode>& tree, double distance_lambda) {
  double best = 0.0;
  for (std::size_t i = 1; i < tree.size(); ++i) {
    best = std::max(best, tree[i].view_gain * std::exp(-distance_lambda * tree[i].cost));
  }
  return best;
}

PlanStep ExplorationPlanner::step(const ExplorationGrid& grid, const Eigen::Vector3d& position,
                                  double yaw) {
  const auto t0 = std::chrono::steady_clock::now();
  PlanStep step;
  if (!transit_.empty() && transit_edge(grid, position, step)) {
    step.total_ns = ns_since(t0);
    return step;
  }
  step.local = local_.plan(grid, position, yaw);
  const GlobalPlannerConfig& g = local_.config().global;
  if (step.local.status == PlanStatus::kPlanned && g.enabled && g.compare_every > 0 &&
      ++local_steps_since_compare_ >= g.compare_every) {
    local_steps_since_compare_ = 0;
    step.global_planned = true;
    step.global = global_.plan(grid, position);
    ++global_plans_;
    const double global_utility =
        step.global.view_gain * std::exp(-g.distance_lambda * step.global.path_length);
    if (step.global.found &&
        global_utility > best_local_utility(step.local.tree, g.distance_lambda) &&
        start_transit(grid, position, step)) {
      step.total_ns = ns_since(t0);
      return step;
    }
  }
  if (step.local.status == PlanStatus::kPlanned) {
    step.kind = StepKind::kLocal;
    step.next = step.local.next;
    step.view_gain = step.local.next_view_gain;
    step.total_ns = ns_since(t0);
    return step;
  }
  if (g.enabled) {
    step.global_planned = true;
    step.global = global_.plan(grid, position);
    ++global_plans_;
    if (step.global.found && start_transit(grid, position, step)) {
      step.total_ns = ns_since(t0);
      return step;
    }
  }
  step.kind = step.local.status == PlanStatus::kStuck ? StepKind::kStuck : StepKind::kComplete;
  step.total_ns = ns_since(t0);
  return step;
}

}  // namespace semex
