#pragma once
// The closed loop in threaded mode (DESIGN §1, §5): the onboard runtime. Five stage threads:
// capture (SimulatedCameraSource: the vehicle flies its path continuously and the camera
// renders at the capture rate), segmentation, projection and fusion (the StagedPipeline,
// the same component calls as the sequential mission), and planning (PlanningStage, fed by
// the fusion stage's MapUpdate notices on the fusion_to_planning edge, reading the map under
// the reader lock). The mission ends when the planner is done or stuck, after the iteration
// limit or the time limit (the camera stops and the pipeline drains: nothing is in flight),
// on request_finish (a signal: the same drain), or on request_stop (frames still queued are
// counted in flight).
//
// Not deterministic: what the planner sees depends on thread timing. The sequential
// ExplorationMission is the deterministic reference; with fast pacing the planner waits for
// every frame, so both see the same kind of map at each plan.

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

#include "pipeline/closed_loop/flight_controller.hpp"
#include "pipeline/closed_loop/planning_stage.hpp"
#include "pipeline/closed_loop/simulated_camera_source.hpp"
#include "pipeline/exploration_mission.hpp"
#include "pipeline/pipeline_config.hpp"
#include "pipeline/staged_pipeline.hpp"
#include "semex/sim/renderer.hpp"

namespace semex::pipeline {

struct ThreadedMissionOptions {
  int iterations = 300;      // planning iterations at most
  double duration_s = 0.0;   // wall-clock limit; 0 = none
  double rate_hz = 0.0;      // capture rate; 0 = the camera's rate_hz
  bool measure_each = true;  // map metrics per iteration (PlanningStageOptions::measure_each)
  PipelineHooks hooks;       // test hooks of the four mapping stages
  std::function<void(int)> before_plan;  // the planning stage's (PlanningStageOptions)
  // Wrap the simulated camera and the segmenter (fault injection); identity when empty.
  std::function<std::unique_ptr<FrameSource>(std::unique_ptr<FrameSource>)> wrap_source;
  std::function<std::unique_ptr<Segmenter>(std::unique_ptr<Segmenter>)> wrap_segmenter;
};

struct ThreadedMissionResult {
  PipelineResult pipeline;
  Termination termination = Termination::kRunning;
  double rate_hz_requested = 0.0;
  double rate_hz_achieved = 0.0;  // frames captured / wall time of the run
  std::uint64_t late_frames = 0;  // frames the camera released later than their period
  std::uint64_t grid_rebuilds = 0;
  QueueStats planning_queue;  // the fusion_to_planning edge
  double wall_s = 0.0;
};

class ThreadedMission {
 public:
  // Throws InvalidField / semex::Error for bad configurations, before any thread starts.
  ThreadedMission(MissionConfig config, PipelineConfig pipeline, std::uint64_t seed,
                  ThreadedMissionOptions options = {});
  ~ThreadedMission();
  ThreadedMission(const ThreadedMission&) = delete;
  ThreadedMission& operator=(const ThreadedMission&) = delete;

  // Runs the mission on five threads (this one waits); once only. Rethrows the first
  // exception a stage threw, after every thread has ended.
  [[nodiscard]] ThreadedMissionResult run();
  // Any thread, not a signal handler: stop at once (within the pipeline's stop_timeout).
  void request_stop();
  // Any thread, not a signal handler: the camera stops, and the frames it has captured are
  // still segmented and fused (the pipeline drains, as at the time limit); the mission ends
  // stopped. A request_stop after it ends the drain at once.
  void request_finish();

  // After run(): the iteration records (0: the initial turn), the flown trajectory, the map.
  [[nodiscard]] const std::vector<IterationRecord>& records() const { return planning_->records(); }
  [[nodiscard]] std::vector<StampedPose> trajectory() const { return flight_->trajectory(); }
  [[nodiscard]] SharedMap& map() { return pipeline_->map(); }
  [[nodiscard]] const StagedPipeline& pipeline() const { return *pipeline_; }
  [[nodiscard]] StagedPipeline& pipeline() { return *pipeline_; }
  [[nodiscard]] const MissionConfig& config() const { return config_; }
  [[nodiscard]] int stuck_events() const { return planning_->stuck_events(); }
  // Frames rejected, by "<stage>: <reason>" (as ExplorationMission::rejected).
  [[nodiscard]] std::map<std::string, std::size_t> rejected() const;
  // {"pipeline": StagedPipeline::report, "rate_hz_requested", "rate_hz_achieved",
  //  "late_frames", "planning": {"notices", "grid_rebuilds", "queue": QueueStats}}
  [[nodiscard]] nlohmann::json report(const ThreadedMissionResult& result) const;

 private:
  void on_fused(const Frame& frame, std::span<const VoxelUpdate> updates);
  void planning_thread();

  MissionConfig config_;
  ThreadedMissionOptions options_;
  double rate_hz_;
  Renderer renderer_;
  std::unique_ptr<FlightController> flight_;
  std::unique_ptr<StagedPipeline> pipeline_;
  std::unique_ptr<PlanningStage> planning_;
  SimulatedCameraSource* camera_raw_ = nullptr;  // owned by source_ (directly or wrapped)
  std::unique_ptr<FrameSource> source_;          // what the capture stage reads
  std::atomic<bool> started_{false};

  std::mutex mutex_;  // guards error_ and finished_
  std::condition_variable finished_cv_;
  bool finished_ = false;
  std::exception_ptr planning_error_;
  double planning_cpu_s_ = 0.0;  // the planning thread's, written by it before it ends
};

}  // namespace semex::pipeline
