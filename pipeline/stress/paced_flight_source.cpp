#include "pipeline/stress/paced_flight_source.hpp"

#include <spdlog/spdlog.h>

#include <cmath>
#include <utility>

#include "profiling/recorder/stage_recorder.hpp"
#include "semex/core/errors.hpp"
#include "semex/sim/depth_noise.hpp"

namespace semex::pipeline {
namespace {

// As `semex map`'s flights: every leg at a quarter of v_max and every turn at a quarter of
// the yaw rate, so a feasible loop always completes.
double flight_timeout(const std::vector<Waypoint>& path, const VehicleConfig& v) {
  double t = 10.0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    t += 4.0 * (path[i].position - path[i - 1].position).norm() / v.v_max;
    t += 4.0 * M_PI / v.yaw_rate_max();
  }
  return t;
}

std::vector<StampedPose> fly_loop(const VehicleConfig& config, std::vector<Waypoint> loop,
                                  double rate_hz) {
  if (loop.size() < 2) throw Error("stress flight: a loop needs at least 2 waypoints");
  if (!(std::isfinite(rate_hz) && rate_hz > 0.0)) {
    throw Error("stress flight: the frame rate must be positive and finite");
  }
  const Waypoint& first = loop.front();
  const Waypoint& last = loop.back();
  const double yaw_gap = std::remainder(last.yaw - first.yaw, 2.0 * M_PI);
  if ((last.position - first.position).norm() > 1e-6 || std::abs(yaw_gap) > 1e-6) {
    loop.push_back(first);  // close it, so a repeat does not teleport
  }
  Vehicle vehicle(config, loop.front());
  vehicle.set_path({loop.begin() + 1, loop.end()});
  Flight flight = vehicle.fly(rate_hz, flight_timeout(loop, config));
  if (!flight.done) spdlog::warn("stress flight: the loop did not close within its time bound");
  if (flight.poses.size() < 3) throw Error("stress flight: the loop is too short to repeat");
  // The last pose is (within the waypoint tolerance) the first: a repeat goes on from pose 1.
  flight.poses.pop_back();
  return std::move(flight.poses);
}

}  // namespace

PacedFlightSource::PacedFlightSource(const Scene& scene, const CameraConfig& camera, int sky_class,
                                     const VehicleConfig& vehicle, std::vector<Waypoint> loop,
                                     double rate_hz, std::uint64_t seed)
    : renderer_(scene, camera, sky_class),
      poses_(fly_loop(vehicle, std::move(loop), rate_hz)),
      rate_hz_(rate_hz),
      period_(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
          std::chrono::duration<double>(1.0 / rate_hz))),
      seed_(seed) {}

bool PacedFlightSource::wait_until(std::chrono::steady_clock::time_point due) {
  std::unique_lock lock(mutex_);
  stop_cv_.wait_until(lock, due, [this] { return stop_; });
  return !stop_;
}

std::unique_ptr<Frame> PacedFlightSource::next() {
  const auto now = std::chrono::steady_clock::now();
  if (!due_) due_ = now;
  if (!wait_until(*due_)) return nullptr;
  const auto released = std::chrono::steady_clock::now();
  {
    const std::lock_guard lock(mutex_);
    if (!first_) first_ = released;
    last_ = released;
  }
  // On time (within half a period of jitter): the next one a period after this one was due,
  // so the rate does not drift. Late (a blocked push or a slow render): a full period from
  // now, not at once.
  due_ = (released - *due_ > period_ / 2 ? released : *due_) + period_;

  const std::uint64_t i = index_.load(std::memory_order_relaxed);
  const std::size_t n = poses_.size();
  const std::size_t pose = i < n ? i : 1 + (i - 1) % (n - 1);
  auto frame = std::make_unique<Frame>();
  frame->id = i;
  frame->stamp = static_cast<double>(i) / rate_hz_;
  frame->at(Stage::kCapture).started_ns = profiling::steady_now_ns();
  renderer_.render_frame(poses_[pose].T_W_B, frame_noise_seed(seed_, i), *frame);
  index_.store(i + 1, std::memory_order_relaxed);
  return frame;
}

void PacedFlightSource::request_stop() {
  {
    const std::lock_guard lock(mutex_);
    stop_ = true;
  }
  stop_cv_.notify_all();
}

std::optional<std::chrono::steady_clock::time_point> PacedFlightSource::first_release() const {
  const std::lock_guard lock(mutex_);
  return first_;
}

std::optional<std::chrono::steady_clock::time_point> PacedFlightSource::last_release() const {
  const std::lock_guard lock(mutex_);
  return last_;
}

}  // namespace semex::pipeline
