#pragma once
// Shared by the benchmark programs: the fixed flight through the default shipyard that every
// benchmark renders its frames along, and the machine's load while they ran. Their medians and
// percentiles are semex/core/sample_statistics.hpp's.

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>
#include <vector>

#include "profiling/recorder/machine_load.hpp"
#include "semex/sim/scene.hpp"

namespace semex::bench {

// Body pose i of n on a loop around the vessel at 3 m, looking for ten frames along the path
// and ten at the hull in turn, so views range from hull close-ups to long views down the dock.
[[nodiscard]] inline Eigen::Isometry3d loop_pose(const Aabb& workspace, int i, int n) {
  const Eigen::Vector3d lo = workspace.min.cast<double>();
  const Eigen::Vector3d hi = workspace.max.cast<double>();
  const Eigen::Vector3d centre = 0.5 * (lo + hi);
  const double ax = 0.42 * (hi.x() - lo.x()), ay = 0.37 * (hi.y() - lo.y());
  const double a = 2.0 * M_PI * i / n;
  const Eigen::Vector3d p(centre.x() + ax * std::cos(a), centre.y() + ay * std::sin(a), 3.0);
  const double along = a + M_PI / 2.0;
  const double inward = std::atan2(centre.y() - p.y(), centre.x() - p.x());
  const double yaw = (i / 10) % 2 == 0 ? along : inward;
  return Eigen::Translation3d(p) * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ());
}

// The "machine_load" of a benchmark's JSON: how much of the CPUs the hypervisor (steal) and
// other processes took while it ran (profiling/recorder/machine_load.hpp), since on these
// shared machines a median means little without it; a warning on stderr when the machine was
// not quiet. Null, with the reason on stderr, where /proc/stat cannot be read: the
// benchmark's own figures stand without it.
[[nodiscard]] inline nlohmann::json machine_load_json(semex::profiling::MachineLoadMeter& meter) {
  if (const auto load = meter.measure()) {
    if (!semex::profiling::is_quiet(*load)) {
      std::cerr << "warning: the machine was busy (" << semex::profiling::describe(*load)
                << "): these are not a quiet machine's figures" << std::endl;
    }
    return semex::profiling::to_json(*load);
  }
  std::cerr << "warning: machine load unknown: " << meter.reason().value_or("?") << std::endl;
  return nullptr;
}

}  // namespace semex::bench
