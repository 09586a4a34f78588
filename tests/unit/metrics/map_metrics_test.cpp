// MapMetrics: both parts computed, one flat JSON object with the documented keys.

#include "semex/metrics/map_metrics.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "semex/core/errors.hpp"
#include "unit/metrics/tiny_map.hpp"

namespace semex {
namespace {

using test::fill_tiny_map;
using test::kTinyClasses;
using test::tiny_workspace;

GroundTruthSurface one_voxel_gt(double resolution) {
  GroundTruthSurface gt;
  gt.resolution = resolution;
  gt.voxels = {SurfaceVoxel{Eigen::Vector3i(1, 0, 0), 2}};
  return gt;
}

TEST(MapMetricsTest, FlatJsonHoldsBothParts) {
  SemanticOcTree tree(1.0, kTinyClasses);
  fill_tiny_map(tree);
  const MapMetrics m = compute_map_metrics(tree, tiny_workspace(), one_voxel_gt(1.0));
  EXPECT_EQ(m.statistics.unknown, 60u);
  EXPECT_DOUBLE_EQ(m.surface.coverage, 1.0);
  EXPECT_DOUBLE_EQ(m.surface.class_accuracy, 1.0);  // (1,0,0) is mapped as class 2

  const nlohmann::json j = m.to_json();
  for (const char* key : {"occupancy_entropy", "semantic_entropy", "voxels_in_bounds", "unknown",
                          "free", "occupied", "occupied_per_class", "coverage_per_class",
                          "coverage", "class_accuracy", "class_accuracy_per_class", "confusion",
                          "num_classes", "occupied_threshold", "resolution"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j.size(), 10u + 13u - 2u);  // num_classes and occupied_threshold once
  EXPECT_EQ(j["voxels_in_bounds"].get<std::uint64_t>(), 64u);
  EXPECT_TRUE(j["coverage_per_class"][0].is_null());
  EXPECT_DOUBLE_EQ(j["coverage_per_class"][2].get<double>(), 1.0);
}

// Ground truth (1,0,0) class 2, (2,0,0) class 2 (free in the map), (0,0,0) class 0; only
// (1,0,0) and (2,0,0) observable: raw class-2 coverage 1/2, observable 1/2; class 0 raw 1,
// observable null (no observable voxel).
TEST(MapMetricsTest, ObservableCoverageBesideTheRawOne) {
  SemanticOcTree tree(1.0, kTinyClasses);
  fill_tiny_map(tree);
  GroundTruthSurface gt;
  gt.resolution = 1.0;
  gt.voxels = {SurfaceVoxel{Eigen::Vector3i(0, 0, 0), 0}, SurfaceVoxel{Eigen::Vector3i(1, 0, 0), 2},
               SurfaceVoxel{Eigen::Vector3i(2, 0, 0), 2},
               SurfaceVoxel{Eigen::Vector3i(3, 0, 0), 2}};
  GroundTruthSurface observable;
  observable.resolution = 1.0;
  observable.voxels = {gt.voxels[1], gt.voxels[2]};
  const MapMetrics m = compute_map_metrics(tree, tiny_workspace(), gt, observable);
  ASSERT_TRUE(m.observable.has_value());
  EXPECT_DOUBLE_EQ(m.surface.coverage_per_class[2], 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(m.observable->coverage_per_class[2], 0.5);
  EXPECT_DOUBLE_EQ(m.observable->coverage, 0.5);
  const nlohmann::json j = m.to_json();
  EXPECT_DOUBLE_EQ(j["coverage_observable_total"].get<double>(), 0.5);
  EXPECT_TRUE(j["coverage_observable_per_class"][0].is_null());
  EXPECT_DOUBLE_EQ(j["coverage_observable_per_class"][2].get<double>(), 0.5);
  EXPECT_EQ(j["observable_voxels"].get<std::uint64_t>(), 2u);
  EXPECT_EQ(j["covered_observable"].get<std::uint64_t>(), 1u);
  EXPECT_EQ(j["observable_voxels_per_class"][2].get<std::uint64_t>(), 2u);
  EXPECT_EQ(j["covered_observable_per_class"][2].get<std::uint64_t>(), 1u);
  // Without an observable ground truth the keys are absent.
  EXPECT_FALSE(compute_map_metrics(tree, tiny_workspace(), gt)
                   .to_json()
                   .contains("coverage_observable_total"));
}

TEST(MapMetricsTest, ResolutionMismatchThrows) {
  const SemanticOcTree tree(1.0, kTinyClasses);
  EXPECT_THROW((void)compute_map_metrics(tree, tiny_workspace(), one_voxel_gt(0.5)), Error);
}

}  // namespace
}  // namespace semex
