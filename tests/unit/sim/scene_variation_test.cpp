// The geometry part of the domain randomisation: placement jitter of `movable` objects and
// clutter on the floor, drawn from the variation's seed.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>

#include "semex/core/config/config_document.hpp"
#include "semex/core/config/config_reader.hpp"
#include "semex/sim/domain_randomization.hpp"
#include "semex/sim/hull_builder.hpp"
#include "semex/sim/scene_loader.hpp"

namespace semex {
namespace {

constexpr const char* kScene = R"(
scene:
  workspace: {min: [0, 0, 0], max: [20, 10, 5]}
  materials:
    grey: {base_colour: [128, 128, 128], texture: concrete}
    red: {base_colour: [200, 20, 20], texture: paint}
  objects:
    - {name: ground, type: box, class: floor, material: grey, min: [-1, -1, -1], max: [21, 11, 0]}
    - {name: crate, type: box, class: unknown, material: red, movable: true, centre: [5, 5, 0.5], size: [1, 1, 1],
       repeat: {count: 2, offset: [4, 0, 0]}}
    - {name: post, type: cylinder, class: unknown, material: grey, base: [15, 5, 0], radius: 0.5, height: 2}
)";

constexpr const char* kHullScene = R"(
scene:
  workspace: {min: [0, 0, 0], max: [40, 20, 10]}
  objects:
    - {name: ship, type: hull, class: vessel, stern_keel: [5, 10, 1], length: 30, beam: 8, depth: 4}
)";

Scene load(const SceneVariation& v) {
  const ConfigDocument doc = ConfigDocument::from_string(kScene, "scene.yaml");
  return load_scene(doc.reader(), ClassSet::shipyard_default(), v);
}

TEST(SceneVariation, JitterShiftsOnlyMovableObjectsWithinTheBound) {
  SceneVariation v;
  v.seed = 11;
  v.jitter_m = 0.8;
  const Scene base = load({});
  const Scene moved = load(v);
  ASSERT_EQ(moved.objects.size(), base.objects.size());
  for (std::size_t i = 0; i < base.objects.size(); ++i) {
    const Eigen::Vector3d d = moved.objects[i].centre - base.objects[i].centre;
    if (base.objects[i].name.rfind("crate", 0) == 0) {
      EXPECT_GT(d.head<2>().norm(), 0.0) << base.objects[i].name;
      EXPECT_LE(std::abs(d.x()), 0.8);
      EXPECT_LE(std::abs(d.y()), 0.8);
      EXPECT_EQ(d.z(), 0.0);
    } else {
      EXPECT_EQ(d.norm(), 0.0) << base.objects[i].name;
    }
  }
  // Each repeated copy draws its own offset; the same seed draws the same ones.
  EXPECT_NE(moved.objects[1].centre.x() - base.objects[1].centre.x(),
            moved.objects[2].centre.x() - base.objects[2].centre.x());
  EXPECT_EQ(load(v).objects[1].centre, moved.objects[1].centre);
}

TEST(SceneVariation, ClutterStandsOnTheFloorInsideTheWorkspaceAsUnknown) {
  SceneVariation v;
  v.seed = 5;
  v.clutter_count = 6;
  v.clutter_size_min = 0.5;
  v.clutter_size_max = 1.0;
  const Scene s = load(v);
  ASSERT_EQ(s.objects.size(), 4u + 6u);
  for (std::size_t i = 4; i < s.objects.size(); ++i) {
    const SceneObject& o = s.objects[i];
    EXPECT_EQ(o.class_id, 4);  // unknown
    EXPECT_NEAR(o.bounds.min.z(), 0.0f, 1e-4f);
    EXPECT_GE(o.bounds.max.z(), 0.5f - 1e-4f);
    EXPECT_LE(o.bounds.max.z(), 1.0f + 1e-4f);
    const Eigen::Vector3f c = 0.5f * (o.bounds.min + o.bounds.max);
    EXPECT_GE(c.x(), 0.0f);
    EXPECT_LE(c.x(), 20.0f);
    EXPECT_GE(c.y(), 0.0f);
    EXPECT_LE(c.y(), 10.0f);
  }
}

TEST(SceneVariation, HullShapeVariesTheHullWithinItsScale) {
  const auto load_hull = [](const SceneVariation& v) {
    const ConfigDocument doc = ConfigDocument::from_string(kHullScene, "hull.yaml");
    return load_scene(doc.reader(), ClassSet::shipyard_default(), v);
  };
  const Scene base = load_hull({});
  SceneVariation v;
  v.hull_shape = true;
  v.hull_scale = 0.1;
  float lengths_differ = 0.0f;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    v.seed = seed;
    const Aabb b = load_hull(v).objects[0].bounds;
    const float length = b.max.x() - b.min.x();
    // Length within +-10 % (and a 3 degree yaw adds at most beam * sin(3 deg) to the extent).
    EXPECT_GE(length, 0.9f * 30.0f - 0.5f);
    EXPECT_LE(length, 1.1f * 30.0f + 0.5f);
    EXPECT_LE(b.max.z() - b.min.z(), 1.1f * 4.0f + 1.2f + 1e-3f);  // depth + the largest sheer
    lengths_differ +=
        std::abs(length - (base.objects[0].bounds.max.x() - base.objects[0].bounds.min.x()));
  }
  EXPECT_GT(lengths_differ, 0.5f);
}

