#include "semex/sim/scene.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "semex/core/errors.hpp"
#include "semex/sim/primitive_meshes.hpp"
#include "unit/sim/test_scenes.hpp"

namespace semex {
namespace {

using test::add_box;
using test::add_cylinder;

// Box centred at (5, 3, 1), half extents (2, 0.5, 1), yawed 30 degrees: its long axis
// points along (cos 30, sin 30) = (0.8660, 0.5).
const Eigen::Vector3d kBoxCentre(5.0, 3.0, 1.0);
const Eigen::Vector3d kBoxHalf(2.0, 0.5, 1.0);
const double kBoxYaw = 30.0 * std::numbers::pi / 180.0;

Eigen::Vector3f box_point(double local_x, double local_y, double local_z) {
  const double c = std::cos(kBoxYaw), s = std::sin(kBoxYaw);
  return (kBoxCentre +
          Eigen::Vector3d(c * local_x - s * local_y, s * local_x + c * local_y, local_z))
      .cast<float>();
}

TEST(SceneInsideSolid, YawedBoxMatchesHandComputedPoints) {
  Scene s = test::empty_scene();
  add_box(s, "box", test::kUnknown, kBoxCentre, kBoxHalf, kBoxYaw);
  s.build();
  EXPECT_TRUE(s.inside_solid(kBoxCentre.cast<float>()));
  // Near the ends of the long axis, inside.
  EXPECT_TRUE(s.inside_solid(box_point(1.9, 0.0, 0.0)));
  EXPECT_TRUE(s.inside_solid(box_point(-1.9, 0.4, -0.9)));
  // (1.8, 0.4) local = world offset (1.8 c - 0.4 s, 1.8 s + 0.4 c) = (1.3588, 1.2464):
  // inside the yawed box, though 1.25 m off its centre across world y (outside the same
  // box unrotated, half 0.5).
  EXPECT_TRUE(s.inside_solid(Eigen::Vector3f(6.3588f, 4.2464f, 1.0f)));
  // World offset (1.9, 0, 0) is local (1.9 c, -1.9 s) = (1.645, -0.95): outside (|y| > 0.5),
  // though inside the box unrotated.
  EXPECT_FALSE(s.inside_solid(Eigen::Vector3f(6.9f, 3.0f, 1.0f)));
  // Just beyond each face.
  EXPECT_FALSE(s.inside_solid(box_point(2.05, 0.0, 0.0)));
  EXPECT_FALSE(s.inside_solid(box_point(0.0, -0.55, 0.0)));
  EXPECT_FALSE(s.inside_solid(box_point(0.0, 0.0, 1.05)));
  EXPECT_FALSE(s.inside_solid(box_point(0.0, 0.0, -1.05)));
  // Far away.
  EXPECT_FALSE(s.inside_solid(Eigen::Vector3f(-10.0f, 0.0f, 0.0f)));
}

TEST(SceneInsideSolid, CylinderMatchesHandComputedPoints) {
  Scene s = test::empty_scene();
  // Base centre (1, -2, 0.5), radius 1.5, height 3: z in (0.5, 3.5).
  add_cylinder(s, "bollard", test::kUnknown, Eigen::Vector3d(1.0, -2.0, 0.5), 1.5, 3.0);
  s.build();
  EXPECT_TRUE(s.inside_solid(Eigen::Vector3f(1.0f, -2.0f, 2.0f)));
  EXPECT_TRUE(s.inside_solid(Eigen::Vector3f(2.4f, -2.0f, 2.0f)));    // r = 1.4
  EXPECT_TRUE(s.inside_solid(Eigen::Vector3f(2.05f, -0.95f, 0.6f)));  // r = 1.485 at 45 deg
  EXPECT_TRUE(s.inside_solid(Eigen::Vector3f(1.0f, -2.0f, 3.4f)));
  // r = 1.556 at 45 degrees: outside the round side, inside its bounding box.
  EXPECT_FALSE(s.inside_solid(Eigen::Vector3f(2.1f, -0.9f, 2.0f)));
  EXPECT_FALSE(s.inside_solid(Eigen::Vector3f(2.6f, -2.0f, 2.0f)));  // r = 1.6
  EXPECT_FALSE(s.inside_solid(Eigen::Vector3f(1.0f, -2.0f, 0.4f)));  // below the base
  EXPECT_FALSE(s.inside_solid(Eigen::Vector3f(1.0f, -2.0f, 3.6f)));  // above the top
}

TEST(SceneInsideSolid, HonoursExceptAndNonSolidObjects) {
  Scene s = test::empty_scene();
  add_box(s, "a", test::kUnknown, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 1));
  SceneObject open;
  open.name = "open";
  open.shape = ShapeKind::kBox;
  open.solid = false;
  open.centre = Eigen::Vector3d(5, 0, 0);
  open.half = Eigen::Vector3d(1, 1, 1);
  s.add_object(open, make_box_mesh(open.centre, open.half, 0.0));
  s.build();
  EXPECT_TRUE(s.inside_solid(Eigen::Vector3f(0.2f, 0.1f, 0.0f)));
  EXPECT_FALSE(s.inside_solid(Eigen::Vector3f(0.2f, 0.1f, 0.0f), 0));
  EXPECT_TRUE(s.inside_solid(Eigen::Vector3f(0.2f, 0.1f, 0.0f), 1));
  EXPECT_FALSE(s.inside_solid(Eigen::Vector3f(5.0f, 0.0f, 0.0f)));
}

TEST(SceneInsideSolid, MeshParityTestAgreesWithAnalyticBox) {
  // The same yawed box once as an analytic box and once as a mesh (ray-parity test).
  Scene analytic = test::empty_scene();
  add_box(analytic, "box", test::kUnknown, kBoxCentre, kBoxHalf, kBoxYaw);
  analytic.build();
  Scene mesh = test::empty_scene();
  add_box(mesh, "box", test::kUnknown, kBoxCentre, kBoxHalf, kBoxYaw, 0, ShapeKind::kMesh);
  mesh.build();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ux(-2.5, 2.5), uy(-1.0, 1.0), uz(-1.5, 1.5);
  int inside = 0, checked = 0;
  for (int i = 0; i < 3000; ++i) {
    const double lx = ux(rng), ly = uy(rng), lz = uz(rng);
    // Skip points within 1 mm of a face, where float rounding may decide either way.
    if (std::abs(std::abs(lx) - kBoxHalf.x()) < 1e-3 ||
        std::abs(std::abs(ly) - kBoxHalf.y()) < 1e-3 ||
        std::abs(std::abs(lz) - kBoxHalf.z()) < 1e-3) {
      continue;
    }
    const bool expected =
        std::abs(lx) < kBoxHalf.x() && std::abs(ly) < kBoxHalf.y() && std::abs(lz) < kBoxHalf.z();
    const Eigen::Vector3f p = box_point(lx, ly, lz);
    ASSERT_EQ(analytic.inside_solid(p), expected) << "local " << lx << " " << ly << " " << lz;
    ASSERT_EQ(mesh.inside_solid(p), expected) << "local " << lx << " " << ly << " " << lz;
    inside += expected;
    ++checked;
  }
  EXPECT_GT(checked, 2900);
  EXPECT_GT(inside, 500);  // both outcomes well represented
}

TEST(SceneBuild, MapsTrianglesToObjectsAndComputesBounds) {
  Scene s = test::empty_scene();
  add_box(s, "a", test::kVessel, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 2, 3));
  add_cylinder(s, "c", test::kUnknown, Eigen::Vector3d(10, 0, 0), 1.0, 2.0, 16);
  // A mesh with one degenerate triangle, which is dropped.
  TriangleMesh m;
  m.vertices = {{0, 0, 5}, {1, 0, 5}, {0, 1, 5}, {2, 0, 5}};
  m.triangles = {{0, 1, 2}, {0, 1, 3}};
  SceneObject o;
  o.name = "sheet";
  o.shape = ShapeKind::kMesh;
  o.solid = false;
  s.add_object(o, m);
  s.build();
  ASSERT_TRUE(s.built());
  ASSERT_EQ(s.objects.size(), 3u);
  EXPECT_EQ(s.objects[0].first_triangle, 0);
  EXPECT_EQ(s.objects[0].triangle_count, 12);
  EXPECT_EQ(s.objects[1].first_triangle, 12);
  EXPECT_EQ(s.objects[1].triangle_count, 4 * 16);
  EXPECT_EQ(s.objects[2].triangle_count, 1);
  const SceneGeometry& g = s.geometry();
  ASSERT_EQ(g.triangles.size(), 12u + 64u + 1u);
  for (int t = 0; t < static_cast<int>(g.triangles.size()); ++t) {
    const int expected = t < 12 ? 0 : (t < 76 ? 1 : 2);
    ASSERT_EQ(s.object_of_triangle(t), expected);
    ASSERT_NEAR(g.face_normals[t].norm(), 1.0f, 1e-5f);
  }
  EXPECT_TRUE(s.objects[0].bounds.min.isApprox(Eigen::Vector3f(-1, -2, -3)));
  EXPECT_TRUE(s.objects[0].bounds.max.isApprox(Eigen::Vector3f(1, 2, 3)));
  EXPECT_NEAR(s.objects[1].bounds.min.z(), 0.0f, 1e-6f);
  EXPECT_NEAR(s.objects[1].bounds.max.z(), 2.0f, 1e-6f);
  EXPECT_NEAR(s.objects[1].bounds.max.x(), 11.0f, 1e-6f);
  // Box faces point outwards: the face normal of every box triangle points away from the
  // centre.
  for (int t = 0; t < 12; ++t) {
    const Eigen::Vector3f a = g.vertices[g.triangles[t][0]];
    EXPECT_GT(g.face_normals[t].dot(a), 0.0f) << "triangle " << t;
  }
  EXPECT_THROW(s.add_object(o, m), Error);
}

