#pragma once
// The files `semex run` writes for a mission: metrics.csv, trajectory.txt, summary.json,
// the map exports and the pictures (map.png, coverage.png, entropy.png). All atomic.

#include <cstdint>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "pipeline/exploration_mission.hpp"

namespace semex::app {

// The header of metrics.csv: iteration, sim_time_s, path_length_m, entropy_total,
// occupancy_entropy, semantic_entropy, view_gain, best_gain, nodes, occupied_total,
// occupied_<class>..., coverage_total, coverage_<class>..., planning_ms, mapping_ms, frames
// (classes in id order), then action, render_ms, coverage_observable_total and
// coverage_observable_<class>... (coverage of the voxels some allowed pose sees).
[[nodiscard]] std::string metrics_csv_header(const ClassSet& classes);
[[nodiscard]] std::string metrics_csv_row(const IterationRecord& r);

struct RunInfo {
  std::uint64_t seed = 0;
  double wall_s = 0.0;
  std::string mode = "sequential";                     // "threaded" | "sequential"
  nlohmann::json pipeline = nlohmann::json::object();  // threaded: the pipeline's report
};

// What a finished mission leaves, whichever mode flew it (references: valid during the
// write_run_outputs call).
struct MissionOutcome {
  const MissionConfig& config;
  const SemanticOcTree& map;
  const std::vector<StampedPose>& trajectory;
  Termination termination = Termination::kRunning;
  std::size_t frames_fused = 0;
  std::map<std::string, std::size_t> rejected;  // "<stage>: <reason>" -> frames
  int stuck_events = 0;
};

[[nodiscard]] MissionOutcome outcome_of(const ExplorationMission& mission);

// Writes every output of the mission into `out` (created if missing): map.ot first,
// summary.json last (with the info's mode, its pipeline report when not empty, and
// "outputs_failed"); an output that fails costs none of the others, and the failures are
// thrown together at the end (IoError naming `out`).
void write_run_outputs(const MissionOutcome& mission, const std::vector<IterationRecord>& records,
                       const RunInfo& info, const std::filesystem::path& out);

}  // namespace semex::app
