#include "pipeline/app/waypoint_flight.hpp"

#include <spdlog/spdlog.h>

#include <cmath>
#include <vector>

#include "semex/sim/waypoint_file.hpp"

namespace semex::app {
namespace {

// Generous bound on the flight time: every leg at a quarter of v_max plus every turn at a
// quarter of the yaw rate, so a feasible path always completes and a stuck one still ends.
double flight_timeout(const std::vector<Waypoint>& path, const VehicleConfig& v) {
  double t = 10.0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    t += 4.0 * (path[i].position - path[i - 1].position).norm() / v.v_max;
    t += 4.0 * M_PI / v.yaw_rate_max();
  }
  return t;
}

}  // namespace

WaypointFlight fly_waypoint_file(const AppConfig& config, const std::string& waypoints_file) {
  const std::vector<Waypoint> path = read_waypoint_file(waypoints_file);
  for (const auto& w : path) {
    if (!config.scene.workspace.contains(w.position.cast<float>())) {
      spdlog::warn("waypoint ({:.2f}, {:.2f}, {:.2f}) lies outside the workspace", w.position.x(),
                   w.position.y(), w.position.z());
    }
  }
  Vehicle vehicle(config.vehicle, path.front());
  vehicle.set_path({path.begin() + 1, path.end()});
  WaypointFlight out{vehicle.fly(config.camera.rate_hz, flight_timeout(path, config.vehicle)),
                     vehicle.path_length()};
  if (!out.flight.done) {
    spdlog::warn(
        "the flight did not reach every waypoint within its time bound; using what was "
        "flown");
  }
  return out;
}

}  // namespace semex::app
