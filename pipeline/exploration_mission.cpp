#include "pipeline/exploration_mission.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <numbers>

#include "semex/metrics/map_metrics.hpp"
#include "semex/planning/backoff.hpp"
#include "semex/sim/depth_noise.hpp"

namespace semex {

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

}  // namespace

ClosedLoopConfig closed_loop_config(const MissionConfig& c) {
  ClosedLoopConfig out;
  out.camera = c.camera;
  out.mapping = c.mapping;
  out.planner = c.planner;
  out.workspace = c.scene.workspace;
  out.body_half_extents = c.vehicle.body_half_extents;
  return out;
}

void measure_map(const SemanticOcTree& tree, const MissionConfig& config,
                 const MissionGroundTruth& ground_truth, IterationRecord& r) {
  const MapMetrics m =
      compute_map_metrics(tree, config.scene.workspace, ground_truth.surface,
                          ground_truth.observable, config.mapping.occupied_threshold);
  record_map_statistics(m.statistics, r);
  r.coverage_total = m.surface.coverage;
  r.coverage_per_class = m.surface.coverage_per_class;
  r.coverage_observable_total = m.observable->coverage;
  r.coverage_observable_per_class = m.observable->coverage_per_class;
}

ExplorationMission::ExplorationMission(MissionConfig config, std::uint64_t seed)
    : config_(std::move(config)),
      seed_(seed),
      renderer_(config_.scene, config_.camera, config_.sky_class),
      segmenter_(make_segmenter(config_.segmentation, config_.classes, seed)),
      projector_(config_.projection, renderer_.camera(), config_.classes.size()),
      fuser_(config_.mapping, config_.classes.size()),
      tree_(make_semantic_octree(config_.mapping, config_.classes.size())),
      grid_(make_exploration_grid(config_.scene.workspace, config_.mapping, config_.planner)),
      planner_(config_.planner, make_view_frustum(config_.camera, config_.planner),
               config_.vehicle.body_half_extents, seed),
      vehicle_(config_.vehicle, mission_start_pose(config_.planner)),
      ground_truth_(load_mission_ground_truth(config_)) {}

ExplorationMission::~ExplorationMission() = default;

std::vector<Waypoint> ExplorationMission::turn_on_spot(double degrees) const {
  return semex::turn_on_spot({vehicle_.position(), vehicle_.yaw()}, degrees);
}

void ExplorationMission::map_frame(const StampedPose& pose, IterationRecord& record) {
  const auto t_render = Clock::now();
  Frame frame;
  frame.id = next_frame_id_++;
  frame.stamp = pose.stamp;
  renderer_.render_frame(pose.T_W_B, frame_noise_seed(seed_, frame.id), frame);
  record.render_ms += ms_since(t_render);
  trajectory_.push_back(pose);
  grid_.mark_flown(pose.T_W_B.translation(), planner_.local().check_half_extents());

  const auto t_map = Clock::now();
  const SegmentationResult seg = segmenter_->segment(frame);
  if (!seg.ok()) {
    spdlog::warn("segmentation rejected {}", seg.detail);
    ++rejected_["segmentation: " + std::string(to_string(seg.reason))];
    record.mapping_ms += ms_since(t_map);
    return;
  }
  const ProjectionResult projected = projector_.project(frame);
  if (!projected.ok()) {
    spdlog::warn("projection rejected {}", projected.detail);
    ++rejected_["projection: " + std::string(to_string(projected.reason))];
    record.mapping_ms += ms_since(t_map);
    return;
  }
  const FusionResult fusion = fuser_.fuse(projected.cloud, *tree_);
  if (!fusion.ok()) {
    spdlog::warn("fusion rejected {}", fusion.detail);
    ++rejected_["fusion: " + std::string(to_string(fusion.reason))];
    record.mapping_ms += ms_since(t_map);
    return;
  }
  grid_.refresh(*tree_, fuser_.last_applied_updates());
  record.mapping_ms += ms_since(t_map);
  ++record.frames;
  ++frames_fused_;
}

