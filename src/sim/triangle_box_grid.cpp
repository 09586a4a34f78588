#include "semex/sim/triangle_box_grid.hpp"

#include <algorithm>
#include <cmath>

namespace semex {
namespace {

bool axis_separates(const Eigen::Vector3f& axis, const Eigen::Vector3f& v0,
                    const Eigen::Vector3f& v1, const Eigen::Vector3f& v2,
                    const Eigen::Vector3f& half) {
  const float p0 = axis.dot(v0), p1 = axis.dot(v1), p2 = axis.dot(v2);
  const float r = half.x() * std::fabs(axis.x()) + half.y() * std::fabs(axis.y()) +
                  half.z() * std::fabs(axis.z());
  return std::min({p0, p1, p2}) > r || std::max({p0, p1, p2}) < -r;
}

}  // namespace

bool triangle_overlaps_box(const Eigen::Vector3f& centre, const Eigen::Vector3f& half,
                           const Eigen::Vector3f& a, const Eigen::Vector3f& b,
                           const Eigen::Vector3f& c) {
  const Eigen::Vector3f v0 = a - centre, v1 = b - centre, v2 = c - centre;
  for (int k = 0; k < 3; ++k) {
    if (std::min({v0[k], v1[k], v2[k]}) > half[k] || std::max({v0[k], v1[k], v2[k]}) < -half[k]) {
      return false;
    }
  }
  const std::array<Eigen::Vector3f, 3> edges{v1 - v0, v2 - v1, v0 - v2};
  if (axis_separates(edges[0].cross(edges[1]), v0, v1, v2, half)) return false;
  for (const Eigen::Vector3f& e : edges) {
    for (int k = 0; k < 3; ++k) {
      if (axis_separates(e.cross(Eigen::Vector3f::Unit(k)), v0, v1, v2, half)) return false;
    }
  }
  return true;
}

TriangleBoxGrid::TriangleBoxGrid(const SceneGeometry& g, const Aabb& region, float cell)
    : g_(g), cell_(cell) {
  origin_ = region.min;
  for (int k = 0; k < 3; ++k) {
    dims_[k] = std::max(1, static_cast<int>(std::ceil((region.max[k] - region.min[k]) / cell)));
  }
  cells_.resize(static_cast<std::size_t>(dims_[0]) * dims_[1] * dims_[2]);
  const Eigen::Vector3f half = Eigen::Vector3f::Constant(0.5f * cell);
  for (int t = 0; t < static_cast<int>(g.triangles.size()); ++t) {
    const auto& ids = g.triangles[t];
    const Eigen::Vector3f &a = g.vertices[ids[0]], &b = g.vertices[ids[1]], &c = g.vertices[ids[2]];
    Aabb box;
    box.extend(a);
    box.extend(b);
    box.extend(c);
    std::array<int, 3> lo{}, hi{};
    if (!range_of(box, lo, hi)) continue;
    for (int z = lo[2]; z <= hi[2]; ++z) {
      for (int y = lo[1]; y <= hi[1]; ++y) {
        for (int x = lo[0]; x <= hi[0]; ++x) {
          const Eigen::Vector3f centre =
              origin_ + (Eigen::Vector3f(x, y, z).array() + 0.5f).matrix() * cell_;
          if (triangle_overlaps_box(centre, half, a, b, c)) cells_[flat(x, y, z)].push_back(t);
        }
      }
    }
  }
}

bool TriangleBoxGrid::box_hits(const Eigen::Vector3f& centre, const Eigen::Vector3f& half) const {
  return any_candidate(centre, half, [&](int t) {
    const auto& ids = g_.triangles[t];
    return triangle_overlaps_box(centre, half, g_.vertices[ids[0]], g_.vertices[ids[1]],
                                 g_.vertices[ids[2]]);
  });
}

bool TriangleBoxGrid::range_of(const Aabb& box, std::array<int, 3>& lo,
                               std::array<int, 3>& hi) const {
  for (int k = 0; k < 3; ++k) {
    lo[k] = static_cast<int>(std::floor((box.min[k] - origin_[k]) / cell_));
    hi[k] = static_cast<int>(std::floor((box.max[k] - origin_[k]) / cell_));
    if (hi[k] < 0 || lo[k] >= dims_[k]) return false;
    lo[k] = std::max(lo[k], 0);
    hi[k] = std::min(hi[k], dims_[k] - 1);
  }
  return true;
}

}  // namespace semex
