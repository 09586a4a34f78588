#include "pipeline/staged_pipeline.hpp"

#include <spdlog/spdlog.h>
#include <tbb/task_arena.h>

#include <nlohmann/json.hpp>
#include <string_view>
#include <utility>

#include "profiling/recorder/stage_names.hpp"
#include "profiling/recorder/thread_cpu.hpp"
#include "semex/core/errors.hpp"

namespace semex::pipeline {
namespace {

using profiling::stage_name;
using profiling::steady_now_ns;

constexpr std::string_view kRejectException = "exception";
constexpr std::string_view kRejectUnreadable = "unreadable";

PipelineConfig validated(PipelineConfig config) {
  config.validate();
  return config;
}

std::array<std::chrono::nanoseconds, kStageCount> budgets(const PipelineConfig& config) {
  std::array<std::chrono::nanoseconds, kStageCount> b{};
  for (int i = 0; i < kStageCount; ++i) b[i] = config.budget(static_cast<Stage>(i));
  return b;
}

Frame& frame_of(std::unique_ptr<Frame>& item) { return *item; }
Frame& frame_of(std::unique_ptr<ProjectedFrame>& item) { return *item->frame; }

Stage next_stage(Stage stage) { return static_cast<Stage>(static_cast<int>(stage) + 1); }

std::string what_of(const std::exception_ptr& error) {
  try {
    std::rethrow_exception(error);
  } catch (const std::exception& e) {
    return e.what();
  } catch (...) {
    return "unknown exception";
  }
}

nlohmann::json counts_json(const FrameCounts& c) {
  nlohmann::json dropped = nlohmann::json::object();
  for (const auto& [key, n] : c.dropped) dropped[key.first][key.second] = n;
  nlohmann::json rejected = nlohmann::json::object();
  for (const auto& [key, n] : c.rejected) rejected[key.first][key.second] = n;
  return {{"captured", c.captured},
          {"completed", c.completed},
          {"dropped", dropped},
          {"dropped_total", c.dropped_total()},
          {"rejected", rejected},
          {"rejected_total", c.rejected_total()},
          {"in_flight_at_stop", c.in_flight_at_stop}};
}

double to_ms(std::chrono::nanoseconds ns) { return static_cast<double>(ns.count()) * 1e-6; }

}  // namespace

std::string_view to_string(FrameOutcome outcome) {
  switch (outcome) {
    case FrameOutcome::kForwarded:
      return "forwarded";
    case FrameOutcome::kCompleted:
      return "completed";
    case FrameOutcome::kRejected:
      return "rejected";
    case FrameOutcome::kDropped:
      return "dropped";
    case FrameOutcome::kInFlight:
      return "in_flight";
  }
  return "?";
}

nlohmann::json PipelineResult::to_json() const {
  nlohmann::json accounting = counts_json(counts);
  accounting["balanced"] = check.balanced;
  accounting["check"] = check.description;
  return {{"mode", threaded ? "threaded" : "sequential"},
          {"accounting", accounting},
          {"queues", queues},
          {"unreadable", unreadable},
          {"relocalisations", relocalisations},
          {"stopped", stopped},
          {"stop_timed_out", stop_timed_out},
          {"stop_latency_ms", to_ms(stop_latency)},
          {"wall_ms", to_ms(wall)},
          {"thread_cpu_s", thread_cpu_s}};
}

MappingComponents MappingComponents::make(const MappingChainConfig& config,
                                          const PinholeCamera& camera) {
  const int k = config.classes.size();
  MappingComponents c;
  c.segmenter = make_segmenter(config.segmentation, config.classes, config.seed);
  c.projector = std::make_unique<CloudProjector>(config.projection, camera, k);
  c.fuser = std::make_unique<MapFuser>(config.mapping, k);
  c.tree = make_semantic_octree(config.mapping, k);
  return c;
}

// One arena per stage, so a stage's parallel loops get at most its configured share of
// the workers, whichever thread (stage thread or the sequential caller) runs them.
struct StagedPipeline::Arenas {
  std::array<std::unique_ptr<tbb::task_arena>, kStageCount> arena;

