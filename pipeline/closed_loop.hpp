#pragma once
// The onboard closed loop: five stage threads. Capture (any FrameSource: a camera, a
// renderer), segmentation, projection and fusion (the StagedPipeline), and planning
// (PlanningStage, fed by the fusion stage's MapUpdate notices on the fusion_to_planning edge,
// reading the map under the reader lock, flying any VehicleLink). Nothing here knows of a
// simulator: a simulated mission is one composition of the loop (a rendered camera, a
// simulated vehicle, and a measure of coverage against its ground truth), a drone another.
//
// The mission ends when the planner is done or stuck, after the iteration limit or the time
// limit (the vehicle is ended, the source stops and the pipeline drains: nothing is in
// flight), on request_finish (the same drain), or on request_stop (frames still queued are
// counted in flight).
//
// Threads: run() on the caller's thread (it runs the capture stage's pipeline and waits);
// request_stop / request_finish from any thread but a signal handler; the accessors after
// run() returned. Ownership: the caller owns the source and the vehicle, which outlive the
// loop; the loop owns the pipeline, its map and the planning stage.
//
// Not deterministic: what the planner sees depends on thread timing, except under fast
// pacing with `block` edges, where the planner waits for every frame (PlanningStage).

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

#include "pipeline/closed_loop_config.hpp"
#include "pipeline/frame_source.hpp"
#include "pipeline/iteration_record.hpp"
#include "pipeline/pipeline_config.hpp"
#include "pipeline/planning_stage.hpp"
#include "pipeline/staged_pipeline.hpp"
#include "pipeline/vehicle_link.hpp"

namespace semex::pipeline {

struct ClosedLoopOptions {
  int iterations = 300;      // planning iterations at most
  double duration_s = 0.0;   // wall-clock limit; 0 = none
  bool measure_each = true;  // map metrics per iteration (PlanningStageOptions::measure_each)
  PipelineHooks hooks;       // test hooks of the four mapping stages
  std::function<void(int)> before_plan;  // the planning stage's (PlanningStageOptions)
  // The planning stage's map measure (PlanningStageOptions::measure); empty: the runtime's.
  std::function<void(const SemanticOcTree&, IterationRecord&)> measure;
};

struct ClosedLoopResult {
  PipelineResult pipeline;
  Termination termination = Termination::kRunning;
  double rate_hz_requested = 0.0;  // set by the owner of a paced source
  double rate_hz_achieved = 0.0;   // frames captured / wall time of the run
  std::uint64_t late_frames = 0;   // set by the owner of a paced source
  std::uint64_t grid_rebuilds = 0;
  QueueStats planning_queue;  // the fusion_to_planning edge
  double wall_s = 0.0;
};

class ClosedLoop {
 public:
  // Throws InvalidField / semex::Error for bad configurations, before any thread starts.
  ClosedLoop(ClosedLoopConfig config, PipelineConfig pipeline, MappingComponents components,
             FrameSource& source, VehicleLink& vehicle, std::uint64_t seed,
             ClosedLoopOptions options = {});
  ~ClosedLoop();
  ClosedLoop(const ClosedLoop&) = delete;
  ClosedLoop& operator=(const ClosedLoop&) = delete;

  // The initial turn on the spot, then the five threads (this one runs the pipeline and
  // waits); once only. Rethrows the first exception a stage threw, after every thread ended.
  [[nodiscard]] ClosedLoopResult run();
  // Stop at once (within the pipeline's stop_timeout).
  void request_stop();
  // The vehicle is ended and the source stops; the frames it has captured are still
  // segmented and fused (the pipeline drains, as at the time limit); the mission ends
  // stopped. A request_stop after it ends the drain at once.
  void request_finish();

  // After run(): the iteration records (0: the initial turn) and the map.
  [[nodiscard]] const std::vector<IterationRecord>& records() const { return planning_->records(); }
  [[nodiscard]] SharedMap& map() { return pipeline_->map(); }
  [[nodiscard]] const StagedPipeline& pipeline() const { return *pipeline_; }
  [[nodiscard]] StagedPipeline& pipeline() { return *pipeline_; }
  [[nodiscard]] const ClosedLoopConfig& config() const { return config_; }
  [[nodiscard]] int stuck_events() const { return planning_->stuck_events(); }
  // Frames rejected, by "<stage>: <reason>" (as ExplorationMission::rejected).
  [[nodiscard]] std::map<std::string, std::size_t> rejected() const;
  // {"pipeline": StagedPipeline::report, "termination", "pacing", "rate_hz_requested",
  //  "rate_hz_achieved", "late_frames", "planning": {"notices", "grid_rebuilds", "queue"}}
  [[nodiscard]] nlohmann::json report(const ClosedLoopResult& result) const;

 private:
  void on_fused(const Frame& frame, std::span<const VoxelUpdate> updates);
  void planning_thread();

  ClosedLoopConfig config_;
  ClosedLoopOptions options_;
  FrameSource& source_;
  VehicleLink& vehicle_;
  std::unique_ptr<StagedPipeline> pipeline_;
  std::unique_ptr<PlanningStage> planning_;
  std::atomic<bool> started_{false};

  std::mutex mutex_;  // guards planning_error_ and finished_
  std::condition_variable finished_cv_;
  bool finished_ = false;
  std::exception_ptr planning_error_;
  double planning_cpu_s_ = 0.0;  // the planning thread's, written by it before it ends
};

}  // namespace semex::pipeline
