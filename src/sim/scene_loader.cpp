#include "semex/sim/scene_loader.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <random>

#include "semex/core/config/config_reader.hpp"
#include "semex/core/errors.hpp"
#include "semex/sim/hull_builder.hpp"
#include "semex/sim/mesh_loader.hpp"
#include "semex/sim/primitive_meshes.hpp"

namespace semex {
namespace {

constexpr double kDeg = M_PI / 180.0;

struct Shape {
  SceneObject object;
  TriangleMesh mesh;
};

Shape read_box(ConfigReader& r) {
  Shape s;
  s.object.shape = ShapeKind::kBox;
  if (r.has("min") || r.has("max")) {
    Eigen::Vector3d lo, hi;
    r.require("min", lo).require("max", hi);
    if (!((hi - lo).array() > 0.0).all()) r.fail("max", "must be greater than min on every axis");
    s.object.centre = 0.5 * (lo + hi);
    s.object.half = 0.5 * (hi - lo);
  } else {
    Eigen::Vector3d size;
    double yaw_deg = 0.0;
    r.require("centre", s.object.centre).require("size", size).get("yaw_deg", yaw_deg);
    if (!(size.array() > 0.0).all()) r.fail("size", "must be positive on every axis");
    s.object.half = 0.5 * size;
    s.object.yaw = yaw_deg * kDeg;
  }
  s.mesh = make_box_mesh(s.object.centre, s.object.half, s.object.yaw);
  return s;
}

Shape read_cylinder(ConfigReader& r) {
  Shape s;
  s.object.shape = ShapeKind::kCylinder;
  double radius = 0.0, height = 0.0;
  int segments = 24;
  r.require("base", s.object.centre).require("radius", radius).require("height", height);
  r.get("segments", segments);
  if (!(radius > 0.0)) r.fail("radius", "must be positive");
  if (!(height > 0.0)) r.fail("height", "must be positive");
  if (segments < 3 || segments > 512) r.fail("segments", "must be in [3, 512]");
  s.object.half = {radius, radius, height};
  s.mesh = make_cylinder_mesh(s.object.centre, radius, height, segments);
  return s;
}

Shape read_hull(ConfigReader& r, const SceneVariation& v, std::mt19937_64& rng) {
  Shape s;
  s.object.shape = ShapeKind::kHull;
  HullParams p;
  double yaw_deg = 0.0;
  r.require("stern_keel", p.stern_keel)
      .get("yaw_deg", yaw_deg)
      .get("length", p.length)
      .get("beam", p.beam)
      .get("depth", p.depth)
      .get("bow_fraction", p.bow_fraction)
      .get("bilge_exponent", p.bilge_exponent)
      .get("sheer", p.sheer)
      .get("stations", p.stations)
      .get("section_points", p.section_points);
  p.yaw = yaw_deg * kDeg;
  r.validate(p);
  if (v.hull_shape) {
    // Drawn after validation: the written hull is valid, and the draws stay in range.
    auto uniform = [&rng](double lo, double hi) {
      return std::uniform_real_distribution<double>(lo, hi)(rng);
    };
    p.length *= 1.0 + uniform(-v.hull_scale, v.hull_scale);
    p.beam *= 1.0 + uniform(-v.hull_scale, v.hull_scale);
    p.depth *= 1.0 + uniform(-v.hull_scale, v.hull_scale);
    p.bow_fraction = uniform(0.15, 0.45);
    p.bilge_exponent = uniform(2.5, 8.0);
    p.sheer = uniform(0.0, 1.2);
    p.yaw += uniform(-3.0, 3.0) * kDeg;
  }
  s.mesh = build_hull_mesh(p);
  return s;
}

Shape read_mesh(ConfigReader& r) {
  Shape s;
  s.object.shape = ShapeKind::kMesh;
  s.object.solid = false;
  std::string file;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double yaw_deg = 0.0, scale = 1.0;
  r.require("file", file).get("position", position).get("yaw_deg", yaw_deg).get("scale", scale);
  if (!(scale > 0.0) || !std::isfinite(scale)) r.fail("scale", "must be positive");
  const std::string path = r.resolve_path("file", file);
  try {
    s.mesh = load_mesh(path);
  } catch (const Error& e) {
    r.fail("file", e.what());
  }
  const Eigen::Matrix3f R =
      Eigen::AngleAxisf(static_cast<float>(yaw_deg * kDeg), Eigen::Vector3f::UnitZ())
          .toRotationMatrix();
  for (auto& v : s.mesh.vertices) v = R * (v * static_cast<float>(scale)) + position.cast<float>();
  for (auto& n : s.mesh.normals) n = R * n;
  return s;
}

void shift(Shape& s, const Eigen::Vector3d& offset) {
  s.object.centre += offset;
  for (auto& v : s.mesh.vertices) v += offset.cast<float>();
}

void add_clutter(Scene& scene, const ClassSet& classes, const SceneVariation& v,
                 std::mt19937_64& rng) {
  if (v.clutter_count <= 0) return;
  const auto unknown = classes.find("unknown");
  if (!unknown) throw ConfigError("scene clutter needs a class named 'unknown' in classes.yaml");
  auto uniform = [&rng](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  };
  const Aabb& ws = scene.workspace;
  const auto floor_z = static_cast<double>(ws.min.z());
  for (int i = 0; i < v.clutter_count; ++i) {
    SceneObject o;
    o.class_id = *unknown;
    o.material =
        std::uniform_int_distribution<int>(0, static_cast<int>(scene.materials.size()) - 1)(rng);
    o.name = "clutter_" + std::to_string(i);
    const double sx = uniform(v.clutter_size_min, v.clutter_size_max);
    const double sy = uniform(v.clutter_size_min, v.clutter_size_max);
    const double sz = uniform(v.clutter_size_min, v.clutter_size_max);
    const double x = uniform(ws.min.x(), ws.max.x());
    const double y = uniform(ws.min.y(), ws.max.y());
    const double yaw = uniform(0.0, M_PI);
    const bool cylinder = uniform(0.0, 1.0) < 0.3;
    TriangleMesh mesh;
    if (cylinder) {
      o.shape = ShapeKind::kCylinder;
      o.centre = {x, y, floor_z};
      o.half = {0.5 * sx, 0.5 * sx, sz};
      mesh = make_cylinder_mesh(o.centre, 0.5 * sx, sz, 16);
    } else {
      o.shape = ShapeKind::kBox;
      o.centre = {x, y, floor_z + 0.5 * sz};
      o.half = {0.5 * sx, 0.5 * sy, 0.5 * sz};
      o.yaw = yaw;
      mesh = make_box_mesh(o.centre, o.half, o.yaw);
    }
    scene.add_object(std::move(o), mesh);
  }
}

}  // namespace

Scene load_scene(const ConfigReader& root, const ClassSet& classes,
                 const SceneVariation& variation) {
  std::mt19937_64 rng(variation.seed);
  auto uniform = [&rng](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  };
  ConfigReader r = root.child("scene");
  Scene scene;
  r.get("name", scene.name);

  ConfigReader ws = r.child("workspace");
  Eigen::Vector3d lo(0, 0, 0), hi(145, 30, 8);
  ws.get("min", lo).get("max", hi);
  ws.finish();
  if (!lo.allFinite() || !hi.allFinite() || !((hi - lo).array() > 0.0).all()) {
    ws.fail("max", "workspace max must be finite and greater than min on every axis");
  }
  scene.workspace.min = lo.cast<float>();
  scene.workspace.max = hi.cast<float>();

  ConfigReader vp = r.child("default_viewpoint");
  double yaw_deg = 0.0;
  scene.default_viewpoint.position = 0.5 * (lo + hi);
  vp.get("position", scene.default_viewpoint.position).get("yaw_deg", yaw_deg);
  vp.finish();
  if (!scene.default_viewpoint.position.allFinite() || !std::isfinite(yaw_deg)) {
    vp.fail("position", "must be finite");
  }
  scene.default_viewpoint.yaw = yaw_deg * kDeg;

  scene.lighting = Lighting::from_config(r.child("lighting"));

  std::map<std::string, int> material_index;
  if (r.has("materials")) {
    ConfigReader mats = r.child("materials");
    // Material names are the keys of the map; iterate them through the items of a dump.
    for (const auto& name : mats.keys()) {
      material_index[name] = static_cast<int>(scene.materials.size());
      scene.materials.push_back(Material::from_config(mats.child(name), name));
    }
    mats.finish();
  } else {
    r.skip("materials");
  }
  if (scene.materials.empty()) {
    scene.materials.push_back(Material{});
    scene.materials.back().name = "default";
    material_index["default"] = 0;
  }

  const auto items = r.items("objects");
  if (items.empty()) r.fail("objects", "a scene needs at least one object");
  for (std::size_t i = 0; i < items.size(); ++i) {
    ConfigReader o = items[i];
    std::string type, class_name, material_name = scene.materials.front().name;
    std::string name = "object_" + std::to_string(i);
    o.require("type", type).require("class", class_name).get("material", material_name);
    o.get("name", name);
    Shape shape;
    if (type == "box") {
      shape = read_box(o);
    } else if (type == "cylinder") {
      shape = read_cylinder(o);
    } else if (type == "hull") {
      shape = read_hull(o, variation, rng);
    } else if (type == "mesh") {
      shape = read_mesh(o);
    } else {
      o.fail("type", "unknown object type '" + type + "' (box, cylinder, hull, mesh)");
    }
    o.get("solid", shape.object.solid);
    bool movable = false;
    o.get("movable", movable);
    const auto class_id = classes.find(class_name);
    if (!class_id) o.fail("class", "unknown class '" + class_name + "' (see classes.yaml)");
    const auto mat = material_index.find(material_name);
    if (mat == material_index.end()) {
      o.fail("material", "unknown material '" + material_name + "'");
    }
    shape.object.class_id = *class_id;
    shape.object.material = mat->second;

    int count = 1;
    Eigen::Vector3d offset = Eigen::Vector3d::Zero();
    if (o.has("repeat")) {
      ConfigReader rep = o.child("repeat");
      rep.require("count", count).require("offset", offset);
      rep.finish();
      if (count < 1 || count > 1000) rep.fail("count", "must be in [1, 1000]");
    } else {
      o.skip("repeat");
    }
    o.finish();
    for (int k = 0; k < count; ++k) {
      Shape copy = shape;
      Eigen::Vector3d jitter = Eigen::Vector3d::Zero();
      if (movable && variation.jitter_m > 0.0) {
        jitter.x() = uniform(-variation.jitter_m, variation.jitter_m);
        jitter.y() = uniform(-variation.jitter_m, variation.jitter_m);
      }
      shift(copy, offset * k + jitter);
      copy.object.name = count > 1 ? name + "_" + std::to_string(k) : name;
      scene.add_object(std::move(copy.object), copy.mesh);
    }
  }
  r.finish();
  add_clutter(scene, classes, variation, rng);
  scene.build();
  return scene;
}

}  // namespace semex
