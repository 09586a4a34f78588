#pragma once
// What an exploration mission records per iteration (one row of metrics.csv) and how it
// ended: shared by the sequential mission, the threaded closed loop and the reports. The map
// figures that need no ground truth (entropies, occupied voxels) are the runtime's own; the
// coverage columns are filled by whoever holds a ground truth (the simulated missions).

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "semex/core/aabb.hpp"
#include "semex/mapping/map_statistics.hpp"
#include "semex/mapping/semantic_octree.hpp"
#include "semex/planning/exploration_planner.hpp"

namespace semex {

// kTimeLimit: a threaded run's wall-clock duration (semex profile --duration) ran out.
enum class Termination { kRunning, kComplete, kStuck, kIterations, kStopped, kTimeLimit };

[[nodiscard]] const char* to_string(Termination t);

// One row of metrics.csv.
struct IterationRecord {
  int iteration = 0;        // 0: the initial turn
  std::string action;       // "turn", "planned", "global", "backoff", "complete", "stuck"
  double sim_time_s = 0.0;  // vehicle time at the end of the iteration
  double path_length_m = 0.0;
  double occupancy_entropy = 0.0;  // nats, over the workspace
  double semantic_entropy = 0.0;
  double view_gain = 0.0;  // of the pose flown to (unknown-voxel units)
  double best_gain = 0.0;  // G of the best branch
  std::size_t nodes = 0;   // RRT nodes
  std::uint64_t occupied_total = 0;
  std::vector<std::uint64_t> occupied_per_class;
  double coverage_total = 0.0;  // ground-truth surface coverage
  std::vector<double> coverage_per_class;
  // Coverage of the observable ground truth (the voxels some allowed pose sees); NaN for a
  // class with no observable voxel.
  double coverage_observable_total = 0.0;
  std::vector<double> coverage_observable_per_class;
  double planning_ms = 0.0;
  double mapping_ms = 0.0;  // segmentation + projection + fusion + grid, all frames
  double render_ms = 0.0;   // the simulated camera (not part of mapping)
  std::size_t frames = 0;   // frames fused in this iteration

  [[nodiscard]] double entropy_total() const { return occupancy_entropy + semantic_entropy; }
};

// What both loops record of a step: its planning time, tree size and best gain, and for a
// step flown or the end its action and view gain; logs a global plan and the end.
void record_step(const PlanStep& step, double gain_threshold, IterationRecord& record);

// The map figures of `record` that need no ground truth: the entropies and the occupied
// voxels, in all and per class.
void record_map_statistics(const MapStatistics& statistics, IterationRecord& record);
// The same, computed from `tree` inside `workspace`.
void measure_map_statistics(const SemanticOcTree& tree, const Aabb& workspace,
                            double occupied_threshold, IterationRecord& record);

}  // namespace semex
