#pragma once
// The open-loop mapping pipeline (docs/architecture.md, Stages and threads): capture ->
// segmentation -> projection -> fusion, as four std::threads joined by bounded FrameQueues
// configured from PipelineConfig, or the same component calls in order on the caller's thread
// (run_sequential). Each stage makes exactly the calls of the sequential chain of `semex map`
// (Segmenter::segment, CloudProjector::project, MapFuser::fuse split into prepare + apply), so with
// `block` on every edge both modes build the same map. The capture stage admits each frame the
// source delivers through a FrameValidator (pose, image sizes, stamps, motion bounds of
// pipeline.capture_checks) and rejects the rest with its reason.
//
// Frames: every frame the source offers is accounted for in FrameAccounting:
//   captured == completed (fused) + dropped (per edge and reason) + rejected (per stage and
//               reason; "capture: unreadable" for frames the source could not read)
//               + in flight at stop (queued, or held by a stage, when the run stopped)
// and check() is run at the end of every run (PipelineResult::check, logged when
// unbalanced).
//
// Stop: request_stop() (any thread) sets an atomic flag and stops every queue and the
// source; stage loops use timed pops and re-check the flag, a frame a stage takes after the
// stop is not worked on, a blocked push gives up within one push_timeout, and the frames
// left in the queues are drained and counted in flight. run() then waits at most
// stop_timeout for the threads (reported in PipelineResult::stop_timed_out when exceeded;
// the threads are still joined, since they use this object).
//
// oneTBB: each stage's component calls run inside the stage's own tbb::task_arena, sized
// from stages.<stage>.tbb_threads (0 = oneTBB's default), so one stage's parallel loops
// cannot take every worker from another's.
//
// Profiling: stage stamps (enqueued / started / finished, steady clock) go to the
// StageRecorder (service time, queue wait, deadline misses, capture -> map latency, queue
// depths) and to the ChromeTrace (one slice per frame and stage; map-lock slices).
//
// A StagedPipeline runs once (run or run_sequential); the map stays readable afterwards.

#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "pipeline/frame_accounting.hpp"
#include "pipeline/frame_queue.hpp"
#include "pipeline/frame_source.hpp"
#include "pipeline/frame_validator.hpp"
#include "pipeline/pipeline_config.hpp"
#include "pipeline/stage_shared_map.hpp"
#include "profiling/recorder/chrome_trace.hpp"
#include "profiling/recorder/stage_recorder.hpp"
#include "semex/core/class_set.hpp"
#include "semex/core/frame.hpp"
#include "semex/mapping/map_fuser.hpp"
#include "semex/mapping/mapping_config.hpp"
#include "semex/projection/cloud_projector.hpp"
#include "semex/projection/projection_config.hpp"
#include "semex/segmentation/segmentation_config.hpp"

namespace semex::pipeline {

// The component configurations of the mapping chain.
struct MappingChainConfig {
  ClassSet classes = ClassSet::shipyard_default();
  SegmentationConfig segmentation;
  ProjectionConfig projection;
  MappingConfig mapping;
  std::uint64_t seed = 1;  // the oracle segmenter's confusion
};

// The components one pipeline runs: the same objects whichever mode.
struct MappingComponents {
  std::unique_ptr<Segmenter> segmenter;
  std::unique_ptr<CloudProjector> projector;
  std::unique_ptr<MapFuser> fuser;
  std::unique_ptr<SemanticOcTree> tree;

