#include "semex/sim/primitive_meshes.hpp"

#include <Eigen/Geometry>
#include <cmath>

namespace semex {

TriangleMesh make_box_mesh(const Eigen::Vector3d& centre, const Eigen::Vector3d& half, double yaw) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  TriangleMesh m;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d corner((i & 1) ? half.x() : -half.x(), (i & 2) ? half.y() : -half.y(),
                                 (i & 4) ? half.z() : -half.z());
    m.vertices.push_back((centre + R * corner).cast<float>());
  }
  // Two triangles per face, counter-clockwise seen from outside.
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : faces) {
    m.triangles.emplace_back(f[0], f[1], f[2]);
    m.triangles.emplace_back(f[0], f[2], f[3]);
  }
  return m;
}

TriangleMesh make_cylinder_mesh(const Eigen::Vector3d& base, double radius, double height,
                                int segments) {
  TriangleMesh m;
  // Side vertices carry radial normals; cap vertices are separate so caps stay flat.
  for (int i = 0; i < segments; ++i) {
    const double a = 2.0 * M_PI * i / segments;
    const Eigen::Vector3d dir(std::cos(a), std::sin(a), 0.0);
    m.vertices.push_back((base + radius * dir).cast<float>());
    m.vertices.push_back((base + radius * dir + Eigen::Vector3d(0, 0, height)).cast<float>());
    m.normals.push_back(dir.cast<float>());
    m.normals.push_back(dir.cast<float>());
  }
  for (int i = 0; i < segments; ++i) {
    const int j = (i + 1) % segments;
    m.triangles.emplace_back(2 * i, 2 * j, 2 * j + 1);
    m.triangles.emplace_back(2 * i, 2 * j + 1, 2 * i + 1);
  }
  const int bottom_centre = static_cast<int>(m.vertices.size());
  m.vertices.push_back(base.cast<float>());
  m.normals.emplace_back(0.f, 0.f, -1.f);
  const int top_centre = bottom_centre + 1;
  m.vertices.push_back((base + Eigen::Vector3d(0, 0, height)).cast<float>());
  m.normals.emplace_back(0.f, 0.f, 1.f);
  const int ring = top_centre + 1;
  for (int i = 0; i < segments; ++i) {
    m.vertices.push_back(m.vertices[2 * i]);
    m.normals.emplace_back(0.f, 0.f, -1.f);
    m.vertices.push_back(m.vertices[2 * i + 1]);
    m.normals.emplace_back(0.f, 0.f, 1.f);
  }
  for (int i = 0; i < segments; ++i) {
    const int j = (i + 1) % segments;
    m.triangles.emplace_back(bottom_centre, ring + 2 * j, ring + 2 * i);
    m.triangles.emplace_back(top_centre, ring + 2 * i + 1, ring + 2 * j + 1);
  }
  return m;
}

}  // namespace semex
