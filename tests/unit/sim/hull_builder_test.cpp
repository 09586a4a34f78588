#include "semex/sim/hull_builder.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <map>
#include <utility>
#include <vector>

#include "semex/core/errors.hpp"
#include "semex/sim/scene.hpp"
#include "unit/sim/test_scenes.hpp"

namespace semex {
namespace {

// Vertex ids after welding equal positions: the hull duplicates vertices along its creases
// (deck edge, end caps) for flat normals, so closedness is a property of positions.
std::vector<int> weld(const TriangleMesh& m) {
  std::map<std::array<float, 3>, int> ids;
  std::vector<int> out(m.vertices.size());
  for (std::size_t i = 0; i < m.vertices.size(); ++i) {
    const auto& v = m.vertices[i];
    out[i] = ids.emplace(std::array<float, 3>{v.x(), v.y(), v.z()}, static_cast<int>(ids.size()))
                 .first->second;
  }
  return out;
}

// Closed and consistently oriented: every directed edge exactly once, its reverse exactly
// once. Returns the number of offending edges.
int bad_edges(const TriangleMesh& m) {
  const std::vector<int> id = weld(m);
  std::map<std::pair<int, int>, int> directed;
  for (const auto& t : m.triangles) {
    for (int k = 0; k < 3; ++k) ++directed[{id[t[k]], id[t[(k + 1) % 3]]}];
  }
  int bad = 0;
  for (const auto& [edge, count] : directed) {
    const auto reverse = directed.find({edge.second, edge.first});
    if (count != 1 || reverse == directed.end() || reverse->second != 1) ++bad;
  }
  return bad;
}

// Divergence theorem, relative to `ref` for precision.
double signed_volume(const TriangleMesh& m, const Eigen::Vector3d& ref) {
  double v = 0.0;
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d a = m.vertices[t[0]].cast<double>() - ref;
    const Eigen::Vector3d b = m.vertices[t[1]].cast<double>() - ref;
    const Eigen::Vector3d c = m.vertices[t[2]].cast<double>() - ref;
    v += a.dot(b.cross(c));
  }
  return v / 6.0;
}

// World -> hull frame (x stern to bow, y to port, z up from the keel at the transom).
Eigen::Vector3d to_local(const HullParams& p, const Eigen::Vector3f& w) {
  const Eigen::Vector3d d = w.cast<double>() - p.stern_keel;
  const double c = std::cos(p.yaw), s = std::sin(p.yaw);
  return {c * d.x() + s * d.y(), -s * d.x() + c * d.y(), d.z()};
}

void expect_well_formed(const HullParams& p) {
  const TriangleMesh m = build_hull_mesh(p);
  ASSERT_FALSE(m.empty());
  EXPECT_EQ(bad_edges(m), 0);

  const double box = p.length * p.beam * p.depth;
  const double volume = signed_volume(m, p.stern_keel);
  EXPECT_GT(volume, 0.5 * box);
  EXPECT_LT(volume, box);

  // Within the box the parameters describe, and reaching its faces.
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = Eigen::Vector3d::Constant(-1e9);
  constexpr double kTol = 1e-3;
  for (const auto& v : m.vertices) {
    const Eigen::Vector3d l = to_local(p, v);
    lo = lo.cwiseMin(l);
    hi = hi.cwiseMax(l);
  }
  EXPECT_GE(lo.x(), -kTol);
  EXPECT_LE(hi.x(), p.length + kTol);
  EXPECT_GE(lo.y(), -0.5 * p.beam - kTol);
  EXPECT_LE(hi.y(), 0.5 * p.beam + kTol);
  EXPECT_GE(lo.z(), -kTol);
  EXPECT_LE(hi.z(), p.depth + p.sheer + kTol);
  EXPECT_NEAR(lo.x(), 0.0, kTol);
  EXPECT_NEAR(hi.x(), p.length, kTol);
  EXPECT_NEAR(hi.y(), 0.5 * p.beam, kTol);  // full beam at midships
  EXPECT_NEAR(lo.y(), -0.5 * p.beam, kTol);
  EXPECT_NEAR(lo.z(), 0.0, kTol);                // flat keel amidships
  EXPECT_NEAR(hi.z(), p.depth + p.sheer, kTol);  // deck at the bow, with sheer

  ASSERT_EQ(m.normals.size(), m.vertices.size());
  for (const auto& n : m.normals) ASSERT_NEAR(n.norm(), 1.0f, 1e-5f);
  for (const auto& t : m.triangles) {
    for (int k = 0; k < 3; ++k) {
      ASSERT_GE(t[k], 0);
      ASSERT_LT(t[k], static_cast<int>(m.vertices.size()));
    }
  }
}

TEST(HullBuilder, DefaultHullIsClosedOrientedAndInsideItsBox) { expect_well_formed(HullParams{}); }

TEST(HullBuilder, YawedCoarseHullIsClosedOrientedAndInsideItsBox) {
  HullParams p;
  p.stern_keel = Eigen::Vector3d(-3.0, 7.0, 0.5);
  p.yaw = 0.7;
  p.length = 40.0;
  p.beam = 9.0;
  p.depth = 4.0;
  p.bilge_exponent = 3.0;
  p.stations = 9;
  p.section_points = 3;
  expect_well_formed(p);
}

TEST(HullBuilder, RejectsInvalidParams) {
  HullParams p;
  p.beam = p.length + 1.0;
  EXPECT_THROW((void)build_hull_mesh(p), InvalidField);
  p = HullParams{};
  p.stations = 2;
  EXPECT_THROW((void)build_hull_mesh(p), InvalidField);
}

TEST(HullBuilder, SceneInsideSolidAtMidshipsAndOutsideTheSide) {
  const HullParams p;
  Scene s = test::empty_scene();
  SceneObject o;
  o.name = "hull";
  o.shape = ShapeKind::kHull;
  o.class_id = test::kVessel;
  s.add_object(o, build_hull_mesh(p));
  s.build();
  const Eigen::Vector3d mid = p.stern_keel + Eigen::Vector3d(0.5 * p.length, 0.0, 0.5 * p.depth);
  EXPECT_TRUE(s.inside_solid(mid.cast<float>()));
  // 0.5 m inside either side at mid-depth, and just above the keel.
  const double side = 0.5 * p.beam;
  EXPECT_TRUE(s.inside_solid((mid + Eigen::Vector3d(0, side - 0.5, 0)).cast<float>()));
  EXPECT_TRUE(s.inside_solid((mid + Eigen::Vector3d(0, -side + 0.5, 0)).cast<float>()));
  EXPECT_TRUE(s.inside_solid((mid + Eigen::Vector3d(0, 0, -0.5 * p.depth + 0.2)).cast<float>()));
  // 1 m outside the sides, above the deck, below the keel, beyond bow and stern.
  EXPECT_FALSE(s.inside_solid((mid + Eigen::Vector3d(0, side + 1.0, 0)).cast<float>()));
  EXPECT_FALSE(s.inside_solid((mid + Eigen::Vector3d(0, -side - 1.0, 0)).cast<float>()));
  EXPECT_FALSE(s.inside_solid((mid + Eigen::Vector3d(0, 0, 0.5 * p.depth + 1.0)).cast<float>()));
  EXPECT_FALSE(s.inside_solid((mid + Eigen::Vector3d(0, 0, -0.5 * p.depth - 1.0)).cast<float>()));
  EXPECT_FALSE(s.inside_solid((mid + Eigen::Vector3d(0.5 * p.length + 1.0, 0, 0)).cast<float>()));
  EXPECT_FALSE(s.inside_solid((mid - Eigen::Vector3d(0.5 * p.length + 1.0, 0, 0)).cast<float>()));
  // Inside the bounding box but outside the tapering bow: near the bow at full half-beam.
  EXPECT_FALSE(s.inside_solid(
      (p.stern_keel + Eigen::Vector3d(0.95 * p.length, side - 0.5, 0.8 * p.depth)).cast<float>()));
}

}  // namespace
}  // namespace semex
