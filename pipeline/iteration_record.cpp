#include "pipeline/iteration_record.hpp"

#include <spdlog/spdlog.h>

namespace semex {

const char* to_string(Termination t) {
  switch (t) {
    case Termination::kRunning:
      return "running";
    case Termination::kComplete:
      return "complete";
    case Termination::kStuck:
      return "stuck";
    case Termination::kIterations:
      return "iterations";
    case Termination::kStopped:
      return "stopped";
    case Termination::kTimeLimit:
      return "time_limit";
  }
  return "running";
}

namespace {

void log_global_plan(int iteration, const PlanStep& step) {
  if (!step.global_planned) return;
  const GlobalPlan& g = step.global;
  // A comparison step plans globally beside a local plan; only a flown global plan is news.
  if (step.local.status == PlanStatus::kPlanned && step.kind != StepKind::kGlobal) return;
  if (g.found) {
    spdlog::info(
        "iteration {}: {}; global re-positioning to ({:.1f}, {:.1f}, {:.1f}), view gain {:.0f}, "
        "{:.1f} m away ({} clusters, {} viewpoints scored, {:.1f} ms)",
        iteration,
        step.local.status == PlanStatus::kPlanned ? "the global goal beats the local tree"
                                                  : "the local tree found nothing",
        g.goal.position.x(), g.goal.position.y(), g.goal.position.z(), g.view_gain, g.path_length,
        g.clusters, g.evaluated, static_cast<double>(g.total_ns) / 1e6);
  } else {
    spdlog::info("iteration {}: no reachable viewpoint of {} frontier clusters gains enough",
                 iteration, g.clusters);
  }
}

void log_complete(int iteration, double gain_threshold) {
  spdlog::info(
      "iteration {}: no reachable view gains more than {} unknown voxels: exploration complete",
      iteration, gain_threshold);
}

}  // namespace

void record_step(const PlanStep& step, double gain_threshold, IterationRecord& r) {
  r.planning_ms = static_cast<double>(step.total_ns) / 1e6;
  r.nodes = step.local.nodes;
  r.best_gain = step.local.best_gain;
  log_global_plan(r.iteration, step);
  switch (step.kind) {
    case StepKind::kLocal:
    case StepKind::kGlobal:
      r.action = to_string(step.kind);
      r.view_gain = step.view_gain;
      break;
    case StepKind::kComplete:
      r.action = to_string(step.kind);
      log_complete(r.iteration, gain_threshold);
      break;
    case StepKind::kStuck:
      break;  // the loop decides: back off or end
  }
}

void record_map_statistics(const MapStatistics& s, IterationRecord& r) {
  r.occupancy_entropy = s.occupancy_entropy;
  r.semantic_entropy = s.semantic_entropy;
  r.occupied_total = s.occupied;
  r.occupied_per_class = s.occupied_per_class;
}

void measure_map_statistics(const SemanticOcTree& tree, const Aabb& workspace,
                            double occupied_threshold, IterationRecord& r) {
  record_map_statistics(compute_map_statistics(tree, workspace, occupied_threshold), r);
}

}  // namespace semex
