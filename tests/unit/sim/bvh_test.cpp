#include "semex/sim/bvh.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "semex/sim/primitive_meshes.hpp"

namespace semex {
namespace {

// Owns the arrays a Bvh points into.
struct Soup {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Eigen::Vector3i> triangles;

  // Returns the index of the first triangle added.
  int add(const TriangleMesh& m) {
    const int first = static_cast<int>(triangles.size());
    const int offset = static_cast<int>(vertices.size());
    vertices.insert(vertices.end(), m.vertices.begin(), m.vertices.end());
    for (const auto& t : m.triangles) triangles.emplace_back(t.array() + offset);
    return first;
  }
  void add_triangle(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c) {
    const int o = static_cast<int>(vertices.size());
    vertices.insert(vertices.end(), {a, b, c});
    triangles.emplace_back(o, o + 1, o + 2);
  }
};

TriangleMesh unit_box() {  // [-1, 1]^3
  return make_box_mesh(Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones(), 0.0);
}

TEST(Bvh, RaycastReturnsAnalyticDistanceToABox) {
  Soup s;
  s.add(unit_box());
  const Bvh bvh(s.vertices, s.triangles);
  EXPECT_TRUE(bvh.bounds().min.isApprox(Eigen::Vector3f(-1, -1, -1)));
  EXPECT_TRUE(bvh.bounds().max.isApprox(Eigen::Vector3f(1, 1, 1)));

  // Along +x from x = -5: the face x = -1 at t = 4.
  auto hit = bvh.raycast({-5.0f, 0.3f, -0.2f}, {1.0f, 0.0f, 0.0f}, 0.0f, 100.0f);
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->t, 4.0f, 1e-5f);
  // t is in units of |dir|.
  hit = bvh.raycast({-5.0f, 0.3f, -0.2f}, {2.0f, 0.0f, 0.0f}, 0.0f, 100.0f);
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->t, 2.0f, 1e-5f);
  // Down onto the top face z = 1 from z = 3.5.
  hit = bvh.raycast({0.4f, -0.7f, 3.5f}, {0.0f, 0.0f, -1.0f}, 0.0f, 100.0f);
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->t, 2.5f, 1e-5f);
  // Oblique: unit direction (4, 3, 0) / 5 from (-4, -3, 0.25) reaches the plane x = -1 at
  // t = 3 / 0.8 = 3.75, where y = -3 + 0.6 * 3.75 = -0.75 (inside the face); it meets the
  // plane y = -1 earlier (t = 3.33) but at x = -1.33, outside the box.
  hit = bvh.raycast({-4.0f, -3.0f, 0.25f}, Eigen::Vector3f(4.0f, 3.0f, 0.0f).normalized(), 0.0f,
                    100.0f);
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->t, 3.75f, 1e-5f);
  // From inside, the exit face: x = +1 from x = 0.25 along +x.
  hit = bvh.raycast({0.25f, 0.1f, 0.3f}, {1.0f, 0.0f, 0.0f}, 0.0f, 100.0f);
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->t, 0.75f, 1e-5f);
}

TEST(Bvh, RaycastMissesReturnNullopt) {
  Soup s;
  s.add(unit_box());
  const Bvh bvh(s.vertices, s.triangles);
  // Pointing away.
  EXPECT_FALSE(bvh.raycast({-5.0f, 0.0f, 0.0f}, {-1.0f, 0.0f, 0.0f}, 0.0f, 100.0f).has_value());
  // Passing beside the box.
  EXPECT_FALSE(bvh.raycast({-5.0f, 1.5f, 0.0f}, {1.0f, 0.0f, 0.0f}, 0.0f, 100.0f).has_value());
  EXPECT_FALSE(bvh.raycast({-5.0f, 0.0f, 1.01f}, {1.0f, 0.0f, 0.0f}, 0.0f, 100.0f).has_value());
  // The hit lies beyond t_max.
  EXPECT_FALSE(bvh.raycast({-5.0f, 0.0f, 0.2f}, {1.0f, 0.0f, 0.0f}, 0.0f, 3.9f).has_value());
  // ... or before t_min and the far face beyond t_max.
  EXPECT_FALSE(bvh.raycast({-5.0f, 0.0f, 0.2f}, {1.0f, 0.0f, 0.0f}, 4.1f, 5.9f).has_value());
  // With t_min past the near face, the far face is the hit.
  const auto far = bvh.raycast({-5.0f, 0.0f, 0.2f}, {1.0f, 0.0f, 0.0f}, 4.1f, 100.0f);
  ASSERT_TRUE(far.has_value());
  EXPECT_NEAR(far->t, 6.0f, 1e-5f);
  // An empty BVH never hits.
  const std::vector<Eigen::Vector3f> no_vertices;
  const std::vector<Eigen::Vector3i> no_triangles;
  const Bvh empty(no_vertices, no_triangles);
  EXPECT_FALSE(empty.raycast({0, 0, 0}, {1, 0, 0}, 0.0f, 100.0f).has_value());
}

