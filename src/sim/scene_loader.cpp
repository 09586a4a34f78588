#include "semex/sim/scene_loader.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "semex/core/config/config_reader.hpp"
#include "semex/core/errors.hpp"
#include "semex/sim/hull_builder.hpp"
#include "semex/sim/mesh_loader.hpp"
#include "semex/sim/primitive_meshes.hpp"

namespace semex {
namespace {

constexpr double kDeg = M_PI / 180.0;

// Bound on every coordinate and extent a scene writes (metres): far beyond any dock, yet small
// enough that float vertices, their edge cross products and the squared norms of those
// (~ coordinate^4) stay finite, so no triangle silently loses its normal in Scene::build.
constexpr double kMaxCoordinate = 1e6;

bool within_world(double v) { return std::isfinite(v) && std::abs(v) <= kMaxCoordinate; }
bool within_world(const Eigen::Vector3d& v) {
  return v.allFinite() && v.cwiseAbs().maxCoeff() <= kMaxCoordinate;
}

// A point, offset or size key: NaN and inf would pass the sign checks and end as an object
// with no triangles.
void check_coordinates(const ConfigReader& r, std::string_view key, const Eigen::Vector3d& v) {
  if (!within_world(v)) r.fail(key, "must be finite and within +-1e6 m on every axis");
}
void check_length(const ConfigReader& r, std::string_view key, double v) {
  if (!within_world(v)) r.fail(key, "must be finite and at most 1e6 m");
}
void check_angle(const ConfigReader& r, std::string_view key, double degrees) {
  if (!std::isfinite(degrees)) r.fail(key, "must be finite");
}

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
    check_coordinates(r, "min", lo);
    check_coordinates(r, "max", hi);
    if (!((hi - lo).array() > 0.0).all()) r.fail("max", "must be greater than min on every axis");
    s.object.centre = 0.5 * (lo + hi);
    s.object.half = 0.5 * (hi - lo);
  } else {
    Eigen::Vector3d size;
    double yaw_deg = 0.0;
    r.require("centre", s.object.centre).require("size", size).get("yaw_deg", yaw_deg);
    check_coordinates(r, "centre", s.object.centre);
    check_coordinates(r, "size", size);
    check_angle(r, "yaw_deg", yaw_deg);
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
  check_coordinates(r, "base", s.object.centre);
  check_length(r, "radius", radius);
  check_length(r, "height", height);
  if (!(radius > 0.0)) r.fail("radius", "must be positive");
  if (!(height > 0.0)) r.fail("height", "must be positive");
  if (segments < 3 || segments > 512) r.fail("segments", "must be in [3, 512]");
  s.object.half = {radius, radius, height};
  s.mesh = make_cylinder_mesh(s.object.centre, radius, height, segments);
  return s;
}

// The open interval (lo, hi) of HullParams::validate: a value inside stays bit-identical (the
// rendered datasets of the shipped scenes depend on it), one outside moves just inside.
double clamp_open(double value, double lo, double hi) {
  return std::clamp(value, std::nextafter(lo, hi), std::nextafter(hi, lo));
}

// Drawn after validation of the written hull. Scaling can push a small or slender hull out of
// range, so the scaled sizes are clamped into HullParams' ranges and the sheer stays below
// the (scaled) depth. The number and order of draws is fixed: for the shipped scenes (depth
// >= 2.6 m, well inside every range) the hulls are exactly the ones drawn before the clamps.
void vary_hull_shape(HullParams& p, const SceneVariation& v, std::mt19937_64& rng) {
  auto uniform = [&rng](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  };
  const auto scaled = [&](double size) {
    return size * (1.0 + uniform(-v.hull_scale, v.hull_scale));
  };
  p.length = clamp_open(scaled(p.length), HullParams::kMinLength, HullParams::kMaxLength);
  p.beam = clamp_open(scaled(p.beam), HullParams::kMinBeam, p.length);
  p.depth = clamp_open(scaled(p.depth), HullParams::kMinDepth, HullParams::kMaxDepth);
  p.bow_fraction = uniform(0.15, 0.45);
  p.bilge_exponent = uniform(2.5, 8.0);
  p.sheer = uniform(0.0, std::min(1.2, 0.9 * p.depth));
  p.yaw += uniform(-3.0, 3.0) * kDeg;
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
  check_coordinates(r, "stern_keel", p.stern_keel);
  if (v.hull_shape) {
    vary_hull_shape(p, v, rng);
    try {
      p.validate();
    } catch (const InvalidField& e) {
      r.fail(e.field(), std::string(e.what()) + " after hull shape randomisation (seed " +
                            std::to_string(v.seed) + ")");
    }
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
  check_coordinates(r, "position", position);
  check_angle(r, "yaw_deg", yaw_deg);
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
  // Checked in double before the float transform: a scale of 1e300 is finite but not a float.
  double radius = 0.0;  // of the file's vertices around its origin; the yaw keeps it
  for (const auto& v : s.mesh.vertices) radius = std::max(radius, v.cast<double>().norm());
  if (!within_world(radius * scale + position.norm())) {
    r.fail("scale", "puts the mesh beyond +-1e6 m (its farthest vertex is " +
                        std::to_string(radius) + " m from the file's origin)");
  }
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

// The backstop behind the key checks: Scene::build drops triangles without an area (NaN or
// degenerate geometry), and an object left with none would be silently invisible.
void require_visible_objects(const Scene& scene, const std::vector<ConfigReader>& items,
                             const std::vector<std::size_t>& item_of_object) {
  for (std::size_t j = 0; j < scene.objects.size(); ++j) {
    const SceneObject& o = scene.objects[j];
    if (o.triangle_count > 0) continue;
    const std::string message =
        "object '" + o.name + "' has no triangle with an area (degenerate or non-finite geometry)";
    if (j < item_of_object.size()) items[item_of_object[j]].fail("", message);
    throw ConfigError("scene '" + scene.name + "': " + message);  // clutter: never expected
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
  if (!within_world(lo) || !within_world(hi) || !((hi - lo).array() > 0.0).all()) {
    ws.fail("max",
            "workspace max must be finite, within +-1e6 m and greater than min on every axis");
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
  std::vector<std::size_t> item_of_object;  // scene.objects[j] came from items[item_of_object[j]]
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
      // NaN * 0 is NaN, so even the first copy would vanish; the last one must fit too.
      check_coordinates(rep, "offset", offset);
      if (!within_world(offset * (count - 1))) {
        rep.fail("offset", "puts the last of " + std::to_string(count) + " copies beyond +-1e6 m");
      }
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
      item_of_object.push_back(i);
    }
  }
  r.finish();
  add_clutter(scene, classes, variation, rng);
  scene.build();
  require_visible_objects(scene, items, item_of_object);
  return scene;
}

}  // namespace semex
