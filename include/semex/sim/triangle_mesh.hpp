#pragma once
// An indexed triangle mesh in its own frame (metres): the common currency of scene objects.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <vector>

namespace semex {

struct TriangleMesh {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Eigen::Vector3i> triangles;  // indices into vertices, counter-clockwise = outside
  // Optional per-vertex normals (same size as vertices) for smooth shading; empty = flat.
  std::vector<Eigen::Vector3f> normals;

  [[nodiscard]] bool empty() const { return triangles.empty(); }
};

// (b - a) x (c - a) of triangle t: twice its area along the outward normal. Zero for repeated
// or collinear corners, which cover no pixel; Scene::build drops those triangles.
[[nodiscard]] inline Eigen::Vector3f area_normal(const TriangleMesh& mesh,
                                                 const Eigen::Vector3i& t) {
  const Eigen::Vector3f& a = mesh.vertices[static_cast<std::size_t>(t[0])];
  return (mesh.vertices[static_cast<std::size_t>(t[1])] - a)
      .cross(mesh.vertices[static_cast<std::size_t>(t[2])] - a);
}

// Whether Scene::build keeps a triangle with this area normal (zero and NaN fail).
[[nodiscard]] inline bool spans_area(const Eigen::Vector3f& area_normal) {
  return area_normal.squaredNorm() > 0.0f;
}

// True if some triangle survives Scene::build, i.e. the mesh would be visible at all.
[[nodiscard]] inline bool has_nondegenerate_triangle(const TriangleMesh& mesh) {
  return std::any_of(
      mesh.triangles.begin(), mesh.triangles.end(),
      [&mesh](const Eigen::Vector3i& t) { return spans_area(area_normal(mesh, t)); });
}

}  // namespace semex