  // Built as `semex map` builds them, for frames of `camera`. Throws what the components'
  // constructors throw (bad config, missing model).
  [[nodiscard]] static MappingComponents make(const MappingChainConfig& config,
                                              const PinholeCamera& camera);
};

// What became of a frame at a stage, as the after-stage hook is told.
enum class FrameOutcome {
  kForwarded,  // pushed into the next stage's queue
  kCompleted,  // fused into the map (fusion only)
  kRejected,   // bad input, counted with the stage's reason
  kDropped,    // refused by a full drop_newest / latest queue
  kInFlight,   // the run stopped while the frame was in this stage or its push
};

[[nodiscard]] std::string_view to_string(FrameOutcome outcome);

// Test hooks, called in the stage's own thread (the caller's in run_sequential), indexed by
// Stage. before_stage runs after the stage took the frame and before it works on it (for
// capture: after the source delivered it), so a test can stall a stage deterministically
// by blocking there (on a latch); after_stage runs once the stage is done with the frame.
// Planning has no stage here; its slots are unused.
struct PipelineHooks {
  using Before = std::function<void(const Frame&)>;
  using After = std::function<void(std::uint64_t frame_id, FrameOutcome outcome)>;
  std::array<Before, kStageCount> before_stage{};
  std::array<After, kStageCount> after_stage{};
};

// What travels on the projection -> fusion edge: the frame (with its stamps, for the
// recorder) and the cloud the projection made of it. Frame has no slot for a cloud.
// Told of every frame the fusion stage wrote into the map, in the fusion thread, after the
// map's write lock was released and before the frame counts as completed: the frame (stamps
// up to fusion finished) and the voxels it changed (MapFuser::last_applied_updates, valid
// only during the call). The closed loop hands these to its planner; what the listener
// throws fails the run as a fusion exception.
using FusionListener =
    std::function<void(const Frame& frame, std::span<const VoxelUpdate> updates)>;

struct ProjectedFrame {
  std::unique_ptr<Frame> frame;
  SemanticCloud cloud;
};

struct PipelineResult {
  bool threaded = false;
  FrameCounts counts;
  AccountingCheck check;
  std::vector<QueueStats> queues;     // the three edges used (threaded mode)
  std::uint64_t unreadable = 0;       // = counts.rejected[("capture", "unreadable")]
  std::uint64_t relocalisations = 0;  // the capture checks' (FrameValidator)
  bool stopped = false;               // a stop or finish was requested (by a caller or a failure)
  bool stop_timed_out = false;        // the threads took longer than stop_timeout to end
  std::chrono::nanoseconds stop_latency{0};  // stop request -> every stage ended
  std::chrono::nanoseconds wall{0};          // the whole run
  // Threaded mode: CPU seconds of each stage thread, by stage name (the thread itself; the
  // oneTBB and OpenCV workers it hands loops to are not in it).
  std::map<std::string, double> thread_cpu_s;

  // {"mode", "accounting": {FrameAccounting::to_json fields}, "queues": [...],
  //  "unreadable", "relocalisations", "stopped", "stop_timed_out", "stop_latency_ms", "wall_ms"}
  [[nodiscard]] nlohmann::json to_json() const;
};

class StagedPipeline {
 public:
  // Throws InvalidField for a bad config, semex::Error for missing components.
  StagedPipeline(PipelineConfig config, MappingComponents components, PipelineHooks hooks = {});
  ~StagedPipeline();
  StagedPipeline(const StagedPipeline&) = delete;
  StagedPipeline& operator=(const StagedPipeline&) = delete;

  // Four stage threads until the source runs out (and every frame is through) or stop is
  // requested. Rethrows the first exception a stage threw, after every thread has ended
  // (that stage's frame counted rejected "exception", the others stopped). Once only.
  [[nodiscard]] PipelineResult run(FrameSource& source);
  // The same stages in order on this thread, one frame at a time. Once only.
  [[nodiscard]] PipelineResult run_sequential(FrameSource& source);

  // Set before run(): see FusionListener.
  void set_fusion_listener(FusionListener listener) { fusion_listener_ = std::move(listener); }
  // The fusion stage's fuser: a FusionListener may read its last_applied_* during its call
  // (the fusion thread); nothing else may while the pipeline runs.
  [[nodiscard]] const MapFuser& fuser() const { return *fuser_; }

  // Any thread (not from a signal handler: it notifies condition variables).
  void request_stop();
  [[nodiscard]] bool stop_requested() const { return stop_.load(std::memory_order_acquire); }
  // Any thread, not a signal handler: the source stops, and the frames it delivered are still
  // worked on (the stages drain, as at the source's end); PipelineResult::stopped is set. A
  // request_stop after it ends the drain at once. Before run() it does nothing.
  void request_finish();

  // The map (readable from any thread, while running too).
  [[nodiscard]] SharedMap& map() { return map_; }
  [[nodiscard]] const SharedMap& map() const { return map_; }
  // Thread safe both: the closed loop's planner records its stage into them too.
  [[nodiscard]] profiling::StageRecorder& recorder() { return recorder_; }
  [[nodiscard]] const profiling::StageRecorder& recorder() const { return recorder_; }
  [[nodiscard]] profiling::ChromeTrace& trace() { return trace_; }
  [[nodiscard]] const profiling::ChromeTrace& trace() const { return trace_; }
  // The steady-clock time that is t = 0 of the trace and the report's series.
  [[nodiscard]] std::int64_t origin_ns() const { return origin_ns_; }
  [[nodiscard]] const FrameAccounting& accounting() const { return accounting_; }
  [[nodiscard]] const PipelineConfig& config() const { return config_; }
  // Everything for a JSON report: the result, the recorder's report and the map lock's.
  [[nodiscard]] nlohmann::json report(const PipelineResult& result) const;

 private:
  struct Arenas;
  struct Verdict;

