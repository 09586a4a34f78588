#pragma once
// The simulated vehicle as the closed loop shares it: the capture thread steps
// it one frame period at a time while the planning thread looks at where its path ends and
// extends the path, so the vehicle flies continuously while the next view is planned.
// Thread safe: one mutex around the Vehicle and the paths. The simulator's VehicleLink.
//
// Paths: the planner appends waypoints to whatever is left of the current path (extend), so
// a plan made before the vehicle arrives takes effect without a stop. The kinematic vehicle
// always reaches its waypoints: a waypoint given is a waypoint that will be flown.

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <mutex>
#include <vector>

#include "pipeline/vehicle_link.hpp"
#include "semex/core/waypoint.hpp"
#include "semex/sim/vehicle.hpp"

namespace semex::pipeline {

class FlightController final : public VehicleLink {
 public:
  // Starts at rest at `start`, stepping 1 / rate_hz per frame. Throws InvalidField for a bad
  // vehicle config, semex::Error for a bad start or a rate that is not positive and finite.
  FlightController(VehicleConfig config, Waypoint start, double rate_hz);

  // -- the capture thread
  // The pose now, without moving (the first frame), appended to the trajectory.
  [[nodiscard]] StampedPose current();
  // One frame period further along the path (or hovering), appended to the trajectory.
  [[nodiscard]] StampedPose step();
  // Until the path has a waypoint left, end() or wake() was called, or the timeout passed;
  // true when there is a path to fly.
  [[nodiscard]] bool wait_for_path(std::chrono::nanoseconds timeout);

  // -- the planning thread
  [[nodiscard]] PathEnd path_end() const override;
  // Appends `path` after the current path's end. Throws semex::Error naming a non-finite
  // waypoint (nothing changes then).
  void extend(const std::vector<Waypoint>& path) override;
  // No more paths will come: wait_for_path returns false from now on.
  void end() override;
  [[nodiscard]] bool ended() const;
  // Wakes a wait_for_path (a stop request).
  void wake();

  // -- any thread
  // Poses of the trajectory from index `from` on (the planner marks them flown).
  [[nodiscard]] std::vector<StampedPose> trajectory_since(std::size_t from) const override;
  [[nodiscard]] std::vector<StampedPose> trajectory() const;
  [[nodiscard]] std::size_t trajectory_size() const override;
  [[nodiscard]] double path_length() const override;
  [[nodiscard]] double time() const override;
  [[nodiscard]] const VehicleConfig& config() const { return config_; }

  // The time a vehicle at rest at `from` needs for `path` (each leg: accelerating, cruising
  // and braking, or turning at the yaw rate, whichever is longer). An estimate for deciding
  // when to replan, exact for the trapezoid of a leg long enough to reach top speed.
  [[nodiscard]] static double flight_time(const VehicleConfig& config, const Waypoint& from,
                                          const std::vector<Waypoint>& path);

 private:
  [[nodiscard]] std::vector<Waypoint> remaining_path() const;  // mutex held
  StampedPose record_pose();                                   // mutex held

  VehicleConfig config_;
  double period_s_;
  mutable std::mutex mutex_;
  std::condition_variable path_cv_;
  Vehicle vehicle_;
  std::vector<StampedPose> trajectory_;
  bool ended_ = false;
  bool woken_ = false;
};

}  // namespace semex::pipeline
