#include "pipeline/planning_stage.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <utility>

#include "profiling/recorder/stage_names.hpp"
#include "semex/planning/backoff.hpp"

namespace semex::pipeline {
namespace {

using profiling::steady_now_ns;

}  // namespace

PlanningStage::PlanningStage(const ClosedLoopConfig& config, const PipelineConfig& pipeline,
                             VehicleLink& vehicle, const SharedMap& map,
                             const FrameAccounting& accounting, profiling::StageRecorder& recorder,
                             profiling::ChromeTrace& trace, std::uint64_t seed,
                             PlanningStageOptions options)
    : config_(config),
      pipeline_(pipeline),
      options_(options),
      vehicle_(vehicle),
      map_(map),
      accounting_(accounting),
      recorder_(recorder),
      trace_(trace),
      grid_(make_exploration_grid(config.workspace, config.mapping, config.planner)),
      planner_(config.planner, make_view_frustum(config.camera, config.planner),
               config.body_half_extents, seed),
      updates_(pipeline.queue_options(Edge::kFusionToPlanning)) {
  options_.refresh_chunk = std::max<std::size_t>(options_.refresh_chunk, 1);
  const int n = pipeline.stage(Stage::kPlanning).tbb_threads;
  arena_ = n > 0 ? std::make_unique<tbb::task_arena>(n) : std::make_unique<tbb::task_arena>();
}

void PlanningStage::start_turn() {
  const Waypoint start = vehicle_.path_end().pose;
  flown_.push_back(start);
  fly(turn_on_spot(start, config_.planner.initial_turn_deg), true);
}

void PlanningStage::fly(const std::vector<Waypoint>& path, bool record_flown) {
  vehicle_.extend(path);  // throws before anything changes
  if (record_flown) flown_.insert(flown_.end(), path.begin(), path.end());
}

void PlanningStage::stop() {
  stop_.store(true, std::memory_order_release);
  updates_.request_stop();
}

void PlanningStage::take(std::unique_ptr<MapUpdate> update) {
  update->planning.started_ns = steady_now_ns();
  if (update->planning.enqueued_ns > 0) {
    recorder_.record_queue_wait(
        Stage::kPlanning,
        std::chrono::nanoseconds(update->planning.started_ns - update->planning.enqueued_ns));
  }
  ++notices_;
  pending_.insert(pending_.end(), update->mortons.begin(), update->mortons.end());
  newest_captured_ns_ = std::max(newest_captured_ns_, update->captured_ns);
  open_.mapping_ms += update->mapping_ms;
  open_.render_ms += update->render_ms;
  ++open_.frames;
}

void PlanningStage::refresh_grid() {
  // The vehicle's box has been at every pose flown so far: free space for the planner.
  for (const StampedPose& p : vehicle_.trajectory_since(trajectory_seen_)) {
    grid_.mark_flown(p.T_W_B.translation(), planner_.local().check_half_extents());
    ++trajectory_seen_;
  }
  const std::int64_t t0 = steady_now_ns();
  if (stale_) {
    map_.read([&](const SemanticOcTree& tree) { grid_.rebuild(tree); });
    // rebuild() forgets the flown cells: mark the whole trajectory again.
    for (const StampedPose& p : vehicle_.trajectory_since(0)) {
      grid_.mark_flown(p.T_W_B.translation(), planner_.local().check_half_extents());
    }
    stale_ = false;
    pending_.clear();
    ++rebuilds_;
  } else if (!pending_.empty()) {
    std::sort(pending_.begin(), pending_.end());
    pending_.erase(std::unique(pending_.begin(), pending_.end()), pending_.end());
    std::vector<VoxelUpdate> chunk;
    chunk.reserve(std::min(options_.refresh_chunk, pending_.size()));
    for (std::size_t i = 0; i < pending_.size(); i += options_.refresh_chunk) {
      const std::size_t end = std::min(pending_.size(), i + options_.refresh_chunk);
      chunk.clear();
      for (std::size_t j = i; j < end; ++j) chunk.push_back({pending_[j], 0.0f, -1});
      // Only the voxel keys matter to refresh(): it reads their current state from the tree.
      map_.read([&](const SemanticOcTree& tree) { grid_.refresh(tree, chunk); });
    }
    pending_.clear();
  } else {
    return;
  }
  profiling::TraceEvent e;
  e.name = "grid refresh";
  e.category = "planning";
  e.tid = profiling::ChromeTrace::stage_tid(Stage::kPlanning);
  e.start_ns = t0;
  e.duration_ns = steady_now_ns() - t0;
  (void)trace_.add_complete(std::move(e));
}

bool PlanningStage::plan_due() const {
  if (termination_ != Termination::kRunning) return false;
  const PathEnd end = vehicle_.path_end();
  if (pipeline_.pacing == CapturePacing::kRealTime) {
    return end.hovering || end.remaining_s <= pipeline_.replan_lead_s;
  }
  if (!end.hovering) return false;
  // Fast pacing: every frame rendered so far is captured and through the pipeline (a fused
  // frame's notice is queued before it counts as completed), and every notice is taken.
  // (Rendered = the trajectory: a pose is appended before its frame is handed over.)
  const FrameCounts c = accounting_.counts();
  return c.captured >= vehicle_.trajectory_size() &&
         c.captured == c.completed + c.dropped_total() + c.rejected_total() &&
         updates_.depth() == 0;
}

void PlanningStage::measure(IterationRecord& r) const {
  r.sim_time_s = vehicle_.time();
  r.path_length_m = vehicle_.path_length();
  map_.read([&](const SemanticOcTree& tree) {
    if (options_.measure) {
      options_.measure(tree, r);
    } else {
      measure_map_statistics(tree, config_.workspace, config_.mapping.occupied_threshold, r);
    }
  });
}

IterationRecord PlanningStage::first_record() {
  IterationRecord r;
  r.iteration = 0;
  r.action = "turn";
  return r;
}

void PlanningStage::close_record() {
  if (options_.measure_each) {
    measure(open_);
  } else {
    open_.sim_time_s = vehicle_.time();
    open_.path_length_m = vehicle_.path_length();
  }
  if (open_.iteration > 0 && open_.iteration % 25 == 0) {
    spdlog::info(
        "iteration {:4d}/{}: coverage {:.3f}, path {:.0f} m, planning {:.1f} ms, {} frames",
        open_.iteration, options_.iterations, open_.coverage_total, open_.path_length_m,
        open_.planning_ms, open_.frames);
  }
  records_.push_back(std::move(open_));
  open_ = IterationRecord{};
}

void PlanningStage::finish_records() {
  if (open_closed_) return;
  open_closed_ = true;
  close_record();
}

void PlanningStage::end_mission(Termination why) {
  termination_ = why;
  ending_ = true;
}

void PlanningStage::plan() {
  refresh_grid();
  // The open record is the last plan's (or the initial turn's): its edge is flown now, and
  // the map is what that flight left, as the sequential mission measures it.
  close_record();
  open_.iteration = ++iteration_;
  const PathEnd end = vehicle_.path_end();
  const std::int64_t t0 = steady_now_ns();
  if (options_.before_plan) options_.before_plan(iteration_);
  const PlanStep step =
      arena_->execute([&] { return planner_.step(grid_, end.pose.position, end.pose.yaw); });
  record_step(step, config_.planner.gain_threshold, open_);
  switch (step.kind) {
    case StepKind::kLocal:
    case StepKind::kGlobal:
      stuck_in_a_row_ = 0;
      fly({step.next}, true);
      break;
    case StepKind::kComplete:
      end_mission(Termination::kComplete);
      break;
    case StepKind::kStuck: {
      ++stuck_events_;
      if (++stuck_in_a_row_ > config_.planner.max_stuck) {
        open_.action = "stuck";
        end_mission(Termination::kStuck);
        spdlog::warn("iteration {}: stuck {} times in a row, mission ends", open_.iteration,
                     stuck_in_a_row_);
        break;
      }
      const double d = config_.planner.backoff_distance;
      const std::vector<Waypoint> path = backoff_path(flown_, d);
      spdlog::warn("iteration {}: no collision-free extension; {}", open_.iteration,
                   path.empty() ? "turning on the spot" : "backing off along the flown path");
      planner_.after_backoff();
      open_.action = "backoff";
      if (path.empty()) {
        fly(semex::turn_on_spot(end.pose, 90.0), true);
      } else {
        // The vehicle flies all of it, so the flown path is cut back now; the retraced
        // waypoints do not join it.
        std::vector<Waypoint> after = flown_after_backoff(flown_, d);
        after.back() = path.back();
        fly(path, false);
        flown_ = std::move(after);
      }
      break;
    }
  }
  const std::int64_t published = steady_now_ns();
  recorder_.record_service(Stage::kPlanning, std::chrono::nanoseconds(published - t0));
  if (newest_captured_ns_ > 0) {
    recorder_.record_capture_to_plan(std::chrono::nanoseconds(published - newest_captured_ns_));
  }
  profiling::TraceEvent e;
  e.name = std::string("plan ") + to_string(step.kind);
  e.category = "stage";
  e.tid = profiling::ChromeTrace::stage_tid(Stage::kPlanning);
  e.start_ns = t0;
  e.duration_ns = published - t0;
  (void)trace_.add_complete(std::move(e));

  if (termination_ == Termination::kRunning && iteration_ >= options_.iterations) {
    end_mission(Termination::kIterations);
  }
}

void PlanningStage::run() {
  const auto lost = [this](std::unique_ptr<MapUpdate> /*superseded*/) { stale_ = true; };
  std::uint64_t dropped_seen = 0;
  while (!stop_.load(std::memory_order_acquire)) {
    std::optional<std::unique_ptr<MapUpdate>> update = updates_.pop(pipeline_.push_timeout(), lost);
    while (update) {
      take(std::move(*update));
      // Take every notice already queued before planning on them.
      update = updates_.pop(std::chrono::nanoseconds(0), lost);
    }
    // Refused pushes and the oldest notices a full `latest` edge evicted at a push: either
    // way the grid missed voxels.
    const std::uint64_t dropped = updates_.stats().dropped();
    if (dropped != dropped_seen) {
      dropped_seen = dropped;
      stale_ = true;
    }
    if (ending_) {
      // The mission is over once the vehicle has flown what it was given (the sequential
      // mission flies each plan's edge too); then the camera stops and the pipeline drains.
      if (vehicle_.path_end().hovering) {
        vehicle_.end();
        if (options_.on_end) options_.on_end();
        ending_ = false;
      }
    } else if (plan_due()) {
      plan();
    }
  }
}

}  // namespace semex::pipeline
