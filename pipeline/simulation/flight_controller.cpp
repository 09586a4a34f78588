#include "pipeline/simulation/flight_controller.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

#include "semex/core/errors.hpp"

namespace semex::pipeline {
namespace {

double checked_period(double rate_hz) {
  if (!std::isfinite(rate_hz) || rate_hz <= 0.0) {
    throw Error("flight controller: the frame rate must be positive and finite");
  }
  return 1.0 / rate_hz;
}

}  // namespace

FlightController::FlightController(VehicleConfig config, Waypoint start, double rate_hz)
    : config_(config), period_s_(checked_period(rate_hz)), vehicle_(std::move(config), start) {}

double FlightController::flight_time(const VehicleConfig& config, const Waypoint& from,
                                     const std::vector<Waypoint>& path) {
  double t = 0.0;
  Waypoint at = from;
  for (const Waypoint& w : path) {
    const double d = (w.position - at.position).norm();
    // A trapezoid from rest to rest: d / v + v / a when top speed is reached, else the
    // triangle's 2 sqrt(d / a).
    const double v = config.v_max;
    const double a = config.a_max;
    const double move = d <= 0.0 ? 0.0 : (d >= v * v / a ? d / v + v / a : 2.0 * std::sqrt(d / a));
    const double turn =
        std::fabs(std::remainder(w.yaw - at.yaw, 2.0 * std::numbers::pi)) / config.yaw_rate_max();
    t += std::max(move, turn);
    at = w;
  }
  return t;
}

std::vector<Waypoint> FlightController::remaining_path() const {
  const std::vector<Waypoint>& path = vehicle_.path();
  return {path.begin() + static_cast<std::ptrdiff_t>(vehicle_.waypoints_reached()), path.end()};
}

StampedPose FlightController::record_pose() {
  StampedPose pose{vehicle_.time(), vehicle_.T_W_B()};
  trajectory_.push_back(pose);
  return pose;
}

StampedPose FlightController::current() {
  const std::lock_guard lock(mutex_);
  return record_pose();
}

StampedPose FlightController::step() {
  const std::lock_guard lock(mutex_);
  vehicle_.step(period_s_);
  return record_pose();
}

bool FlightController::wait_for_path(std::chrono::nanoseconds timeout) {
  std::unique_lock lock(mutex_);
  path_cv_.wait_for(lock, timeout, [this] { return !vehicle_.done() || ended_ || woken_; });
  woken_ = false;
  return !vehicle_.done() && !ended_;
}

PathEnd FlightController::path_end() const {
  const std::lock_guard lock(mutex_);
  PathEnd end;
  end.sim_time_s = vehicle_.time();
  const Waypoint here{vehicle_.position(), vehicle_.yaw()};
  if (vehicle_.done()) {
    end.pose = here;
    end.hovering = true;
    return end;
  }
  const std::vector<Waypoint> left = remaining_path();
  end.pose = left.back();
  end.remaining_s = flight_time(config_, here, left);
  return end;
}

void FlightController::extend(const std::vector<Waypoint>& path) {
  {
    const std::lock_guard lock(mutex_);
    std::vector<Waypoint> next = remaining_path();
    next.insert(next.end(), path.begin(), path.end());
    vehicle_.set_path(std::move(next));  // throws before changing anything
  }
  path_cv_.notify_all();
}

void FlightController::end() {
  {
    const std::lock_guard lock(mutex_);
    ended_ = true;
  }
  path_cv_.notify_all();
}

bool FlightController::ended() const {
  const std::lock_guard lock(mutex_);
  return ended_;
}

void FlightController::wake() {
  {
    const std::lock_guard lock(mutex_);
    woken_ = true;
  }
  path_cv_.notify_all();
}

std::vector<StampedPose> FlightController::trajectory_since(std::size_t from) const {
  const std::lock_guard lock(mutex_);
  if (from >= trajectory_.size()) return {};
  return {trajectory_.begin() + static_cast<std::ptrdiff_t>(from), trajectory_.end()};
}

std::vector<StampedPose> FlightController::trajectory() const {
  const std::lock_guard lock(mutex_);
  return trajectory_;
}

std::size_t FlightController::trajectory_size() const {
  const std::lock_guard lock(mutex_);
  return trajectory_.size();
}

double FlightController::path_length() const {
  const std::lock_guard lock(mutex_);
  return vehicle_.path_length();
}

double FlightController::time() const {
  const std::lock_guard lock(mutex_);
  return vehicle_.time();
}

}  // namespace semex::pipeline
