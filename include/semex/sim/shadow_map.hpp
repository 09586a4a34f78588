#pragma once
// Sun shadows for a static scene: an orthographic depth map seen from the sun, built once
// per (scene, lighting), then a point is lit if nothing lies nearer the sun above it.

#include <Eigen/Core>
#include <vector>

#include "semex/sim/scene.hpp"

namespace semex {

class ShadowMap {
 public:
  ShadowMap() = default;
  // Covers the scene's workspace grown by `margin` metres, `texel` metres per texel.
  ShadowMap(const Scene& scene, float texel = 0.08f, float margin = 25.0f);

  // 1 where the sun reaches p (a point on a surface with normal n), 0 in shadow.
  [[nodiscard]] float visibility(const Eigen::Vector3f& p, const Eigen::Vector3f& n) const;
  [[nodiscard]] bool empty() const { return depth_.empty(); }

 private:
  Eigen::Vector3f axis_u_, axis_v_, towards_sun_;
  float u0_ = 0, v0_ = 0, texel_ = 1;
  int width_ = 0, height_ = 0;
  std::vector<float> depth_;  // height along towards_sun_ of the nearest occluder
};

}  // namespace semex
