#pragma once
// Small scenes and camera poses built in code for the simulator's unit tests: a plain
// untextured material, no haze, shadows off unless asked for, boxes and cylinders added
// with both their analytic shape (for inside tests) and their mesh.

#include <Eigen/Geometry>
#include <cstring>
#include <opencv2/core.hpp>
#include <string>

#include "semex/core/camera_config.hpp"
#include "semex/sim/material.hpp"
#include "semex/sim/primitive_meshes.hpp"
#include "semex/sim/scene.hpp"

namespace semex::test {

// Class ids as in config/classes.yaml.
constexpr int kSky = 0;
constexpr int kFloor = 1;
constexpr int kVessel = 2;
constexpr int kHarborWall = 3;
constexpr int kUnknown = 4;

// Untextured, fully diffuse (no highlight): its colour depends on lighting only.
inline Material plain_material(const Eigen::Vector3f& colour = {0.5f, 0.5f, 0.5f}) {
  Material m;
  m.name = "plain";
  m.base_colour = colour;
  m.texture = TextureKind::kNone;
  m.roughness = 1.0f;
  return m;
}

// An empty scene with one plain material (index 0), no haze and shadows as asked.
inline Scene empty_scene(bool shadows = false) {
  Scene s;
  s.name = "test";
  s.workspace.min = Eigen::Vector3f(-15.0f, -15.0f, -1.0f);
  s.workspace.max = Eigen::Vector3f(15.0f, 15.0f, 8.0f);
  s.lighting.shadows = shadows;
  s.lighting.haze_density = 0.0f;
  s.materials = {plain_material()};
  return s;
}

inline void add_box(Scene& s, const std::string& name, int class_id, const Eigen::Vector3d& centre,
                    const Eigen::Vector3d& half, double yaw = 0.0, int material = 0,
                    ShapeKind shape = ShapeKind::kBox) {
  SceneObject o;
  o.name = name;
  o.shape = shape;
  o.class_id = class_id;
  o.material = material;
  o.centre = centre;
  o.half = half;
  o.yaw = yaw;
  s.add_object(o, make_box_mesh(centre, half, yaw));
}

inline void add_cylinder(Scene& s, const std::string& name, int class_id,
                         const Eigen::Vector3d& base, double radius, double height,
                         int segments = 48) {
  SceneObject o;
  o.name = name;
  o.shape = ShapeKind::kCylinder;
  o.class_id = class_id;
  o.centre = base;
  o.half = Eigen::Vector3d(radius, radius, height);
  s.add_object(o, make_cylinder_mesh(base, radius, height, segments));
}

// A large floor slab whose top face is the plane z = top_z.
inline void add_floor(Scene& s, int class_id = kFloor, double top_z = 0.0,
                      double half_extent = 100.0) {
  add_box(s, "floor", class_id, Eigen::Vector3d(0.0, 0.0, top_z - 0.5),
          Eigen::Vector3d(half_extent, half_extent, 0.5));
}

// Camera pose at `eye` looking along `forward`, image up towards world `up`: optical
// z = forward, x = forward x up (image right), y = z x x (image down).
inline Eigen::Isometry3d look_along(const Eigen::Vector3d& eye, const Eigen::Vector3d& forward,
                                    const Eigen::Vector3d& up = Eigen::Vector3d::UnitZ()) {
  const Eigen::Vector3d z = forward.normalized();
  const Eigen::Vector3d x = z.cross(up).normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = y;
  T.linear().col(2) = z;
  T.translation() = eye;
  return T;
}

inline Eigen::Isometry3d look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                                 const Eigen::Vector3d& up = Eigen::Vector3d::UnitZ()) {
  return look_along(eye, target - eye, up);
}

// A small camera (fast renders); exact depth unless lambda_a is given.
inline CameraConfig small_camera(int width = 128, int height = 96, double hfov_deg = 90.0,
                                 double lambda_a = 0.0) {
  CameraConfig c;
  c.width = width;
  c.height = height;
  c.hfov_deg = hfov_deg;
  c.min_range = 0.3;
  c.max_range = 10.0;
  c.depth_noise_lambda_a = lambda_a;
  c.validate();
  return c;
}

// Same type, size and bytes.
inline bool identical(const cv::Mat& a, const cv::Mat& b) {
  if (a.type() != b.type() || a.size() != b.size()) return false;
  const std::size_t row_bytes = a.cols * a.elemSize();
  for (int r = 0; r < a.rows; ++r) {
    if (std::memcmp(a.ptr(r), b.ptr(r), row_bytes) != 0) return false;
  }
  return true;
}

}  // namespace semex::test