double ExplorationMission::flight_timeout(const std::vector<Waypoint>& path) const {
  // Each leg flown from rest: its length at top speed, the time to speed up and brake, and
  // its turn at the yaw rate; four times that plus 10 s, so only a vehicle that cannot
  // reach its waypoint (never, for the kinematic one) runs into it.
  const VehicleConfig& v = config_.vehicle;
  double t = 0.0;
  Eigen::Vector3d from = vehicle_.position();
  double yaw = vehicle_.yaw();
  for (const Waypoint& w : path) {
    const double turn = std::fabs(std::remainder(w.yaw - yaw, 2.0 * std::numbers::pi));
    t += (w.position - from).norm() / v.v_max + v.v_max / v.a_max + turn / v.yaw_rate_max();
    from = w.position;
    yaw = w.yaw;
  }
  return 10.0 + 4.0 * t;
}

bool ExplorationMission::fly(std::vector<Waypoint> path, IterationRecord& record,
                             bool record_flown) {
  if (path.empty()) return true;
  const std::vector<Waypoint> targets = path;
  const double timeout = flight_timeout(path);
  vehicle_.set_path(std::move(path));
  const Flight flight = vehicle_.fly(config_.camera.rate_hz, timeout);
  if (!flight.done) {
    spdlog::warn("iteration {}: the flight did not reach its waypoint within {:.0f} s",
                 record.iteration, timeout);
  }
  // poses[0] is where the last flight ended, already rendered.
  for (std::size_t i = 1; i < flight.poses.size(); ++i) map_frame(flight.poses[i], record);
  if (!record_flown) return flight.done;
  const std::size_t reached = vehicle_.waypoints_reached();
  for (std::size_t i = 0; i < reached && i < targets.size(); ++i) flown_.push_back(targets[i]);
  if (!flight.done) flown_.push_back({vehicle_.position(), vehicle_.yaw()});
  return flight.done;
}

void ExplorationMission::measure(IterationRecord& r) const {
  r.sim_time_s = vehicle_.time();
  r.path_length_m = vehicle_.path_length();
  measure_map(*tree_, config_, ground_truth_, r);
}

IterationRecord ExplorationMission::start() {
  IterationRecord r;
  r.iteration = 0;
  r.action = "turn";
  iteration_ = 0;
  flown_.push_back({vehicle_.position(), vehicle_.yaw()});
  map_frame({vehicle_.time(), vehicle_.T_W_B()}, r);
  (void)fly(turn_on_spot(config_.planner.initial_turn_deg), r, true);
  measure(r);
  return r;
}

IterationRecord ExplorationMission::iterate() {
  IterationRecord r;
  r.iteration = ++iteration_;
  if (termination_ != Termination::kRunning) {
    r.action = to_string(termination_);
    measure(r);
    return r;
  }
  const PlanStep step = planner_.step(grid_, vehicle_.position(), vehicle_.yaw());
  record_step(step, config_.planner.gain_threshold, r);
  switch (step.kind) {
    case StepKind::kLocal:
    case StepKind::kGlobal:
      stuck_in_a_row_ = 0;
      (void)fly({step.next}, r, true);
      break;
    case StepKind::kComplete:
      termination_ = Termination::kComplete;
      break;
    case StepKind::kStuck: {
      ++stuck_events_;
      if (++stuck_in_a_row_ > config_.planner.max_stuck) {
        r.action = "stuck";
        termination_ = Termination::kStuck;
        spdlog::warn("iteration {}: stuck {} times in a row, mission ends", r.iteration,
                     stuck_in_a_row_);
        break;
      }
      const double d = config_.planner.backoff_distance;
      std::vector<Waypoint> path = backoff_path(flown_, d);
      const bool turn = path.empty();
      spdlog::warn("iteration {}: no collision-free extension; {}", r.iteration,
                   turn ? "turning on the spot" : "backing off along the flown path");
      planner_.after_backoff();
      r.action = "backoff";
      if (turn) {
        (void)fly(turn_on_spot(90.0), r, true);
      } else {
        // Retrace the flown path by as much as was actually flown back (all of d, unless
        // the flight timed out), so the path never holds a chord that was not flown.
        const double before = vehicle_.path_length();
        const bool done = fly(std::move(path), r, false);
        flown_ = flown_after_backoff(flown_, done ? d : vehicle_.path_length() - before);
        flown_.back() = {vehicle_.position(), vehicle_.yaw()};
      }
      break;
    }
  }
  measure(r);
  return r;
}

}  // namespace semex