TEST(Bvh, RaycastReturnsTheClosestOfTwoBoxes) {
  Soup s;
  // The far box first, so array order cannot decide.
  const int far_first =
      s.add(make_box_mesh(Eigen::Vector3d(8.0, 0.0, 0.0), Eigen::Vector3d(0.5, 2.0, 2.0), 0.0));
  const int near_first =
      s.add(make_box_mesh(Eigen::Vector3d(3.0, 0.0, 0.0), Eigen::Vector3d(0.5, 1.0, 1.0), 0.0));
  // Pad with many small far triangles so the tree has several levels.
  for (int i = 0; i < 40; ++i) {
    const float y = -2.0f + 0.1f * static_cast<float>(i);
    s.add_triangle({20.0f, y, -0.5f}, {20.0f, y + 0.05f, -0.5f}, {20.0f, y, 0.5f});
  }
  const Bvh bvh(s.vertices, s.triangles);
  EXPECT_GT(bvh.node_count(), 1u);
  for (const float y : {-0.6f, -0.1f, 0.35f, 0.8f}) {
    const auto hit = bvh.raycast({0.0f, y, 0.15f}, {1.0f, 0.0f, 0.0f}, 0.0f, 100.0f);
    ASSERT_TRUE(hit.has_value());
    EXPECT_NEAR(hit->t, 2.5f, 1e-5f);
    EXPECT_GE(hit->triangle, near_first);
    EXPECT_LT(hit->triangle, near_first + 12);
  }
  // Beside the near box only the far one is in the way.
  const auto hit = bvh.raycast({0.0f, 1.5f, 0.15f}, {1.0f, 0.0f, 0.0f}, 0.0f, 100.0f);
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->t, 7.5f, 1e-5f);
  EXPECT_GE(hit->triangle, far_first);
  EXPECT_LT(hit->triangle, far_first + 12);
  // From the other side the far box is the near one.
  const auto back = bvh.raycast({15.0f, 0.2f, 0.15f}, {-1.0f, 0.0f, 0.0f}, 0.0f, 100.0f);
  ASSERT_TRUE(back.has_value());
  EXPECT_NEAR(back->t, 6.5f, 1e-5f);
  EXPECT_LT(back->triangle, far_first + 12);
}

TEST(Bvh, ForEachHitCountsTwoCrossingsThroughAClosedBox) {
  Soup s;
  s.add(unit_box());
  const Bvh bvh(s.vertices, s.triangles);
  auto crossings = [&](const Eigen::Vector3f& o, const Eigen::Vector3f& d, float t_max) {
    std::vector<float> ts;
    bvh.for_each_hit(o, d, t_max, [&](const TriangleHit& h) { ts.push_back(h.t); });
    std::sort(ts.begin(), ts.end());
    return ts;
  };
  // Off the faces' diagonals (y != z) so no ray runs through a shared edge.
  std::vector<float> ts = crossings({-5.0f, 0.3f, -0.2f}, {1.0f, 0.0f, 0.0f}, 100.0f);
  ASSERT_EQ(ts.size(), 2u);
  EXPECT_NEAR(ts[0], 4.0f, 1e-5f);
  EXPECT_NEAR(ts[1], 6.0f, 1e-5f);
  // A tilted ray through top and bottom.
  ts = crossings({0.1f, 0.2f, -4.0f}, Eigen::Vector3f(0.0123f, 0.0071f, 1.0f).normalized(), 100.0f);
  EXPECT_EQ(ts.size(), 2u);
  // From inside: one crossing (the parity inside test relies on it).
  EXPECT_EQ(crossings({0.1f, 0.2f, 0.3f}, {0.0f, 0.0f, 1.0f}, 100.0f).size(), 1u);
  // t_max cuts the far face off.
  EXPECT_EQ(crossings({-5.0f, 0.3f, -0.2f}, {1.0f, 0.0f, 0.0f}, 5.0f).size(), 1u);
  // Missing the box: none.
  EXPECT_EQ(crossings({-5.0f, 3.0f, 0.0f}, {1.0f, 0.0f, 0.0f}, 100.0f).size(), 0u);
}

