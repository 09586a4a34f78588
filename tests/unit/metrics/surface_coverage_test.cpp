// SurfaceCoverage: per-class coverage of the ground-truth surface and class accuracy of the
// covered voxels, on the hand-made tiny map.

#include "semex/metrics/surface_coverage.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "semex/core/errors.hpp"
#include "unit/metrics/tiny_map.hpp"

namespace semex {
namespace {

using test::fill_pruned_block;
using test::fill_tiny_map;
using test::kTinyClasses;

GroundTruthSurface make_gt(double resolution, std::initializer_list<SurfaceVoxel> voxels) {
  GroundTruthSurface gt;
  gt.resolution = resolution;
  gt.voxels = voxels;
  return gt;
}

SurfaceVoxel voxel(int x, int y, int z, int class_id) {
  return SurfaceVoxel{Eigen::Vector3i(x, y, z), class_id};
}

// On the tiny map (see tiny_map.hpp):
//   (0,0,0) GT 0: occupied, map class 0 -> covered, correct
//   (1,0,0) GT 1: occupied, map class 2 -> covered, wrong (confusion[1][2])
//   (2,0,0) GT 1: free (p = 0.2)        -> not covered
//   (3,3,3) GT 0: p = 0.6 <= 0.7        -> not covered
//   (0,1,0) GT 0: no node               -> not covered
// Class 2 has no GT voxel: coverage and accuracy NaN.
GroundTruthSurface tiny_gt() {
  return make_gt(1.0, {voxel(0, 0, 0, 0), voxel(0, 1, 0, 0), voxel(1, 0, 0, 1), voxel(2, 0, 0, 1),
                       voxel(3, 3, 3, 0)});
}

TEST(SurfaceCoverageTest, TinyMapMatchesHandComputation) {
  SemanticOcTree tree(1.0, kTinyClasses);
  fill_tiny_map(tree);
  const SurfaceCoverage c = compute_surface_coverage(tree, tiny_gt());

  EXPECT_EQ(c.surface_voxels_per_class, (std::vector<std::uint64_t>{3, 2, 0}));
  EXPECT_EQ(c.covered_per_class, (std::vector<std::uint64_t>{1, 1, 0}));
  EXPECT_EQ(c.correct_per_class, (std::vector<std::uint64_t>{1, 0, 0}));
  EXPECT_EQ(c.surface_voxels, 5u);
  EXPECT_EQ(c.covered, 2u);
  EXPECT_EQ(c.correct, 1u);

  ASSERT_EQ(c.coverage_per_class.size(), 3u);
  EXPECT_DOUBLE_EQ(c.coverage_per_class[0], 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(c.coverage_per_class[1], 0.5);
  EXPECT_TRUE(std::isnan(c.coverage_per_class[2]));
  EXPECT_DOUBLE_EQ(c.coverage, 0.4);

  ASSERT_EQ(c.class_accuracy_per_class.size(), 3u);
  EXPECT_DOUBLE_EQ(c.class_accuracy_per_class[0], 1.0);
  EXPECT_DOUBLE_EQ(c.class_accuracy_per_class[1], 0.0);
  EXPECT_TRUE(std::isnan(c.class_accuracy_per_class[2]));
  EXPECT_DOUBLE_EQ(c.class_accuracy, 0.5);

  const std::vector<std::vector<std::uint64_t>> confusion{{1, 0, 0}, {0, 0, 1}, {0, 0, 0}};
  EXPECT_EQ(c.confusion, confusion);
}

TEST(SurfaceCoverageTest, OccupiedThresholdIsAParameter) {
  SemanticOcTree tree(1.0, kTinyClasses);
  fill_tiny_map(tree);
  // At 0.5 the p = 0.6 voxel (3,3,3), map class 0, GT 0, is covered too.
  const SurfaceCoverage c = compute_surface_coverage(tree, tiny_gt(), 0.5);
  EXPECT_EQ(c.covered_per_class, (std::vector<std::uint64_t>{2, 1, 0}));
  EXPECT_DOUBLE_EQ(c.coverage, 0.6);
  EXPECT_DOUBLE_EQ(c.class_accuracy, 2.0 / 3.0);
}

TEST(SurfaceCoverageTest, PrunedParentCoversItsVoxels) {
  SemanticOcTree tree(1.0, kTinyClasses);
  fill_pruned_block(tree, 0.9, {0.1f, 0.1f, 0.8f});
  ASSERT_EQ(tree.getNumLeafNodes(), 1u);
  const SurfaceCoverage c = compute_surface_coverage(
      tree, make_gt(1.0, {voxel(0, 0, 0, 2), voxel(1, 1, 1, 1), voxel(2, 0, 0, 2)}));
  EXPECT_EQ(c.covered_per_class, (std::vector<std::uint64_t>{0, 1, 1}));
  EXPECT_EQ(c.correct_per_class, (std::vector<std::uint64_t>{0, 0, 1}));
  EXPECT_EQ(c.confusion[1][2], 1u);
  EXPECT_DOUBLE_EQ(c.coverage_per_class[2], 0.5);  // (2,0,0) lies outside the block
  EXPECT_TRUE(std::isnan(c.coverage_per_class[0]));
}

TEST(SurfaceCoverageTest, ResolutionMismatchThrowsWithBothResolutions) {
  const SemanticOcTree tree(0.4, kTinyClasses);
  try {
    (void)compute_surface_coverage(tree, make_gt(0.2, {voxel(0, 0, 0, 0)}));
    FAIL() << "expected semex::Error";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("resolution"), std::string::npos) << what;
    EXPECT_NE(what.find("0.2"), std::string::npos) << what;
    EXPECT_NE(what.find("0.4"), std::string::npos) << what;
  }
  // Within 1e-9 is the same resolution.
  EXPECT_NO_THROW((void)compute_surface_coverage(tree, make_gt(0.4 + 1e-12, {})));
}

TEST(SurfaceCoverageTest, ClassIdOutsideTheMapsClassesThrows) {
  const SemanticOcTree tree(1.0, kTinyClasses);
  EXPECT_THROW((void)compute_surface_coverage(tree, make_gt(1.0, {voxel(0, 0, 0, 3)})), Error);
  EXPECT_THROW((void)compute_surface_coverage(tree, make_gt(1.0, {voxel(0, 0, 0, -1)})), Error);
}

TEST(SurfaceCoverageTest, EmptyGroundTruthGivesNan) {
  SemanticOcTree tree(1.0, kTinyClasses);
  fill_tiny_map(tree);
  const SurfaceCoverage c = compute_surface_coverage(tree, make_gt(1.0, {}));
  EXPECT_EQ(c.surface_voxels, 0u);
  EXPECT_TRUE(std::isnan(c.coverage));
  EXPECT_TRUE(std::isnan(c.class_accuracy));
  for (double v : c.coverage_per_class) EXPECT_TRUE(std::isnan(v));
}

TEST(SurfaceCoverageTest, IndexOutsideTheKeyRangeIsMissedNotAliased) {
  SemanticOcTree tree(1.0, kTinyClasses);
  fill_tiny_map(tree);
  // Index 40000 -> key 72768, which a 16-bit key would wrap to 7232 (index -25536); that
  // voxel is occupied, and must not be taken for the GT voxel.
  test::set_voxel(tree, -25536, 0, 0, 0.9, {0.8f, 0.1f, 0.1f});
  const SurfaceCoverage c = compute_surface_coverage(
      tree, make_gt(1.0, {voxel(40000, 0, 0, 0), voxel(-40000, 0, 0, 0), voxel(0, 0, 0, 0)}));
  EXPECT_EQ(c.surface_voxels, 3u);
  EXPECT_EQ(c.covered, 1u);  // only (0,0,0)
}

TEST(SurfaceCoverageTest, JsonWritesNanAsNull) {
  SemanticOcTree tree(1.0, kTinyClasses);
  fill_tiny_map(tree);
  const nlohmann::json j = compute_surface_coverage(tree, tiny_gt()).to_json();
  EXPECT_TRUE(j["coverage_per_class"][2].is_null());
  EXPECT_TRUE(j["class_accuracy_per_class"][2].is_null());
  EXPECT_DOUBLE_EQ(j["coverage"].get<double>(), 0.4);
  EXPECT_DOUBLE_EQ(j["class_accuracy_per_class"][0].get<double>(), 1.0);
  EXPECT_EQ(j["confusion"], nlohmann::json::parse("[[1,0,0],[0,0,1],[0,0,0]]"));
  EXPECT_EQ(j.dump().find("NaN"), std::string::npos);
  for (const char* key :
       {"num_classes", "occupied_threshold", "surface_voxels", "surface_voxels_per_class",
        "covered", "covered_per_class", "correct", "correct_per_class", "coverage",
        "coverage_per_class", "class_accuracy", "class_accuracy_per_class", "confusion"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j.size(), 13u);
}

}  // namespace
}  // namespace semex
