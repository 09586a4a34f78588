// What a drone integrator writes to fly semex's closed loop on their own vehicle: a
// VehicleLink (here a point-mass multirotor that flies straight legs at constant speed and
// turns at a constant yaw rate, standing in for an autopilot bridge) and a FrameSource (here
// the simulator's renderer at the vehicle's pose, standing in for the drone's RGB-D camera).
// semex::pipeline::ClosedLoop runs the five stage threads and plans the next best views.
//
//   closed_loop [--config FILE] [--iterations N] [--out DIR]
//
// Prints one line: termination, iterations, path flown, frames fused, leaf voxels; writes the
// map as DIR/map.ot.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdlib>
#include <deque>
#include <exception>
#include <filesystem>
#include <iostream>
#include <memory>
#include <mutex>
#include <numbers>
#include <string>
#include <string_view>
#include <vector>

#include "pipeline/app_config.hpp"
#include "pipeline/closed_loop.hpp"
#include "pipeline/frame_source.hpp"
#include "pipeline/vehicle_link.hpp"
#include "semex/core/errors.hpp"
#include "semex/sim/depth_noise.hpp"
#include "semex/sim/renderer.hpp"

namespace fs = std::filesystem;
using semex::StampedPose;
using semex::Waypoint;

namespace {

// A point-mass multirotor: each leg turns to the waypoint's yaw at yaw_rate, then flies
// straight at speed. Stepped by the camera, one frame period per frame, so its time is
// frames / rate. Thread safe: the planning thread extends and reads, the capture thread steps.
class PointMassVehicle final : public semex::pipeline::VehicleLink {
 public:
  PointMassVehicle(Waypoint start, double speed, double yaw_rate, double period)
      : pose_(start), speed_(speed), yaw_rate_(yaw_rate), period_(period) {}

