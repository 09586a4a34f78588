#include "semex/sim/bvh.hpp"

#include <algorithm>
#include <cmath>

namespace semex {
namespace {

constexpr int kLeafSize = 8;
constexpr int kMaxDepth = 48;

// Slab test: does the ray segment [t_min, t_max] pass through the box?
inline bool ray_box(const Aabb& b, const Eigen::Vector3f& o, const Eigen::Vector3f& inv_d,
                    float t_min, float t_max) {
  for (int a = 0; a < 3; ++a) {
    float t0 = (b.min[a] - o[a]) * inv_d[a];
    float t1 = (b.max[a] - o[a]) * inv_d[a];
    if (t0 > t1) std::swap(t0, t1);
    // NaN (0 * inf on a slab boundary) must not reject: fmax/fmin ignore NaN.
    t_min = std::fmax(t_min, t0);
    t_max = std::fmin(t_max, t1);
    if (t_min > t_max) return false;
  }
  return true;
}

}  // namespace

Bvh::Bvh(const std::vector<Eigen::Vector3f>& vertices,
         const std::vector<Eigen::Vector3i>& triangles)
    : vertices_(&vertices), triangles_(&triangles) {
  const int n = static_cast<int>(triangles.size());
  order_.resize(n);
  std::vector<Eigen::Vector3f> centroids(n);
  for (int i = 0; i < n; ++i) {
    order_[i] = i;
    const auto& t = triangles[i];
    centroids[i] = (vertices[t[0]] + vertices[t[1]] + vertices[t[2]]) / 3.0f;
  }
  nodes_.reserve(2 * n / kLeafSize + 2);
  if (n > 0) build(0, n, centroids, 0);
}

int Bvh::build(int first, int count, std::vector<Eigen::Vector3f>& centroids, int depth) {
  const int index = static_cast<int>(nodes_.size());
  nodes_.push_back({});
  Aabb box, cbox;
  for (int i = first; i < first + count; ++i) {
    const auto& t = (*triangles_)[order_[i]];
    for (int k = 0; k < 3; ++k) box.extend((*vertices_)[t[k]]);
    cbox.extend(centroids[order_[i]]);
  }
  nodes_[index].box = box;
  const Eigen::Vector3f extent = cbox.max - cbox.min;
  int axis = 0;
  extent.maxCoeff(&axis);
  if (count <= kLeafSize || depth >= kMaxDepth || extent[axis] <= 0.0f) {
    nodes_[index].first = first;
    nodes_[index].count = count;
    return index;
  }
  // Median split on the widest centroid axis: balanced and deterministic.
  const int mid = first + count / 2;
  std::nth_element(order_.begin() + first, order_.begin() + mid, order_.begin() + first + count,
                   [&](int a, int b) { return centroids[a][axis] < centroids[b][axis]; });
  build(first, mid - first, centroids, depth + 1);  // left child lands at index + 1
  const int right = build(mid, first + count - mid, centroids, depth + 1);
  nodes_[index].first = right;
  nodes_[index].count = 0;
  return index;
}

bool Bvh::intersect(int tri, const Eigen::Vector3f& o, const Eigen::Vector3f& d, float& t) const {
  // Moller-Trumbore, both faces.
  const auto& ids = (*triangles_)[tri];
  const Eigen::Vector3f& v0 = (*vertices_)[ids[0]];
  const Eigen::Vector3f e1 = (*vertices_)[ids[1]] - v0;
  const Eigen::Vector3f e2 = (*vertices_)[ids[2]] - v0;
  const Eigen::Vector3f p = d.cross(e2);
  const float det = e1.dot(p);
  if (std::abs(det) < 1e-12f) return false;
  const float inv = 1.0f / det;
  const Eigen::Vector3f s = o - v0;
  const float u = s.dot(p) * inv;
  if (u < 0.0f || u > 1.0f) return false;
  const Eigen::Vector3f q = s.cross(e1);
  const float v = d.dot(q) * inv;
  if (v < 0.0f || u + v > 1.0f) return false;
  t = e2.dot(q) * inv;
  return true;
}

std::optional<TriangleHit> Bvh::raycast(const Eigen::Vector3f& origin, const Eigen::Vector3f& dir,
                                        float t_min, float t_max) const {
  if (nodes_.empty()) return std::nullopt;
  const Eigen::Vector3f inv_d = dir.cwiseInverse();
  std::optional<TriangleHit> best;
  int stack[2 * kMaxDepth + 4];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    if (!ray_box(node.box, origin, inv_d, t_min, t_max)) continue;
    if (node.count > 0) {
      for (int i = node.first; i < node.first + node.count; ++i) {
        float t = 0.0f;
        if (intersect(order_[i], origin, dir, t) && t > t_min && t <= t_max) {
          t_max = t;
          best = TriangleHit{t, order_[i]};
        }
      }
    } else {
      const int self = static_cast<int>(&node - nodes_.data());
      stack[top++] = node.first;
      stack[top++] = self + 1;
    }
  }
  return best;
}

void Bvh::for_each_hit(const Eigen::Vector3f& origin, const Eigen::Vector3f& dir, float t_max,
                       const std::function<void(const TriangleHit&)>& fn) const {
  if (nodes_.empty()) return;
  const Eigen::Vector3f inv_d = dir.cwiseInverse();
  int stack[2 * kMaxDepth + 4];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    if (!ray_box(node.box, origin, inv_d, 0.0f, t_max)) continue;
    if (node.count > 0) {
      for (int i = node.first; i < node.first + node.count; ++i) {
        float t = 0.0f;
        if (intersect(order_[i], origin, dir, t) && t > 0.0f && t <= t_max) fn({t, order_[i]});
      }
    } else {
      const int self = static_cast<int>(&node - nodes_.data());
      stack[top++] = node.first;
      stack[top++] = self + 1;
    }
  }
}

void Bvh::collect_in_frustum(const std::vector<Plane>& planes, std::vector<int>& out) const {
  if (nodes_.empty()) return;
  int stack[2 * kMaxDepth + 4];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    bool outside = false;
    for (const auto& pl : planes) {
      // The box corner farthest along the plane normal: if even it is outside, all are.
      const Eigen::Vector3f far((pl.x() >= 0 ? node.box.max.x() : node.box.min.x()),
                                (pl.y() >= 0 ? node.box.max.y() : node.box.min.y()),
                                (pl.z() >= 0 ? node.box.max.z() : node.box.min.z()));
      if (pl.head<3>().dot(far) + pl.w() < 0.0f) {
        outside = true;
        break;
      }
    }
    if (outside) continue;
    if (node.count > 0) {
      out.insert(out.end(), order_.begin() + node.first, order_.begin() + node.first + node.count);
    } else {
      const int self = static_cast<int>(&node - nodes_.data());
      stack[top++] = node.first;
      stack[top++] = self + 1;
    }
  }
}

}  // namespace semex
