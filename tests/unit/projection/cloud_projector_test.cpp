// CloudProjector: hand-computed world points and ranges on a 4 x 3 image, invalid depth
// counted by reason, free-space rays, pixel stride, voxel downsampling through the
// projector, and the same cloud whatever the TBB thread count.

#include "semex/projection/cloud_projector.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "semex/core/errors.hpp"
#include "unit/projection/projection_test_support.hpp"

namespace semex {
namespace {

using test::set_probs;
using test::small_camera;
using test::small_frame;

constexpr float kNan = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kTol = 1e-5f;

void expect_point(const Eigen::Vector3f& actual, float x, float y, float z) {
  EXPECT_NEAR(actual.x(), x, kTol);
  EXPECT_NEAR(actual.y(), y, kTol);
  EXPECT_NEAR(actual.z(), z, kTol);
}

std::array<float, 12> filled(float d) {
  std::array<float, 12> a{};
  a.fill(d);
  return a;
}

TEST(CloudProjectorTest, IdentityPoseGivesHandComputedPointsAndRanges) {
  const CloudProjector projector({}, small_camera(), 2);
  const ProjectionResult r = projector.project(small_frame(filled(2.0f)));
  ASSERT_TRUE(r.ok()) << r.detail;
  const SemanticCloud& c = r.cloud;
  EXPECT_EQ(c.frame_id, 42u);
  EXPECT_DOUBLE_EQ(c.stamp, 1.5);
  EXPECT_EQ(c.num_classes, 2);
  ASSERT_EQ(c.size(), 12u);  // row-major, all valid
  ASSERT_EQ(c.ranges.size(), 12u);
  ASSERT_EQ(c.probs.size(), 24u);
  expect_point(c.origin_W, 0, 0, 0);
  // (u=2, v=0): ray (0.5, -1, 1) * 2 = (1, -2, 2), range 3.
  expect_point(c.points[2], 1, -2, 2);
  EXPECT_NEAR(c.ranges[2], 3.0f, kTol);
  // (u=1, v=1): ray (-0.5, 0, 1) * 2 = (-1, 0, 2), range sqrt(5).
  expect_point(c.points[5], -1, 0, 2);
  EXPECT_NEAR(c.ranges[5], 2.2360680f, kTol);
  // (u=0, v=2): ray (-1.5, 1, 1) * 2 = (-3, 2, 2), range sqrt(17).
  expect_point(c.points[8], -3, 2, 2);
  EXPECT_NEAR(c.ranges[8], 4.1231056f, kTol);
  EXPECT_NEAR(c.probs_of(8)[0], 0.7f, 1e-6f);
  EXPECT_NEAR(c.probs_of(8)[1], 0.3f, 1e-6f);
  EXPECT_EQ(c.stats.pixels, 12u);
  EXPECT_EQ(c.stats.valid, 12u);
  EXPECT_EQ(c.stats.invalid(), 0u);
  EXPECT_TRUE(c.free_ray_ends.empty());
}

TEST(CloudProjectorTest, RotatedPoseMapsPointsIntoTheWorld) {
  const CloudProjector projector({}, small_camera(), 2);
  Frame f = small_frame(filled(2.0f));
  // 90 degrees about z maps (x, y, z) to (-y, x, z); then shift by (1, 2, 3).
  f.T_W_C = Eigen::Translation3d(1, 2, 3) * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ());
  const ProjectionResult r = projector.project(f);
  ASSERT_TRUE(r.ok()) << r.detail;
  expect_point(r.cloud.origin_W, 1, 2, 3);
  expect_point(r.cloud.points[2], 3, 3, 5);  // (1, -2, 2) -> (2, 1, 2) + t
  EXPECT_NEAR(r.cloud.ranges[2], 3.0f, kTol);
  expect_point(r.cloud.points[5], 1, 1, 5);  // (-1, 0, 2) -> (0, -1, 2) + t
  EXPECT_NEAR(r.cloud.ranges[5], 2.2360680f, kTol);
  EXPECT_NEAR((r.cloud.points[8] - r.cloud.origin_W).norm(), r.cloud.ranges[8], kTol);
}

// Row 0: NaN, +inf, -inf, 0. Row 1: below min (range 0.18), beyond max (range 22.4),
// negative, valid. Row 2: valid.
std::array<float, 12> mixed_depth() {
  return {kNan, kInf, -kInf, 0.0f, 0.1f, 20.0f, -1.0f, 2.0f, 2.0f, 2.0f, 2.0f, 2.0f};
}

TEST(CloudProjectorTest, CountsEveryInvalidDepthReason) {
  ProjectionConfig config;
  config.no_return_as_free = false;  // only the return beyond max range makes a free ray
  const CloudProjector projector(config, small_camera(), 2);
  const ProjectionResult r = projector.project(small_frame(mixed_depth()));
  ASSERT_TRUE(r.ok()) << r.detail;
  const ProjectionStats& s = r.cloud.stats;
  EXPECT_EQ(s.pixels, 12u);
  EXPECT_EQ(s.nan, 1u);
  EXPECT_EQ(s.inf, 2u);
  EXPECT_EQ(s.zero, 1u);
  EXPECT_EQ(s.negative, 1u);
  EXPECT_EQ(s.below_min_range, 1u);
  EXPECT_EQ(s.beyond_max_range, 1u);
  EXPECT_EQ(s.valid, 5u);
  EXPECT_EQ(s.downsampled, 0u);
  EXPECT_EQ(s.valid + s.invalid(), s.pixels);
  ASSERT_EQ(r.cloud.size(), 5u);
  expect_point(r.cloud.points[0], 3, 0, 2);  // (u=3, v=1): (1.5, 0, 1) * 2
  // Beyond max range always clears free space (docs/architecture.md, Fusion): (u=1, v=1), ray
  // (-0.5, 0, 1) scaled to 10 m.
  ASSERT_EQ(r.cloud.free_ray_ends.size(), 1u);
  expect_point(r.cloud.free_ray_ends[0], -4.4721360f, 0.0f, 8.9442719f);
}

TEST(CloudProjectorTest, NoReturnPixelsBecomeFreeRaysOnlyWhenConfigured) {
  ProjectionConfig config;
  config.no_return_as_free = true;
  const CloudProjector projector(config, small_camera(), 2);
  Frame f = small_frame(mixed_depth());
  f.T_W_C = Eigen::Isometry3d(Eigen::Translation3d(1, 0, 0));
  const ProjectionResult r = projector.project(f);
  ASSERT_TRUE(r.ok()) << r.detail;
  // Row order: NaN (0,0), +inf (1,0), zero (3,0), beyond max (1,1); -inf is no ray.
  const std::array<Eigen::Vector3d, 4> rays = {
      Eigen::Vector3d(-1.5, -1, 1), Eigen::Vector3d(-0.5, -1, 1), Eigen::Vector3d(1.5, -1, 1),
      Eigen::Vector3d(-0.5, 0, 1)};
  ASSERT_EQ(r.cloud.free_ray_ends.size(), 4u);
  for (std::size_t i = 0; i < rays.size(); ++i) {
    const Eigen::Vector3f expected =
        (Eigen::Vector3d(1, 0, 0) + rays[i].normalized() * 10.0).cast<float>();
    EXPECT_TRUE(r.cloud.free_ray_ends[i].isApprox(expected, 1e-6f)) << i;
    EXPECT_NEAR((r.cloud.free_ray_ends[i] - r.cloud.origin_W).norm(), 10.0f, kTol);
  }
  // (1,0): ray (-0.5, -1, 1) has length 1.5, so the end is (-10/3, -20/3, 20/3) + (1, 0, 0).
  expect_point(r.cloud.free_ray_ends[1], 1.0f - 10.0f / 3, -20.0f / 3, 20.0f / 3);
  EXPECT_EQ(r.cloud.size(), 5u);  // free rays add no endpoints
}

TEST(CloudProjectorTest, PixelStrideTwoKeepsEveryOtherPixelFromTheCorner) {
  ProjectionConfig config;
  config.pixel_stride = 2;
  const CloudProjector projector(config, small_camera(), 2);
  std::array<float, 12> depth{};
  for (int i = 0; i < 12; ++i) depth[static_cast<std::size_t>(i)] = 1.0f + 0.1f * i;
  const ProjectionResult r = projector.project(small_frame(depth));
  ASSERT_TRUE(r.ok()) << r.detail;
  // Pixels (0,0), (2,0), (0,2), (2,2) with depths 1.0, 1.2, 1.8, 2.0.
  EXPECT_EQ(r.cloud.stats.pixels, 4u);
  EXPECT_EQ(r.cloud.stats.valid, 4u);
  ASSERT_EQ(r.cloud.size(), 4u);
  expect_point(r.cloud.points[0], -1.5f, -1.0f, 1.0f);
  expect_point(r.cloud.points[1], 0.6f, -1.2f, 1.2f);
  expect_point(r.cloud.points[2], -2.7f, 1.8f, 1.8f);
  expect_point(r.cloud.points[3], 1.0f, 2.0f, 2.0f);
  EXPECT_NEAR(r.cloud.ranges[0], 2.0615528f, kTol);  // sqrt(4.25)
  EXPECT_NEAR(r.cloud.ranges[1], 1.8f, kTol);        // 1.5 * 1.2
  EXPECT_NEAR(r.cloud.ranges[2], 3.7107950f, kTol);  // sqrt(4.25) * 1.8
  EXPECT_NEAR(r.cloud.ranges[3], 3.0f, kTol);        // 1.5 * 2
}

TEST(CloudProjectorTest, DownsamplingMergesReturnsInOneVoxelWithGeometricMean) {
  ProjectionConfig config;
  config.downsample_voxel = 4.0;
  const CloudProjector projector(config, small_camera(), 2);
  std::array<float, 12> depth = filled(0.0f);
  depth[5] = 2.0f;  // (1,1): (-1, 0, 2)
  depth[6] = 2.0f;  // (2,1): ( 1, 0, 2)
  Frame f = small_frame(depth);
  set_probs(f, 1, 1, 0.9f, 0.1f);
  set_probs(f, 2, 1, 0.6f, 0.4f);
  // Shifted so both land in voxel (0, 0, 0) of the 4 m grid: (1, 0, 2) and (3, 0, 2).
  f.T_W_C = Eigen::Isometry3d(Eigen::Translation3d(2, 0, 0));
  const ProjectionResult r = projector.project(f);
  ASSERT_TRUE(r.ok()) << r.detail;
  EXPECT_EQ(r.cloud.stats.valid, 2u);
  EXPECT_EQ(r.cloud.stats.downsampled, 1u);
  EXPECT_EQ(r.cloud.stats.zero, 10u);
  ASSERT_EQ(r.cloud.size(), 1u);
  expect_point(r.cloud.points[0], 2, 0, 2);
  // The nearer return's range (both sqrt(5) from the camera), not the centroid's 2 m.
  EXPECT_NEAR(r.cloud.ranges[0], std::sqrt(5.0f), kTol);
  EXPECT_EQ(r.cloud.returns, (std::vector<std::uint32_t>{2}));
  // normalise(sqrt(0.9 * 0.6), sqrt(0.1 * 0.4)) = (0.734847, 0.2) / 0.934847.
  EXPECT_NEAR(r.cloud.probs_of(0)[0], 0.7860612f, 1e-6f);
  EXPECT_NEAR(r.cloud.probs_of(0)[1], 0.2139388f, 1e-6f);
}

TEST(CloudProjectorTest, ProbabilitiesWithinToleranceAreRenormalised) {
  const CloudProjector projector({}, small_camera(), 2);
  Frame f = small_frame(filled(2.0f));
  set_probs(f, 0, 0, 0.5f, 0.5005f);  // sum 1.0005, inside 1e-3
  const ProjectionResult r = projector.project(f);
  ASSERT_TRUE(r.ok()) << r.detail;
  EXPECT_NEAR(r.cloud.probs_of(0)[0] + r.cloud.probs_of(0)[1], 1.0f, 1e-6f);
  EXPECT_NEAR(r.cloud.probs_of(0)[0], 0.5f / 1.0005f, 1e-6f);
}

TEST(CloudProjectorTest, InvalidDepthPixelsAreNotProbabilityChecked) {
  const CloudProjector projector({}, small_camera(), 2);
  Frame f = small_frame(mixed_depth());
  // Garbage semantics on every pixel without an endpoint, beyond max range included.
  for (int i = 0; i < 7; ++i) set_probs(f, i % 4, i / 4, kNan, -3.0f);
  const ProjectionResult r = projector.project(f);
  EXPECT_TRUE(r.ok()) << r.detail;
  EXPECT_EQ(r.cloud.size(), 5u);
}

// A larger random frame: uniform depths with some no-return pixels and random Dirichlet-like
// class distributions, fixed seed.
Frame random_frame(const PinholeCamera& cam, int k) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> depth(0.0f, 12.0f);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  Frame f;
  f.id = 9;
  f.T_W_C = Eigen::Translation3d(3, -1, 2) *
            Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized());
  f.depth = cv::Mat(cam.height, cam.width, CV_32FC1);
  for (int c = 0; c < k; ++c) f.class_probs.emplace_back(cam.height, cam.width, CV_32FC1);
  for (int v = 0; v < cam.height; ++v) {
    for (int u = 0; u < cam.width; ++u) {
      const float roll = unit(rng);
      f.depth.at<float>(v, u) = roll < 0.05f ? kNan : roll < 0.1f ? 0.0f : depth(rng);
      std::vector<float> p(static_cast<std::size_t>(k));
      float sum = 0.0f;
      for (float& x : p) sum += (x = unit(rng) + 1e-3f);
      for (int c = 0; c < k; ++c) f.class_probs[c].at<float>(v, u) = p[c] / sum;
    }
  }
  return f;
}

