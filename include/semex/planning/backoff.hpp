#pragma once
// The way out when the planner is stuck (no collision-free extension from where the
// vehicle is): fly back along the path already flown, which is free space by
// construction (the vehicle was there), and try again from there.

#include <vector>

#include "semex/core/waypoint.hpp"

namespace semex {

// The waypoints that retrace `flown` (oldest first; its last entry is where the vehicle
// is now) backwards for `distance` metres: each earlier waypoint passed, then a point
// interpolated on the last segment (with that segment's older yaw), so the path ends
// exactly `distance` back along the polyline, or at flown.front() when the flown path is
// shorter. Empty when there is nothing to go back to (fewer than two waypoints, distance
// <= 0, or every waypoint at the current position).
[[nodiscard]] std::vector<Waypoint> backoff_path(const std::vector<Waypoint>& flown,
                                                 double distance);

// What the flown path becomes once backoff_path(flown, distance) has been flown: its
// prefix up to the point backed off to (so a second back-off goes further back instead of
// forward again). `flown` itself when there is nothing to go back to.
[[nodiscard]] std::vector<Waypoint> flown_after_backoff(const std::vector<Waypoint>& flown,
                                                        double distance);

}  // namespace semex
