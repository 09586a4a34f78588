#pragma once
// The simulated vehicle: a kinematic multirotor that flies a queue of waypoints with a
// trapezoidal speed profile (accelerate, cruise, brake to a stop at each waypoint) and a
// rate-limited yaw. There is no attitude dynamics: roll and pitch stay zero, so T_W_B is
// a translation plus a rotation about W z. config/vehicle.yaml holds its limits.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <vector>

#include "semex/core/waypoint.hpp"

namespace semex {

class ConfigReader;

struct VehicleConfig {
  double v_max = 1.0;              // m/s; slow, as the paper's drone
  double a_max = 1.0;              // m/s^2, for speeding up and for braking
  double yaw_rate_max_deg = 45.0;  // degrees/s
  // A waypoint is reached when the position is within position_tolerance (m) and the yaw
  // within yaw_tolerance_deg of it and the vehicle has settled (slow enough to stop in one
  // step, yaw no longer turning). The speed and yaw profiles end exactly on the waypoint,
  // so a normal leg reaches it exactly; the tolerances bound states off a profile.
  double position_tolerance = 0.05;
  double yaw_tolerance_deg = 2.0;
  // Half sizes (m) of the body's axis-aligned bounding box in B (x forward, z up); the
  // planner collision-checks edges with it.
  Eigen::Vector3d body_half_extents{0.3, 0.3, 0.15};

  void validate() const;                       // throws InvalidField
  [[nodiscard]] double yaw_rate_max() const;   // rad/s
  [[nodiscard]] double yaw_tolerance() const;  // rad
  // Reads the `vehicle` map of the document root.
  [[nodiscard]] static VehicleConfig from_config(const ConfigReader& root);
};

// A waypoint of the path reached during Vehicle::fly(): the index in `poses` of the first
// pose at it, and the distance flown (Vehicle::path_length) at that pose.
struct WaypointReached {
  std::size_t pose = 0;
  double path_length = 0.0;
};

// What Vehicle::fly() flew: the poses at the sample rate, the first one where the flight
// started, the last one where it ended; `done` is false when it ran into the timeout.
// `reached` holds one entry per waypoint reached during the call, in path order.
struct Flight {
  std::vector<StampedPose> poses;
  std::vector<WaypointReached> reached;
  bool done = false;
};

class Vehicle {
 public:
  // Starts at rest at `start`. Throws InvalidField for a bad config and semex::Error for
  // a start pose with non-finite values.
  Vehicle(VehicleConfig config, Waypoint start);

  // Replaces the waypoint queue (an empty path means hover). The velocity is kept: a
  // moving vehicle cannot stop instantly. Throws semex::Error naming the index of the
  // first waypoint with a non-finite value, and then leaves the old path in place.
  void set_path(std::vector<Waypoint> path);

  // Advances the state by dt seconds. dt <= 0 or non-finite is ignored (no change), so a
  // bad clock cannot move the vehicle. Reaches at most one waypoint per step.
  void step(double dt);

  // Steps at rate_hz until the path is done or timeout_s of vehicle time has passed, and
  // returns the pose before the first step and after each one. The number of steps is
  // bounded by timeout_s * rate_hz, so it always returns. Throws semex::Error for a
  // rate_hz that is not positive and finite or a timeout_s that is negative or not finite.
  [[nodiscard]] Flight fly(double rate_hz, double timeout_s);

  // True when every waypoint of the path has been reached (or the path is empty).
  [[nodiscard]] bool done() const { return next_ >= path_.size(); }
  [[nodiscard]] Eigen::Isometry3d T_W_B() const;
  [[nodiscard]] const Eigen::Vector3d& position() const { return position_; }
  // Velocity (m/s in W) over the last step; zero before the first one.
  [[nodiscard]] const Eigen::Vector3d& velocity() const { return velocity_; }
  [[nodiscard]] double speed() const { return velocity_.norm(); }
  // Yaw about W z in radians, in (-pi, pi].
  [[nodiscard]] double yaw() const { return yaw_; }
  // Distance flown so far (m), summed over steps.
  [[nodiscard]] double path_length() const { return path_length_; }
  // Vehicle time (s): the sum of the accepted dt.
  [[nodiscard]] double time() const { return time_; }
  [[nodiscard]] const std::vector<Waypoint>& path() const { return path_; }
  // How many waypoints of the current path were reached; the next target is
  // path()[waypoints_reached()] while !done().
  [[nodiscard]] std::size_t waypoints_reached() const { return next_; }
  [[nodiscard]] const VehicleConfig& config() const { return config_; }

  // The largest speed s such that flying at s for one step of dt and then braking by
  // a_max * dt per step covers at most `distance` before stopping: the discrete-time form
  // of sqrt(2 a d). The continuous formula asks for slightly more than a_max per step when
  // sampled, so braking on it would either break the acceleration limit or overshoot;
  // braking on this one decelerates by exactly a_max * dt per step (at a constant dt) and
  // the last step lands on the target. 0 for distance <= 0.
  [[nodiscard]] static double braking_speed(double distance, double a_max, double dt);

 private:
  void translate(const Eigen::Vector3d& target, double dt);
  bool rotate(double target_yaw, double dt);  // true when the yaw landed on target

  VehicleConfig config_;
  Eigen::Vector3d position_;
  Eigen::Vector3d velocity_ = Eigen::Vector3d::Zero();
  double yaw_ = 0.0;
  double path_length_ = 0.0;
  double time_ = 0.0;
  std::vector<Waypoint> path_;
  std::size_t next_ = 0;  // index of the current target in path_
};

}  // namespace semex