void expect_identical(const SemanticCloud& a, const SemanticCloud& b) {
  EXPECT_EQ(a.stats, b.stats);
  ASSERT_EQ(a.points.size(), b.points.size());
  for (std::size_t i = 0; i < a.points.size(); ++i) ASSERT_EQ(a.points[i], b.points[i]) << i;
  EXPECT_EQ(a.ranges, b.ranges);
  EXPECT_EQ(a.probs, b.probs);
  EXPECT_EQ(a.free_ray_ends, b.free_ray_ends);
}

TEST(CloudProjectorTest, ResultDoesNotDependOnTbbThreadCount) {
  PinholeCamera cam = PinholeCamera::from_hfov(64, 48, 90.0, 0.3, 10.0);
  const Frame f = random_frame(cam, 5);
  for (const double voxel : {0.0, 0.25}) {
    ProjectionConfig config;
    config.downsample_voxel = voxel;
    config.no_return_as_free = true;
    const CloudProjector projector(config, cam, 5);
    ProjectionResult one;
    ProjectionResult two;
    {
      const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
      one = projector.project(f);
    }
    {
      const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
      two = projector.project(f);
    }
    ASSERT_TRUE(one.ok()) << one.detail;
    ASSERT_TRUE(two.ok()) << two.detail;
    EXPECT_GT(one.cloud.size(), 1000u);
    EXPECT_GT(one.cloud.free_ray_ends.size(), 100u);
    if (voxel > 0.0) {
      EXPECT_GT(one.cloud.stats.downsampled, 0u);
    }
    expect_identical(one.cloud, two.cloud);
  }
}

TEST(CloudProjectorTest, ConstructorRejectsBadArguments) {
  EXPECT_THROW(CloudProjector({}, small_camera(), 0), Error);
  ProjectionConfig bad;
  bad.pixel_stride = 0;
  EXPECT_THROW(CloudProjector(bad, small_camera(), 2), InvalidField);
  PinholeCamera cam = small_camera();
  cam.max_range = cam.min_range;
  EXPECT_THROW(CloudProjector({}, cam, 2), Error);
}

}  // namespace
}  // namespace semex
