#pragma once
// The closed loop's seam to the vehicle: what the planning stage reads of the vehicle (where
// its path ends, where it has been) and what it gives it (waypoints to append, a stop). The
// simulator's FlightController is one implementation; a drone's is a bridge to its autopilot
// (pose estimate in, position and yaw setpoints out).
//
// Threads: the planning stage calls every method from its own thread; the capture side (the
// camera that tags frames with the vehicle's pose) and the mission's owner call the "any
// thread" ones. An implementation is thread safe.
//
// Ownership: the caller of ClosedLoop owns the vehicle, which outlives the loop; the loop
// keeps no pose or path of its own beyond the flown path it backs off along.
//
// What a stop guarantees: after end() the loop gives no more waypoints; the vehicle finishes
// or holds (its own policy: a drone hovers and hands control back), and a source that paces
// its frames by the vehicle's path (the simulated camera) stops producing them.

#include <cstddef>
#include <vector>

#include "semex/core/waypoint.hpp"

namespace semex::pipeline {

// Where the vehicle will be when its current path is done.
struct PathEnd {
  Waypoint pose;             // the last waypoint of the path, or the vehicle's pose when hovering
  double remaining_s = 0.0;  // estimated flight time until it gets there (0 when hovering)
  bool hovering = false;     // the path is done: the vehicle holds its pose
  double sim_time_s = 0.0;   // vehicle time now
};

class VehicleLink {
 public:
  virtual ~VehicleLink() = default;

  // -- the planning thread
  [[nodiscard]] virtual PathEnd path_end() const = 0;
  // Appends `path` after the current path's end; the vehicle flies the waypoints in order.
  // Throws semex::Error naming a waypoint it cannot take (not finite, say); nothing changes
  // then.
  virtual void extend(const std::vector<Waypoint>& path) = 0;
  // No more paths will come (the mission is over, or it was stopped).
  virtual void end() = 0;

  // -- any thread
  // The poses the vehicle was at, with their stamps, from index `from` on. The planner marks
  // the vehicle's box free along them. Under fast capture pacing the loop counts one pose per
  // frame captured (ClosedLoop), as the simulator appends them.
  [[nodiscard]] virtual std::vector<StampedPose> trajectory_since(std::size_t from) const = 0;
  [[nodiscard]] virtual std::size_t trajectory_size() const = 0;
  [[nodiscard]] virtual double path_length() const = 0;  // m flown so far
  [[nodiscard]] virtual double time() const = 0;         // s of vehicle time so far
};

}  // namespace semex::pipeline