  semex::pipeline::PathEnd path_end() const override {
    const std::lock_guard lock(mutex_);
    semex::pipeline::PathEnd end;
    end.sim_time_s = time_;
    end.hovering = path_.empty();
    end.pose = path_.empty() ? pose_ : path_.back();
    Waypoint at = pose_;
    for (const Waypoint& w : path_) {
      end.remaining_s += leg_time(at, w);
      at = w;
    }
    return end;
  }
  void extend(const std::vector<Waypoint>& path) override {
    for (const Waypoint& w : path) {
      if (!w.position.allFinite() || !std::isfinite(w.yaw)) {
        throw semex::Error("point-mass vehicle: a waypoint is not finite");
      }
    }
    {
      const std::lock_guard lock(mutex_);
      path_.insert(path_.end(), path.begin(), path.end());
    }
    cv_.notify_all();
  }
  void end() override {
    {
      const std::lock_guard lock(mutex_);
      ended_ = true;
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
  double time() const override {
    const std::lock_guard lock(mutex_);
    return time_;
  }

  // -- the camera's side: waits (up to `timeout`) for a path to fly; false once ended or when
  // nothing came. Then steps one frame period and returns the pose there.
  bool wait_for_path(std::chrono::milliseconds timeout) {
    std::unique_lock lock(mutex_);
    cv_.wait_for(lock, timeout, [this] { return ended_ || !path_.empty(); });
    return !ended_ && !path_.empty();
  }
  bool ended() const {
    const std::lock_guard lock(mutex_);
    return ended_;
  }
  StampedPose step(bool first) {
    const std::lock_guard lock(mutex_);
    if (!first) advance(period_);
    StampedPose p{time_, pose_matrix()};
    trajectory_.push_back(p);
    return p;
  }

 private:
  double leg_time(const Waypoint& from, const Waypoint& to) const {
    const double turn = std::fabs(std::remainder(to.yaw - from.yaw, 2.0 * std::numbers::pi));
    return turn / yaw_rate_ + (to.position - from.position).norm() / speed_;
  }
  void advance(double dt) {  // mutex held
    time_ += dt;
    while (dt > 0.0 && !path_.empty()) {
      const Waypoint& w = path_.front();
      const double turn = std::remainder(w.yaw - pose_.yaw, 2.0 * std::numbers::pi);
      if (std::fabs(turn) > 1e-9) {
        const double step = std::min(std::fabs(turn), yaw_rate_ * dt);
        pose_.yaw += std::copysign(step, turn);
        dt -= step / yaw_rate_;
        continue;
      }
      const Eigen::Vector3d to = w.position - pose_.position;
      const double d = to.norm();
      const double step = std::min(d, speed_ * dt);
      if (d > 0.0) pose_.position += to * (step / d);
      length_ += step;
      dt -= step / speed_;
      if (step >= d) {
        pose_ = w;
        path_.pop_front();
      }
    }
  }
  Eigen::Isometry3d pose_matrix() const {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = pose_.position;
    T.linear() = Eigen::AngleAxisd(pose_.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    return T;
  }

  mutable std::mutex mutex_;
  std::condition_variable cv_;
  Waypoint pose_;
  std::deque<Waypoint> path_;
  std::vector<StampedPose> trajectory_;
  double speed_, yaw_rate_, period_;
  double time_ = 0.0, length_ = 0.0;
  bool ended_ = false;
};

// The camera: one frame per step of the vehicle, rendered at its pose. While the vehicle
// waits for its next path, no frame is taken (a real camera would keep streaming; the loop
// copes with either).
class RenderedCamera final : public semex::pipeline::FrameSource {
 public:
  RenderedCamera(const semex::Renderer& renderer, PointMassVehicle& vehicle)
      : renderer_(renderer), vehicle_(vehicle) {}

  std::unique_ptr<semex::Frame> next() override {
    while (!stop_.load() && !vehicle_.ended()) {
      if (id_ == 0 || vehicle_.wait_for_path(std::chrono::milliseconds(20))) {
        const StampedPose pose = vehicle_.step(id_ == 0);
        auto frame = std::make_unique<semex::Frame>();
        frame->id = id_++;
        frame->stamp = pose.stamp;
        renderer_.render_frame(pose.T_W_B, semex::frame_noise_seed(7, frame->id), *frame);
        return frame;
      }
    }
    return nullptr;
  }
  semex::PinholeCamera camera() const override { return renderer_.camera(); }
  void request_stop() override { stop_.store(true); }

 private:
  const semex::Renderer& renderer_;
  PointMassVehicle& vehicle_;
  std::atomic<bool> stop_{false};
  std::uint64_t id_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  fs::path config_file = SEMEX_EXAMPLE_CONFIG;
  fs::path out = "closed_loop_out";
  int iterations = 10;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string_view key = argv[i];
    if (key == "--config") {
      config_file = argv[i + 1];
    } else if (key == "--iterations") {
      iterations = std::atoi(argv[i + 1]);
    } else if (key == "--out") {
      out = argv[i + 1];
    } else {
      std::cerr << "usage: closed_loop [--config FILE] [--iterations N] [--out DIR]\n";
      return 2;
    }
  }
  try {
    // A small camera and the oracle segmenter keep the example quick.
    const semex::app::AppConfig config = semex::app::load_app_config(
        config_file, {"camera.width=160", "camera.height=90", "segmentation.backend=oracle"});
    const semex::Renderer renderer(config.scene, config.camera, config.sky_class);

    // What the closed loop needs of the world and the vehicle.
    semex::ClosedLoopConfig loop_config;
    loop_config.camera = config.camera;
    loop_config.mapping = config.mapping;
    loop_config.planner = config.planner;
    loop_config.workspace = config.scene.workspace;
    loop_config.body_half_extents = config.vehicle.body_half_extents;

    PointMassVehicle vehicle(semex::mission_start_pose(config.planner), 1.5,
                             45.0 * std::numbers::pi / 180.0, 1.0 / config.camera.rate_hz);
    RenderedCamera camera(renderer, vehicle);
    const semex::pipeline::MappingChainConfig chain{config.classes, config.segmentation,
                                                    config.projection, config.mapping, 1};
    semex::pipeline::ClosedLoopOptions options;
    options.iterations = iterations;
    semex::pipeline::ClosedLoop loop(
        loop_config, config.pipeline,
        semex::pipeline::MappingComponents::make(chain, camera.camera()), camera, vehicle, 1,
        options);
    const semex::pipeline::ClosedLoopResult result = loop.run();

    fs::create_directories(out);
    const fs::path map_file = out / "map.ot";
    const std::size_t leaves = loop.map().read([&](const semex::SemanticOcTree& tree) {
      tree.save(map_file);
      return tree.getNumLeafNodes();
    });
    std::cout << "termination " << semex::to_string(result.termination) << " iterations "
              << loop.records().size() - 1 << " path_m " << vehicle.path_length() << " fused "
              << result.pipeline.counts.completed << " leaves " << leaves << " map "
              << map_file.string() << "\n";
    return result.pipeline.check.balanced && leaves > 0 ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "closed_loop: " << e.what() << "\n";
    return 1;
  }
}
