#pragma once
// An indexed triangle mesh in its own frame (metres): the common currency of scene objects.

#include <Eigen/Core>
#include <vector>

namespace semex {

struct TriangleMesh {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Eigen::Vector3i> triangles;  // indices into vertices, counter-clockwise = outside
  // Optional per-vertex normals (same size as vertices) for smooth shading; empty = flat.
  std::vector<Eigen::Vector3f> normals;

  [[nodiscard]] bool empty() const { return triangles.empty(); }
};

}  // namespace semex