// A 90-degree frustum of a camera at the origin looking along +x (inside: n . x + d >= 0).
std::vector<Plane> frustum_along_x() {
  const float k = 1.0f / std::sqrt(2.0f);
  return {Plane(k, -k, 0.0f, 0.0f), Plane(k, k, 0.0f, 0.0f), Plane(k, 0.0f, -k, 0.0f),
          Plane(k, 0.0f, k, 0.0f), Plane(1.0f, 0.0f, 0.0f, -0.05f)};
}

TEST(Bvh, CollectInFrustumKeepsATriangleInFrontAndDropsOneBehind) {
  const std::vector<Plane> planes = frustum_along_x();
  {
    Soup s;
    s.add_triangle({5.0f, -0.5f, -0.5f}, {5.0f, 0.5f, -0.5f}, {5.0f, 0.0f, 0.5f});
    const Bvh bvh(s.vertices, s.triangles);
    std::vector<int> out;
    bvh.collect_in_frustum(planes, out);
    EXPECT_EQ(out, std::vector<int>{0});
  }
  {
    Soup s;
    s.add_triangle({-5.0f, -0.5f, -0.5f}, {-5.0f, 0.5f, -0.5f}, {-5.0f, 0.0f, 0.5f});
    const Bvh bvh(s.vertices, s.triangles);
    std::vector<int> out;
    bvh.collect_in_frustum(planes, out);
    EXPECT_TRUE(out.empty());
  }
}

TEST(Bvh, CollectInFrustumSeparatesTrianglesInDifferentLeaves) {
  // The cull works per leaf (up to 8 triangles): two groups of 8, in front of and behind
  // the camera, land in different leaves; the front group is kept, the back one dropped.
  // A third group beside the frustum (y = 8 at x = 5) is dropped too.
  Soup s;
  for (int i = 0; i < 8; ++i) {
    const float y = -0.8f + 0.2f * static_cast<float>(i);
    s.add_triangle({5.0f, y, -0.5f}, {5.0f, y + 0.1f, -0.5f}, {5.0f, y, 0.5f});
  }
  for (int i = 0; i < 8; ++i) {
    const float y = -0.8f + 0.2f * static_cast<float>(i);
    s.add_triangle({-5.0f, y, -0.5f}, {-5.0f, y + 0.1f, -0.5f}, {-5.0f, y, 0.5f});
  }
  const Bvh bvh(s.vertices, s.triangles);
  std::vector<int> out;
  bvh.collect_in_frustum(frustum_along_x(), out);
  std::sort(out.begin(), out.end());
  EXPECT_EQ(out, (std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7}));

  Soup beside;
  for (int i = 0; i < 16; ++i) {
    const float x = 3.0f + 0.3f * static_cast<float>(i);
    const float y = i < 8 ? 0.0f : 8.0f + 0.3f * static_cast<float>(i);
    beside.add_triangle({x, y - 0.1f, -0.1f}, {x, y + 0.1f, -0.1f}, {x, y, 0.1f});
  }
  const Bvh bvh2(beside.vertices, beside.triangles);
  out.clear();
  bvh2.collect_in_frustum(frustum_along_x(), out);
  std::sort(out.begin(), out.end());
  EXPECT_EQ(out, (std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7}));
}

}  // namespace
}  // namespace semex
