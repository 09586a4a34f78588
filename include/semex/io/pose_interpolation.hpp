#pragma once
// The camera pose at an arbitrary stamp from a ground-truth trajectory.

#include <Eigen/Geometry>
#include <optional>
#include <span>

#include "semex/io/tum_index_file.hpp"

namespace semex {

// T_W_C at `stamp`: translation linear and rotation slerped (shortest arc) between the two
// entries that bracket it; an entry's own stamp gives its pose exactly. A stamp before the
// first or after the last entry by at most `max_outside` seconds gets that end's pose (no
// extrapolation); further out gives nullopt. `trajectory` is sorted by stamp.
[[nodiscard]] std::optional<Eigen::Isometry3d> interpolate_pose(
    std::span<const TumPoseEntry> trajectory, double stamp, double max_outside);

}  // namespace semex
