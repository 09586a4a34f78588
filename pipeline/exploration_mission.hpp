#pragma once
// The closed loop in sequential mode: sense, segment, project, fuse, plan, act,
// one stage call after another in this thread. Each stage is one member call on a plain
// component (Renderer, Segmenter, CloudProjector, MapFuser + ExplorationGrid, NbvPlanner),
// so the threaded pipeline can wrap the same calls in stage threads.
//
// One iteration: plan from the vehicle's pose, fly the first edge of the best branch while
// the camera renders at its rate, and fuse every frame of that flight. start() flies the
// initial turn on the spot, so the planner begins with its surroundings mapped. The
// ExplorationPlanner decides each step: a local edge, an edge of a global re-positioning
// flight, the end ("complete": no reachable view is worth flying to), or stuck; then the
// vehicle backs off along its flown path (or turns on the spot when there is none) and the
// mission ends "stuck" after max_stuck attempts in a row. Deterministic for a seed.

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "pipeline/closed_loop_config.hpp"
#include "pipeline/iteration_record.hpp"
#include "semex/core/camera_config.hpp"
#include "semex/core/class_set.hpp"
#include "semex/mapping/map_fuser.hpp"
#include "semex/mapping/mapping_config.hpp"
#include "semex/metrics/observability_config.hpp"
#include "semex/planning/exploration_grid.hpp"
#include "semex/planning/exploration_planner.hpp"
#include "semex/planning/planner_config.hpp"
#include "semex/projection/cloud_projector.hpp"
#include "semex/projection/projection_config.hpp"
#include "semex/segmentation/segmentation_config.hpp"
#include "semex/sim/ground_truth.hpp"
#include "semex/sim/renderer.hpp"
#include "semex/sim/scene.hpp"
#include "semex/sim/vehicle.hpp"

namespace semex {

// The component configurations a mission runs with.
struct MissionConfig {
  ClassSet classes;
  CameraConfig camera;
  VehicleConfig vehicle;
  Scene scene;
  SegmentationConfig segmentation;
  ProjectionConfig projection;
  MappingConfig mapping;
  PlannerConfig planner;
  int sky_class = 0;
  ObservabilityConfig observability;  // metrics.observable
};

// The closed loop's share of the configuration.
[[nodiscard]] ClosedLoopConfig closed_loop_config(const MissionConfig& config);

// The ground truth a mission measures coverage against: every surface voxel, and those some
// allowed pose sees.
struct MissionGroundTruth {
  GroundTruthSurface surface;
  GroundTruthSurface observable;
};

// The surface voxels of the scene and the observable ones (from the cache in
// config.observability's directory when it holds them, else computed and cached).
[[nodiscard]] MissionGroundTruth load_mission_ground_truth(const MissionConfig& config);

// Fills the map metrics of `record` (entropies, occupied counts, raw and observable
// coverage) from `tree`.
void measure_map(const SemanticOcTree& tree, const MissionConfig& config,
                 const MissionGroundTruth& ground_truth, IterationRecord& record);

class ExplorationMission {
 public:
  // Throws InvalidField / semex::Error for bad configurations (checked before anything runs).
  ExplorationMission(MissionConfig config, std::uint64_t seed);
  ~ExplorationMission();
  ExplorationMission(const ExplorationMission&) = delete;
  ExplorationMission& operator=(const ExplorationMission&) = delete;

  // Renders the start pose and turns on the spot (planner.initial_turn_deg). Record 0.
  [[nodiscard]] IterationRecord start();
  // One plan-fly-map iteration. Sets termination() to kComplete or kStuck when the mission
  // ends.
  [[nodiscard]] IterationRecord iterate();
  // Ends the mission from outside (iteration limit, stop signal).
  void finish(Termination why) {
    if (termination_ == Termination::kRunning) termination_ = why;
  }

  [[nodiscard]] Termination termination() const { return termination_; }
  [[nodiscard]] const SemanticOcTree& map() const { return *tree_; }
  [[nodiscard]] const ExplorationGrid& grid() const { return grid_; }
  // T_W_B at every rendered frame, with its stamp.
  [[nodiscard]] const std::vector<StampedPose>& trajectory() const { return trajectory_; }
  [[nodiscard]] const MissionConfig& config() const { return config_; }
  // Frames rejected by a stage, by "<stage>: <reason>".
  [[nodiscard]] const std::map<std::string, std::size_t>& rejected() const { return rejected_; }
  [[nodiscard]] std::size_t frames_fused() const { return frames_fused_; }
  [[nodiscard]] int stuck_events() const { return stuck_events_; }

 private:
  // Flies `path`, rendering and fusing each new frame; adds the timings to `record`.
  // record_flown: append the waypoints reached to the flown path (not when retracing it).
  // Returns whether the flight reached its last waypoint.
  bool fly(std::vector<Waypoint> path, IterationRecord& record, bool record_flown);
  // A time bound for flying `path` from the vehicle's pose that only a stuck vehicle hits.
  [[nodiscard]] double flight_timeout(const std::vector<Waypoint>& path) const;
  void map_frame(const StampedPose& pose, IterationRecord& record);
  void measure(IterationRecord& record) const;
  [[nodiscard]] std::vector<Waypoint> turn_on_spot(double degrees) const;

  MissionConfig config_;
  std::uint64_t seed_;
  Renderer renderer_;
  std::unique_ptr<Segmenter> segmenter_;
  CloudProjector projector_;
  MapFuser fuser_;
  std::unique_ptr<SemanticOcTree> tree_;
  ExplorationGrid grid_;
  ExplorationPlanner planner_;
  Vehicle vehicle_;
  MissionGroundTruth ground_truth_;

  Termination termination_ = Termination::kRunning;
  int iteration_ = 0;
  int stuck_in_a_row_ = 0;
  int stuck_events_ = 0;
  std::uint64_t next_frame_id_ = 0;
  std::size_t frames_fused_ = 0;
  std::vector<StampedPose> trajectory_;
  std::vector<Waypoint> flown_;  // the poses the vehicle reached, oldest first
  std::map<std::string, std::size_t> rejected_;
};

}  // namespace semex
