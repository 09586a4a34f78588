#include "pipeline/closed_loop.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <thread>
#include <utility>

#include "profiling/recorder/stage_recorder.hpp"
#include "profiling/recorder/thread_cpu.hpp"
#include "semex/core/errors.hpp"

namespace semex::pipeline {
namespace {

using profiling::steady_now_ns;

double service_ms(const Frame& frame, Stage stage) {
  const StageStamps& s = frame.stamps[static_cast<int>(stage)];
  if (s.started_ns == 0 || s.finished_ns < s.started_ns) return 0.0;
  return static_cast<double>(s.finished_ns - s.started_ns) * 1e-6;
}

const ClosedLoopOptions& checked(const ClosedLoopOptions& o) {
  check_field(std::isfinite(o.duration_s) && o.duration_s >= 0.0, "duration_s",
              "must be >= 0 seconds (0 = no limit)");
  check_field(o.iterations >= 0, "iterations", "must be >= 0");
  return o;
}

}  // namespace

ClosedLoop::ClosedLoop(ClosedLoopConfig config, PipelineConfig pipeline,
                       MappingComponents components, FrameSource& source, VehicleLink& vehicle,
                       std::uint64_t seed, ClosedLoopOptions options)
    : config_(std::move(config)), options_(checked(options)), source_(source), vehicle_(vehicle) {
  pipeline.validate();
  pipeline_ = std::make_unique<StagedPipeline>(pipeline, std::move(components), options_.hooks);
  PlanningStageOptions planning;
  planning.iterations = options_.iterations;
  planning.measure_each = options_.measure_each;
  planning.before_plan = options_.before_plan;
  planning.measure = options_.measure;
  // The mission is over once the vehicle has flown its last path: the source ends, and the
  // pipeline drains what it delivered (as at a recorded sequence's end: not a stop).
  planning.on_end = [this] { source_.request_stop(); };
  planning_ = std::make_unique<PlanningStage>(
      config_, pipeline_->config(), vehicle_, pipeline_->map(), pipeline_->accounting(),
      pipeline_->recorder(), pipeline_->trace(), seed, std::move(planning));
  pipeline_->set_fusion_listener([this](const Frame& frame, std::span<const VoxelUpdate> updates) {
    on_fused(frame, updates);
  });
}

ClosedLoop::~ClosedLoop() = default;

void ClosedLoop::on_fused(const Frame& frame, std::span<const VoxelUpdate> updates) {
  auto update = std::make_unique<MapUpdate>();
  update->frame_id = frame.id;
  update->captured_ns = frame.stamps[static_cast<int>(Stage::kCapture)].started_ns;
  update->render_ms = service_ms(frame, Stage::kCapture);
  update->mapping_ms = service_ms(frame, Stage::kSegmentation) +
                       service_ms(frame, Stage::kProjection) + service_ms(frame, Stage::kFusion);
  update->mortons.reserve(updates.size());
  for (const VoxelUpdate& u : updates) update->mortons.push_back(u.morton);
  update->planning.enqueued_ns = steady_now_ns();
  FrameQueue<std::unique_ptr<MapUpdate>>& queue = planning_->updates();
  // A refused notice (full lossy edge, or stopped) is seen by the planner in the queue's
  // counters, which makes it rebuild its grid; the frame itself is in the map either way.
  (void)queue.push(std::move(update));
  pipeline_->recorder().record_queue_depth(queue.name(), steady_now_ns(), queue.depth());
}

void ClosedLoop::request_stop() {
  pipeline_->request_stop();
  planning_->stop();
  {
    const std::lock_guard lock(mutex_);
    finished_ = true;
  }
  finished_cv_.notify_all();
}

void ClosedLoop::request_finish() {
  vehicle_.end();  // no more paths
  // The source stops (a paced wait for its next frame ends at once, however slow its rate),
  // and the stages finish what they hold; the result says it was stopped.
  pipeline_->request_finish();
}

void ClosedLoop::planning_thread() {
  try {
    planning_->run();
    planning_cpu_s_ = static_cast<double>(profiling::this_thread_cpu_time().count()) * 1e-9;
  } catch (...) {
    spdlog::error("closed loop: the planning stage failed");
    {
      const std::lock_guard lock(mutex_);
      planning_error_ = std::current_exception();
    }
    pipeline_->request_stop();
    planning_->stop();
  }
}

ClosedLoopResult ClosedLoop::run() {
  if (started_.exchange(true)) throw Error("closed loop: a mission runs only once");
  planning_->start_turn();
  const auto t0 = std::chrono::steady_clock::now();
  std::thread planner([this] { planning_thread(); });
  std::atomic<bool> time_limit_hit{false};
  std::thread timer;
  if (options_.duration_s > 0.0) {
    timer = std::thread([this, &time_limit_hit] {
      std::unique_lock lock(mutex_);
      const auto limit = std::chrono::duration<double>(options_.duration_s);
      if (!finished_cv_.wait_for(lock, limit, [this] { return finished_; })) {
        time_limit_hit.store(true);
        vehicle_.end();
        source_.request_stop();  // the pipeline drains what it holds
      }
    });
  }
  std::exception_ptr pipeline_error;
  ClosedLoopResult result;
  try {
    result.pipeline = pipeline_->run(source_);
  } catch (...) {
    pipeline_error = std::current_exception();
  }
  planning_->stop();
  {
    const std::lock_guard lock(mutex_);
    finished_ = true;
  }
  finished_cv_.notify_all();
  planner.join();
  if (timer.joinable()) timer.join();
  if (pipeline_error) std::rethrow_exception(pipeline_error);
  if (planning_error_) std::rethrow_exception(planning_error_);

  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  planning_->finish_records();
  result.termination = planning_->termination();
  if (result.termination == Termination::kRunning) {
    result.termination = time_limit_hit.load() ? Termination::kTimeLimit : Termination::kStopped;
  }
  result.rate_hz_achieved =
      result.wall_s > 0.0 ? static_cast<double>(result.pipeline.counts.captured) / result.wall_s
                          : 0.0;
  if (planning_cpu_s_ > 0.0) result.pipeline.thread_cpu_s["planning"] = planning_cpu_s_;
  result.grid_rebuilds = planning_->grid_rebuilds();
  result.planning_queue = planning_->updates().stats();
  return result;
}

std::map<std::string, std::size_t> ClosedLoop::rejected() const {
  std::map<std::string, std::size_t> out;
  for (const auto& [key, n] : pipeline_->accounting().counts().rejected) {
    out[key.first + ": " + key.second] += static_cast<std::size_t>(n);
  }
  return out;
}

nlohmann::json ClosedLoop::report(const ClosedLoopResult& result) const {
  nlohmann::json j = pipeline_->report(result.pipeline);
  j["termination"] = to_string(result.termination);
  j["pacing"] = to_string(pipeline_->config().pacing);
  j["rate_hz_requested"] = result.rate_hz_requested;
  j["rate_hz_achieved"] = result.rate_hz_achieved;
  j["late_frames"] = result.late_frames;
  j["planning"] = {{"notices", planning_->notices()},
                   {"grid_rebuilds", result.grid_rebuilds},
                   {"queue", planning_->updates().stats()}};
  return j;
}

}  // namespace semex::pipeline