  explicit Arenas(const PipelineConfig& config) {
    for (int i = 0; i < kStageCount; ++i) {
      const int n = config.stages[i].tbb_threads;
      // The default-constructed arena is oneTBB's automatic size (naming `automatic` in a
      // conditional would ODR-use a constant this oneTBB version does not define out of line).
      arena[i] = n > 0 ? std::make_unique<tbb::task_arena>(n) : std::make_unique<tbb::task_arena>();
    }
  }
  template <class Fn>
  decltype(auto) run(Stage stage, Fn&& fn) {
    return arena[static_cast<int>(stage)]->execute(std::forward<Fn>(fn));
  }
};

struct StagedPipeline::Verdict {
  std::string reason;  // empty: accepted
  std::string detail;
  [[nodiscard]] bool ok() const { return reason.empty(); }
};

StagedPipeline::StagedPipeline(PipelineConfig config, MappingComponents components,
                               PipelineHooks hooks)
    : config_(validated(std::move(config))),
      hooks_(std::move(hooks)),
      segmenter_(std::move(components.segmenter)),
      projector_(std::move(components.projector)),
      fuser_(std::move(components.fuser)),
      arenas_(std::make_unique<Arenas>(config_)),
      origin_ns_(steady_now_ns()),
      recorder_(budgets(config_)),
      trace_(origin_ns_),
      map_(std::move(components.tree)),
      to_segmentation_(config_.queue_options(Edge::kCaptureToSegmentation)),
      to_projection_(config_.queue_options(Edge::kSegmentationToProjection)),
      to_fusion_(config_.queue_options(Edge::kProjectionToFusion)) {
  if (!segmenter_ || !projector_ || !fuser_) {
    throw Error("StagedPipeline: a segmenter, a projector and a fuser are needed");
  }
  map_.attach_trace(trace_);
}

StagedPipeline::~StagedPipeline() = default;

void StagedPipeline::start_once(const FrameSource& source) {
  if (started_.exchange(true)) throw Error("StagedPipeline: a pipeline runs only once");
  validator_.emplace(config_.capture_checks, source.camera());
}

void StagedPipeline::request_stop() {
  std::int64_t none = 0;
  (void)stop_requested_ns_.compare_exchange_strong(none, steady_now_ns());
  stop_.store(true, std::memory_order_release);
  to_segmentation_.request_stop();
  to_projection_.request_stop();
  to_fusion_.request_stop();
  {
    const std::lock_guard lock(done_mutex_);
    if (source_ != nullptr) source_->request_stop();
  }
  done_cv_.notify_all();
}

void StagedPipeline::request_finish() {
  const std::lock_guard lock(done_mutex_);
  if (source_ == nullptr) return;
  // Its own stamp, not stop_requested_ns_: a request_stop after it still gets its whole
  // stop_timeout; the stop latency counts from the earlier of the two.
  std::int64_t none = 0;
  (void)finish_requested_ns_.compare_exchange_strong(none, steady_now_ns());
  source_->request_stop();  // its next() is none: each stage ends once its queue is empty
}

// -- one stage's work ---------------------------------------------------------------------

StagedPipeline::Verdict StagedPipeline::segment(Frame& frame) {
  const SegmentationResult r =
      arenas_->run(Stage::kSegmentation, [&] { return segmenter_->segment(frame); });
  if (!r.ok()) return {std::string(to_string(r.reason)), r.detail};
  return {};
}

StagedPipeline::Verdict StagedPipeline::project(const Frame& frame, SemanticCloud& cloud) {
  ProjectionResult r = arenas_->run(Stage::kProjection, [&] { return projector_->project(frame); });
  if (!r.ok()) return {std::string(to_string(r.reason)), r.detail};
  cloud = std::move(r.cloud);
  return {};
}

StagedPipeline::Verdict StagedPipeline::fuse(const SemanticCloud& cloud) {
  // MapFuser::fuse is prepare + apply; prepare reads only the cloud, so only apply holds
  // the map's write lock and readers wait the shortest time.
  return arenas_->run(Stage::kFusion, [&]() -> Verdict {
    const FusionResult r = fuser_->prepare(cloud);
    if (!r.ok()) return {std::string(to_string(r.reason)), r.detail};
    map_.write([&](SemanticOcTree& tree) { (void)fuser_->apply(tree); });
    return {};
  });
}

bool StagedPipeline::begin(Stage stage, Frame& frame) {
  StageStamps& stamps = frame.at(stage);
  if (stamps.started_ns == 0) stamps.started_ns = steady_now_ns();
  if (stop_requested()) return false;
  if (const auto& hook = hooks_.before_stage[static_cast<int>(stage)]) hook(frame);
  return !stop_requested();
}

void StagedPipeline::finish(Stage stage, Frame& frame) {
  StageStamps& stamps = frame.at(stage);
  // Capture stamps its own end when the source delivers, before the hook.
  if (stamps.finished_ns == 0) stamps.finished_ns = steady_now_ns();
  recorder_.record_stage(stage, stamps);
  (void)trace_.add_stage(stage, frame.id, stamps);
}

bool StagedPipeline::forwarded(Stage stage, std::unique_ptr<Frame>& frame, FrameOutcome outcome) {
  if (outcome == FrameOutcome::kForwarded) return true;
  const std::uint64_t id = frame->id;
  frame.reset();
  after(stage, id, outcome);
  return false;
}

void StagedPipeline::after(Stage stage, std::uint64_t frame_id, FrameOutcome outcome) {
  if (const auto& hook = hooks_.after_stage[static_cast<int>(stage)]) hook(frame_id, outcome);
}

void StagedPipeline::fail(Stage stage, std::exception_ptr error,
                          std::optional<std::uint64_t> frame_id) {
  if (frame_id) {
    spdlog::error("pipeline: the {} stage failed on frame {}: {}", stage_name(stage), *frame_id,
                  what_of(error));
  } else {
    spdlog::error("pipeline: the {} stage failed: {}", stage_name(stage), what_of(error));
  }
  {
    const std::lock_guard lock(done_mutex_);
    if (!error_) error_ = std::move(error);
  }
  request_stop();
}

FrameOutcome StagedPipeline::work(Stage stage, Frame& frame, SemanticCloud* cloud) {
  const std::string_view name = stage_name(stage);
  Verdict verdict;
  try {
    if (!begin(stage, frame)) {
      accounting_.add_in_flight_at_stop();
      return FrameOutcome::kInFlight;
    }
    switch (stage) {
      case Stage::kSegmentation:
        verdict = segment(frame);
        break;
      case Stage::kProjection:
        verdict = project(frame, *cloud);
        break;
      case Stage::kFusion:
        verdict = fuse(*cloud);
        break;
      case Stage::kCapture: {
        // The frame itself comes from the source's next(); this is its admission check.
        FrameVerdict v = validator_->check(frame);
        if (v.relocalised) spdlog::warn("pipeline: capture: frame {}: {}", frame.id, v.detail);
        verdict = {std::move(v.reason), std::move(v.detail)};
        break;
      }
      default:
        break;  // planning is not a stage here
    }
  } catch (...) {
    // A component's own failure (not bad frame content, which is a verdict): this frame is
    // rejected and the run stops, since the next frame would most likely fail the same way.
    accounting_.add_rejected(name, kRejectException);
    fail(stage, std::current_exception(), frame.id);
    return FrameOutcome::kRejected;
  }
  finish(stage, frame);
  if (!verdict.ok()) {
    spdlog::warn("pipeline: {} rejected frame {} ({}): {}", name, frame.id, verdict.reason,
                 verdict.detail);
    accounting_.add_rejected(name, verdict.reason);
    return FrameOutcome::kRejected;
  }
  if (stage == Stage::kFusion) {
    if (fusion_listener_) {
      try {
        fusion_listener_(frame, fuser_->last_applied_updates());
      } catch (...) {
        accounting_.add_rejected(name, kRejectException);
        fail(stage, std::current_exception(), frame.id);
        return FrameOutcome::kRejected;
      }
    }
    accounting_.add_completed();
    recorder_.record_end_to_end(frame);
    return FrameOutcome::kCompleted;
  }
  return FrameOutcome::kForwarded;
}

void StagedPipeline::account_unreadable(FrameSource& source) {
  const std::uint64_t total = source.unreadable();
  if (total <= unreadable_seen_) return;
  const std::uint64_t n = total - unreadable_seen_;
  unreadable_seen_ = total;
  // The source offered these frames and could not deliver them: captured, then rejected by
  // capture, so the identity covers them too.
  accounting_.add_captured(n);
  accounting_.add_rejected(stage_name(Stage::kCapture), kRejectUnreadable, n);
}

// -- threaded mode ------------------------------------------------------------------------

template <class Item>
FrameOutcome StagedPipeline::forward(Stage stage, FrameQueue<Item>& out, Edge edge, Item item) {
  Frame& frame = frame_of(item);
  const std::uint64_t id = frame.id;
  // Set before the push: under `block` the time spent waiting for room is queue wait too.
  frame.at(next_stage(stage)).enqueued_ns = steady_now_ns();
  PushResult<Item> pushed = out.push(std::move(item));
  recorder_.record_queue_depth(out.name(), steady_now_ns(), out.depth());
  // A full `latest` edge dropped its oldest frame to make room for this one.
  if (pushed.evicted) {
    accounting_.add_dropped(edge_name(edge), kDropFull);
    pushed.evicted.reset();
  }
  FrameOutcome outcome = FrameOutcome::kForwarded;
  switch (pushed.status) {
    case PushStatus::kPushed:
      break;
    case PushStatus::kDroppedFull:
      accounting_.add_dropped(edge_name(edge), kDropFull);
      outcome = FrameOutcome::kDropped;
      break;
    case PushStatus::kStopped:
      accounting_.add_in_flight_at_stop();
      outcome = FrameOutcome::kInFlight;
      break;
  }
  pushed.item.reset();  // a refused frame ends here, counted
  after(stage, id, outcome);
  return outcome;
}

template <class In, class Handle>
void StagedPipeline::consume(FrameQueue<In>& in, Edge edge, Handle&& handle) {
  const typename FrameQueue<In>::Sink superseded = [this, edge](In /*dropped*/) {
    accounting_.add_dropped(edge_name(edge), kDropSuperseded);
  };
  const std::chrono::nanoseconds timeout = config_.push_timeout();
  std::atomic<bool>& upstream_done = producer_done_[static_cast<int>(edge)];
  while (!stop_requested()) {
    // Read before the pop: the producer sets it after its last push, so "done, and then
    // nothing to pop" means nothing will ever come.
    const bool done = upstream_done.load(std::memory_order_acquire);
    std::optional<In> item = in.pop(timeout, superseded);
    if (!item) {
      if (done) break;
      continue;
    }
    handle(std::move(*item));
  }
}

std::unique_ptr<Frame> StagedPipeline::capture_next(FrameSource& source) {
  const std::int64_t asked = steady_now_ns();
  std::unique_ptr<Frame> frame = source.next();
  account_unreadable(source);
  if (!frame) {
    source_ended_.store(true, std::memory_order_release);
    return nullptr;
  }
  accounting_.add_captured();
  StageStamps& stamps = frame->at(Stage::kCapture);
  // A pacing source stamps the start itself, so its waits do not count as service time.
  if (stamps.started_ns == 0) stamps.started_ns = asked;
  stamps.finished_ns = steady_now_ns();
  return frame;
}

void StagedPipeline::capture_loop(FrameSource& source) {
  while (!stop_requested()) {
    std::unique_ptr<Frame> frame = capture_next(source);
    if (!frame) break;
    if (!forwarded(Stage::kCapture, frame, work(Stage::kCapture, *frame, nullptr))) continue;
    (void)forward(Stage::kCapture, to_segmentation_, Edge::kCaptureToSegmentation,
                  std::move(frame));
  }
}

void StagedPipeline::segmentation_loop() {
  consume(to_segmentation_, Edge::kCaptureToSegmentation, [this](std::unique_ptr<Frame> frame) {
    if (!forwarded(Stage::kSegmentation, frame, work(Stage::kSegmentation, *frame, nullptr))) {
      return;
    }
    (void)forward(Stage::kSegmentation, to_projection_, Edge::kSegmentationToProjection,
                  std::move(frame));
  });
}

void StagedPipeline::projection_loop() {
  consume(to_projection_, Edge::kSegmentationToProjection, [this](std::unique_ptr<Frame> frame) {
    auto projected = std::make_unique<ProjectedFrame>();
    if (!forwarded(Stage::kProjection, frame,
                   work(Stage::kProjection, *frame, &projected->cloud))) {
      return;
    }
    projected->frame = std::move(frame);
    (void)forward(Stage::kProjection, to_fusion_, Edge::kProjectionToFusion, std::move(projected));
  });
}

void StagedPipeline::fusion_loop() {
  consume(to_fusion_, Edge::kProjectionToFusion, [this](std::unique_ptr<ProjectedFrame> item) {
    const std::uint64_t id = item->frame->id;
    const FrameOutcome outcome = work(Stage::kFusion, *item->frame, &item->cloud);
    item.reset();
    after(Stage::kFusion, id, outcome);
  });
}

void StagedPipeline::stage_ended(Stage stage, std::int64_t cpu_ns) {
  {
    const std::lock_guard lock(done_mutex_);
    stage_cpu_ns_[static_cast<int>(stage)] = cpu_ns;
    --running_;
    stage_running_[static_cast<int>(stage)] = false;
    last_stage_ended_ns_ = steady_now_ns();
  }
  done_cv_.notify_all();
}

void StagedPipeline::run_stage_thread(Stage stage, const std::function<void()>& body) {
  try {
    body();
  } catch (...) {
    // Outside any frame's work (work() catches its own): the source, or the bookkeeping.
    fail(stage, std::current_exception());
  }
  // Whether it ended or failed, nothing more comes out of this stage.
  if (stage != Stage::kFusion) {
    producer_done_[static_cast<int>(stage)].store(true, std::memory_order_release);
  }
  std::int64_t cpu_ns = 0;
  try {
    cpu_ns = profiling::this_thread_cpu_time().count();
  } catch (const std::exception& e) {
    spdlog::debug("pipeline: no CPU time for the {} thread: {}", stage_name(stage), e.what());
  }
  stage_ended(stage, cpu_ns);
}

PipelineResult StagedPipeline::run(FrameSource& source) {
  start_once(source);
  const auto started = std::chrono::steady_clock::now();
  constexpr std::array<Stage, 4> kStages = {Stage::kCapture, Stage::kSegmentation,
                                            Stage::kProjection, Stage::kFusion};
  {
    const std::lock_guard lock(done_mutex_);
    source_ = &source;
    running_ = static_cast<int>(kStages.size());
    for (const Stage s : kStages) stage_running_[static_cast<int>(s)] = true;
  }
  if (stop_requested()) source.request_stop();  // stopped before the run began

  std::vector<std::thread> threads;
  threads.reserve(kStages.size());
  try {
    threads.emplace_back(
        [this, &source] { run_stage_thread(Stage::kCapture, [&] { capture_loop(source); }); });
    threads.emplace_back(
        [this] { run_stage_thread(Stage::kSegmentation, [this] { segmentation_loop(); }); });
    threads.emplace_back(
        [this] { run_stage_thread(Stage::kProjection, [this] { projection_loop(); }); });
    threads.emplace_back([this] { run_stage_thread(Stage::kFusion, [this] { fusion_loop(); }); });
  } catch (...) {
    // A thread could not be started: the started ones stop, then the error goes up.
    request_stop();
    {
      const std::lock_guard lock(done_mutex_);
      running_ -= static_cast<int>(kStages.size() - threads.size());
    }
    for (auto& t : threads) t.join();
    throw;
  }

  // Until every stage has ended; once stop is requested, at most stop_timeout longer.
  bool timed_out = false;
  std::vector<std::string> late;
  {
    std::unique_lock lock(done_mutex_);
    done_cv_.wait(lock, [this] { return running_ == 0 || stop_requested(); });
    if (running_ > 0) {
      const auto requested = std::chrono::steady_clock::time_point(
          std::chrono::duration_cast<std::chrono::steady_clock::duration>(
              std::chrono::nanoseconds(stop_requested_ns_.load())));
      timed_out = !done_cv_.wait_until(lock, requested + config_.stop_timeout(),
                                       [this] { return running_ == 0; });
      if (timed_out) {
        for (const Stage s : kStages) {
          if (stage_running_[static_cast<int>(s)]) late.emplace_back(stage_name(s));
        }
      }
    }
  }
  if (timed_out) {
    std::string names;
    for (const std::string& n : late) names += (names.empty() ? "" : ", ") + n;
    spdlog::error(
        "pipeline: stage(s) {} still running {} ms after the stop request (stop_timeout_ms); "
        "waiting for them, since they use the pipeline's state",
        names, config_.stop_timeout_ms);
  }
  for (auto& t : threads) t.join();

  // What is left in the queues never reached its stage.
  accounting_.add_in_flight_at_stop(to_segmentation_.drain().size());
  accounting_.add_in_flight_at_stop(to_projection_.drain().size());
  accounting_.add_in_flight_at_stop(to_fusion_.drain().size());
  {
    const std::lock_guard lock(done_mutex_);
    source_ = nullptr;
  }

  PipelineResult result = finish_run(true, source, started);
  result.stop_timed_out = timed_out;
  {
    const std::lock_guard lock(done_mutex_);
    for (const Stage s : kStages) {
      const std::int64_t ns = stage_cpu_ns_[static_cast<int>(s)];
      if (ns > 0) result.thread_cpu_s[std::string(stage_name(s))] = static_cast<double>(ns) * 1e-9;
    }
  }
  result.queues = {to_segmentation_.stats(), to_projection_.stats(), to_fusion_.stats()};
  if (error_) std::rethrow_exception(error_);
  return result;
}

// -- sequential mode ----------------------------------------------------------------------

void StagedPipeline::run_sequential_frame(std::unique_ptr<Frame> frame) {
  const std::uint64_t id = frame->id;
  SemanticCloud cloud;
  constexpr std::array<Stage, 4> kStages = {Stage::kCapture, Stage::kSegmentation,
                                            Stage::kProjection, Stage::kFusion};
  for (const Stage stage : kStages) {
    // No queue between the stages: a frame enters the next one as the previous finishes.
    if (stage != Stage::kCapture) frame->at(stage).enqueued_ns = steady_now_ns();
    const FrameOutcome outcome = work(stage, *frame, &cloud);
    if (outcome != FrameOutcome::kForwarded) {
      frame.reset();
      after(stage, id, outcome);
      return;
    }
    after(stage, id, outcome);
  }
}

PipelineResult StagedPipeline::run_sequential(FrameSource& source) {
  start_once(source);
  const auto started = std::chrono::steady_clock::now();
  {
    const std::lock_guard lock(done_mutex_);
    source_ = &source;
  }
  if (stop_requested()) source.request_stop();
  try {
    while (!stop_requested()) {
      std::unique_ptr<Frame> frame = capture_next(source);
      if (!frame) break;
      run_sequential_frame(std::move(frame));
    }
  } catch (...) {
    fail(Stage::kCapture, std::current_exception());
  }
  {
    const std::lock_guard lock(done_mutex_);
    source_ = nullptr;
    last_stage_ended_ns_ = steady_now_ns();
  }
  PipelineResult result = finish_run(false, source, started);
  if (error_) std::rethrow_exception(error_);
  return result;
}

PipelineResult StagedPipeline::finish_run(bool threaded, FrameSource& source,
                                          std::chrono::steady_clock::time_point started) {
  PipelineResult result;
  result.threaded = threaded;
  result.counts = accounting_.counts();
  result.check = check_counts(result.counts);
  result.unreadable = source.unreadable();
  result.relocalisations = validator_ ? validator_->relocalisations() : 0;
  const std::int64_t finish_ns = finish_requested_ns_.load();
  result.stopped = stop_requested() || finish_ns != 0;
  result.wall = std::chrono::steady_clock::now() - started;
  if (result.stopped) {
    const std::lock_guard lock(done_mutex_);
    const std::int64_t stop_ns = stop_requested_ns_.load();
    const std::int64_t asked =
        stop_ns == 0 ? finish_ns : (finish_ns == 0 ? stop_ns : std::min(stop_ns, finish_ns));
    if (asked > 0 && last_stage_ended_ns_ > asked) {
      result.stop_latency = std::chrono::nanoseconds(last_stage_ended_ns_ - asked);
    }
  }
  if (result.check.balanced) {
    spdlog::info("pipeline ({}): frames balanced: {}", threaded ? "threaded" : "sequential",
                 result.check.description);
  } else {
    spdlog::error("pipeline ({}): frames unbalanced: {}", threaded ? "threaded" : "sequential",
                  result.check.description);
  }
  return result;
}

nlohmann::json StagedPipeline::report(const PipelineResult& result) const {
  return {{"result", result.to_json()},
          {"latency", profiling::to_json(recorder_.report(), origin_ns_)},
          {"map_lock", map_.lock_report()}};
}

}  // namespace semex::pipeline
