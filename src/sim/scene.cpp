#include "semex/sim/scene.hpp"

#include <cmath>
#include <string>

#include "semex/core/errors.hpp"

namespace semex {

void Scene::add_object(SceneObject object, const TriangleMesh& mesh) {
  if (geometry_) throw Error("scene '" + name + "': add_object after build()");
  pending_.emplace_back(std::move(object), mesh);
}

// Every triangle index must name a vertex of its own mesh: the loops below read
// mesh.vertices[t[k]] unchecked. Checked for all objects first, so a throw leaves the pending
// objects untouched.
void Scene::check_pending_indices() const {
  for (const auto& [object, mesh] : pending_) {
    const auto count = static_cast<long long>(mesh.vertices.size());
    for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
      const Eigen::Vector3i& t = mesh.triangles[i];
      if ((t.array() < 0).any() || (t.cast<long long>().array() >= count).any()) {
        throw Error("scene '" + name + "': object '" + object.name + "': triangle " +
                    std::to_string(i) + " refers to a vertex outside 0.." +
                    std::to_string(count - 1));
      }
    }
  }
}

void Scene::build() {
  if (geometry_) return;  // built already: the geometry is immutable, a second call is a no-op
  check_pending_indices();
  auto g = std::make_shared<SceneGeometry>();
  objects.clear();
  for (auto& [object, mesh] : pending_) {
    const int index = static_cast<int>(objects.size());
    const int offset = static_cast<int>(g->vertices.size());
    const bool smooth = mesh.normals.size() == mesh.vertices.size();
    object.first_triangle = static_cast<int>(g->triangles.size());
    object.triangle_count = 0;
    object.bounds = Aabb{};
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
      g->vertices.push_back(mesh.vertices[i]);
      g->vertex_normals.push_back(smooth ? mesh.normals[i] : Eigen::Vector3f::Zero());
      object.bounds.extend(mesh.vertices[i]);
    }
    for (const auto& t : mesh.triangles) {
      const Eigen::Vector3f n = area_normal(mesh, t);
      if (!spans_area(n)) continue;  // degenerate triangles cover no pixel
      g->triangles.emplace_back(t.array() + offset);
      g->face_normals.push_back(n.normalized());
      g->triangle_object.push_back(index);
      g->triangle_smooth.push_back(smooth ? 1 : 0);
      ++object.triangle_count;
    }
    objects.push_back(std::move(object));
  }
  pending_.clear();
  g->bvh = Bvh(g->vertices, g->triangles);
  geometry_ = std::move(g);
}

bool Scene::inside_object(const SceneObject& o, int index, const Eigen::Vector3f& p) const {
  const Eigen::Vector3d q = p.cast<double>();
  switch (o.shape) {
    case ShapeKind::kBox: {
      const Eigen::Vector3d d = q - o.centre;
      const double c = std::cos(o.yaw), s = std::sin(o.yaw);
      const Eigen::Vector3d local(c * d.x() + s * d.y(), -s * d.x() + c * d.y(), d.z());
      return (local.cwiseAbs().array() < o.half.array()).all();
    }
    case ShapeKind::kCylinder: {
      const Eigen::Vector3d d = q - o.centre;
      return d.z() > 0.0 && d.z() < o.half.z() && d.head<2>().norm() < o.half.x();
    }
    case ShapeKind::kHull:
    case ShapeKind::kMesh: {
      // Parity of crossings along a ray; the direction is tilted off the axes so it does not
      // graze mesh edges of axis-aligned features.
      const Eigen::Vector3f dir = Eigen::Vector3f(0.0123f, 0.0071f, 1.0f).normalized();
      const float t_max = (o.bounds.max - o.bounds.min).norm() + 1.0f;
      int crossings = 0;
      geometry_->bvh.for_each_hit(p, dir, t_max, [&](const TriangleHit& h) {
        if (geometry_->triangle_object[h.triangle] == index) ++crossings;
      });
      return (crossings % 2) == 1;
    }
  }
  return false;
}

bool Scene::inside_solid(const Eigen::Vector3f& p, int except) const {
  for (int i = 0; i < static_cast<int>(objects.size()); ++i) {
    const SceneObject& o = objects[i];
    if (i == except || !o.solid || !o.bounds.contains(p)) continue;
    if (inside_object(o, i, p)) return true;
  }
  return false;
}

}  // namespace semex
