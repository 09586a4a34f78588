#pragma once
// The simulated vehicle flown along a waypoint file, at the camera rate: shared by
// `semex record` and `semex map`.

#include <string>

#include "pipeline/app_config.hpp"
#include "semex/sim/vehicle.hpp"

namespace semex::app {

struct WaypointFlight {
  Flight flight;             // poses at the camera rate
  double path_length = 0.0;  // metres along the waypoints
};

// Reads `waypoints_file` (IoError naming it), warns about waypoints outside the workspace
// and flies them with a generous time bound (warning when the flight does not finish). A
// bound over 4 h (a waypoint far off; the flight is held in memory) is an IoError naming
// the file.
[[nodiscard]] WaypointFlight fly_waypoint_file(const AppConfig& config,
                                               const std::string& waypoints_file);

}  // namespace semex::app
