// ProjectionConfig: defaults, reading the `projection` map, config/projection.yaml, and
// out-of-range values rejected with the file and key path.

#include "semex/projection/projection_config.hpp"

#include <gtest/gtest.h>

#include <string>

#include "semex/core/config/config_document.hpp"
#include "semex/core/config/config_reader.hpp"
#include "unit/core/config_test_support.hpp"

namespace semex {
namespace {

using test::throws_config_error;

ProjectionConfig load(const std::string& yaml) {
  return ProjectionConfig::from_config(
      ConfigDocument::from_string(yaml, "projection.yaml").reader());
}

TEST(ProjectionConfigTest, DefaultsAreValid) {
  const ProjectionConfig c;
  EXPECT_NO_THROW(c.validate());
  EXPECT_EQ(c.pixel_stride, 1);
  EXPECT_EQ(c.downsample_voxel, 0.0);
  EXPECT_TRUE(c.no_return_as_free);
  EXPECT_TRUE(c.reject_without_returns);
  EXPECT_DOUBLE_EQ(c.probability_tolerance, 1e-3);
}

TEST(ProjectionConfigTest, ReadsEveryKey) {
  const ProjectionConfig c = load(
      "projection:\n  pixel_stride: 3\n  downsample_voxel: 0.2\n  no_return_as_free: false\n"
      "  probability_tolerance: 0.01\n  reject_without_returns: false\n");
  EXPECT_FALSE(c.reject_without_returns);
  EXPECT_EQ(c.pixel_stride, 3);
  EXPECT_DOUBLE_EQ(c.downsample_voxel, 0.2);
  EXPECT_FALSE(c.no_return_as_free);
  EXPECT_DOUBLE_EQ(c.probability_tolerance, 0.01);
}

TEST(ProjectionConfigTest, ShippedFileHoldsTheDefaults) {
  const ProjectionConfig c = ProjectionConfig::from_config(
      ConfigDocument::load(SEMEX_SOURCE_DIR "/config/projection.yaml").reader());
  const ProjectionConfig d;
  EXPECT_EQ(c.pixel_stride, d.pixel_stride);
  EXPECT_DOUBLE_EQ(c.downsample_voxel, d.downsample_voxel);
  EXPECT_EQ(c.no_return_as_free, d.no_return_as_free);
  EXPECT_EQ(c.reject_without_returns, d.reject_without_returns);
  EXPECT_DOUBLE_EQ(c.probability_tolerance, d.probability_tolerance);
}

TEST(ProjectionConfigTest, MissingMapKeepsDefaults) {
  EXPECT_EQ(load("other: 1\n").pixel_stride, 1);
}

TEST(ProjectionConfigTest, OutOfRangeValuesNameTheKey) {
  EXPECT_TRUE(throws_config_error([] { (void)load("projection:\n  pixel_stride: 0\n"); },
                                  {"projection.yaml", "projection.pixel_stride"}));
  EXPECT_TRUE(throws_config_error([] { (void)load("projection:\n  downsample_voxel: -0.1\n"); },
                                  {"projection.yaml", "projection.downsample_voxel"}));
  EXPECT_TRUE(throws_config_error([] { (void)load("projection:\n  probability_tolerance: 0\n"); },
                                  {"projection.yaml", "projection.probability_tolerance"}));
  EXPECT_TRUE(throws_config_error([] { (void)load("projection:\n  probability_tolerance: 0.6\n"); },
                                  {"projection.probability_tolerance"}));
}

TEST(ProjectionConfigTest, RejectsUnknownKeysAndWrongTypes) {
  EXPECT_TRUE(throws_config_error([] { (void)load("projection:\n  voxel: 0.1\n"); },
                                  {"projection.yaml", "voxel"}));
  EXPECT_TRUE(throws_config_error([] { (void)load("projection:\n  pixel_stride: two\n"); },
                                  {"projection.yaml", "projection.pixel_stride"}));
}

}  // namespace
}  // namespace semex
