#pragma once
// An axis-aligned box in float metres (a scene's workspace, a mesh's bounds): what the
// simulator, the map metrics and the planner's grid share.

#include <Eigen/Core>
#include <limits>

namespace semex {

struct Aabb {
  Eigen::Vector3f min = Eigen::Vector3f::Constant(std::numeric_limits<float>::max());
  Eigen::Vector3f max = Eigen::Vector3f::Constant(-std::numeric_limits<float>::max());

  void extend(const Eigen::Vector3f& p) {
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
  void extend(const Aabb& b) {
    min = min.cwiseMin(b.min);
    max = max.cwiseMax(b.max);
  }
  [[nodiscard]] bool contains(const Eigen::Vector3f& p) const {
    return (p.array() >= min.array()).all() && (p.array() <= max.array()).all();
  }
  [[nodiscard]] bool valid() const { return (min.array() <= max.array()).all(); }
};

}  // namespace semex
