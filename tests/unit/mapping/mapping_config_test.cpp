// MappingConfig: defaults, every key read, the mode names, and bad values rejected with the
// file and key path.

#include "semex/mapping/mapping_config.hpp"

#include <gtest/gtest.h>

#include <string>

#include "semex/core/config/config_document.hpp"
#include "semex/core/config/config_reader.hpp"
#include "unit/core/config_test_support.hpp"

namespace semex {
namespace {

using test::throws_config_error;

MappingConfig load(const std::string& yaml, double lambda = 0.005) {
  return MappingConfig::from_config(ConfigDocument::from_string(yaml, "mapping.yaml").reader(),
                                    lambda);
}

TEST(MappingConfigTest, DefaultsAreThePapers) {
  const MappingConfig c;
  EXPECT_NO_THROW(c.validate());
  EXPECT_DOUBLE_EQ(c.resolution, 0.4);
  EXPECT_EQ(c.mode, FusionMode::kSemantic);
  EXPECT_DOUBLE_EQ(c.clamp_min, 0.12);
  EXPECT_DOUBLE_EQ(c.clamp_max, 0.97);
  EXPECT_DOUBLE_EQ(c.occupied_threshold, 0.7);
  EXPECT_DOUBLE_EQ(c.p_free, 0.4);
  EXPECT_DOUBLE_EQ(c.class_measurement_mixing, 0.0);  // the paper's Bayes product
  EXPECT_DOUBLE_EQ(c.free_ray_margin_sigmas, 0.0);    // rays to the endpoint voxel
}

TEST(MappingConfigTest, ReadsEveryKeyAndTheCameraNoise) {
  const MappingConfig c = load(
      "mapping:\n  resolution: 0.2\n  fusion_mode: geometric\n  p_free: 0.3\n  p_hit_max: 0.8\n"
      "  octomap_prob_hit: 0.75\n  octomap_prob_miss: 0.35\n  clamp_min: 0.1\n  clamp_max: 0.95\n"
      "  occupied_threshold: 0.6\n  class_probability_floor: 0.01\n"
      "  class_measurement_mixing: 0.25\n  free_ray_margin_sigmas: 1.5\n"
      "  ray_end: nearest_return\n  keep_grazed: true\n",
      0.01);
  EXPECT_DOUBLE_EQ(c.resolution, 0.2);
  EXPECT_EQ(c.mode, FusionMode::kGeometric);
  EXPECT_DOUBLE_EQ(c.p_free, 0.3);
  EXPECT_DOUBLE_EQ(c.p_hit_max, 0.8);
  EXPECT_DOUBLE_EQ(c.octomap_prob_hit, 0.75);
  EXPECT_DOUBLE_EQ(c.octomap_prob_miss, 0.35);
  EXPECT_DOUBLE_EQ(c.clamp_min, 0.1);
  EXPECT_DOUBLE_EQ(c.clamp_max, 0.95);
  EXPECT_DOUBLE_EQ(c.occupied_threshold, 0.6);
  EXPECT_DOUBLE_EQ(c.class_probability_floor, 0.01);
  EXPECT_DOUBLE_EQ(c.class_measurement_mixing, 0.25);
  EXPECT_DOUBLE_EQ(c.free_ray_margin_sigmas, 1.5);
  EXPECT_EQ(c.ray_end, RayEnd::kNearestReturn);
  EXPECT_TRUE(c.keep_grazed);
  EXPECT_EQ(load("mapping: {}\n").ray_end, RayEnd::kVoxelCentre);
  EXPECT_EQ(to_string(RayEnd::kNearestReturn), "nearest_return");
  EXPECT_DOUBLE_EQ(c.depth_noise_lambda_a, 0.01);
  EXPECT_EQ(load("mapping:\n  fusion_mode: octomap\n").mode, FusionMode::kOctomap);
  EXPECT_EQ(to_string(FusionMode::kSemantic), "semantic");
}

TEST(MappingConfigTest, RejectsUnknownKeysModesAndOutOfRangeValues) {
  EXPECT_TRUE(throws_config_error([] { (void)load("mapping:\n  resolutoin: 0.2\n"); },
                                  {"mapping.yaml", "mapping.resolutoin"}));
  EXPECT_TRUE(throws_config_error([] { (void)load("mapping:\n  fusion_mode: bayes\n"); },
                                  {"mapping.fusion_mode", "octomap, geometric or semantic"}));
  EXPECT_TRUE(throws_config_error([] { (void)load("mapping:\n  resolution: 0\n"); },
                                  {"mapping.resolution"}));
  EXPECT_TRUE(
      throws_config_error([] { (void)load("mapping:\n  p_free: 0.6\n"); }, {"mapping.p_free"}));
  EXPECT_TRUE(throws_config_error([] { (void)load("mapping:\n  p_hit_max: 0.5\n"); },
                                  {"mapping.p_hit_max"}));
  EXPECT_TRUE(throws_config_error([] { (void)load("mapping:\n  occupied_threshold: 0.99\n"); },
                                  {"mapping.occupied_threshold"}));
  EXPECT_TRUE(throws_config_error([] { (void)load("mapping:\n  class_probability_floor: 0\n"); },
                                  {"mapping.class_probability_floor"}));
  EXPECT_TRUE(
      throws_config_error([] { (void)load("mapping:\n  class_probability_floor: 1e-13\n"); },
                          {"mapping.class_probability_floor", "[1e-12, 0.1)"}));
  EXPECT_TRUE(throws_config_error([] { (void)load("mapping:\n  class_measurement_mixing: 1\n"); },
                                  {"mapping.class_measurement_mixing", "[0, 1)"}));
  EXPECT_TRUE(
      throws_config_error([] { (void)load("mapping:\n  class_measurement_mixing: -0.1\n"); },
                          {"mapping.class_measurement_mixing"}));
  EXPECT_TRUE(throws_config_error([] { (void)load("mapping:\n  free_ray_margin_sigmas: -1\n"); },
                                  {"mapping.free_ray_margin_sigmas", "[0, 10]"}));
  EXPECT_TRUE(throws_config_error([] { (void)load("mapping:\n  ray_end: middle\n"); },
                                  {"mapping.ray_end", "voxel_centre or nearest_return"}));
  EXPECT_TRUE(throws_config_error([] { (void)load("mapping:\n  clamp_max: .nan\n"); },
                                  {"mapping.clamp_max"}));
  EXPECT_TRUE(
      throws_config_error([] { (void)load("mapping: {}\n", -1.0); }, {"depth_noise_lambda_a"}));
}

}  // namespace
}  // namespace semex
