#pragma once
// config/pipeline.yaml: the threaded pipeline's queues, deadlines and oneTBB arenas
// (docs/architecture.md, Stages and threads, Profiling).
//
//   pipeline:
//     push_timeout_ms: 5        # block policy: how often a waiting producer re-checks stop
//     stop_timeout_ms: 1000     # how long a stop waits for the stage threads
//     pacing: fast              # semex run's simulated camera: real_time | fast
//     replan_lead_s: 1.0        # real_time: replan this long before the path ends
//     capture_checks: {max_speed_mps: 20, max_yaw_rate_deg_s: 720,
//                      relocalise_after_frames: 10}
//     edges:
//       capture_to_segmentation: {capacity: 4, policy: block}
//       ...                     # segmentation_to_projection, projection_to_fusion,
//                               # fusion_to_planning
//     stages:
//       capture: {budget_ms: 33.3}
//       segmentation: {budget_ms: 30, tbb_threads: 2}
//       ...                     # projection, fusion, planning
//
// tbb_threads exists only for the stages that run oneTBB inside (segmentation, projection,
// fusion, planning); writing it for capture is an unknown key.

#include <array>
#include <chrono>
#include <optional>
#include <string_view>

#include "pipeline/frame_queue.hpp"
#include "pipeline/frame_validator.hpp"
#include "semex/core/frame.hpp"

namespace semex {
class ConfigReader;
}

namespace semex::pipeline {

// Edge i joins stage i to stage i + 1.
enum class Edge : int {
  kCaptureToSegmentation = 0,
  kSegmentationToProjection,
  kProjectionToFusion,
  kFusionToPlanning
};
inline constexpr int kEdgeCount = 4;

// "capture_to_segmentation", ... (the keys of pipeline.edges).
[[nodiscard]] std::string_view edge_name(Edge edge);
// Whether the stage runs oneTBB inside, and so has a tbb_threads key.
[[nodiscard]] bool stage_uses_tbb(Stage stage);

// How the closed loop's simulated camera releases frames.
enum class CapturePacing {
  kRealTime,  // at the capture rate on the wall clock, as a camera does (never early)
  kFast,      // as fast as the pipeline takes them: the simulator waits for the pipeline and,
              // at the end of a path, for the planner (its clock is the frame count)
};

[[nodiscard]] std::string_view to_string(CapturePacing pacing);
[[nodiscard]] std::optional<CapturePacing> capture_pacing_from_string(std::string_view name);

struct EdgeConfig {
  int capacity = 4;  // frames, >= 1 (at most 1024)
  QueuePolicy policy = QueuePolicy::kBlock;
};

struct StageConfig {
  double budget_ms = 10.0;  // deadline for one frame's service time, (0, 60000]
  // oneTBB arena size for the stage's parallel loops: 0 = oneTBB's default (all cores),
  // else in [1, 256]. Unused (0) for stages without oneTBB.
  int tbb_threads = 0;
};

struct PipelineConfig {
  // Lossless by default: the simulator can wait for the pipeline, and a run without drops
  // builds the same map as the sequential mode. A real camera wants drop_newest or latest on
  // capture_to_segmentation, since it cannot be paused.
  std::array<EdgeConfig, kEdgeCount> edges{};
  // Indexed by Stage. Capture at 30 Hz has one frame period (100/3 ms).
  std::array<StageConfig, kStageCount> stages = {{
      {33.3, 0},  // capture
      {30.0, 2},  // segmentation
      {10.0, 2},  // projection
      {10.0, 2},  // fusion
      {30.0, 2},  // planning
  }};
  int push_timeout_ms = 5;     // [1, 1000]
  int stop_timeout_ms = 1000;  // [1, 600000]
  // The closed loop's camera in `semex run` (profile and stress always pace in real time, at
  // their --rate). Fast by default: the simulator need not wait for the wall clock, and a
  // mission then takes the pipeline's time rather than its flight time.
  CapturePacing pacing = CapturePacing::kFast;
  // Under kRealTime the planner replans when the vehicle is this close (seconds of flight)
  // to the end of its path, so the next plan is there before the vehicle stops; [0, 30].
  // Under kFast the planner waits for every captured frame to be mapped instead.
  double replan_lead_s = 1.0;
  // The capture stage's checks of every incoming frame (pose, sizes, stamps, motion bounds).
  FrameValidatorConfig capture_checks;

  [[nodiscard]] const EdgeConfig& edge(Edge e) const { return edges[static_cast<int>(e)]; }
  [[nodiscard]] const StageConfig& stage(Stage s) const { return stages[static_cast<int>(s)]; }
  [[nodiscard]] std::chrono::nanoseconds budget(Stage s) const;
  [[nodiscard]] std::chrono::nanoseconds push_timeout() const;
  [[nodiscard]] std::chrono::nanoseconds stop_timeout() const;
  // The queue options of one edge (name, capacity, policy, push_timeout as wait slice).
  [[nodiscard]] FrameQueueOptions queue_options(Edge e) const;

  void validate() const;  // throws InvalidField with the key path below `pipeline`
  // Reads the `pipeline` map of the document root (absent: the defaults).
  [[nodiscard]] static PipelineConfig from_config(const ConfigReader& root);
};

}  // namespace semex::pipeline
