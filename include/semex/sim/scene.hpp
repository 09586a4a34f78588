#pragma once
// The simulated world: workspace bounds, lighting, materials and objects, each object a
// triangle mesh with a semantic class. Geometry is immutable once built and shared between
// copies, so a randomised copy (other materials, other light) costs no rebuild.

#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "semex/core/waypoint.hpp"
#include "semex/sim/bvh.hpp"
#include "semex/sim/lighting.hpp"
#include "semex/sim/material.hpp"
#include "semex/sim/triangle_mesh.hpp"

namespace semex {

enum class ShapeKind { kBox, kCylinder, kHull, kMesh };

struct SceneObject {
  std::string name;
  ShapeKind shape = ShapeKind::kBox;
  int class_id = 0;
  int material = 0;  // index into Scene::materials
  // Closed, outward-wound solids: they take part in inside/outside tests (ground-truth
  // visibility) and the renderer culls their back faces. Meshes from files may be open or
  // badly wound, so they are solid only on request (a wrongly marked mesh renders holes).
  bool solid = true;
  // Analytic shape for fast inside tests (boxes and cylinders).
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // box centre / cylinder base centre
  Eigen::Vector3d half = Eigen::Vector3d::Zero();    // box half extents; cylinder (r, r, h)
  double yaw = 0.0;
  // Filled by SceneGeometry.
  Aabb bounds;
  int first_triangle = 0;
  int triangle_count = 0;
};

// All objects' triangles in one array (world coordinates) with their BVH.
struct SceneGeometry {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Eigen::Vector3f> vertex_normals;  // used where triangle_smooth is set
  std::vector<Eigen::Vector3i> triangles;
  std::vector<Eigen::Vector3f> face_normals;  // unit, outward
  std::vector<int> triangle_object;
  std::vector<std::uint8_t> triangle_smooth;
  Bvh bvh;

  SceneGeometry() = default;
  SceneGeometry(const SceneGeometry&) = delete;  // the Bvh points into the arrays
  SceneGeometry& operator=(const SceneGeometry&) = delete;
};

class Scene {
 public:
  std::string name = "scene";
  Aabb workspace;  // where the drone may fly and the map and ground truth are kept
  Waypoint default_viewpoint;
  Lighting lighting;
  std::vector<Material> materials;
  std::vector<SceneObject> objects;

  // Adds an object and its mesh (world coordinates). Call build() after the last one;
  // build() is idempotent and add_object() after it throws. build() throws Error naming the
  // scene and object when a triangle refers to a vertex outside its mesh.
  void add_object(SceneObject object, const TriangleMesh& mesh);
  void build();

  [[nodiscard]] const SceneGeometry& geometry() const { return *geometry_; }
  [[nodiscard]] bool built() const { return geometry_ != nullptr; }
  // True if p is strictly inside a solid object other than `except` (-1: none excepted).
  [[nodiscard]] bool inside_solid(const Eigen::Vector3f& p, int except = -1) const;
  [[nodiscard]] int object_of_triangle(int tri) const { return geometry_->triangle_object[tri]; }

 private:
  void check_pending_indices() const;
  [[nodiscard]] bool inside_object(const SceneObject& o, int index, const Eigen::Vector3f& p) const;

  std::vector<std::pair<SceneObject, TriangleMesh>> pending_;
  std::shared_ptr<const SceneGeometry> geometry_;
};

}  // namespace semex
