#include "semex/planning/backoff.hpp"

#include <cmath>

namespace semex {

std::vector<Waypoint> backoff_path(const std::vector<Waypoint>& flown, double distance) {
  std::vector<Waypoint> path;
  if (flown.size() < 2 || !(distance > 0.0) || !std::isfinite(distance)) return path;
  double left = distance;
  for (std::size_t i = flown.size() - 1; i > 0 && left > 0.0; --i) {
    const Waypoint& from = flown[i];
    const Waypoint& to = flown[i - 1];
    const double length = (to.position - from.position).norm();
    if (!(length > 1e-9)) continue;  // a turn on the spot: nothing to retrace
    if (length <= left) {
      path.push_back(to);
      left -= length;
    } else {
      path.push_back({from.position + (to.position - from.position) * (left / length), to.yaw});
      left = 0.0;
    }
  }
  return path;
}

std::vector<Waypoint> flown_after_backoff(const std::vector<Waypoint>& flown, double distance) {
  const std::vector<Waypoint> path = backoff_path(flown, distance);
  if (path.empty()) return flown;
  // Walk back the same way: drop every waypoint the back-off passed or left behind.
  std::vector<Waypoint> rest = flown;
  double left = distance;
  while (rest.size() >= 2 && left > 0.0) {
    const double length = (rest[rest.size() - 2].position - rest.back().position).norm();
    if (length <= left) {
      left -= length;
      rest.pop_back();
    } else {
      rest.back() = path.back();
      left = 0.0;
    }
  }
  return rest;
}

}  // namespace semex
