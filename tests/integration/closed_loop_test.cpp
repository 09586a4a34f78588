// The onboard ClosedLoop with a vehicle that is not the simulator's: a scripted VehicleLink
// that arrives at each waypoint at once (one pose per frame, as fast pacing expects) and a
// source rendering at its pose. The loop gives the initial turn first, then one edge per plan
// within the planner's extension range, ends the vehicle once and stops the source at the
// iteration limit, measures the map without a ground truth, backs off along the flown path
// when stuck and ends stuck after max_stuck back-offs, and a vehicle that refuses a
// waypoint ends the run with that error instead of hanging.

#include "pipeline/closed_loop.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <limits>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "pipeline/app_config.hpp"
#include "pipeline/exploration_mission.hpp"
#include "semex/core/errors.hpp"
#include "semex/sim/depth_noise.hpp"
#include "semex/sim/renderer.hpp"

namespace semex::pipeline {
namespace {

app::AppConfig small_config(std::vector<std::string> sets = {}) {
  for (const char* s : {"camera.width=128", "camera.height=72", "segmentation.backend=oracle",
                        "planner.initial_turn_deg=360"}) {
    sets.emplace_back(s);
  }
  return app::load_app_config(app::default_config_path(), sets);
}

// Arrives at each waypoint it is given, one waypoint per frame the camera takes.
class ScriptedVehicle final : public VehicleLink {
 public:
  explicit ScriptedVehicle(Waypoint start) : pose_(start) {}

  PathEnd path_end() const override {
    const std::lock_guard lock(mutex_);
    PathEnd end;
    end.hovering = path_.empty();
    end.pose = path_.empty() ? pose_ : path_.back();
    // A state estimate gone astray: once lost, the vehicle says it hovers at `lost_at_`.
    if (lost_after_ >= 0 && static_cast<int>(given_.size()) >= lost_after_ && end.hovering) {
      end.pose.position = lost_at_;
    }
    end.remaining_s = static_cast<double>(path_.size());
    end.sim_time_s = static_cast<double>(trajectory_.size());
    return end;
  }
  void extend(const std::vector<Waypoint>& path) override {
    {
      const std::lock_guard lock(mutex_);
      if (refuse_after_ >= 0 && static_cast<int>(given_.size()) >= refuse_after_) {
        throw Error("scripted vehicle: waypoint refused");
      }
      given_.push_back(path);
      path_.insert(path_.end(), path.begin(), path.end());
    }
    cv_.notify_all();
  }
  void end() override {
    {
      const std::lock_guard lock(mutex_);
      ++ends_;
    }
    cv_.notify_all();
  }
  std::vector<StampedPose> trajectory_since(std::size_t from) const override {
    const std::lock_guard lock(mutex_);
    if (from >= trajectory_.size()) return {};
    return {trajectory_.begin() + static_cast<std::ptrdiff_t>(from), trajectory_.end()};
  }
  std::size_t trajectory_size() const override {
    const std::lock_guard lock(mutex_);
    return trajectory_.size();
  }
  double path_length() const override {
    const std::lock_guard lock(mutex_);
    return length_;
  }
  double time() const override { return static_cast<double>(trajectory_size()); }

