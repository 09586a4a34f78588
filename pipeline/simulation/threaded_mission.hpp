#pragma once
// The simulated closed loop in threaded mode: the runtime's ClosedLoop (closed_loop.hpp) with
// the simulator's camera (SimulatedCameraSource: the vehicle flies its path continuously and
// the camera renders at the capture rate) and vehicle (FlightController), and coverage
// measured against the scene's ground truth. The mission ends as ClosedLoop's does.
//
// Not deterministic: what the planner sees depends on thread timing. The sequential
// ExplorationMission is the deterministic reference; with fast pacing the planner waits for
// every frame, so both see the same kind of map at each plan.

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "pipeline/closed_loop.hpp"
#include "pipeline/exploration_mission.hpp"
#include "pipeline/pipeline_config.hpp"
#include "pipeline/simulation/flight_controller.hpp"
#include "pipeline/simulation/simulated_camera_source.hpp"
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

using ThreadedMissionResult = ClosedLoopResult;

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
  // Any thread, not a signal handler: ClosedLoop::request_stop.
  void request_stop() { loop_->request_stop(); }
  // Any thread, not a signal handler: ClosedLoop::request_finish.
  void request_finish() { loop_->request_finish(); }

  // After run(): the iteration records (0: the initial turn), the flown trajectory, the map.
  [[nodiscard]] const std::vector<IterationRecord>& records() const { return loop_->records(); }
  [[nodiscard]] std::vector<StampedPose> trajectory() const { return flight_->trajectory(); }
  [[nodiscard]] SharedMap& map() { return loop_->map(); }
  [[nodiscard]] const StagedPipeline& pipeline() const { return loop_->pipeline(); }
  [[nodiscard]] StagedPipeline& pipeline() { return loop_->pipeline(); }
  [[nodiscard]] const MissionConfig& config() const { return config_; }
  [[nodiscard]] int stuck_events() const { return loop_->stuck_events(); }
  // Frames rejected, by "<stage>: <reason>" (as ExplorationMission::rejected).
  [[nodiscard]] std::map<std::string, std::size_t> rejected() const { return loop_->rejected(); }
  // ClosedLoop::report.
  [[nodiscard]] nlohmann::json report(const ThreadedMissionResult& result) const {
    return loop_->report(result);
  }

 private:
  MissionConfig config_;
  double rate_hz_;
  Renderer renderer_;
  MissionGroundTruth ground_truth_;
  std::unique_ptr<FlightController> flight_;
  SimulatedCameraSource* camera_raw_ = nullptr;  // owned by source_ (directly or wrapped)
  std::unique_ptr<FrameSource> source_;          // what the capture stage reads
  std::unique_ptr<ClosedLoop> loop_;
};

}  // namespace semex::pipeline
