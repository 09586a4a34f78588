#include "semex/sim/shadow_map.hpp"

#include <tbb/parallel_for.h>

#include <cmath>

#include "rasterizer.hpp"

namespace semex {

ShadowMap::ShadowMap(const Scene& scene, float texel, float margin) : texel_(texel) {
  towards_sun_ = scene.lighting.sun_direction();
  const Eigen::Vector3f ref =
      std::abs(towards_sun_.z()) < 0.99f ? Eigen::Vector3f::UnitZ() : Eigen::Vector3f::UnitX();
  axis_u_ = ref.cross(towards_sun_).normalized();
  axis_v_ = towards_sun_.cross(axis_u_);
  // Extent: the workspace corners (grown) projected on the map plane.
  const Eigen::Vector3f lo = scene.workspace.min - Eigen::Vector3f(margin, margin, 0.0f);
  const Eigen::Vector3f hi = scene.workspace.max + Eigen::Vector3f(margin, margin, margin);
  float umin = 1e30f, umax = -1e30f, vmin = 1e30f, vmax = -1e30f;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3f c((i & 1) ? hi.x() : lo.x(), (i & 2) ? hi.y() : lo.y(),
                            (i & 4) ? hi.z() : lo.z());
    umin = std::min(umin, axis_u_.dot(c));
    umax = std::max(umax, axis_u_.dot(c));
    vmin = std::min(vmin, axis_v_.dot(c));
    vmax = std::max(vmax, axis_v_.dot(c));
  }
  u0_ = umin;
  v0_ = vmin;
  // A large workspace coarsens the texels rather than leaving part of it unshadowed.
  constexpr int kMaxTexels = 8192;
  texel_ = std::max(texel_, std::max(umax - umin, vmax - vmin) / (kMaxTexels - 1));
  width_ = static_cast<int>(std::ceil((umax - umin) / texel_)) + 1;
  height_ = static_cast<int>(std::ceil((vmax - vmin) / texel_)) + 1;
  depth_.assign(static_cast<std::size_t>(width_) * height_, -1e30f);
  std::vector<std::int32_t> ids(depth_.size(), -1);

  const SceneGeometry& g = scene.geometry();
  std::vector<raster::ScreenTriangle> tris;
  tris.reserve(g.triangles.size());
  auto to_screen = [&](const Eigen::Vector3f& p) {
    return raster::ScreenVertex{(axis_u_.dot(p) - u0_) / texel_, (axis_v_.dot(p) - v0_) / texel_,
                                towards_sun_.dot(p)};
  };
  for (int i = 0; i < static_cast<int>(g.triangles.size()); ++i) {
    const auto& t = g.triangles[i];
    raster::ScreenTriangle st{};
    if (raster::make_screen_triangle(to_screen(g.vertices[t[0]]), to_screen(g.vertices[t[1]]),
                                     to_screen(g.vertices[t[2]]), i, width_, height_, st)) {
      tris.push_back(st);
    }
  }
  constexpr int kBand = 32;
  const int bands = (height_ + kBand - 1) / kBand;
  tbb::parallel_for(0, bands, [&](int b) {
    const int r0 = b * kBand, r1 = std::min(height_, r0 + kBand);
    for (const auto& t : tris) raster::rasterize_rows(t, r0, r1, width_, depth_.data(), ids.data());
  });
}

float ShadowMap::visibility(const Eigen::Vector3f& p, const Eigen::Vector3f& n) const {
  if (depth_.empty()) return 1.0f;
  const float cos_sun = n.dot(towards_sun_);
  if (cos_sun <= 0.0f) return 0.0f;  // facing away from the sun: self-shadowed
  const float fu = (axis_u_.dot(p) - u0_) / texel_, fv = (axis_v_.dot(p) - v0_) / texel_;
  if (!(fu >= 0.0f && fv >= 0.0f)) return 1.0f;  // off the map (or NaN): lit
  const int u = static_cast<int>(fu + 0.5f), v = static_cast<int>(fv + 0.5f);
  if (u >= width_ || v >= height_) return 1.0f;
  // Slope-scaled bias: grazing surfaces span more depth per texel.
  const float tan_theta = std::sqrt(std::max(0.0f, 1.0f - cos_sun * cos_sun)) / cos_sun;
  const float bias = 0.03f + texel_ * std::min(tan_theta, 10.0f);
  const float occluder = depth_[static_cast<std::size_t>(v) * width_ + u];
  return towards_sun_.dot(p) + bias >= occluder ? 1.0f : 0.0f;
}

}  // namespace semex