  // Once only; builds the capture stage's FrameValidator for the source's camera.
  void start_once(const FrameSource& source);
  // The work of each stage on one frame, shared by both modes. An empty verdict reason is
  // acceptance.
  [[nodiscard]] Verdict segment(Frame& frame);
  [[nodiscard]] Verdict project(const Frame& frame, SemanticCloud& cloud);
  [[nodiscard]] Verdict fuse(const SemanticCloud& cloud);

  // Stamps `started`, runs the before hook; false when stop was requested meanwhile (the
  // frame is then counted in flight).
  [[nodiscard]] bool begin(Stage stage, Frame& frame);
  void finish(Stage stage, Frame& frame);
  void after(Stage stage, std::uint64_t frame_id, FrameOutcome outcome);
  // True when the stage forwards the frame; otherwise the frame ends here: it is released and
  // its outcome recorded (after()).
  [[nodiscard]] bool forwarded(Stage stage, std::unique_ptr<Frame>& frame, FrameOutcome outcome);
  // Captured-side bookkeeping of frames the source skipped since the last call.
  void account_unreadable(FrameSource& source);
  // The source's next frame, counted as captured and stamped; nullptr at the end (marks the
  // source ended). Shared by the threaded and the sequential loop.
  [[nodiscard]] std::unique_ptr<Frame> capture_next(FrameSource& source);
  // One stage's work on a frame, with its accounting, in both modes: kForwarded (accepted,
  // the caller hands it on), kCompleted (fusion accepted it), kRejected or kInFlight. A
  // component or hook that throws rejects the frame ("exception") and stops the run.
  [[nodiscard]] FrameOutcome work(Stage stage, Frame& frame, SemanticCloud* cloud);
  // Logs the failure (naming the frame, when there is one), keeps the first, stops the run.
  void fail(Stage stage, std::exception_ptr error, std::optional<std::uint64_t> frame_id = {});
  void stage_ended(Stage stage, std::int64_t cpu_ns);

  // Stage threads.
  void capture_loop(FrameSource& source);
  void segmentation_loop();
  void projection_loop();
  void fusion_loop();
  // Pops items of `in` until stop, or until its producer ended and it is empty; calls
  // handle(item) for each. Superseded items (latest) are counted dropped on the edge.
  template <class In, class Handle>
  void consume(FrameQueue<In>& in, Edge edge, Handle&& handle);
  // Pushes into `out`, counting a refusal as dropped ("full") or in flight (stopped).
  template <class Item>
  FrameOutcome forward(Stage stage, FrameQueue<Item>& out, Edge edge, Item item);
  void run_stage_thread(Stage stage, const std::function<void()>& body);
  void run_sequential_frame(std::unique_ptr<Frame> frame);

  [[nodiscard]] PipelineResult finish_run(bool threaded, FrameSource& source,
                                          std::chrono::steady_clock::time_point started);

  PipelineConfig config_;
  PipelineHooks hooks_;
  FusionListener fusion_listener_;
  std::optional<FrameValidator> validator_;  // the capture stage's; set when a run starts
  std::unique_ptr<Segmenter> segmenter_;
  std::unique_ptr<CloudProjector> projector_;
  std::unique_ptr<MapFuser> fuser_;
  std::unique_ptr<Arenas> arenas_;
  std::int64_t origin_ns_;
  profiling::StageRecorder recorder_;
  profiling::ChromeTrace trace_;
  SharedMap map_;
  FrameAccounting accounting_;

  FrameQueue<std::unique_ptr<Frame>> to_segmentation_;
  FrameQueue<std::unique_ptr<Frame>> to_projection_;
  FrameQueue<std::unique_ptr<ProjectedFrame>> to_fusion_;
  // Set by a stage when it ended normally: its output edge gets no more items.
  std::array<std::atomic<bool>, kEdgeCount> producer_done_{};

  std::atomic<bool> stop_{false};
  std::atomic<std::int64_t> finish_requested_ns_{0};  // 0: no request_finish
  std::atomic<bool> started_{false};
  std::atomic<bool> source_ended_{false};
  std::atomic<std::int64_t> stop_requested_ns_{0};
  std::uint64_t unreadable_seen_ = 0;  // the capture thread's

  // Guards running_, source_ and error_; run() waits on done_cv_ for the stages to end.
  std::mutex done_mutex_;
  std::condition_variable done_cv_;
  int running_ = 0;
  std::array<bool, kStageCount> stage_running_{};
  std::int64_t last_stage_ended_ns_ = 0;
  std::array<std::int64_t, kStageCount> stage_cpu_ns_{};  // set as each stage thread ends
  FrameSource* source_ = nullptr;                         // not owned; set while a run uses it
  std::exception_ptr error_;
};

}  // namespace semex::pipeline
