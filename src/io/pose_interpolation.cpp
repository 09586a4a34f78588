#include "semex/io/pose_interpolation.hpp"

#include <algorithm>
#include <cmath>

#include "semex/io/stamp_association.hpp"

namespace semex {
namespace {

Eigen::Isometry3d to_isometry(const Eigen::Vector3d& t, const Eigen::Quaterniond& q) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = q.toRotationMatrix();
  T.translation() = t;
  return T;
}

}  // namespace

std::optional<Eigen::Isometry3d> interpolate_pose(std::span<const TumPoseEntry> trajectory,
                                                  double stamp, double max_outside) {
  if (trajectory.empty() || !std::isfinite(stamp)) return std::nullopt;
  const TumPoseEntry& first = trajectory.front();
  const TumPoseEntry& last = trajectory.back();
  const double limit = max_outside + kStampSlack;
  if (stamp <= first.stamp) {
    if (first.stamp - stamp > limit) return std::nullopt;
    return to_isometry(first.translation, first.rotation);
  }
  if (stamp >= last.stamp) {
    if (stamp - last.stamp > limit) return std::nullopt;
    return to_isometry(last.translation, last.rotation);
  }
  // first.stamp < stamp < last.stamp: `after` is the first entry at or after the stamp.
  const auto after = std::lower_bound(trajectory.begin(), trajectory.end(), stamp,
                                      [](const TumPoseEntry& e, double s) { return e.stamp < s; });
  if (after->stamp == stamp) return to_isometry(after->translation, after->rotation);
  const TumPoseEntry& b = *after;
  const TumPoseEntry& a = *(after - 1);
  const double alpha = (stamp - a.stamp) / (b.stamp - a.stamp);
  // Eigen's slerp takes the shorter arc, so q and -q in the file interpolate the same way.
  return to_isometry((1.0 - alpha) * a.translation + alpha * b.translation,
                     a.rotation.slerp(alpha, b.rotation));
}

}  // namespace semex
