#include "pipeline/closed_loop/threaded_mission.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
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

MappingComponents mapping_components(const MissionConfig& c, const PinholeCamera& camera,
                                     std::uint64_t seed) {
  MappingChainConfig chain;
  chain.classes = c.classes;
  chain.segmentation = c.segmentation;
  chain.projection = c.projection;
  chain.mapping = c.mapping;
  chain.seed = seed;
  return MappingComponents::make(chain, camera);
}

double checked_rate(const ThreadedMissionOptions& o, const MissionConfig& c) {
  const double rate = o.rate_hz > 0.0 ? o.rate_hz : c.camera.rate_hz;
  check_field(std::isfinite(rate) && rate > 0.0 && rate <= 1000.0, "rate_hz",
              "must be in (0, 1000] frames per second");
  check_field(std::isfinite(o.duration_s) && o.duration_s >= 0.0, "duration_s",
              "must be >= 0 seconds (0 = no limit)");
  check_field(o.iterations >= 0, "iterations", "must be >= 0");
  return rate;
}

}  // namespace

ThreadedMission::ThreadedMission(MissionConfig config, PipelineConfig pipeline, std::uint64_t seed,
                                 ThreadedMissionOptions options)
    : config_(std::move(config)),
      options_(std::move(options)),
      rate_hz_(checked_rate(options_, config_)),
      renderer_(config_.scene, config_.camera, config_.sky_class) {
  pipeline.validate();
  flight_ = std::make_unique<FlightController>(config_.vehicle, mission_start_pose(config_.planner),
                                               rate_hz_);
  MappingComponents components = mapping_components(config_, renderer_.camera(), seed);
  if (options_.wrap_segmenter) {
    components.segmenter = options_.wrap_segmenter(std::move(components.segmenter));
  }
  pipeline_ = std::make_unique<StagedPipeline>(pipeline, std::move(components), options_.hooks);
  PlanningStageOptions planning;
  planning.iterations = options_.iterations;
  planning.measure_each = options_.measure_each;
  planning.before_plan = options_.before_plan;
  planning_ = std::make_unique<PlanningStage>(
      config_, pipeline_->config(), *flight_, pipeline_->map(), pipeline_->accounting(),
      pipeline_->recorder(), pipeline_->trace(), seed, planning);
  // The initial turn on the spot, so the first plan sees the surroundings.
  flight_->extend(
      turn_on_spot(mission_start_pose(config_.planner), config_.planner.initial_turn_deg), true);
  auto camera = std::make_unique<SimulatedCameraSource>(renderer_, *flight_,
                                                        pipeline_->config().pacing, rate_hz_, seed);
  camera_raw_ = camera.get();
  source_ = options_.wrap_source ? options_.wrap_source(std::move(camera)) : std::move(camera);
  if (!source_) throw Error("threaded mission: wrap_source returned no source");
  pipeline_->set_fusion_listener([this](const Frame& frame, std::span<const VoxelUpdate> updates) {
    on_fused(frame, updates);
  });
}

ThreadedMission::~ThreadedMission() = default;

void ThreadedMission::on_fused(const Frame& frame, std::span<const VoxelUpdate> updates) {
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

void ThreadedMission::request_stop() {
  pipeline_->request_stop();
  planning_->stop();
  {
    const std::lock_guard lock(mutex_);
    finished_ = true;
  }
  finished_cv_.notify_all();
}

void ThreadedMission::request_finish() {
  flight_->end();  // no more paths
  // The camera stops (a paced wait for its next frame ends at once, however slow its rate),
  // and the stages finish what they hold; the result says it was stopped.
  pipeline_->request_finish();
}

void ThreadedMission::planning_thread() {
  try {
    planning_->run();
    planning_cpu_s_ = static_cast<double>(profiling::this_thread_cpu_time().count()) * 1e-9;
  } catch (...) {
    spdlog::error("threaded mission: the planning stage failed");
    {
      const std::lock_guard lock(mutex_);
      planning_error_ = std::current_exception();
    }
    pipeline_->request_stop();
    planning_->stop();
  }
}

ThreadedMissionResult ThreadedMission::run() {
  if (started_.exchange(true)) throw Error("threaded mission: a mission runs only once");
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
        flight_->end();  // the camera stops; the pipeline drains what it holds
      }
    });
  }
  std::exception_ptr pipeline_error;
  ThreadedMissionResult result;
  try {
    result.pipeline = pipeline_->run(*source_);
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
  result.rate_hz_requested = rate_hz_;
  result.rate_hz_achieved =
      result.wall_s > 0.0 ? static_cast<double>(result.pipeline.counts.captured) / result.wall_s
                          : 0.0;
  result.late_frames = camera_raw_->late_frames();
  if (planning_cpu_s_ > 0.0) result.pipeline.thread_cpu_s["planning"] = planning_cpu_s_;
  result.grid_rebuilds = planning_->grid_rebuilds();
  result.planning_queue = planning_->updates().stats();
  return result;
}

std::map<std::string, std::size_t> ThreadedMission::rejected() const {
  std::map<std::string, std::size_t> out;
  for (const auto& [key, n] : pipeline_->accounting().counts().rejected) {
    out[key.first + ": " + key.second] += static_cast<std::size_t>(n);
  }
  return out;
}

nlohmann::json ThreadedMission::report(const ThreadedMissionResult& result) const {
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
