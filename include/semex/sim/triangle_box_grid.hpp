#pragma once
// Box queries against a scene's triangles: does any triangle overlap an axis-aligned box?
// The BVH answers rays only; this buckets the triangles in cubic cells over a region, so a
// box query tests the few triangles of the cells the box spans (separating-axis test after
// Akenine-Moeller; touching counts as overlap). Built once, then const: any number of
// threads may query one grid.

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <vector>

#include "semex/core/aabb.hpp"
#include "semex/sim/scene.hpp"

namespace semex {

// True if the triangle (a, b, c) and the box centre +- half overlap (touching counts).
[[nodiscard]] bool triangle_overlaps_box(const Eigen::Vector3f& centre, const Eigen::Vector3f& half,
                                         const Eigen::Vector3f& a, const Eigen::Vector3f& b,
                                         const Eigen::Vector3f& c);

class TriangleBoxGrid {
 public:
  // Buckets the triangles of `g` that overlap `region` in cells of edge `cell` (m). A box
  // query outside the region finds nothing. `g` must outlive the grid.
  TriangleBoxGrid(const SceneGeometry& g, const Aabb& region, float cell);

  // True if some triangle overlaps the box centre +- half.
  [[nodiscard]] bool box_hits(const Eigen::Vector3f& centre, const Eigen::Vector3f& half) const;
  // True if `hit(triangle index)` is true for some triangle bucketed in a cell the box
  // centre +- half spans (a triangle may be offered more than once).
  template <class Hit>
  [[nodiscard]] bool any_candidate(const Eigen::Vector3f& centre, const Eigen::Vector3f& half,
                                   Hit&& hit) const {
    Aabb box;
    box.min = centre - half;
    box.max = centre + half;
    std::array<int, 3> lo{}, hi{};
    if (!range_of(box, lo, hi)) return false;
    for (int z = lo[2]; z <= hi[2]; ++z) {
      for (int y = lo[1]; y <= hi[1]; ++y) {
        for (int x = lo[0]; x <= hi[0]; ++x) {
          for (int t : cells_[flat(x, y, z)]) {
            if (hit(t)) return true;
          }
        }
      }
    }
    return false;
  }
  [[nodiscard]] const SceneGeometry& geometry() const { return g_; }

 private:
  // Cell index range of a box, clipped to the grid; false when it misses the grid.
  bool range_of(const Aabb& box, std::array<int, 3>& lo, std::array<int, 3>& hi) const;
  [[nodiscard]] std::size_t flat(int x, int y, int z) const {
    return (static_cast<std::size_t>(z) * dims_[1] + y) * dims_[0] + x;
  }

  const SceneGeometry& g_;
  float cell_;
  Eigen::Vector3f origin_;
  std::array<int, 3> dims_{};
  std::vector<std::vector<int>> cells_;
};

}  // namespace semex
