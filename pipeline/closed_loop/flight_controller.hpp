#pragma once
// The simulated vehicle as the closed loop shares it (DESIGN §5): the capture thread steps
// it one frame period at a time while the planning thread looks at where its path ends and
// extends the path, so the vehicle flies continuously while the next view is planned.
// Thread safe: one mutex around the Vehicle and the paths.
//
// Paths: the planner appends waypoints to whatever is left of the current path (extend), so
// a plan made before the vehicle arrives takes effect without a stop. The flown path (what
// back-offs retrace) holds every waypoint given with record_flown, in order: the kinematic
// vehicle always reaches its waypoints, so a waypoint given is a waypoint that will be flown.

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <mutex>
#include <vector>

#include "semex/core/waypoint.hpp"
#include "semex/sim/vehicle.hpp"

namespace semex::pipeline {

// Where the vehicle will be when its current path is done.
struct PathEnd {
  Waypoint pose;             // the last waypoint of the path, or the vehicle's pose when hovering
  double remaining_s = 0.0;  // estimated flight time until it gets there (0 when hovering)
  bool hovering = false;     // the path is done: the vehicle holds its pose
  double sim_time_s = 0.0;   // vehicle time now
};

class FlightController {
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
  [[nodiscard]] PathEnd path_end() const;
  // Appends `path` after the current path's end. record_flown: the waypoints join the flown
  // path. Throws semex::Error naming a non-finite waypoint (nothing changes then).
  void extend(const std::vector<Waypoint>& path, bool record_flown);
  [[nodiscard]] std::vector<Waypoint> flown() const;
  void set_flown(std::vector<Waypoint> flown);
  // No more paths will come: wait_for_path returns false from now on.
  void end();
  [[nodiscard]] bool ended() const;
  // Wakes a wait_for_path (a stop request).
  void wake();

  // -- any thread
  // Poses of the trajectory from index `from` on (the planner marks them flown).
  [[nodiscard]] std::vector<StampedPose> trajectory_since(std::size_t from) const;
  [[nodiscard]] std::vector<StampedPose> trajectory() const;
  [[nodiscard]] std::size_t trajectory_size() const;
  [[nodiscard]] double path_length() const;
  [[nodiscard]] double time() const;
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
  std::vector<Waypoint> flown_;
  std::vector<StampedPose> trajectory_;
  bool ended_ = false;
  bool woken_ = false;
};

}  // namespace semex::pipeline
