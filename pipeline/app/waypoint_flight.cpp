#include "pipeline/app/waypoint_flight.hpp"

#include <spdlog/spdlog.h>

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "semex/core/errors.hpp"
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

// The flight is held in memory, a pose per camera frame: 4 h at 30 Hz is 432 000 poses
// (about 60 MB). A bound past it is a waypoint far from anything to map (1e7 m gave a
// bad_alloc after seconds of work that no signal could stop), not a mission.
constexpr double kLongestFlightBound_s = 4.0 * 3600.0;

}  // namespace

WaypointFlight fly_waypoint_file(const AppConfig& config, const std::string& waypoints_file) {
  const std::vector<Waypoint> path = read_waypoint_file(waypoints_file);
  std::optional<std::size_t> first_outside;
  for (std::size_t i = 0; i < path.size(); ++i) {
    const Waypoint& w = path[i];
    if (!config.scene.workspace.contains(w.position.cast<float>())) {
      if (!first_outside) first_outside = i;
      spdlog::warn("{}: waypoint {} ({:.2f}, {:.2f}, {:.2f}) lies outside the workspace",
                   waypoints_file, i + 1, w.position.x(), w.position.y(), w.position.z());
    }
  }
  const double bound_s = flight_timeout(path, config.vehicle);
  if (!std::isfinite(bound_s) || bound_s > kLongestFlightBound_s) {
    throw IoError(
        waypoints_file,
        fmt::format("flying these waypoints may take up to {:.3g} s, more than the {} s a "
                    "flight may last{}",
                    bound_s, kLongestFlightBound_s,
                    first_outside ? fmt::format(" (waypoint {} lies outside the workspace)",
                                                *first_outside + 1)
                                  : std::string()));
  }
  Vehicle vehicle(config.vehicle, path.front());
  vehicle.set_path({path.begin() + 1, path.end()});
  WaypointFlight out{vehicle.fly(config.camera.rate_hz, bound_s), vehicle.path_length()};
  if (!out.flight.done) {
    spdlog::warn(
        "the flight did not reach every waypoint within its time bound; using what was "
        "flown");
  }
  return out;
}

}  // namespace semex::app
