#pragma once
// config/pipeline.yaml: the threaded pipeline's queues, deadlines and oneTBB arenas
// (DESIGN §5, §6).
//
//   pipeline:
//     push_timeout_ms: 5        # block policy: how often a waiting producer re-checks stop
//     stop_timeout_ms: 1000     # how long a stop waits for the stage threads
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
#include <string_view>

#include "pipeline/frame_queue.hpp"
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
