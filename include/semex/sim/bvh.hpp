#pragma once
// Bounding-volume hierarchy over the scene's triangles: the renderer culls to the camera
// frustum with it, and ray queries (visibility, inside/outside tests) traverse it.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <vector>

#include "semex/core/aabb.hpp"

namespace semex {

struct TriangleHit {
  float t = 0.0f;     // distance along the (unit) direction
  int triangle = -1;  // index into the mesh's triangles
};

// A plane n . x + d >= 0 is the inside half-space.
using Plane = Eigen::Vector4f;

class Bvh {
 public:
  Bvh() = default;
  // Builds over `triangles` of `vertices` (kept by reference: both must outlive the Bvh).
  Bvh(const std::vector<Eigen::Vector3f>& vertices, const std::vector<Eigen::Vector3i>& triangles);

  // Closest hit along origin + t * dir, t in (t_min, t_max]; `dir` need not be unit, t is in
  // units of |dir|. Both faces of a triangle count.
  [[nodiscard]] std::optional<TriangleHit> raycast(const Eigen::Vector3f& origin,
                                                   const Eigen::Vector3f& dir, float t_min,
                                                   float t_max) const;
  // Calls fn(hit) for every hit along the ray, in no particular order.
  void for_each_hit(const Eigen::Vector3f& origin, const Eigen::Vector3f& dir, float t_max,
                    const std::function<void(const TriangleHit&)>& fn) const;
  // Appends the triangles of every leaf whose box is not fully outside one of `planes`.
  void collect_in_frustum(const std::vector<Plane>& planes, std::vector<int>& out) const;

  [[nodiscard]] const Aabb& bounds() const { return nodes_.empty() ? empty_ : nodes_[0].box; }
  [[nodiscard]] std::size_t node_count() const { return nodes_.size(); }

 private:
  struct Node {
    Aabb box;
    std::int32_t first = 0;  // leaf: first index into order_; inner: index of the right child
    std::int32_t count = 0;  // leaf: triangle count; inner: 0 (left child = own index + 1)
  };
  int build(int first, int count, std::vector<Eigen::Vector3f>& centroids, int depth);
  [[nodiscard]] bool intersect(int tri, const Eigen::Vector3f& o, const Eigen::Vector3f& d,
                               float& t) const;

  const std::vector<Eigen::Vector3f>* vertices_ = nullptr;
  const std::vector<Eigen::Vector3i>* triangles_ = nullptr;
  std::vector<Node> nodes_;
  std::vector<int> order_;  // triangle indices, grouped by leaf
  Aabb empty_;
};

}  // namespace semex