  // The camera's side: the pose of the next frame (the first: the start; then the next
  // waypoint, once the planner has given one), or nothing once ended.
  std::optional<StampedPose> next_pose(bool first) {
    std::unique_lock lock(mutex_);
    if (!first) {
      cv_.wait(lock, [this] { return ends_ > 0 || released_ || !path_.empty(); });
      if (ends_ > 0 || released_) return std::nullopt;
      length_ += (path_.front().position - pose_.position).norm();
      pose_ = path_.front();
      path_.pop_front();
    }
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = pose_.position;
    T.linear() = Eigen::AngleAxisd(pose_.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    trajectory_.push_back({static_cast<double>(trajectory_.size()), T});
    return trajectory_.back();
  }
  // A waiting next_pose returns nothing (the camera was stopped).
  void release() {
    {
      const std::lock_guard lock(mutex_);
      released_ = true;
    }
    cv_.notify_all();
  }

  void refuse_after(int calls) { refuse_after_ = calls; }
  // After `calls` paths given, path_end() reports `where` whenever the vehicle hovers.
  void lost_after(int calls, const Eigen::Vector3d& where) {
    const std::lock_guard lock(mutex_);
    lost_after_ = calls;
    lost_at_ = where;
  }
  std::vector<std::vector<Waypoint>> given() const {
    const std::lock_guard lock(mutex_);
    return given_;
  }
  int ends() const {
    const std::lock_guard lock(mutex_);
    return ends_;
  }

 private:
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  Waypoint pose_;
  std::deque<Waypoint> path_;
  std::vector<StampedPose> trajectory_;
  std::vector<std::vector<Waypoint>> given_;
  double length_ = 0.0;
  int ends_ = 0;
  bool released_ = false;
  int refuse_after_ = -1;
  int lost_after_ = -1;
  Eigen::Vector3d lost_at_ = Eigen::Vector3d::Zero();
};

class VehicleCamera final : public FrameSource {
 public:
  VehicleCamera(const Renderer& renderer, ScriptedVehicle& vehicle)
      : renderer_(renderer), vehicle_(vehicle) {}
  std::unique_ptr<Frame> next() override {
    if (stop_.load()) return nullptr;
    const std::optional<StampedPose> pose = vehicle_.next_pose(id_ == 0);
    if (!pose || stop_.load()) return nullptr;
    auto frame = std::make_unique<Frame>();
    frame->id = id_++;
    frame->stamp = pose->stamp;
    renderer_.render_frame(pose->T_W_B, frame_noise_seed(3, frame->id), *frame);
    return frame;
  }
  PinholeCamera camera() const override { return renderer_.camera(); }
  void request_stop() override {
    stop_.store(true);
    vehicle_.release();  // a waiting next() returns
  }

 private:
  const Renderer& renderer_;
  ScriptedVehicle& vehicle_;
  std::atomic<bool> stop_{false};
  std::uint64_t id_ = 0;
};

struct Rig {
  explicit Rig(std::vector<std::string> sets = {}) : config(small_config(std::move(sets))) {}

  app::AppConfig config;
  Renderer renderer{config.scene, config.camera, config.sky_class};
  ScriptedVehicle vehicle{mission_start_pose(config.planner)};
  VehicleCamera camera{renderer, vehicle};

