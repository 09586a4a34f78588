#include "semex/sim/observable_surface.hpp"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "semex/core/camera_config.hpp"
#include "semex/core/errors.hpp"
#include "semex/sim/primitive_meshes.hpp"
#include "support/box_scene.hpp"

namespace semex {
namespace {

constexpr double kRes = 0.4;
constexpr int kFloorClass = 1;
constexpr int kBoxClass = 2;
constexpr int kOtherClass = 3;

using test::add_box;

// A 20 x 20 x 8 m workspace over a floor (top z = 0).
Scene floor_scene() {
  Scene s;
  s.workspace.min = Eigen::Vector3f(0, 0, 0);
  s.workspace.max = Eigen::Vector3f(20, 20, 8);
  s.materials.push_back(Material{});
  add_box(s, {-1, -1, -1}, {21, 21, 0}, kFloorClass);
  return s;
}

// The default camera (horizontal, 90 x 59 degrees), the default body box, a 7.7 m range.
ObservabilityParams params(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  const CameraConfig cam;
  ObservabilityParams p;
  p.bounds_min = lo;
  p.bounds_max = hi;
  p.box_half_horizontal = std::hypot(0.3, 0.3);
  p.box_half_vertical = 0.15;
  p.camera = cam.intrinsics();
  p.T_B_C = cam.T_B_C();
  p.max_range = 7.7;
  return p;
}

Eigen::Vector3d centre_of(const GroundTruthSurface& gt, const SurfaceVoxel& v) {
  return gt.centre(v);
}

// A 2 x 2 x 3 m box on the floor, its top (z = 3) above every camera (bounds up to z = 2.5,
// so the camera is at most 2.5 m high and looks horizontally): the top is unobservable, the
// sides and the floor around are seen.
TEST(ObservableSurface, BoxTopAboveTheBoundsIsUnobservableItsSidesAreSeen) {
  Scene s = floor_scene();
  add_box(s, {9, 9, 0}, {11, 11, 3}, kBoxClass);
  s.build();
  const ObservableSurface o = compute_observable_surface(s, kRes, params({1, 1, 1}, {19, 19, 2.5}));
  ASSERT_EQ(o.observable.size(), o.surface.voxels.size());
  std::size_t top = 0, sides = 0, floor_seen = 0, floor_total = 0;
  for (std::size_t i = 0; i < o.surface.voxels.size(); ++i) {
    const SurfaceVoxel& v = o.surface.voxels[i];
    const Eigen::Vector3d c = centre_of(o.surface, v);
    if (v.class_id == kBoxClass) {
      // Voxel columns holding the top but none of the sides (x, y centres 9.4 .. 10.6).
      const bool inner = c.x() > 9.3 && c.x() < 10.7 && c.y() > 9.3 && c.y() < 10.7;
      if (c.z() > 2.9 && inner) {
        ++top;
        EXPECT_EQ(o.observable[i], 0) << v.index.transpose();
      } else if (c.z() > 0.4 && c.z() < 2.6) {  // the four sides, within the camera's reach
        ++sides;
        EXPECT_EQ(o.observable[i], 1) << v.index.transpose();
      }
    } else {
      ++floor_total;
      floor_seen += o.observable[i];
    }
  }
  EXPECT_EQ(top, 16u);
  EXPECT_GT(sides, 50u);
  // The floor is seen everywhere (the box hides no floor from every pose).
  EXPECT_EQ(floor_seen, floor_total);
}

// Two full-height walls across the workspace; the bounds lie on one side: the far wall is
// hidden behind the near one from every pose.
TEST(ObservableSurface, WallBehindAnotherWallIsUnobservable) {
  Scene s = floor_scene();
  add_box(s, {10, -1, 0}, {10.4, 21, 9}, kBoxClass);
  add_box(s, {12, -1, 0}, {12.4, 21, 9}, kOtherClass);
  s.build();
  const ObservableSurface o =
      compute_observable_surface(s, kRes, params({1, 1, 1}, {9.5, 19, 7.5}));
  const auto per_class = o.observable_per_class(4);
  const auto total = o.surface.count_per_class(4);
  ASSERT_GT(total[kOtherClass], 0u);
  EXPECT_EQ(per_class[kOtherClass], 0u);
  // The near wall's face towards the bounds is seen (its far face is not).
  std::size_t near_face = 0, near_seen = 0;
  for (std::size_t i = 0; i < o.surface.voxels.size(); ++i) {
    const SurfaceVoxel& v = o.surface.voxels[i];
    if (v.class_id != kBoxClass) continue;
    const Eigen::Vector3d c = centre_of(o.surface, v);
    if (c.x() < 10.0 && c.y() > 2 && c.y() < 18 && c.z() > 1 && c.z() < 7) {
      ++near_face;
      near_seen += o.observable[i];
    }
    if (c.x() > 10.4) {
      EXPECT_EQ(o.observable[i], 0) << v.index.transpose();
    }
  }
  EXPECT_GT(near_face, 100u);
  EXPECT_EQ(near_seen, near_face);
  // Floor between the walls: hidden too.
  for (std::size_t i = 0; i < o.surface.voxels.size(); ++i) {
    const Eigen::Vector3d c = centre_of(o.surface, o.surface.voxels[i]);
    if (o.surface.voxels[i].class_id == kFloorClass && c.x() > 10.4 && c.x() < 12.0) {
      EXPECT_EQ(o.observable[i], 0) << o.surface.voxels[i].index.transpose();
    }
  }
}

// A wall 10 m from the nearest allowed pose: beyond the 7.7 m range from every pose, and
// seen once the range reaches it.
TEST(ObservableSurface, SurfaceBeyondRangeFromEveryPoseIsUnobservable) {
  Scene s = floor_scene();
  add_box(s, {14, 2, 0}, {14.4, 18, 4}, kBoxClass);
  s.build();
  ObservabilityParams p = params({1, 1, 1}, {4, 19, 3});
  const ObservableSurface o = compute_observable_surface(s, kRes, p);
  const auto total = o.surface.count_per_class(4);
  ASSERT_GT(total[kBoxClass], 0u);
  EXPECT_EQ(o.observable_per_class(4)[kBoxClass], 0u);
  p.max_range = 15.0;
  const ObservableSurface far = compute_observable_surface(s, kRes, p);
  EXPECT_GT(far.observable_per_class(4)[kBoxClass], total[kBoxClass] / 4);
}

// A wall seen only along its face from a small box of poses: beyond 4 m the viewing ray
// meets it at less than 10 degrees (asin(0.5 / 4) = 7 degrees); with no incidence limit
// those voxels are seen.
TEST(ObservableSurface, GrazingIncidenceIsNotObservation) {
  Scene s = floor_scene();
  add_box(s, {9.6, -1, 0}, {10, 21, 9}, kBoxClass);
  s.build();
  ObservabilityParams p = params({10.45, 0.5, 1.0}, {10.5, 1.0, 1.2});
  const ObservableSurface strict = compute_observable_surface(s, kRes, p);
  p.min_incidence_deg = 0.0;
  const ObservableSurface lax = compute_observable_surface(s, kRes, p);
  std::size_t far_voxels = 0, lax_seen = 0;
  for (std::size_t i = 0; i < strict.surface.voxels.size(); ++i) {
    const SurfaceVoxel& v = strict.surface.voxels[i];
    const Eigen::Vector3d c = centre_of(strict.surface, v);
    if (v.class_id != kBoxClass || c.x() < 10.0 || c.y() < 5.0 || c.y() > 7.0) continue;
    if (c.z() < 0.6 || c.z() > 1.8) continue;
    ++far_voxels;
    EXPECT_EQ(strict.observable[i], 0) << v.index.transpose();
    lax_seen += lax.observable[i];
  }
  ASSERT_GT(far_voxels, 5u);
  EXPECT_GT(lax_seen, 0u);
}

// A cluttered yard: boxes of several sizes and heights, some in clusters with narrow gaps.
Scene cluttered_scene() {
  Scene s = floor_scene();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> pos(2.0, 18.0), size(0.3, 2.0), height(0.5, 6.0);
  for (int i = 0; i < 14; ++i) {
    const Eigen::Vector3d lo(pos(rng), pos(rng), 0.0);
    const Eigen::Vector3d hi = lo + Eigen::Vector3d(size(rng), size(rng), height(rng));
    add_box(s, lo, hi, i % 2 == 0 ? kBoxClass : kOtherClass);
  }
  s.build();
  return s;
}

TEST(ObservableSurface, FinerPoseAndFaceSamplingAddsAtMostOnePercent) {
  const Scene s = cluttered_scene();
  ObservabilityParams p = params({1, 1, 1}, {19, 19, 5});
  const GroundTruthSurface gt = compute_surface_voxels(s, kRes);
  const auto coarse = compute_observable_voxels(s, gt, p);
  p.pose_spacing = 0.25;
  p.samples_per_face = 1000;
  const auto fine = compute_observable_voxels(s, gt, p);
  std::size_t n_coarse = 0, n_fine = 0, only_coarse = 0;
  for (std::size_t i = 0; i < gt.voxels.size(); ++i) {
    n_coarse += coarse[i];
    n_fine += fine[i];
    only_coarse += coarse[i] && !fine[i];
  }
  // The fine lattice holds the coarse one (the extents are multiples of both steps), and
  // every sample tried coarsely is tried finely: finer sampling only adds.
  EXPECT_EQ(only_coarse, 0u);
  EXPECT_LE(static_cast<double>(n_fine - n_coarse), 0.01 * static_cast<double>(gt.voxels.size()))
      << n_coarse << " coarse, " << n_fine << " fine of " << gt.voxels.size();
  // Some voxels are hidden (floor under the clusters, box tops above 5 m + camera height).
  EXPECT_LT(n_fine, gt.voxels.size());
}

TEST(ObservableSurface, ResultDoesNotDependOnThreadCount) {
  const Scene s = cluttered_scene();
  const ObservabilityParams p = params({1, 1, 1}, {19, 19, 5});
  const GroundTruthSurface gt = compute_surface_voxels(s, kRes);
  const auto parallel = compute_observable_voxels(s, gt, p);
  tbb::task_arena one(1);
  std::vector<std::uint8_t> serial;
  one.execute([&] { serial = compute_observable_voxels(s, gt, p); });
  EXPECT_EQ(serial, parallel);
}

TEST(ObservableSurface, BadParamsNameTheField) {
  const Scene s = cluttered_scene();
  ObservabilityParams p = params({1, 1, 1}, {19, 19, 5});
  p.min_incidence_deg = 95.0;
  try {
    (void)compute_observable_surface(s, kRes, p);
    FAIL() << "no throw";
  } catch (const InvalidField& e) {
    EXPECT_EQ(e.field(), "min_incidence_deg");
  }
  p = params({1, 1, 1}, {19, 19, 5});
  p.pose_spacing = 0.0;
  EXPECT_THROW((void)compute_observable_surface(s, kRes, p), InvalidField);
}

class ObservableCache : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("semex_observable_cache_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

TEST_F(ObservableCache, RoundTripReadsTheSameResult) {
  const Scene s = cluttered_scene();
  const ObservabilityParams p = params({1, 1, 1}, {19, 19, 5});
  const ObservableLoad first = load_or_compute_observable_surface(s, kRes, p, dir_);
  EXPECT_FALSE(first.from_cache);
  EXPECT_TRUE(first.warning.empty());
  ASSERT_TRUE(std::filesystem::exists(first.file));
  EXPECT_EQ(first.file.parent_path(), dir_);
  const ObservableLoad second = load_or_compute_observable_surface(s, kRes, p, dir_);
  EXPECT_TRUE(second.from_cache);
  EXPECT_TRUE(second.warning.empty());
  EXPECT_EQ(second.file, first.file);
  EXPECT_EQ(second.result.observable, first.result.observable);
  EXPECT_EQ(second.result.surface.voxels.size(), first.result.surface.voxels.size());
  EXPECT_EQ(first.result.observable, compute_observable_voxels(s, first.result.surface, p));
}

TEST_F(ObservableCache, AnotherKeyComputesAnew) {
  const Scene s = cluttered_scene();
  ObservabilityParams p = params({1, 1, 1}, {19, 19, 5});
  const ObservableLoad first = load_or_compute_observable_surface(s, kRes, p, dir_);
  p.min_incidence_deg = 20.0;
  const ObservableLoad other = load_or_compute_observable_surface(s, kRes, p, dir_);
  EXPECT_FALSE(other.from_cache);
  EXPECT_NE(other.file, first.file);
  EXPECT_LE(other.result.observable_count(), first.result.observable_count());
  // Any geometry change is another key too.
  Scene moved = floor_scene();
  add_box(moved, {5, 5, 0}, {6, 6, 1}, kBoxClass);
  moved.build();
  EXPECT_NE(observability_key(moved, kRes, p), observability_key(s, kRes, p));
  EXPECT_NE(observability_key(s, 0.2, p), observability_key(s, kRes, p));
}

TEST_F(ObservableCache, CorruptFileIsReportedAndRecomputed) {
  const Scene s = cluttered_scene();
  const ObservabilityParams p = params({1, 1, 1}, {19, 19, 5});
  const ObservableLoad first = load_or_compute_observable_surface(s, kRes, p, dir_);
  const auto size = std::filesystem::file_size(first.file);
  {
    // Flip one flag byte: the checksum catches it.
    std::fstream f(first.file, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(size - 20));
    f.put('\x07');
  }
  const ObservableLoad flipped = load_or_compute_observable_surface(s, kRes, p, dir_);
  EXPECT_FALSE(flipped.from_cache);
  EXPECT_NE(flipped.warning.find(first.file.string()), std::string::npos) << flipped.warning;
  EXPECT_EQ(flipped.result.observable, first.result.observable);
  // The file was rewritten and is good again.
  EXPECT_TRUE(load_or_compute_observable_surface(s, kRes, p, dir_).from_cache);
  // Truncated, and garbage.
  std::filesystem::resize_file(first.file, size / 2);
  const ObservableLoad truncated = load_or_compute_observable_surface(s, kRes, p, dir_);
  EXPECT_FALSE(truncated.from_cache);
  EXPECT_NE(truncated.warning.find(first.file.string()), std::string::npos);
  std::ofstream(first.file, std::ios::binary | std::ios::trunc) << "not a cache";
  const ObservableLoad garbage = load_or_compute_observable_surface(s, kRes, p, dir_);
  EXPECT_FALSE(garbage.from_cache);
  EXPECT_NE(garbage.warning.find("not an observability cache"), std::string::npos);
  EXPECT_EQ(garbage.result.observable, first.result.observable);
}

}  // namespace
}  // namespace semex