TEST(SceneBuild, RejectsTriangleIndicesOutsideTheMeshNamingTheObject) {
  // What a reader bug (e.g. an OBJ index of LLONG_MIN) could hand over: one past the end.
  for (const Eigen::Vector3i& bad : {Eigen::Vector3i(0, 1, 3), Eigen::Vector3i(-1, 1, 2)}) {
    Scene s = test::empty_scene();
    add_box(s, "a", test::kVessel, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 1));
    TriangleMesh m;
    m.vertices = {{0, 0, 5}, {1, 0, 5}, {0, 1, 5}};
    m.triangles = {{0, 1, 2}, bad};
    SceneObject o;
    o.name = "sheet";
    o.shape = ShapeKind::kMesh;
    s.add_object(o, m);
    try {
      s.build();
      ADD_FAILURE() << "no error for triangle " << bad.transpose();
    } catch (const Error& e) {
      EXPECT_NE(
          std::string(e.what()).find("object 'sheet': triangle 1 refers to a vertex outside 0..2"),
          std::string::npos)
          << e.what();
    }
    EXPECT_FALSE(s.built());
  }
}

TEST(SceneBuild, BuildingTwiceKeepsTheScene) {
  Scene s = test::empty_scene();
  add_box(s, "a", test::kVessel, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 1));
  s.build();
  ASSERT_EQ(s.objects.size(), 1u);
  // A second build() may refuse (throw) or do nothing; it must not lose the objects.
  try {
    s.build();
  } catch (const Error&) {
  }
  EXPECT_EQ(s.objects.size(), 1u);
  EXPECT_EQ(s.geometry().triangles.size(), 12u);
  EXPECT_TRUE(s.inside_solid(Eigen::Vector3f(0.1f, 0.2f, 0.3f)));
}

}  // namespace
}  // namespace semex