  std::unique_ptr<ClosedLoop> loop(int iterations) {
    const ClosedLoopConfig c = closed_loop_config(app::mission_config(config));
    const MappingChainConfig chain{config.classes, config.segmentation, config.projection,
                                   config.mapping, 1};
    ClosedLoopOptions options;
    options.iterations = iterations;
    return std::make_unique<ClosedLoop>(c, config.pipeline,
                                        MappingComponents::make(chain, camera.camera()), camera,
                                        vehicle, 1, options);
  }
};

TEST(ClosedLoopTest, FliesAVehicleOfItsOwnToTheIterationLimit) {
  Rig rig;
  ASSERT_EQ(rig.config.pipeline.pacing, CapturePacing::kFast);
  auto loop = rig.loop(4);
  const ClosedLoopResult result = loop->run();
  EXPECT_EQ(result.termination, Termination::kIterations);
  EXPECT_TRUE(result.pipeline.check.balanced) << result.pipeline.check.description;
  EXPECT_FALSE(result.pipeline.stopped);  // the source ended: not a stop
  EXPECT_EQ(rig.vehicle.ends(), 1);

  const std::vector<std::vector<Waypoint>> given = rig.vehicle.given();
  ASSERT_EQ(given.size(), 5u);  // the initial turn, then one edge per plan
  const Waypoint start = mission_start_pose(rig.config.planner);
  ASSERT_EQ(given[0].size(), 4u);  // 360 degrees in turns of 90
  for (const Waypoint& w : given[0]) EXPECT_EQ(w.position, start.position);
  Eigen::Vector3d at = start.position;
  for (std::size_t i = 1; i < given.size(); ++i) {
    ASSERT_EQ(given[i].size(), 1u) << i;
    EXPECT_LE((given[i][0].position - at).norm(), rig.config.planner.extension_range + 1e-6) << i;
    at = given[i][0].position;
  }
  // One frame per pose: the start, the four turns, one per edge.
  EXPECT_EQ(result.pipeline.counts.captured, 1u + 4u + 4u);

  const std::vector<IterationRecord>& records = loop->records();
  ASSERT_EQ(records.size(), 5u);
  EXPECT_EQ(records.back().iteration, 4);
  // The runtime's own measure: entropies and occupied voxels, no ground-truth coverage.
  EXPECT_GT(records.back().occupied_total, 0u);
  EXPECT_GT(records.back().occupancy_entropy, 0.0);
  EXPECT_EQ(records.back().coverage_total, 0.0);
  EXPECT_GT(records.back().path_length_m, 0.0);
}

// Distance from p to the polyline through `points`.
double distance_to_path(const Eigen::Vector3d& p, const std::vector<Eigen::Vector3d>& points) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < points.size(); ++i) {
    const Eigen::Vector3d a = points[i - 1];
    const Eigen::Vector3d ab = points[i] - a;
    const double t =
        ab.squaredNorm() > 0.0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
    best = std::min(best, (a + t * ab - p).norm());
  }
  return best;
}

TEST(ClosedLoopTest, StuckPlansBackOffAlongTheFlownPathThenEndTheMissionStuck) {
  Rig rig({"planner.max_stuck=2"});
  // After the initial turn and three edges the vehicle reports a pose at the far end of the
  // dock, in space the map has never seen: no extension from there is collision free.
  rig.vehicle.lost_after(4, Eigen::Vector3d(140.0, 28.0, 7.0));
  auto loop = rig.loop(20);
  const ClosedLoopResult result = loop->run();
  EXPECT_EQ(result.termination, Termination::kStuck);
  EXPECT_TRUE(result.pipeline.check.balanced) << result.pipeline.check.description;
  EXPECT_EQ(loop->stuck_events(), 3);  // max_stuck back-offs, then the end

  const std::vector<std::vector<Waypoint>> given = rig.vehicle.given();
  ASSERT_EQ(given.size(), 4u + 2u);  // turn, three edges, two back-offs
  std::vector<Eigen::Vector3d> flown{mission_start_pose(rig.config.planner).position};
  for (std::size_t i = 0; i < 4; ++i) {
    for (const Waypoint& w : given[i]) flown.push_back(w.position);
  }
  double flown_length = 0.0;
  for (std::size_t i = 1; i < flown.size(); ++i) flown_length += (flown[i] - flown[i - 1]).norm();
  ASSERT_GT(flown_length, 0.5) << "the three edges flew nowhere";
  // The first back-off retraces the flown path, ending backoff_distance behind its end.
  const std::vector<Waypoint>& back = given[4];
  ASSERT_FALSE(back.empty());
  for (const Waypoint& w : back) EXPECT_LT(distance_to_path(w.position, flown), 1e-6);
  double retraced = (back.front().position - flown.back()).norm();
  for (std::size_t i = 1; i < back.size(); ++i) {
    retraced += (back[i].position - back[i - 1].position).norm();
  }
  EXPECT_NEAR(retraced, std::min(rig.config.planner.backoff_distance, flown_length), 1e-6);

  const std::vector<IterationRecord>& records = loop->records();
  ASSERT_EQ(records.size(), 1u + 3u + 3u);
  EXPECT_EQ(records[4].action, "backoff");
  EXPECT_EQ(records[5].action, "backoff");
  EXPECT_EQ(records[6].action, "stuck");
}

TEST(ClosedLoopTest, AVehicleThatRefusesAWaypointEndsTheRunWithItsError) {
  Rig rig;
  rig.vehicle.refuse_after(1);  // the initial turn is taken, the first edge is not
  auto loop = rig.loop(4);
  try {
    (void)loop->run();
    FAIL() << "the vehicle's error was not rethrown";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("waypoint refused"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace semex::pipeline