// A dinghy and a slender punt: +-30 % on length, beam and depth can push them out of
// HullParams' ranges (beam >= length, depth <= 0.5, length <= 1), and a sheer of up to 1.2 m
// is more than their depth.
constexpr const char* kSmallHullScene = R"(
scene:
  workspace: {min: [0, 0, 0], max: [20, 10, 5]}
  objects:
    - {name: dinghy, type: hull, class: vessel, stern_keel: [2, 3, 0.5], length: 6, beam: 2, depth: 0.8, sheer: 0.3}
    - {name: punt, type: hull, class: vessel, stern_keel: [2, 7, 0.5], length: 1.2, beam: 1.1, depth: 0.6, sheer: 0.1}
)";

TEST(SceneVariation, HullShapeOfSmallHullsStaysValidForEverySeed) {
  const ConfigDocument doc = ConfigDocument::from_string(kSmallHullScene, "small.yaml");
  SceneVariation v;
  v.hull_shape = true;
  v.hull_scale = 0.3;  // the most DomainRandomizationConfig allows
  for (std::uint64_t seed = 0; seed < 40; ++seed) {
    v.seed = seed;
    Scene s;
    ASSERT_NO_THROW(s = load_scene(doc.reader(), ClassSet::shipyard_default(), v)) << seed;
    ASSERT_EQ(s.objects.size(), 2u);
    for (const SceneObject& o : s.objects) {
      EXPECT_GT(o.triangle_count, 0) << o.name << " seed " << seed;
      // Keel to deck: depth (at most 1.3 x the written one) plus a sheer below 0.9 x depth.
      EXPECT_LE(o.bounds.max.z() - o.bounds.min.z(), 1.3f * 0.8f * 1.9f + 1e-3f) << o.name;
    }
  }
}

TEST(SceneVariation, HullShapeDrawsOfAValidHullAreTheUnclampedOnes) {
  // The rendered datasets of the shipped scenes depend on these draws: for a hull that stays
  // in range they must be exactly the formula below, in this order, with nothing clamped.
  SceneVariation v;
  v.hull_shape = true;
  v.hull_scale = 0.15;
  for (std::uint64_t seed : {0u, 3u, 17u}) {
    v.seed = seed;
    const ConfigDocument doc = ConfigDocument::from_string(kHullScene, "hull.yaml");
    const Scene s = load_scene(doc.reader(), ClassSet::shipyard_default(), v);
    std::mt19937_64 rng(seed);
    auto uniform = [&rng](double lo, double hi) {
      return std::uniform_real_distribution<double>(lo, hi)(rng);
    };
    HullParams p;
    p.stern_keel = {5, 10, 1};
    p.length = 30.0 * (1.0 + uniform(-0.15, 0.15));
    p.beam = 8.0 * (1.0 + uniform(-0.15, 0.15));
    p.depth = 4.0 * (1.0 + uniform(-0.15, 0.15));
    p.bow_fraction = uniform(0.15, 0.45);
    p.bilge_exponent = uniform(2.5, 8.0);
    p.sheer = uniform(0.0, 1.2);
    p.yaw = uniform(-3.0, 3.0) * (M_PI / 180.0);  // as the loader's kDeg
    const TriangleMesh expected = build_hull_mesh(p);
    const SceneGeometry& g = s.geometry();
    ASSERT_EQ(g.vertices.size(), expected.vertices.size()) << seed;
    for (std::size_t i = 0; i < expected.vertices.size(); ++i) {
      ASSERT_EQ(g.vertices[i], expected.vertices[i]) << "seed " << seed << " vertex " << i;
    }
  }
}

TEST(SceneVariation, DrawnFromTheRandomisationSwitches) {
  DomainRandomizationConfig c;
  c.placement_jitter_m = 1.2f;
  c.clutter_count_max = 7;
  const SceneVariation a = scene_variation(c, 3);
  EXPECT_DOUBLE_EQ(a.jitter_m, 1.2f);
  EXPECT_GE(a.clutter_count, 0);
  EXPECT_LE(a.clutter_count, 7);
  EXPECT_TRUE(a.hull_shape);
  c.placement_jitter = false;
  c.clutter = false;
  c.hull_shape = false;
  const SceneVariation off = scene_variation(c, 3);
  EXPECT_EQ(off.jitter_m, 0.0);
  EXPECT_EQ(off.clutter_count, 0);
  EXPECT_FALSE(off.hull_shape);
}

}  // namespace
}  // namespace semex
